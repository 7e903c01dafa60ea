"""RTL stream_window == window model (models/window.py), on both simulators.

One small bench (tb/window/tb_window.v, 15 instances: 3x3, 5x5, 3x1, 1x3, 1x1 x reflect,
constant, replicate) per frame size, driven per clock from Python with random idle clocks;
windows, positions, flags and clocks compared with the model, err_o checked on clean and on
malformed input. Elaboration checks by building the core alone with bad parameters.
"""
from __future__ import annotations

import json

import pytest

from tb.runner import SimulationFailed, TB, build, hdl, rtl, run

SOURCES = hdl("clk_gen") + rtl("stream_window") + [TB / "window" / "tb_window.v"]


@pytest.mark.parametrize("w,h,seed", [(8, 6, 11), (7, 5, 12)])
def test_window_small_frames(sim, tmp_path, w, h, seed):
    print(f"seed {seed}")
    case = {"width": w, "height": h, "frames": 3, "seed": seed, "border_value": 2653,
            "data_w": 12, "idle_prob": 0.3}
    (tmp_path / "case.json").write_text(json.dumps(case))
    run(sim, "tb_window", SOURCES, "tb.window.test_window", f"window-{w}x{h}",
        parameters={"WIDTH": w, "HEIGHT": h, "BORDER_VALUE": 2653},
        extra_env={"UBIBOT_WINDOW_CASE": json.dumps(case)})


@pytest.mark.parametrize("params,error", [
    ({"ROWS": 4}, "stream_window_rows_must_be_odd"),
    ({"COLS": 0}, "stream_window_cols_must_be_odd"),
    ({"BORDER": 3}, "stream_window_border_must_be_0_to_2"),
    ({"WIDTH": 2, "HEIGHT": 8, "COLS": 5}, "stream_window_frame_too_small_to_reflect"),
])
def test_bad_parameters_rejected_at_elaboration(sim, params, error):
    name = "window-bad-" + "-".join(f"{k}{v}" for k, v in params.items())
    with pytest.raises(SimulationFailed, match=error):
        build(sim, "stream_window", rtl("stream_window"), name, parameters=params)


# ------------------------------------------------------------------ on the kit (issue 13)
from models.stream import Stimulus  # noqa: E402
from models.window import min_vblank  # noqa: E402
from models.window_stage import Window  # noqa: E402
from tb.kit import BenchTop, run_video  # noqa: E402

KIT_TOP = BenchTop("window_kit", rtl=("stream_window",), cam_rx=False, folder="window")


def test_rtl_kit_every_element(sim, tmp_path):
    """The erosion's window (5 x 5, constant 1, 1 bit, 16 x 12) alone on the kit: all 25
    elements of every window, its position, flags and clock, with seeded idle clocks; the
    frames are random bits (half ones), so every corner element differs from its neighbours
    somewhere (a mutant of one element's path is seen)."""
    import numpy as np
    f = (np.random.default_rng(41).random((3, 12, 16)) < 0.5).astype(np.int64)
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.2), idle_max=3, seed=43)
    r = run_video(sim, KIT_TOP, Window(5, 5, "constant", 1, 1), f, tmp_path, stim=stim,
                  timing={"hblank": 2, "vblank": min_vblank(16, 5, 5) + 1})
    assert r["group0"]["frames"] == 3 and r["err"] == 0
