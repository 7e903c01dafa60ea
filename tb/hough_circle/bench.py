"""Runs of the benches that end in rtl/hough_circle.v (tb/hough_circle, and tb/loc_hough in
its reference and tracking modes): the kit plays the frames and scores every tap and the
{peak, votes} output
(values and clocks); :func:`run_hough` then scores the peak records (+peaks_out) against the
model with the record scoreboard (tb/records.py). Used by tests/test_hough_circle.py,
tests/test_loc_hough.py and ``ubibot localize --engine rtl``.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from models import hough_circle as hc
from tb.capture import read_capture
from tb.kit import BenchTop, prepare
from tb.records import Records, check_records, records_from_capture, spec_bits

TOP = BenchTop("hough_circle", rtl=("hough_circle", "hough_acc", "hough_peak", "stream_window"),
               cam_rx=False, taps=("hough_acc",))
LOC_RTL = ("loc_hough", "loc_front", "grayscale", "sobel", "stream_window", "isqrt",
           "threshold", "hough_circle", "hough_acc", "hough_peak")
# the two modes share one top, tb/loc_hough (ERODE 0: reference, 1: tracking), which holds the
# chain top rtl/loc_hough.v
REF = BenchTop("loc_ref", rtl=LOC_RTL + ("erosion",), cam_rx=False, module="loc_hough",
               top_params=(("ERODE", 0),), taps=("grayscale", "sobel", "threshold", "hough_acc"))
TRACK = BenchTop("loc_track", rtl=LOC_RTL + ("erosion",), cam_rx=False, module="loc_hough",
                 top_params=(("ERODE", 1),),
                 taps=("grayscale", "sobel", "threshold", "erosion", "hough_acc"))


def run_hough(sim: str, model, frames: np.ndarray, work: Path, run_name: str = "hough",
              top: BenchTop = TOP, **kw) -> dict:
    """Play frames through a top that ends in hough_circle (tb_hough_circle, or a chain top
    with a +peaks_out monitor); the kit scores every tap and the {peak, votes} output (values
    and clocks); here the peak records are scored against the model (tb.records). Returns the
    bench's summary with the records."""
    case = prepare(top, model, frames, work, **kw)
    case.plusargs.append("+peaks_out=peaks.bin")
    rdir = case.run(sim, run_name)
    result = json.loads((rdir / "result.json").read_text())
    f, h, w = frames.shape
    cin = read_capture(rdir / "mon_in.bin", model.stages[0].in_bits)
    t_in = cin.cycle.astype(np.int64).reshape(f, h, w)
    taps = model.taps(frames, t_in)
    vals, clks = taps[-1][1], taps[-1][2]
    clocks, rows = hc.peak_records(vals, clks)
    spec = hc.record_spec(w, h, taps[-1][0].vote_w)
    got = records_from_capture(read_capture(rdir / "peaks.bin", spec_bits(spec)), spec,
                               "p_valid_o")
    want = Records.from_rows(spec, clocks, rows, "p_valid_o")
    check_records(want, got, rdir, "hough-peaks")
    result["peaks"] = got.rows()
    result["values"] = vals
    result["run_dir"] = str(rdir)
    return result
