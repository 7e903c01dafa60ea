"""The chip's cocotb bench (tb/chip/tb_chip.v), started by tb.chip.bench: frames fed one at a
time on the chip's frame clock, every stage and record scored against models.chip.ChipModel
per frame, and a ChipOut collected per frame from the RTL's outputs.

The case (UBIBOT_CASE JSON, written by tb/chip/bench.py):
  width, height, pattern, algo, timing ({"camera": CameraTiming fields, "rc5": Timing
          fields, "clock_hz"}), settings ({register: value}, written before frame 0)
  feeder  {"factory": "module:callable", "args": {...}}: the object that gives the frames,
          one at a time (``next_frame()``, ``apply(out)``, ``done``; optional
          ``writes() -> {register: value}`` before each frame and ``mid_write() -> {"name",
          "value", "at"} or None`` in it); tb.chip.bench.Frames plays a fixed list
  out     path of the pickle the ChipOuts (and the feeder) are written to

Frame k's clocks are [W_k, W_k + P): W_0 a few clocks after reset, W_k = W_0 + k P
(P = ChipTiming.period). In each frame's first GAP clocks the bench writes the feeder's
registers (VideoBench.write_reg) and hands the frame to the source so that fval rises on
W_k + GAP (VideoBench.play(first_at=...)); it waits for the overlay's last pixel, lets the
simulation run to W_{k+1}, flushes the record monitors (py_flush) and reads every record of
the frame's window. Then it scores, against the model's frame (ChipModel.frame, with the same
writes): the input monitor (cam_rx), the taps demosaic, colour_disc, noise_filter, tracker
and the overlay's picture (values and clocks, tb/scoreboard.py), the tracker's three record
streams, the four PPIR streams, the formation controller's inputs (at its start: what
rtl/chip.v wires into it) and outputs and the three IR pins' change records (tb/records.py); the
RTL's ChipOut must equal the model's. Then ``feeder.apply(out)`` and the next frame.
A mid-frame write (``mid_write``, "at" clocks after fval rises) goes in through the harness's
scheduled write and, as documented, counts from the next frame (the model writes it to the
live bank after the frame).
"""
from __future__ import annotations

import importlib
import pickle
import time
from pathlib import Path

import numpy as np

import cocotb
from cocotb.triggers import RisingEdge

from models import rc5, regmap
from models import tracker as tm
from models.chip import (FC_SPEC, GAP, ChipModel, ChipOut, ChipTiming, fc_in_spec,
                         formation_dicts, formation_row, split_pins)
from models.stream import CameraTiming
from tb.capture import Capture, read_capture, record_bytes
from tb.records import Records, check_records, records_from_capture, spec_bits
from tb.scoreboard import Expected, ScoreboardMismatch, check_frames
from tb.video import VideoBench, load_case, run_dir, write_result

TAPS = (("demosaic", 36, (12, 12, 12)), ("colour_disc", 2, (1, 1)),
        ("noise_filter", 2, (1, 1)), ("tracker", 2, (1, 1)))
PPIR_FILES = (("ppir_f1_ratio", tm.PPIR_RATIO_SPEC), ("ppir_f1_dist", tm.PPIR_DIST_SPEC),
              ("ppir_f2_ratio", tm.PPIR_RATIO_SPEC), ("ppir_f2_dist", tm.PPIR_DIST_SPEC))
IR_SPEC = [("bb", 1), ("ir", 1)]


def timing_from(d: dict) -> ChipTiming:
    return ChipTiming(CameraTiming(**d["camera"]), rc5.Timing(**d["rc5"]),
                      float(d.get("clock_hz", 77e6)))


def make(spec: dict):
    mod, _, name = spec["factory"].partition(":")
    return getattr(importlib.import_module(mod), name)(**spec.get("args", {}))


class Files:
    """The monitors' files, read on from where the last read stopped."""

    def __init__(self, rdir: Path):
        self.rdir = rdir
        self.off: dict[str, int] = {}

    def read(self, name: str, bits: int):
        path = self.rdir / f"{name}.bin"
        if not path.exists():
            return None
        cap = read_capture(path, bits, self.off.get(name, 0), complete_only=True)
        self.off[name] = self.off.get(name, 0) + len(cap) * record_bytes(bits)
        return cap


