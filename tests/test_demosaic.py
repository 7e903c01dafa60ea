"""RTL demosaicker == golden model, whole frames and clocks, on both simulators.

Matrix: all four Bayer phases x all four algorithms on small frames (random data, 0 and 4095
extremes), tiny 4x4 frames, random idles from the per-clock driver, camera glitches, several
frames back to back, and one full 1280x1024 frame per algorithm.
"""
from __future__ import annotations


import numpy as np
import pytest

from models.demosaic import ALGOS
from tb.demosaic.bench import SOURCES, params, run_demosaic
from tb.runner import SimulationFailed, build

PATTERNS = ("RGGB", "GRBG", "GBRG", "BGGR")


def run_case(sim, tmp_path, frames, pattern, algo, **kw):
    return run_demosaic(sim, tmp_path, frames, pattern, algo, **kw)


def random_frames(seed, n, h, w, extremes=True):
    rng = np.random.default_rng(seed)
    f = rng.integers(0, 4096, (n, h, w))
    if extremes:
        f[:, 0, :] = 0            # a black top row
        f[:, -1, :] = 4095        # a saturated bottom row
        f[:, :, 1] = 4095
        f[:, :, -2] = 0
    return f


@pytest.mark.parametrize("algo", ALGOS)
@pytest.mark.parametrize("pattern", PATTERNS)
def test_small_frames_all_phases(sim, tmp_path, pattern, algo):
    seed = 1000 + 10 * PATTERNS.index(pattern) + ALGOS.index(algo)
    print(f"seed {seed}")
    frames = random_frames(seed, 2, 24, 32)
    r = run_case(sim, tmp_path, frames, pattern, algo, timing={"hblank": 3, "fv_pre": 1})
    assert r["group0"]["samples"] == 2 * 24 * 32


@pytest.mark.parametrize("algo", ALGOS)
def test_tiny_frame(sim, tmp_path, algo):
    frames = random_frames(7, 1, 4, 4, extremes=False)
    frames[0, 0, 0] = 4095
    run_case(sim, tmp_path, frames, "GRBG", algo, timing={"hblank": 0, "fv_pre": 0, "fv_post": 0})


@pytest.mark.parametrize("algo", ALGOS)
def test_flat_extremes(sim, tmp_path, algo):
    """All-zero and all-4095 frames give all-zero and all-4095 RGB (malvar saturates)."""
    frames = np.stack([np.zeros((24, 32)), np.full((24, 32), 4095)]).astype(np.uint16)
    run_case(sim, tmp_path, frames, "BGGR", algo, per_frame_start=True)


@pytest.mark.parametrize("algo", ALGOS)
def test_random_idles(sim, tmp_path, algo):
    seed = 77 + ALGOS.index(algo)
    print(f"seed {seed}")
    frames = random_frames(seed, 2, 24, 32)
    r = run_case(sim, tmp_path, frames, "RGGB", algo, mode="stream", seed=seed, idle_prob=0.35)
    assert r["idle_clocks"] > 0


@pytest.mark.parametrize("algo", ["linear", "malvar"])
def test_camera_glitch_recovers(sim, tmp_path, algo):
    frames = random_frames(5, 2, 24, 32)
    r = run_case(sim, tmp_path, frames, "GBRG", algo, mode="glitch",
                 timing={"hblank": 4, "vblank": 200})
    assert r["check"]["samples"] == 24 * 32


def test_odd_width_rejected_at_elaboration(sim):
    with pytest.raises(SimulationFailed, match="demosaic_frame_size_must_be_even"):
        build(sim, "tb_demosaic", SOURCES, "demosaic-odd-width",
              parameters=params(63, 48, "GRBG", "linear"))


@pytest.mark.full
@pytest.mark.parametrize("algo", ALGOS)
def test_full_frame_1280x1024(sim, tmp_path, algo):
    """One rendered 1280x1024 scene per algorithm, the D5M default phase."""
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
    with pytest.raises(SimulationFailed, match=r"1 samples differ in value; first: frame 2 row 5 "
                       r"column 7 channel G expected \d+ got \d+ \(clock \d+\)\. Images: "
                       r"\S*group0-frame2-expected.png"):
        run_case(sim, tmp_path, frames, "RGGB", "malvar", poison=[2, 5, 7], run_name="poison")
