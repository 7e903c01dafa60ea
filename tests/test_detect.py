"""The detection chain (issue 9, first part): camera -> cam_rx -> demosaic (linear, GRBG) ->
colour_disc -> noise_filter as one bench top (tb/detect/tb_detect.v), scored per stage by the
kit against Chain(Demosaic, ColourDisc, NoiseFilter): the input monitor (cam_rx), the taps
after demosaic and after colour_disc, and the output, values and clocks, whole frames.

Rendered default scenes at 64x48 and 160x128 (labels in view, marks at the taps), a poisoned
colour_disc expectation reported by name, and one full 1280x1024 frame, which is the Icarus
full frame of the default run (the longest chain; tests/conftest.py).
"""
from __future__ import annotations

import numpy as np
import pytest

from models.pipeline import Chain
from tb.detect.bench import TIMING, TOP, chain
from tb.kit import run_video


def scene(w: int, h: int, seed: int = 3):
    """The rendered default scene's Bayer frame, with its labels checked to be in view."""
    from models.render import render_default_scene
    sc = render_default_scene(w, h, seed=seed)
    ring = sum(int(t.ring_mask.sum()) for t in sc.truth)
    disc = sum(int(t.disc_mask.sum()) for t in sc.truth)
    assert ring > 0 and disc > 0, f"the labels are not in view at {w}x{h}"
    return sc.bayer("GRBG")


def stage_values(model: Chain, raw: np.ndarray) -> dict:
    """{stage name: (F, H, W, C) values} of the chained models."""
    return {s.name: v for s, v, _ in model.taps(raw[None], np.zeros((1,) + raw.shape, np.int64)
                                                + np.arange(raw.size).reshape(raw.shape))}


@pytest.mark.parametrize("w, h", [(64, 48), (160, 128)])
def test_rendered_scene_small(sim, tmp_path, w, h):
    raw = scene(w, h)
    model = chain()
    vals = stage_values(model, raw)
    cd = vals["colour_disc"]
    assert cd[..., 0].sum() > 10 and cd[..., 1].sum() > 5, "no marks at the colour_disc tap"
    if w >= 160:
        nf = vals["noise_filter"]
        assert nf[..., 0].sum() > 10 and nf[..., 1].sum() > 10, "no marks after the filter"
    r = run_video(sim, TOP, model, raw[None], tmp_path, timing=TIMING)
    assert r["group0"]["taps"] == ["cam_rx", "colour_disc", "demosaic", "noise_filter"]
    assert r["group0"]["samples"] == w * h and r["err"] == 0


def test_single_threshold_mode(sim, tmp_path):
    """The baseline mode through the chain (other parameters, other build)."""
    raw = scene(64, 48, seed=5)
    run_video(sim, TOP, chain("single"), raw[None], tmp_path, timing=TIMING)


def test_chain_names_the_broken_colour_disc_stage(sim, tmp_path):
    """One colour_disc expectation flipped (a green mark the noise filter keeps): the report
    names colour_disc first; demosaic stays exact; noise_filter, computed from it, differs too."""
    from tb.runner import SimulationFailed
    raw = scene(160, 128)
    model = chain()
    nf = stage_values(model, raw)["noise_filter"][0, ..., 0]
    ys, xs = np.nonzero(nf)
    y, x = int(ys[len(ys) // 2]), int(xs[len(xs) // 2])
    pattern = (rf"first differing stage colour_disc: 1 samples differ in value; first: frame 0 "
               rf"row {y} column {x} channel green")
    with pytest.raises(SimulationFailed, match=pattern) as exc:
        run_video(sim, TOP, model, raw[None], tmp_path, run_name="poison-colour_disc",
                  timing=TIMING, poison={"stage": "colour_disc", "frame": 0, "row": y,
                                         "column": x, "field": 0})
    assert "later stages differ too: stage noise_filter" in str(exc.value)
    assert "stage demosaic" not in str(exc.value)


@pytest.mark.full
@pytest.mark.timeout(3600)
def test_full_frame_1280x1024(sim, tmp_path):
    """The rendered default scene at full size through the whole chain: every tap scored.
    Icarus: about 145 CPU-seconds for the bare bench's frame (scripts/bench_demosaic.py --chain
    detect), in make slow: the default run's one Icarus full frame is the longer tracking chain
    of tests/test_tracker.py, which holds this one. The longer timeout is for a loaded machine."""
    raw = scene(1280, 1024)
    r = run_video(sim, TOP, chain(), raw[None], tmp_path, mon_in=False, max_frames=1,
                  timing=TIMING)
    assert r["group0"]["samples"] == 1280 * 1024
    assert r["group0"]["taps"] == ["colour_disc", "demosaic", "noise_filter"]
