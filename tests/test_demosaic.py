"""RTL demosaicker == golden model, whole frames and clocks, on both simulators.

Matrix: all four Bayer phases x all four algorithms on small frames (by default the diagonal:
each phase and each algorithm once; the rest in ``make slow``) (random data, 0 and 4095
extremes), tiny 4x4 frames, seeded random idles from the HDL source, camera glitches, a frame
starting during the flush, several frames back to back, and one full 1280x1024 frame per
algorithm (by default the chip's ``linear`` on Verilator; the rest in ``make slow``). Every run also scores cam_rx's output (the input monitor: values, clocks, row and
column) and requires every error flag low unless the case expects one.
"""
from __future__ import annotations


from pathlib import Path

import numpy as np
import pytest

from models.demosaic import ALGOS, min_vblank
from models.stream import Stimulus, idle_draws
from tb.demosaic.bench import SOURCES, params, run_demosaic
from tb.kit import random_frames
from tb.runner import SimulationFailed, build
from tests.budget import default_sample, icarus_sample

ERR_DEMOSAIC, ERR_CAM_RX = 1, 2        # bits of the harness's err vector (tb_demosaic)

PATTERNS = ("RGGB", "GRBG", "GBRG", "BGGR")


# by default the diagonal of phase x algorithm: every phase once and every algorithm once
PHASE_ALGO = [(p, a) for p in PATTERNS for a in ALGOS]
DIAGONAL = [(p, ALGOS[i % len(ALGOS)]) for i, p in enumerate(PATTERNS)]


def run_case(sim, tmp_path, frames, pattern, algo, **kw):
    return run_demosaic(sim, tmp_path, frames, pattern, algo, **kw)


@pytest.mark.parametrize("pattern, algo", default_sample(PHASE_ALGO, DIAGONAL))
def test_small_frames_all_phases(sim, tmp_path, pattern, algo):
    seed = 1000 + 10 * PATTERNS.index(pattern) + ALGOS.index(algo)
    print(f"seed {seed}")
    frames = random_frames(seed, 2, 24, 32)
    r = run_case(sim, tmp_path, frames, pattern, algo, timing={"hblank": 3, "fv_pre": 1})
    assert r["group0"]["samples"] == 2 * 24 * 32


@pytest.mark.parametrize("algo", icarus_sample(ALGOS, ["malvar"]))
def test_tiny_frame(sim, tmp_path, algo):
    """4x4 frames with the shortest camera timing cam_rx takes: one blank clock between lines
    (cam_rx finds a line's end when lval drops)."""
    frames = random_frames(7, 1, 4, 4, extremes=False)
    frames[0, 0, 0] = 4095
    run_case(sim, tmp_path, frames, "GRBG", algo, timing={"hblank": 1, "fv_pre": 0, "fv_post": 0})


def test_lines_without_blanking_are_flagged(sim, tmp_path):
    """Without horizontal blanking lval never drops: cam_rx sees one long line and flags it,
    and the demosaicker, given no end of line, flags it too."""
    frames = random_frames(7, 1, 4, 4, extremes=False)
    r = run_case(sim, tmp_path, frames, "GRBG", "linear", mode="flags",
                 timing={"hblank": 0, "fv_pre": 0, "fv_post": 0},
                 expect_err=ERR_DEMOSAIC | ERR_CAM_RX)
    assert r["err"] == ERR_DEMOSAIC | ERR_CAM_RX


@pytest.mark.parametrize("lines", [23, 25])
def test_a_frame_a_line_short_or_long_is_flagged(sim, tmp_path, lines):
    """Frames of 23 or 25 lines into a bench built for 24: cam_rx counts the lines when fval
    falls and flags both (the demosaicker, whose lines are all of the right length, does not
    see a short frame by itself: it only finds a long one, or the next frame's start)."""
    frames = random_frames(12, 1, lines, 32)
    r = run_case(sim, tmp_path, frames, "GRBG", "linear", mode="flags", hdl_size=(32, 24),
                 timing={"hblank": 4}, expect_err=ERR_CAM_RX | (ERR_DEMOSAIC if lines > 24 else 0))
    assert r["err"] & ERR_CAM_RX


