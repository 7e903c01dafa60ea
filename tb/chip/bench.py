"""The chip bench (tb/chip/tb_chip.v + tb/chip/test_chip.py) on the kit: build the top for a
frame size and a ChipTiming, feed it frames one at a time, get a ChipOut per frame.

    run_chip(sim, frames, work, timing=..., settings=..., writes=..., mid_writes=...)
        a fixed list of Bayer frames (tests): every stage and record scored per frame against
        models.chip.ChipModel by the bench (a difference raises SimulationFailed); returns
        the bench's summary with "outs" (the RTL's ChipOut per frame)
    run_loop(scenario, sim, out_dir, feeder="models.loop:ClosedLoop")
        the closed loop with the RTL in it: the feeder (``next_frame()``, ``apply(out)``,
        ``done``; optional ``writes()``) is built inside the simulator's Python from
        ``feeder(scenario)``, and in this process first to learn the frame size and timing
        (``width``, ``height``, ``chip_timing`` or a ChipTiming ``timing``; ``settings``);
        returns the ChipOut list (``return_feeder=True``: and the feeder as the bench left it)

The top's parameters: the frame size, the demosaic's pattern and algorithm, the register
map's reset image at the frame size (BenchTop(reg_frame=True)), the transmitters' timing
(models.rc5.Timing, ChipTiming.rc5), the source's capacity (one frame).
"""
from __future__ import annotations

import importlib
import json
import pickle
from dataclasses import asdict
from pathlib import Path

import numpy as np

from models.chip import ChipModel, ChipTiming
from tb.kit import BenchTop
from tb.runner import run

TOP = BenchTop("chip", rtl=("chip_top", "cam_rx", "chip", "regmap", "demosaic", "stream_window", "colour_disc",
                            "noise_filter", "track_core", "tracker", "ppir_meas", "ppir", "ppir_div",
                            "formation", "formation_head", "formation_speed", "sbala",
                            "sbala_div", "sbala_hypot", "sbala_lut", "sbala_turn1",
                            "sbala_turn2", "sbala_fsm", "rc5_tx", "pixel_fifo", "overlay",
                            "opc"),
               cam_rx=True, taps=("demosaic", "colour_disc", "noise_filter", "tracker"),
               tb_files=("tracker/tracker_records.v",), reg_frame=True, dut_cam=True)
PLUSARGS = (["+mon_out=mon_out.bin", "+mon_in=mon_in.bin"]
            + [f"+tap_{t}=tap_{t}.bin" for t in TOP.taps]
            + [f"+trk_r{r}=trk_r{r}.bin" for r in range(3)]
            + [f"+ppir_f{f}_{k}=ppir_f{f}_{k}.bin" for f in (1, 2) for k in ("ratio", "dist")]
            + [f"+ir_r{r}=ir_r{r}.bin" for r in range(3)] + ["+formation=formation.bin", "+fc_in=fc_in.bin",
                                                               "+tap_opc=tap_opc.bin"])


class Frames:
    """A feeder that plays a fixed list of frames (tests): frame k with ``writes[k]``
    ({register: value}) before it and ``mid_writes[k]`` ({"name", "value", "at"}) in it."""

    def __init__(self, path: str, writes=None, mid_writes=None):
        self.frames = np.load(path)
        self.writes_ = list(writes or [])
        self.mid_ = list(mid_writes or [])
        self.k = 0
        self.applied = []

    @property
    def done(self) -> bool:
        return self.k >= len(self.frames)

    def next_frame(self):
        f = self.frames[self.k]
        return f

    def writes(self):
        return self.writes_[self.k] if self.k < len(self.writes_) else {}

    def mid_write(self):
        return self.mid_[self.k] if self.k < len(self.mid_) else None

    def apply(self, out):
        self.applied.append(out)
        self.k += 1


def timing_dict(t: ChipTiming) -> dict:
    return {"camera": asdict(t.camera), "rc5": t.rc5.params(), "clock_hz": t.clock_hz}