@cocotb.test()
async def run_chip(dut):
    case = load_case()
    w, h = int(case["width"]), int(case["height"])
    timing = timing_from(case["timing"])
    model = ChipModel(w, h, case.get("settings") or {}, timing, case.get("pattern", "GRBG"),
                      case.get("algo", "linear"), security=bool(case.get("security")))
    feeder = make(case["feeder"])
    bench = VideoBench(dut, out_bits=36, in_bits=12)
    out_dir = run_dir()
    files = Files(out_dir)
    await bench.reset()
    period = model.period
    for name, value in (case.get("settings") or {}).items():   # before frame 0
        await bench.write_reg(*regmap.encode(name, value))
    w0 = await bench.cycle_now() + 4               # frame 0's clock 0
    await RisingEdge(bench.clk)
    spec_t = tm.record_spec(w, h)
    spec_fi = fc_in_spec(w, h)
    pend = {n: [] for n in [f"trk_r{r}" for r in range(3)] + [f for f, _ in PPIR_FILES]
            + [f"ir_r{r}" for r in range(3)] + ["formation", "fc_in"]}
    ir_hist = [([], []) for _ in range(3)]          # every {bb, ir} record so far, per robot
    outs: list[ChipOut] = []
    summary: dict = {"frames": 0, "width": w, "height": h, "period": period, "w0": w0}
    t_model = t_score = 0.0
    k = 0
    while not feeder.done:
        c0 = w0 + k * period
        first_at = c0 + GAP
        bayer = np.asarray(feeder.next_frame())
        writes = feeder.writes() if hasattr(feeder, "writes") else {}
        items = list(writes.items()) if isinstance(writes, dict) else list(writes or [])
        if k:
            await bench.run_to(c0 + 2)
        for name, value in items:
            await bench.write_reg(*regmap.encode(name, value))
        mid = feeder.mid_write() if hasattr(feeder, "mid_write") else None
        t0 = time.perf_counter()
        exp = model.frame(bayer, items)
        t_model += time.perf_counter() - t0
        if mid is not None:
            at = first_at + int(mid["at"])
            cam = timing.camera.resolved(w)
            lo = first_at + cam.fv_pre + 2              # the chip's first pixel: the bank loads
            hi = first_at + cam.frame_period(w, h) - cam.vblank - cam.fv_post
            if not lo < at < hi:
                raise ValueError(f"mid_write at {mid['at']}: not inside frame {k}'s pixels "
                                 f"({lo - first_at} < at < {hi - first_at})")
            addr, data = regmap.encode(mid["name"], mid["value"])
            bench.schedule_write(addr, data, at)
        cap, first, timed_out = await bench.play(
            bayer[None].astype(np.uint16), timing.camera, h * w, period,
            max_words=case.get("max_words"), first_at=first_at)
        assert not timed_out, f"frame {k}: timed out after {len(cap)} of {h * w} outputs"
        if mid is not None:
            model.regs.write(addr, data)            # in the live bank: from the next frame
        # the rest of the frame's window, then every record of it
        end = c0 + period
        await bench.run_to(end)
        dut.py_flush.value = 1
        await bench.run_to(end + 2)
        dut.py_flush.value = 0
        t0 = time.perf_counter()
        got_in = bench.read_in()
        taps = bool(case.get("taps", True))
        caps = {n: files.read(f"tap_{n}", bits) for n, bits, _ in TAPS} if taps else {}
        if model.security:
            caps["opc"] = files.read("tap_opc", 1)
        recs = {}
        for name in pend:
            bits = spec_bits(spec_t) if name.startswith("trk") else 32 if name.startswith(
                "ppir") else spec_bits(FC_SPEC) if name == "formation" else spec_bits(
                spec_fi) if name == "fc_in" else 2
            c = files.read(name, bits)
            pend[name].append(c)
            allc = Capture.concat([x for x in pend[name] if x is not None and len(x)]) \
                if any(x is not None and len(x) for x in pend[name]) else None
            if allc is None:
                recs[name], pend[name] = None, []
                continue
            inside = allc.cycle < end
            recs[name] = allc[np.nonzero(inside)[0]] if inside.any() else None
            pend[name] = [allc[np.nonzero(~inside)[0]]] if (~inside).any() else []
        score(k, model, exp, c0 - k * period, got_in, cap, caps, recs, spec_t, out_dir, taps)
        # the RTL's ChipOut
        rtl_out = chip_out(k, model, recs, cap, spec_t, c0, end, ir_hist, w, h)
        diff = rtl_out.diff(exp)
        assert diff is None, f"frame {k}: the RTL's ChipOut differs from the model's: {diff}"
        t_score += time.perf_counter() - t0
        outs.append(rtl_out)
        feeder.apply(rtl_out)
        k += 1
    await bench.cycle_now()
    err = int(bench.dut.err.value)
    assert err == 0, f"error flags raised at the end: {err:#x}"
    summary.update(frames=k, err=err, model_s=t_model, score_s=t_score,
                   timings=bench.timings)
    with open(case["out"], "wb") as f:
        pickle.dump({"outs": outs, "feeder": feeder}, f)
    write_result(summary)