def test_rows_past_the_counter_of_a_flagged_frame(sim, tmp_path):
    """A frame of 40 lines into a bench built for 24 (Y_W 5): flagged, and cam_rx still gives
    every pixel with its column and its row modulo 2^Y_W = 32 (rows 32..39 as 0..7: the
    counter's spare bit carries, m_y shows the low bits), read from the input monitor (the
    stream cam_rx hands on) sample by sample; issue 13's make mutate found no test reading
    m_y past row 31 (cam_rx mutant 5)."""
    from tb.capture import read_capture
    frames = random_frames(14, 1, 40, 32)
    r = run_case(sim, tmp_path, frames, "GRBG", "linear", mode="flags", hdl_size=(32, 24),
                 timing={"hblank": 4}, expect_err=ERR_CAM_RX | ERR_DEMOSAIC)
    assert r["err"] & ERR_CAM_RX
    cap = read_capture(Path(r["run_dir"]) / "mon_in.bin", 12)
    rows, cols = np.divmod(np.arange(40 * 32), 32)
    assert len(cap) == 40 * 32, len(cap)
    bad = np.nonzero((cap.y != rows % 32) | (cap.x != cols))[0]
    assert not bad.size, (f"sample {bad[0]} (row {rows[bad[0]]}, column {cols[bad[0]]}): "
                          f"cam_rx gave x={cap.x[bad[0]]} y={cap.y[bad[0]]}")
    assert np.array_equal(cap.data.astype(np.int64), frames[0].reshape(-1))
    assert np.array_equal(cap.eol, cols == 31) and np.array_equal(cap.sof, np.arange(1280) == 0)


@pytest.mark.parametrize("width", [32, 36])
def test_a_line_a_power_of_two_longer_is_flagged(sim, tmp_path, width):
    """Lines of width + 32 pixels at width 32 (a power of two: a 5-bit column counter would
    wrap onto the last column) and at width 36: cam_rx flags both."""
    frames = random_frames(13, 1, 8, width + 32)
    r = run_case(sim, tmp_path, frames, "GRBG", "linear", mode="flags", hdl_size=(width, 8),
                 timing={"hblank": 4}, expect_err=ERR_CAM_RX | ERR_DEMOSAIC)
    assert r["err"] & ERR_CAM_RX


def test_new_frame_during_the_flush_is_flagged(sim, tmp_path):
    """A frame that starts before the previous one has flushed out of the window (vertical
    blanking shorter than the core's lag) sets the demosaicker's err; cam_rx is content."""
    frames = random_frames(9, 2, 24, 32)
    t = {"hblank": 4, "fv_pre": 1, "fv_post": 1, "vblank": 4}
    gap = t["fv_post"] + t["vblank"] + t["fv_pre"] + 1    # last sample to the next first one
    assert gap < min_vblank(32, "linear")
    r = run_case(sim, tmp_path, frames, "GRBG", "linear", mode="flags", timing=t,
                 expect_err=ERR_DEMOSAIC)
    assert r["err"] == ERR_DEMOSAIC


@pytest.mark.parametrize("algo", icarus_sample(ALGOS, ["malvar"]))
def test_flat_extremes(sim, tmp_path, algo):
    """All-zero and all-4095 frames give all-zero and all-4095 RGB (malvar saturates)."""
    frames = np.stack([np.zeros((24, 32)), np.full((24, 32), 4095)]).astype(np.uint16)
    run_case(sim, tmp_path, frames, "BGGR", algo, per_frame_start=True)


@pytest.mark.parametrize("algo", icarus_sample(ALGOS, ["linear"]))
def test_random_idles(sim, tmp_path, algo):
    """Seeded idle clocks anywhere in the stream, played by the HDL source (no cam_rx)."""
    seed = 77 + ALGOS.index(algo)
    print(f"seed {seed}")
    frames = random_frames(seed, 2, 24, 32)
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.35), idle_max=4, seed=seed)
    assert idle_draws(frames.size, stim).sum() > frames.size // 4   # the case has idles
    r = run_case(sim, tmp_path, frames, "RGGB", algo, stim=stim,
                 timing={"vblank": min_vblank(32, algo) + 3})
    assert r["group0"]["samples"] == frames.size and r["stages"][0] == "source"


