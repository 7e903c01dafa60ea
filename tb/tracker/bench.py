"""Run the tracker's bench tops on the kit and score their records (tests, scripts).

Two tops hold rtl/tracker.v:

* ``TRACKER`` (tb/tracker/tb_tracker.v): rtl/track_core.v, the tracker and the two PPIRs
  behind it, fed {green, blue} marks from the source's stream pins (any timing; malformed
  frames).
* ``TRACK`` (tb/track/tb_track.v): rtl/track.v, camera pins -> its own cam_rx -> demosaic
  -> colour_disc -> noise_filter -> track_core (tracker -> ppir_meas -> 2 x ppir).

:func:`run_tracking` plays frames through either with :func:`tb.kit.prepare` (the generic
bench scores every tap and the tracker's pass-through marks, values and clocks), then scores
here, with tb/records.py, the tracker's three per-frame record streams (``tracker-r0..2``) and
the four PPIR streams (``ppir-f1-ratio`` ...), against models/tracker.py, values
and clocks. The model's input is the tracker's input stream *as the model chain predicts it*
(from the input monitor's clocks), except for malformed input (mode ``flags`` or a glitch,
on ``TRACKER``), where it is the stream the tracker took (the harness's input monitor: on that top the
tracker's own input).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from models import tracker as tm
from models.pipeline import Chain
from tb.capture import read_capture
from tb.kit import BenchTop, prepare
from tb.records import Records, check_records, records_from_capture, spec_bits

TRACKER = BenchTop("tracker", rtl=("track_core", "tracker", "ppir_meas", "ppir_div", "ppir"),
                   cam_rx=False,
                   tb_files=("tracker/tracker_records.v", "tracker/ppir_records.v"))
TRACK = BenchTop("track", rtl=("track", "detect", "cam_rx", "demosaic", "colour_disc",
                               "noise_filter", "stream_window", "track_core", "tracker",
                               "ppir_meas", "ppir_div", "ppir"),
                 cam_rx=True, taps=("demosaic", "colour_disc", "noise_filter"),
                 tb_files=("tracker/tracker_records.v", "tracker/ppir_records.v"), dut_cam=True)
ROBOT_FILES = [f"trk_r{r}" for r in range(tm.ROBOTS)]
TAIL = 32          # clocks after the last output: the PPIR's records come 14 clocks after it
PPIR_FILES = ["ppir_f1_ratio", "ppir_f1_dist", "ppir_f2_ratio", "ppir_f2_dist"]


def tracker_of(model) -> tm.Tracker:
    st = model.stages[-1]
    if not isinstance(st, tm.Tracker):
        raise ValueError("the model's last stage must be models.tracker.Tracker")
    return st


def expected_results(top: BenchTop, model, frames: np.ndarray, rdir: Path, from_input: bool,
                     n_frames: int | None = None, resets=()) -> list[tm.FrameResult]:
    """The model's records for a run: from the model chain's predicted tracker input, or
    (``from_input``: malformed input, top TRACKER) from the tracker's recorded input."""
    trk = tracker_of(model)
    frames = np.asarray(frames)
    if from_input:
        if top is not TRACKER:
            raise ValueError("malformed input is scored on the tracker-only top")
        cin = read_capture(rdir / "mon_in.bin", 2)
        return tm.track(cin.cycle, cin.sof, cin.eol, (cin.data & np.uint64(1)) != 0,
                        trk.width, trk.height, trk.settings, resets=resets)
    f, h, w = frames.shape
    n = n_frames or f
    cin = read_capture(rdir / "mon_in.bin", model.stages[0].in_bits)
    t_in = cin.cycle[len(cin) - n * h * w:].reshape(n, h, w)
    stages = model.stages
    if len(stages) == 1:
        vals, clk = frames[f - n:].astype(np.int64), t_in
    else:
        up = Chain(*stages[:-1])
        taps = up.taps(frames[f - n:], t_in)
        s, v, clk = taps[-1]
        vals = s.pack(v).astype(np.int64)
    if len(resets):              # resets between frames (top TRACK): the tracker's only
        first, last = clk[:, 0, 0], clk[:, -1, -1]
        for rc in resets:
            if np.any((first <= rc) & (rc <= last)):
                raise ValueError(f"a reset on clock {rc} falls inside a frame; on top "
                                 f"{top.name} resets go in the blanking between frames")
        return tm.track(*tm.frames_stream(vals, clk), trk.width, trk.height, trk.settings,
                        resets=resets)
    return trk.records(vals, clk)


def score_records(top: BenchTop, model, results: list[tm.FrameResult], rdir: Path) -> dict:
    """Score the run's tracker (and PPIR) record files against ``results``."""
    trk = tracker_of(model)
    spec = tm.record_spec(trk.width, trk.height)
    out = {}
    ctx = [f"frame closed on clock {r.close_clock} (ok={int(r.ok)})" for r in results]
    for r, name in enumerate(ROBOT_FILES):
        got = records_from_capture(read_capture(rdir / f"{name}.bin", spec_bits(spec)), spec,
                                   "res_valid")
        want = Records.from_rows(spec, [x.clock for x in results],
                                 [x.robots[r] for x in results], "res_valid")
        want.check_range()
        out[f"tracker-r{r}"] = check_records(want, got, rdir, f"tracker-r{r}", context=ctx)
        out[f"tracker-r{r}"]["rows"] = got.rows()
    if True:                                   # both tops hold the two PPIRs
        pr = tm.ppir_records(results, trk.settings)
        for f in range(2):
            ck_r, rat, ck_d, dist, pins = pr[f]
            pctx = [str(p) for p in pins]
            for kind, spec_p, ck, rows in (("ratio", tm.PPIR_RATIO_SPEC, ck_r, rat),
                                           ("dist", tm.PPIR_DIST_SPEC, ck_d, dist)):
                stem = f"ppir-f{f + 1}-{kind}"
                got = records_from_capture(read_capture(
                    rdir / f"ppir_f{f + 1}_{kind}.bin", spec_bits(spec_p)), spec_p)
                want = Records.from_rows(spec_p, ck, rows)
                out[stem] = check_records(want, got, rdir, stem, context=pctx)
                out[stem]["rows"] = got.rows()
    return out


def run_tracking(sim: str, top: BenchTop, model, frames: np.ndarray, work: Path,
                 run_name: str = "track", waves: bool | None = None, **kw) -> dict:
    """Play frames through ``top`` (the kit scores taps and marks), then score the records.
    Returns the bench's summary with ``records`` (per stream: the count, clocks and rows) and
    ``results`` (the model's :class:`models.tracker.FrameResult` list). ``waves``: keep a
    dump in the run folder (scripts/claims.py measures from it)."""
    kw.setdefault("tail", TAIL)
    case = prepare(top, model, frames, work, **kw)
    case.plusargs += [f"+{n}={n}.bin" for n in ROBOT_FILES]
    case.plusargs += [f"+{n}={n}.bin" for n in PPIR_FILES]
    rdir = case.run(sim, run_name, waves)
    result = json.loads((rdir / "result.json").read_text())
    result["run_dir"] = str(rdir)
    mode = kw.get("mode", "source")
    glitch = kw.get("stim").glitch if kw.get("stim") is not None else None
    resets = kw.get("reset_at") or ()
    # a reset on TRACKER is scored from the stream the tracker took; on TRACK (resets in the
    # blanking between frames) from the model chain's prediction
    res = expected_results(top, model, frames, rdir,
                           mode == "flags" or glitch is not None or (bool(resets) and
                                                                     top is TRACKER),
                           resets=resets)
    result["records"] = score_records(top, model, res, rdir)
    result["results"] = res
    return result
