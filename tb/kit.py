"""The video-pipeline kit, pytest side: one call plays frames through any video bench.

A video bench is a bench top ``tb/<name>/tb_<name>.v`` (tb/hdl/video_harness.v as ``h``, the
device under test or a chain of them, optional tap monitors) and a golden model: a
:class:`models.pipeline.Stage` or :class:`~models.pipeline.Chain` of the cores it holds.
:func:`run_video` builds the top for the frame size and the model's HDL parameters, writes the
case, and runs the one generic cocotb bench (tb/test_video.py), which plays the frames from
the HDL source, scores every tap and the output against the model (values and clocks, whole
frames) and raises on the first stage whose output differs.

    from tb.kit import BenchTop, run_video
    TOP = BenchTop("noise_filter", rtl=("noise_filter", "stream_window"), cam_rx=False)
    run_video(sim, TOP, NoiseFilter(), frames, tmp_path, stim=Stimulus(stream=True, ...))

The stage the harness itself contributes (``cam_rx`` with ``cam_rx=True``, else ``source``) is
put in front of the model; its tap is the harness's input monitor.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from models.pipeline import CamRx, Chain, Source, Stage
from models.stream import HEADER_WORDS, CameraTiming, Stimulus
from tb.runner import TB, hdl, rtl, run

HARNESS = ("clk_gen", "frame_source", "stream_monitor", "video_harness")
MAX_FRAMES = 4     # default replay capacity of a build (frames of its size)
BUILD_PARAMS_MAX = 200   # longer parameter strings are replaced by a digest in build names (a file name holds 255 bytes; the detect chain has 161)


@dataclass(frozen=True)
class BenchTop:
    """A video bench top: ``tb/<name>/tb_<name>.v`` and the rtl modules it instantiates.

    Every top has the parameters WIDTH, HEIGHT, MAX_WORDS and CAM_RX (handed to the harness)
    besides its cores'. ``cam_rx``: the default front (cam_rx, or the source's stream pins;
    :func:`run_video` can choose the other). ``taps``: names of the stages (other than the
    last) whose output the top records with a ``stream_monitor`` named by the plusarg
    ``tap_<stage>=%s``. The top's ``err_i`` to the harness has one bit per core, the first
    core's in bit 0. ``module``, ``top_params``: a top shared by several benches (the module
    ``tb_<module>`` with these fixed parameters; the build folders keep the bench's ``name``).
    ``tb_files``: bench modules besides the harness the top instantiates
    (e.g. ``tracker/tracker_records.v``, the tracker's record monitors, or ``hdl/unit_stage.v``)."""

    name: str
    rtl: tuple[str, ...]
    cam_rx: bool = True
    taps: tuple[str, ...] = ()
    tb_files: tuple[str, ...] = ()     # further bench files, paths under tb/ (record monitors)
    folder: str | None = None          # tb/<folder>/ holds the top (default: tb/<module>/)
    module: str | None = None          # the top is tb_<module> (default: tb_<name>), so that
    #                                    two benches can share one top with other parameters
    top_params: tuple = ()             # (name, value) pairs: the top's own fixed parameters
    reg_frame: bool = False            # its rtl/regmap.v resets to the register defaults at
    #                                    the frame size (models.regmap.defaults(w, h): the
    #                                    docking areas), not the table's 1280x1024 ones
    dut_cam: bool = False              # the device under test holds its own cam_rx (a chain
    #                                    top from the camera pins: rtl/security.v): the top
    #                                    sets the harness's DUT_CAM 1 and feeds it that
    #                                    cam_rx's stream and error flag; camera pins only

    @property
    def toplevel(self) -> str:
        return f"tb_{self.module or self.name}"

    @property
    def top_file(self) -> Path:
        return TB / (self.folder or self.module or self.name) / f"{self.toplevel}.v"

    def sources(self) -> list[Path]:
        """The harness (with cam_rx, which the top holds even when unused) and the cores."""
        return hdl(*HARNESS) + rtl(*dict.fromkeys(("cam_rx",) + tuple(self.rtl))) + \
            [TB / f for f in self.tb_files] + [self.top_file]

    def front(self, in_bits: int, cam_rx: bool | None = None) -> Stage:
        """The harness's own stage in front of the cores."""
        cam = self._cam(cam_rx)
        return CamRx(in_bits) if cam else Source(in_bits)

    def _cam(self, cam_rx: bool | None) -> bool:
        cam = self.cam_rx if cam_rx is None else cam_rx
        if self.dut_cam and not cam:
            raise ValueError(f"bench {self.name!r}: its device under test holds cam_rx, so it "
                             f"takes camera pins only (cam_rx=False, or idle clocks inside a "
                             f"line, cannot be played)")
        return cam

    def params(self, model: Stage, width: int, height: int, frames: int = MAX_FRAMES,
               cam_rx: bool | None = None) -> dict:
        """HDL parameters of the top: the frame size, the replay capacity, the front, and the
        model's."""
        cam = self._cam(cam_rx)
        p = {"WIDTH": width, "HEIGHT": height, **model.hdl_params(), **dict(self.top_params),
             "MAX_WORDS": HEADER_WORDS + frames * width * height, "CAM_RX": int(cam)}
        if self.reg_frame and "REG_DEFAULTS" in p:
            from models import regmap
            p.update(regmap.hdl_params(width, height))
        return p

    def build_name(self, model: Stage, width: int, height: int, frames: int = MAX_FRAMES,
                   cam_rx: bool | None = None) -> str:
        cam = self.cam_rx if cam_rx is None else cam_rx
        p = "-".join(f"{k}{v}" for k, v in sorted(model.hdl_params().items()))
        if len(p) > BUILD_PARAMS_MAX:          # a file name holds 255 bytes: a digest instead
            p = "p" + hashlib.sha256(p.encode()).hexdigest()[:16]
        return (f"{self.name}-{width}x{height}" + (f"-{p}" if p else "") +
                ("" if cam else "-stream") + f"-f{frames}")


def chain_for(top: BenchTop, model: Stage, cam_rx: bool | None = None) -> Chain:
    """The model of everything the bench holds: the harness's stage, then the cores."""
    return Chain(top.front(model.stages[0].in_bits, cam_rx), model)


@dataclass
class Case:
    """A prepared run of a bench top: its case file and what the runner needs."""

    top: BenchTop
    path: Path                 # case.json
    params: dict               # HDL parameters
    build_name: str
    plusargs: list[str]

    def run(self, sim: str, run_name: str, waves: bool | None = None) -> Path:
        return run(sim, self.top.toplevel, self.top.sources(), "tb.test_video", self.build_name,
                   parameters=self.params, plusargs=self.plusargs,
                   extra_env={"UBIBOT_CASE": str(self.path)}, run_name=run_name, waves=waves)


def prepare(top: BenchTop, model: Stage, frames: np.ndarray, work: Path, *,
            timing: dict | CameraTiming | None = None, stim: Stimulus | None = None,
            mode: str = "source", max_frames: int | None = None, mon_in: bool = True,
            cam_rx: bool | None = None, hdl_size: tuple[int, int] | None = None,
            prelude: np.ndarray | None = None, taps: bool = True,
            **extra) -> Case:
    """Write the frames and the case file for tb/test_video.py into ``work``.

    ``hdl_size`` (width, height): build the top for another frame size than the frames have
    (malformed-frame tests, mode "flags"). ``prelude`` (P, H', W'): frames of any size played
    before the frames and not scored (malformed frames followed by good ones). Runtime
    settings go through the register map (``reg_writes``, see :func:`run_video`).
    ``taps=False``: the top's tap monitors record nothing and only the input and the output
    are scored (a full frame whose stages are scored tap by tap on small frames)."""
    frames = np.asarray(frames)
    if frames.ndim == 2:
        frames = frames[None]
    if frames.ndim != 3:
        raise ValueError(f"frames must be (H, W) or (F, H, W), got shape {frames.shape}")
    _, h, w = frames.shape
    if hdl_size is not None:
        if mode != "flags":
            raise ValueError("frames of another size than the build can only be played in "
                             "mode 'flags' (nothing to score them against)")
        w, h = hdl_size
    max_frames = max_frames or MAX_FRAMES
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    np.save(work / "frames.npy", frames.astype(np.uint64 if frames.dtype.itemsize > 2
                                               else np.uint16))
    if isinstance(timing, CameraTiming):
        timing = asdict(timing)
    if stim is not None and stim.idle_thr and cam_rx is None:
        cam_rx = False                     # idle clocks inside a line: stream pins only
    cam = top._cam(cam_rx)
    stim = Stimulus(**{**asdict(stim or Stimulus()), "stream": not cam})
    chain = chain_for(top, model, cam_rx)
    p = top.params(model, w, h, max_frames, cam_rx)
    if prelude is not None:
        prelude = np.asarray(prelude)
        if prelude.ndim != 3 or HEADER_WORDS + prelude.size > p["MAX_WORDS"]:
            raise ValueError(f"a prelude is (P, H, W) frames that fit the build's MAX_WORDS "
                             f"{p['MAX_WORDS']}, got shape {prelude.shape}")
        np.save(work / "prelude.npy", prelude.astype(np.uint64 if prelude.dtype.itemsize > 2
                                                     else np.uint16))
        extra["prelude"] = str(work / "prelude.npy")
    if extra.get("reg_writes") is not None:
        extra["reg_writes"] = encode_writes(extra["reg_writes"])
    if top.reg_frame:
        extra["reg_frame"] = [w, h]
    case = {"model": chain.spec(), "frames": str(work / "frames.npy"), "mode": mode,
            "timing": timing or {}, "stim": _stim_dict(stim), "max_words": p["MAX_WORDS"],
            "mon_in": mon_in, "taps": list(top.taps) if taps else [], **extra}
    (work / "case.json").write_text(json.dumps(case))
    plus = ["+mon_out=mon_out.bin"] + (["+mon_in=mon_in.bin"] if mon_in else []) + \
        [f"+tap_{t}=tap_{t}.bin" for t in case["taps"]]
    return Case(top, work / "case.json", p, top.build_name(model, w, h, max_frames, cam_rx),
                plus)


def run_video(sim: str, top: BenchTop, model: Stage, frames: np.ndarray, work: Path, *,
              run_name: str | None = None, waves: bool | None = None, **kw) -> dict:
    """Play frames through the bench top on ``sim``; the bench scores every tap and output
    against ``model`` (values and clocks) and raises ``SimulationFailed`` on any difference.
    Returns the bench's summary with ``run_dir`` added. ``work`` holds the case and frames.

    ``frames`` (F, H, W): the input samples (packed integers for multi-field inputs).
    Keywords of :func:`prepare`: ``timing``, ``stim``, ``mode``, ``max_frames``, ``mon_in``,
    ``cam_rx`` (feed the cores through cam_rx, or straight from the source's stream pins,
    which seeded idle clocks need; default: the top's), and case fields for
    tb/test_video.py: ``per_frame_start``, ``poison``, ``save_output``, ``expect_err``,
    ``corrupt``, ``reg_writes`` (register writes per frame, for tops with rtl/regmap.v:
    dicts {"frame", "name", "value"} and optional "at", the clocks after the frame's start is
    armed for a mid-frame write; see tb/test_video.py), ``save_png`` (a folder: the output
    frames as PNG, models.overlay.write_png), ``reset`` ([frame, row, column]: the cores are
    reset there, mid-stream), and ``prelude`` (see :func:`prepare`).
    """
    case = prepare(top, model, frames, work, **kw)
    rdir = case.run(sim, run_name or kw.get("mode", "source"), waves)
    result = json.loads((rdir / "result.json").read_text())
    result["run_dir"] = str(rdir)
    return result


def encode_writes(writes) -> list[dict]:
    """Register writes by name ({"frame", "name", "value"[, "at"]}) -> the case's
    {"frame", "addr", "data", "at", "name"} (models.regmap.encode checks each)."""
    from models.regmap import encode
    ws = []
    for wr in writes:
        if "addr" in wr:                       # already encoded
            ws.append(dict(wr))
            continue
        addr, data = encode(wr["name"], wr["value"])
        ws.append({"frame": int(wr["frame"]), "addr": addr, "data": data,
                   "at": wr.get("at"), "name": wr["name"]})
    return ws


def _stim_dict(stim: Stimulus | None) -> dict:
    if stim is None:
        return {}
    d = asdict(stim)
    if d["glitch"] is not None:
        d["glitch"] = list(d["glitch"])
    return d


def stim_from_dict(d: dict | None) -> Stimulus:
    d = dict(d or {})
    if d.get("glitch") is not None:
        d["glitch"] = tuple(d["glitch"])
    return Stimulus(**d)


def random_frames(seed: int, n: int, h: int, w: int, extremes: bool = True,
                  bits: int = 12) -> np.ndarray:
    """(n, h, w) random samples; with ``extremes`` a black top row, a saturated bottom row and
    a saturated and a black column (borders and full scale on purpose)."""
    rng = np.random.default_rng(seed)
    top = (1 << bits) - 1
    f = rng.integers(0, top, (n, h, w), dtype=np.uint64 if bits > 62 else np.int64,
                     endpoint=True)
    if extremes:
        f[:, 0, :] = 0
        f[:, -1, :] = top
        f[:, :, 1] = top
        f[:, :, -2] = 0
    return f
