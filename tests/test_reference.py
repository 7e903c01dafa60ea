"""Reference-frame regression: the models and the RTL still give the stored frames.

The stored frames (tests/reference/video.npz, see tb/reference.py) change only through
`make reference`, which prints what changed. A failure here names the array and the first
differing row, column and channel; if the change is intended, run `make reference` and commit
the new file with the change that caused it.
"""
from __future__ import annotations

import numpy as np
import pytest

from models.demosaic import ALGOS
from tb import reference
from tb.demosaic.bench import run_demosaic


@pytest.fixture(scope="module")
def stored():
    return reference.load()


def test_models_reproduce_the_reference_frames(stored):
    changes = reference.diff(stored, reference.compute())
    assert not changes, ("the models no longer give the stored reference frames (if intended: "
                         "make reference):\n" + "\n".join(changes))


def test_diff_names_the_first_difference(stored):
    """The report says where a frame changed (so the check above cannot pass vacuously)."""
    new = {k: v.copy() for k, v in stored.items()}
    new["rgb_GRBG_malvar"][7, 11, 2] += 1
    del new["bayer_RGGB"]
    lines = reference.diff(stored, new)
    assert lines == ["bayer_RGGB: no longer produced",
                     "rgb_GRBG_malvar: 1 of 4608 values differ; first at row 7 column 11 "
                     f"channel 2: {stored['rgb_GRBG_malvar'][7, 11, 2]} -> "
                     f"{stored['rgb_GRBG_malvar'][7, 11, 2] + 1}"]


@pytest.mark.parametrize("algo", ALGOS)
def test_rtl_gives_the_reference_frames(sim, tmp_path, stored, algo):
    """The RTL on the stored Bayer input gives the stored RGB frame (the bench also scores it
    against the live model, clock for clock; the stored clocks are for the same schedule)."""
    out = tmp_path / "rgb.npy"
    r = run_demosaic(sim, tmp_path, stored["bayer_GRBG"], "GRBG", algo,
                     timing=reference.CLOCK_TIMING, save_output=str(out), run_name="reference")
    got = np.load(out)[0]
    exp = stored[f"rgb_GRBG_{algo}"]
    bad = np.argwhere(got != exp)
    assert bad.size == 0, (f"{len(bad)} values differ from the reference; first at row, column, "
                           f"channel {tuple(bad[0])}: RTL {got[tuple(bad[0])]}, stored "
                           f"{exp[tuple(bad[0])]}")
    # the first output comes on the stored clock shifted by when the source started
    first = r["group0"]["first_clock"]
    offset = first - int(stored[f"clocks_{algo}"][0, 0])
    assert r["group0"]["last_clock"] == int(stored[f"clocks_{algo}"][-1, -1]) + offset