def score(k, model, exp, w0, got_in, cap, caps, recs, spec_t, out_dir, taps=True):
    """Every stage of frame k (values and clocks) and its records against the model; a
    difference names the frame and the stage or record stream first."""
    try:
        _score(k, model, exp, w0, got_in, cap, caps, recs, spec_t, out_dir, taps)
    except ScoreboardMismatch as exc:
        raise ScoreboardMismatch(f"frame {k}, {exc.args[0] if exc.args else exc}") from None


def _score(k, model, exp, w0, got_in, cap, caps, recs, spec_t, out_dir, taps=True):
    """``taps`` false (the case's "taps"): the taps were not recorded, the stages between the
    input and the overlay are not scored one by one."""
    stem = f"frame{k}"
    off = w0                                        # model clocks -> the run's
    for (stage, vals, clk) in model.taps:
        if not taps and stage.name != "cam_rx":
            continue
        e = Expected(vals, clk + off, stage.channel_names,
                     max_value=max((1 << f.width) - 1 for f in stage.out_fields))
        got = got_in if stage.name == "cam_rx" else caps.get(stage.name)
        _named(stage.name, check_frames, e, got, stage.widths, out_dir,
               stem=f"{stem}-{stage.name}", images=False)
    if model.security:
        mv, mc = model.opc_tap
        _named("opc", check_frames, Expected(mv, mc + off, ("motion",), max_value=1),
               caps["opc"], [1], out_dir, stem=f"{stem}-opc", images=False)
    ov = exp.overlay[None].astype(np.int64)
    _named("overlay", check_frames, Expected(ov, model.overlay_clocks + off, ("r", "g", "b"),
                                             max_value=4095), cap,
           [12, 12, 12], out_dir, stem=f"{stem}-overlay", images=False)
    tr = exp.records["tracker"]
    c0 = k * model.period
    for r in range(3):
        want = Records.from_rows(spec_t, [tr["clock"] + c0 + off], [tr["robots"][r]],
                                 "res_valid")
        check_records(want, _records(recs[f"trk_r{r}"], spec_t), out_dir,
                      f"{stem}-tracker-r{r}")
    for f in range(2):
        p = exp.records["ppir"][f]
        for kind, spec in (("ratio", tm.PPIR_RATIO_SPEC), ("dist", tm.PPIR_DIST_SPEC)):
            names = ("rv", "rh") if kind == "ratio" else ("rs", "rc")
            rows = [] if p is None else [{names[0]: p[names[0]], names[1]: p[names[1]]}]
            ck = [] if p is None else [p[f"{kind}_clock"] + c0 + off]
            want = Records.from_rows(spec, ck, rows)
            check_records(want, _records(recs[f"ppir_f{f + 1}_{kind}"], spec), out_dir,
                          f"{stem}-ppir-f{f + 1}-{kind}")
    # the formation controller's inputs at its start (what rtl/chip.v wires into it)
    spec_fi = fc_in_spec(model.width, model.height)
    ck, row = model.fc_in
    check_records(Records.from_rows(spec_fi, [ck + c0 + off], [row]),
                  _records(recs["fc_in"], spec_fi), out_dir, f"{stem}-formation-inputs")
    fc = exp.records["formation"]
    want = Records.from_rows(FC_SPEC, [fc[0]["clock"] + c0 + off], [formation_row(fc)])
    check_records(want, _records(recs["formation"], FC_SPEC), out_dir, f"{stem}-formation")
    for r in range(3):
        ck, val = model.pin_records[r]
        want = Records.from_rows(IR_SPEC, ck + c0 + off,
                                 [{"bb": int(v) >> 1, "ir": int(v) & 1} for v in val])
        check_records(want, _records(recs[f"ir_r{r}"], IR_SPEC), out_dir, f"{stem}-ir-r{r}")