def params(width: int, height: int, timing: ChipTiming, pattern: str = "GRBG",
           algo: str = "linear", security: bool = False) -> tuple[dict, str]:
    """The top's parameters and its build name."""
    model = ChipModel(width, height, None, timing, pattern, algo)
    p = TOP.params(model.chain, width, height, frames=1)
    p.update(timing.rc5.params())
    p.update(SECURITY=int(security), SLOT_W=32)
    name = TOP.build_name(model.chain, width, height, frames=1) + "-rc5-" + "-".join(
        str(v) for v in timing.rc5.params().values()) + ("-opc" if security else "")
    return p, name


def _run(sim: str, width: int, height: int, timing: ChipTiming, feeder: dict, work: Path,
         settings: dict | None, run_name: str, pattern: str = "GRBG", algo: str = "linear",
         waves: bool | None = None, security: bool = False, taps: bool = True) -> dict:
    """``taps=False``: the tap monitors (demosaic, colour_disc, noise_filter, the tracker's
    marks) record nothing and the bench scores the input, the overlay's picture and every
    record only (a full frame whose stages are scored tap by tap on small frames)."""
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    p, name = params(width, height, timing, pattern, algo, security)
    case = {"width": width, "height": height, "pattern": pattern, "algo": algo,
            "security": bool(security),
            "timing": timing_dict(timing), "settings": settings or {}, "feeder": feeder,
            "out": str(work / "outs.pkl"), "max_words": p["MAX_WORDS"], "taps": bool(taps)}
    plusargs = PLUSARGS if taps else [a for a in PLUSARGS if not any(
        a.startswith(f"+tap_{t}=") for t in TOP.taps)]
    (work / "case.json").write_text(json.dumps(case))
    rdir = run(sim, TOP.toplevel, TOP.sources(), "tb.chip.test_chip", name, parameters=p,
               plusargs=plusargs, extra_env={"UBIBOT_CASE": str(work / "case.json")},
               run_name=run_name, waves=waves)
    result = json.loads((rdir / "result.json").read_text())
    result["run_dir"] = str(rdir)
    with open(work / "outs.pkl", "rb") as f:
        got = pickle.load(f)
    result["outs"], result["feeder"] = got["outs"], got["feeder"]
    return result


def run_chip(sim: str, frames: np.ndarray, work: Path, timing: ChipTiming | None = None,
             settings: dict | None = None, writes=None, mid_writes=None,
             run_name: str = "chip", **kw) -> dict:
    """Play (F, H, W) Bayer frames through the chip one at a time (see the module doc)."""
    frames = np.asarray(frames)
    if frames.ndim != 3:
        raise ValueError(f"frames: (F, H, W) Bayer frames, got shape {frames.shape}")
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    np.save(work / "frames.npy", frames.astype(np.uint16))
    feeder = {"factory": "tb.chip.bench:Frames",
              "args": {"path": str(work / "frames.npy"), "writes": writes or [],
                       "mid_writes": mid_writes or []}}
    _, h, w = frames.shape
    return _run(sim, w, h, timing or ChipTiming(), feeder, work, settings, run_name, **kw)


def _factory(spec: str):
    mod, _, name = spec.partition(":")
    return getattr(importlib.import_module(mod), name)


def chip_timing_of(feeder) -> ChipTiming:
    t = getattr(feeder, "chip_timing", None) or getattr(feeder, "timing", None)
    if not isinstance(t, ChipTiming):
        raise ValueError("the feeder gives no ChipTiming (attribute chip_timing or timing)")
    return t


def run_loop(scenario, sim: str, out_dir: Path, feeder: str = "models.loop:ClosedLoop",
             return_feeder: bool = False, run_name: str = "loop", **kw):
    """The closed loop with the RTL chip in it (LOOP_API.md section 2): ``feeder(scenario)``
    gives the frames one at a time; frame k + 1 is rendered after frame k's ChipOut is
    applied. ``scenario`` must be JSON-able (a dict or a path string)."""
    probe = _factory(feeder)(scenario)
    w, h = int(probe.width), int(probe.height)
    timing = chip_timing_of(probe)
    settings = dict(getattr(probe, "settings", None) or {})
    r = _run(sim, w, h, timing, {"factory": feeder, "args": {"scenario": scenario}},
             Path(out_dir), settings, run_name, **kw)
    return (r["outs"], r["feeder"]) if return_feeder else r["outs"]