@pytest.mark.parametrize("algo", icarus_sample(["linear", "malvar"], ["linear"]))
def test_camera_glitch_recovers(sim, tmp_path, algo):
    """Frame 0 has row 2 cut 3 pixels short (lval drops early, played by the HDL source):
    cam_rx and the demosaicker flag it and frame 1 comes out exact."""
    frames = random_frames(5, 2, 24, 32)
    r = run_case(sim, tmp_path, frames, "GBRG", algo, stim=Stimulus(glitch=(0, 2, 3)),
                 timing={"hblank": 4, "vblank": 200}, expect_err=ERR_DEMOSAIC | ERR_CAM_RX)
    assert r["group0"]["samples"] == 24 * 32 and r["group0"]["frames"] == 1


def test_odd_width_rejected_at_elaboration(sim):
    with pytest.raises(SimulationFailed, match="demosaic_frame_size_must_be_even"):
        build(sim, "tb_demosaic", SOURCES, "demosaic-odd-width",
              parameters=params(63, 48, "GRBG", "linear"))


@pytest.mark.full
@pytest.mark.parametrize("algo", default_sample(ALGOS, ["linear"]))
def test_full_frame_1280x1024(sim, tmp_path, algo):
    """One rendered 1280x1024 scene per algorithm, the D5M default phase: the default run has
    the chip's ``linear`` on Verilator, the other algorithms are in ``make slow``; on Icarus all
    are (tests/conftest.py: the default run's Icarus full frame is the longest chain's, which
    holds cam_rx + linear demosaic)."""
    from models.render import render_default_scene
    raw = render_default_scene(1280, 1024, seed=3).bayer("GRBG")
    r = run_case(sim, tmp_path, raw, "GRBG", algo, mon_in=False, max_frames=1,
                 timing={"hblank": 32, "fv_pre": 8, "fv_post": 8})
    assert r["group0"]["samples"] == 1280 * 1024


def test_frame_larger_than_the_bench_is_refused(sim, tmp_path):
    """More frames than the bench holds are refused before the run with a clear message
    (nothing is scored against a partial frame)."""
    frames = random_frames(3, 5, 24, 32)       # 5 frames, the 32x24 builds hold 4
    with pytest.raises(SimulationFailed, match="do not fit the bench"):
        run_case(sim, tmp_path, frames, "GRBG", "linear", run_name="too-big")


@pytest.mark.parametrize("how", ["truncated", "trailing", "magic", "huge"])
def test_corrupt_source_file_is_rejected_by_the_hdl(sim, tmp_path, how):
    """The HDL frame source checks its file itself: a damaged one raises src_bad and plays
    nothing (the bench reports it instead of scoring garbage)."""
    frames = random_frames(4, 1, 24, 32)
    r = run_case(sim, tmp_path, frames, "GRBG", "linear", mode="corrupt", corrupt=how,
                 run_name=f"corrupt-{how}")
    assert r["rejected"]


def test_a_wrong_value_is_reported_where_it_is(sim, tmp_path):
    """The scoreboard's own test: one expected value flipped in frame 2 of 3 must fail the run
    with the frame, row, column, channel and clock of the difference (found by the live
    scoreboard while the frames play, reported by the whole-capture check)."""
    frames = random_frames(8, 3, 24, 32)
    with pytest.raises(SimulationFailed, match=r"first differing stage demosaic: 1 samples differ "
                       r"in value; first: frame 2 row 5 column 7 channel G expected \d+ got \d+ "
                       r"\(clock \d+\)\. Images: \S*group0-demosaic-frame2-expected.png"):
        run_case(sim, tmp_path, frames, "RGGB", "malvar", run_name="poison",
                 poison={"stage": "demosaic", "frame": 2, "row": 5, "column": 7, "field": 1})


def test_the_first_broken_stage_is_named(sim, tmp_path):
    """A chain of two stages (cam_rx, then the demosaicker) with the first one wrong: the report
    names cam_rx, where it first differs, and that the later stage differs too."""
    frames = random_frames(8, 2, 24, 32)
    with pytest.raises(SimulationFailed, match=r"first differing stage cam_rx: 1 samples differ "
                       r"in value; first: frame 1 row 3 column 4 channel data .*later stages "
                       r"differ too: stage demosaic"):
        run_case(sim, tmp_path, frames, "GRBG", "linear", run_name="poison-cam",
                 poison={"stage": "cam_rx", "frame": 1, "row": 3, "column": 4})