def _named(stage: str, fn, *a, **kw):
    try:
        return fn(*a, **kw)
    except ScoreboardMismatch as exc:
        raise ScoreboardMismatch(f"stage {stage}: {exc}") from None


def _records(cap, spec) -> Records:
    if cap is None:
        return Records(spec, np.zeros(0, np.int64), {n: np.zeros(0, np.int64)
                                                     for n, *_ in spec})
    return records_from_capture(cap, spec)


def chip_out(k, model, recs, cap, spec_t, c0, end, ir_hist, w, h) -> ChipOut:
    """The ChipOut of frame k from the RTL's records (clocks from the frame's clock 0)."""
    rows = []
    clock = None
    for r in range(3):
        rec = _records(recs[f"trk_r{r}"], spec_t)
        if rec.clocks.size != 1:
            raise AssertionError(f"frame {k}: {rec.clocks.size} tracker records of robot {r}")
        row = {n: int(rec.fields[n][0]) for n, *_ in spec_t}
        clock = int(rec.clocks[0]) - c0
        rows.append(row)
    ok = bool(rows[0]["ok"])
    ppir = []
    for f in range(2):
        ra = _records(recs[f"ppir_f{f + 1}_ratio"], tm.PPIR_RATIO_SPEC)
        di = _records(recs[f"ppir_f{f + 1}_dist"], tm.PPIR_DIST_SPEC)
        if ra.clocks.size == 0 and di.clocks.size == 0:
            ppir.append(None)
            continue
        ppir.append({"ratio_clock": int(ra.clocks[0]) - c0, "rv": int(ra.fields["rv"][0]),
                     "rh": int(ra.fields["rh"][0]), "dist_clock": int(di.clocks[0]) - c0,
                     "rs": int(di.fields["rs"][0]), "rc": int(di.fields["rc"][0])})
    ir, bb = [], []
    for r in range(3):
        rec = _records(recs[f"ir_r{r}"], IR_SPEC)
        ir_hist[r][0].extend(rec.clocks.tolist())
        ir_hist[r][1].extend((2 * rec.fields["bb"] + rec.fields["ir"]).tolist())
        p_ir, p_bb = split_pins(np.array(ir_hist[r][0], np.int64),
                                np.array(ir_hist[r][1], np.int64))
        for pins, out in ((p_ir, ir), (p_bb, bb)):
            sel = (pins[0] >= c0) & (pins[0] < end)
            out.append((pins[0][sel] - c0, pins[1][sel]))
    fr = _records(recs["formation"], FC_SPEC)
    if fr.clocks.size != 1:
        raise AssertionError(f"frame {k}: {fr.clocks.size} formation records")
    fc = formation_dicts({n: int(fr.fields[n][0]) for n, *_ in FC_SPEC}, int(fr.clocks[0]) - c0)
    pic = cap.fields([12, 12, 12]).reshape(h, w, 3).astype(np.uint16)
    return ChipOut({"tracker": {"clock": clock, "ok": ok,
                                "robots": [{n: row[n] for n, *_ in spec_t} for row in rows]},
                    "ppir": ppir, "formation": fc}, ir, bb, pic)
