"""scripts/bench_demosaic.py's logic that runs no simulator (cheap): the per-frame figure's
sanity check against the in-run median frame, the flag it leaves in docs/bench.md's text, the
chains and the long runs' lengths."""
from __future__ import annotations

import sys

import pytest

from tb.docstamp import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import bench_demosaic as bd  # noqa: E402


@pytest.mark.parametrize("pf, inrun, flagged", [
    (0.07, 0.14, True),     # the idle 4-frame run of 2026-12-17: ratio 0.58, nonsense
    (0.16, 0.167, False),   # the same day's 16-frame run: 4 % below, noise
    (0.20, 0.14, False),    # above the in-run median: start-up in T_N, not flagged
    (0.14, 0.14, False),
    (0.118, 0.14, True),    # 16 % below: just past the tolerance
    (-0.05, 0.14, True),    # T_N below T_1
    (0.14, 0.0, True),      # no in-run figure to compare with
])
def test_per_frame_check(pf, inrun, flagged):
    why = bd.per_frame_check(pf, inrun)
    assert (why is not None) == flagged, why
    if flagged:
        assert f"{inrun:.3f}" in why


def test_per_frame_check_tolerance():
    assert bd.INRUN_TOL == 0.15
    assert bd.per_frame_check(0.86, 1.0) is None
    assert bd.per_frame_check(0.84, 1.0) is not None
    assert bd.per_frame_check(0.84, 1.0, tol=0.2) is None


def _row(chain: str, flag: str | None = None) -> dict:
    r = {"sim": "verilator", "chain": chain, "date": "2026-12-17", "frames": 16,
         "core_pf": 0.17, "bare_pf": 1.0, "harness_pf": 0.07, "ratio_core": 0.41,
         "harness_inrun_pf": 0.14, "inrun_ratio_core": 0.82, "ratio_pf": 0.07,
         "bare1": 0.94, "harness1": 1.29, "ratio1": 1.37, "bare_clocks_per_s": 1.35e6,
         "harness_clocks_per_s": 3.7e6, "core_cpu_pf": 0.17, "bare_cpu_pf": 0.93,
         "harness_cpu_pf": 0.48, "sim_thread_cpu_pf": 0.34, "load": [1.1, 1.4],
         "phases_pf": {"write_source": 0.01, "simulate": 0.34, "read_capture": 0.01,
                       "score": 0.01}, "bare_ratio_core": 5.9}
    if flag:
        r["pf_flag"] = flag
    return r


def test_doc_flags_a_suspect_row():
    why = bd.per_frame_check(0.07, 0.14)
    text = bd.doc_text([_row("demosaic", why), _row("chip")], "linear")
    demosaic = next(line for line in text.splitlines() if line.startswith("| verilator |"))
    chip = next(line for line in text.splitlines() if line.startswith("| verilator, chip |"))
    assert "| 0.07 (!) |" in demosaic
    assert "(!)" not in chip and "| 0.07 |" in chip
    assert f"(!) verilator: {why}" in text
    assert "(!) verilator, chip" not in text


def test_doc_names_the_longest_chain():
    text = bd.doc_text([_row("demosaic"), _row("chip")], "linear")
    assert "**the chip**, the longest chain" in text
    assert f"{bd.frame_period('chip')} clocks per frame" in text
    assert "detect chain" in text and "not in the default run" in text


def test_chains_and_long_runs():
    from models.chip import GAP
    assert bd.DEFAULT_CHAINS == ("demosaic", "chip")
    assert set(bd.FRAMES) == set(bd.CHAINS)
    # N - 1 frames of several seconds: cam_rx + demosaic's frame is ~0.35 s (harness)
    assert bd.FRAMES["demosaic"] >= 16 and bd.FRAMES["chip"] >= 4
    # the chip's bare bench and core play frames back to back with its bench's period
    t = bd.camera_timing("chip")
    assert t.frame_period(bd.W, bd.H) == bd.frame_period("chip") == \
        bd.chip_timing().period(bd.W, bd.H) == GAP + bd.chip_timing().camera.frame_period(
            bd.W, bd.H)
    assert bd.camera_timing("demosaic") is bd.TIMING


def test_chip_core_is_the_chip_bench():
    """The chip's C++-driven core top takes every parameter of the chip bench's (the build
    drops only the harness's own); the bare bench's source is sized for N frames."""
    p = bd.params("linear", 3, "chip")
    assert p["MAX_WORDS"] == 16 + 3 * bd.W * bd.H
    src = (ROOT / "scripts" / "core_bench" / "core_chip.v").read_text()
    for k in p:
        if k not in ("MAX_WORDS", "CAM_RX", "DATA_W"):
            assert f"parameter integer {k} " in src or f"parameter [REG_WORDS*32-1:0] {k}" \
                in src, k


def test_a_rows_inputs_are_its_chains():
    """cam_rx + demosaic's rows (the Icarus row among them) are stamped from that chain's
    inputs only, so a change to the chip's RTL or bench does not ask for make bench-icarus;
    the chip's row from every input of the doc."""
    from tb import docstamp
    demo = set(docstamp.inputs(bd.row_doc({"sim": "icarus"})))
    chip = set(docstamp.inputs(bd.row_doc({"sim": "verilator", "chain": "chip"})))
    assert chip == set(docstamp.inputs(docstamp.doc("docs/bench.md")))
    assert {"rtl/cam_rx.v", "rtl/demosaic.v", "rtl/stream_window.v", "tb/demosaic/bench.py",
            "scripts/bench_demosaic.py", "scripts/core_bench/core_demosaic.v"} <= demo
    assert not {"rtl/formation.v", "rtl/regmap.v", "rtl/chip.v", "tb/chip/test_chip.py",
                "tests/test_tracker.py"} & demo
    assert demo < chip
