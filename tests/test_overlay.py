"""The monitor overlay (rtl/overlay.v, models/overlay.py; docs/algorithms.md §6).

Model against an independent reference: outlines drawn by cv2.rectangle (thickness 1) and the
marks painted by numpy boolean masks, layer by layer, compared exactly. RTL against the model
on the kit (tb/overlay/tb_overlay.v, the source's stream pins): random colours, marks and
rectangles (clipped, one pixel, one line, the frame border, reversed) with seeded idle
clocks; a glitch flagged and the next frame exact; settings from the register map's live
bank written in mid-frame (the overlay samples them at its first pixel; some layers off);
one full 1280x1024 frame of the rendered scene with colour_disc's marks on Verilator, written
as PNG by the harness.
"""
from __future__ import annotations

import numpy as np
import pytest

from models.overlay import (BLUE, GREEN, NO_RECT, WHITE, YELLOW, Overlay, outline_mask,
                            overlay, pack_input, write_png)
from models.stream import Stimulus
from tb.kit import BenchTop, run_video

TOP = BenchTop("overlay", rtl=("overlay", "regmap"), cam_rx=False)
ERR_OVERLAY = 1


def random_case(seed: int, n: int, h: int, w: int):
    """(rgb (n, h, w, 3), motion, green, blue) with the marks in blobs and scattered."""
    rng = np.random.default_rng(seed)
    rgb = rng.integers(0, 4096, (n, h, w, 3))
    marks = [rng.random((n, h, w)) < p for p in (0.08, 0.2, 0.2)]
    return rgb, marks


def random_rects(seed: int, h: int, w: int):
    rng = np.random.default_rng(seed)
    rects = [(2, 1, w - 3, h - 2),                 # inside
             (w // 2, h // 2, w + 40, h + 40),     # clipped right and bottom
             (5, 3, 5, 3),                         # one pixel
             (0, 0, w - 1, h - 1),                 # the frame border
             (3, h - 4, w // 2, h - 4),            # one line
             (int(rng.integers(0, w)), int(rng.integers(0, h)), w // 3, h // 3)]  # 6: reversed
    return rects


def cv2_reference(rgb, marks, enable, rects):
    """The picture by cv2.rectangle and numpy masks (no code shared with models/overlay.py
    besides the colour constants)."""
    import cv2
    out = rgb.astype(np.int64).copy()
    motion, green, blue = marks
    for m, bit, colour in ((green, 0, GREEN), (blue, 1, BLUE), (motion, 2, WHITE)):
        if enable >> bit & 1:
            out[m] = colour
    for group, colour in ((range(3), YELLOW), (range(3, 6), WHITE)):
        for k in group:
            x0, y0, x1, y1 = rects[k]
            if not enable >> (3 + k) & 1 or x0 > x1 or y0 > y1:
                continue
            canvas = np.zeros(out.shape[1:3], np.uint8)
            cv2.rectangle(canvas, (x0, y0), (x1, y1), 1, thickness=1)
            out[:, canvas.astype(bool)] = colour
    return out


@pytest.mark.parametrize("enable", [0x1FF, 0x0A5, 0x000, 0x15A])
def test_model_against_cv2_rectangle_and_masks(enable):
    h, w = 24, 40
    rgb, marks = random_case(enable, 2, h, w)
    rects = random_rects(enable + 1, h, w)
    want = cv2_reference(rgb, marks, enable, rects)
    got = overlay(pack_input(rgb, *marks), enable, rects[:3], rects[3:])
    assert np.array_equal(got, want)
    if enable == 0:
        assert np.array_equal(got, rgb)


def test_reversed_rectangle_draws_nothing_and_one_pixel_is_one_pixel():
    assert not outline_mask(8, 8, (5, 1, 2, 6)).any()
    assert not outline_mask(8, 8, NO_RECT).any()
    assert outline_mask(8, 8, (3, 4, 3, 4)).sum() == 1
    assert outline_mask(8, 8, (2, 2, 5, 5)).sum() == 12
    assert outline_mask(8, 8, (6, 6, 100, 100)).sum() == 3     # clipped: two edges inside


def test_write_png_roundtrip(tmp_path):
    import cv2
    rgb = np.zeros((4, 6, 3), np.int64)
    rgb[1, 2] = (4095, 16, 0)
    p = write_png(rgb, tmp_path / "f.png")
    back = cv2.cvtColor(cv2.imread(str(p)), cv2.COLOR_BGR2RGB)
    assert back.shape == (4, 6, 3) and tuple(back[1, 2]) == (255, 1, 0) and back.sum() == 256


def run_case(sim, tmp_path, rgb, marks, enable, rects, **kw):
    model = Overlay(enable, rects[:3], rects[3:])
    return run_video(sim, TOP, model, pack_input(rgb, *marks).astype(np.uint64), tmp_path, **kw)


def test_rtl_random_small(sim, tmp_path):
    """Two 32x12 frames, every layer on, six awkward rectangles, idle clocks."""
    h, w = 12, 32
    rgb, marks = random_case(5, 2, h, w)
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.25), idle_max=3, seed=91)
    r = run_case(sim, tmp_path, rgb, marks, 0x1FF, random_rects(6, h, w), stim=stim)
    assert r["group0"]["samples"] == 2 * w * h and r["err"] == 0


def other_rects(h: int, w: int):
    """A second set: every rectangle moved so that each coordinate bit takes the value it does
    not take in random_rects (the one line at an odd-pair row, x0 = 1 and 4), one of them off."""
    return [(1, 2, w - 4, h - 3),
            (w // 2 + 1, h // 2 - 2, w + 40, h + 40),
            (3, 3, 9, 8),                         # right edge at x1 = 9 (bit 1 clear)
            (4, 1, w - 2, h - 3),
            (1, h - 2, w // 2 + 3, h - 2),
            (w - 5, h - 5, w - 1, h - 1)]


@pytest.mark.parametrize("simulator", [pytest.param("icarus", id="icarus"),
                                       pytest.param("verilator", id="verilator",
                                                    marks=pytest.mark.slow)])
def test_rtl_other_enables_and_rects(simulator, tmp_path):
    """Two 32x12 frames with the first rectangle's enable off (0x1F7) and the second set of
    rectangles: an enable or a rectangle coordinate bit stuck, or an edge compare that ignores
    a bit, shows (make mutate: overlay; both simulators, Verilator in the slow set: its own
    build)."""
    h, w = 12, 32
    rgb, marks = random_case(21, 2, h, w)
    r = run_case(simulator, tmp_path, rgb, marks, 0x1F7, other_rects(h, w))
    assert r["group0"]["samples"] == 2 * w * h and r["err"] == 0


def test_rtl_glitch_flagged_and_next_frame_exact(sim, tmp_path):
    """Frame 0 has row 2 cut short: err rises, frame 1 is exact (the same build as above)."""
    h, w = 12, 32
    rgb, marks = random_case(8, 2, h, w)
    r = run_case(sim, tmp_path, rgb, marks, 0x1FF, random_rects(6, h, w),
                 stim=Stimulus(glitch=(0, 2, 3)), timing={"hblank": 3, "vblank": 40},
                 expect_err=ERR_OVERLAY)
    assert r["group0"]["frames"] == 1 and r["err"] == ERR_OVERLAY


def test_rtl_settings_sampled_at_start_of_frame(sim, tmp_path):
    """OV_REGS 1: the enables and docking areas come straight from the register map's live
    bank, so a mid-frame write reaches the overlay's ports at once; the overlay holds what it
    sampled at the frame's first pixel: frame 0 keeps dock 1 where it was and frame 1 shows it
    moved; ov_enable written in frame 1 shows in frame 2 only."""
    from models import regmap
    from models.stream import CameraTiming
    h, w = 12, 24
    rgb, marks = random_case(12, 3, h, w)
    timing = {"hblank": 4, "fv_pre": 2, "fv_post": 2}
    mid = CameraTiming(**timing).frame_period(w, h) // 2
    writes = [{"frame": 0, "name": "dock1_p0", "value": (1 << 16) | 2, "at": mid},
              {"frame": 1, "name": "ov_enable", "value": 0x038, "at": mid}]
    imgs = regmap.frame_images(writes, 3)
    wins = ((4, 3, 10, 8), NO_RECT, (0, 0, w - 1, h - 1))
    model = Overlay(windows=wins, regs=True)
    words = pack_input(rgb, *marks)
    new = [model.configure(img).values(words[f:f + 1])[0] for f, img in enumerate(imgs)]
    for f in (0, 1):            # applied at once, the rest of frame f would differ
        at_once = model.configure(imgs[f + 1]).values(words[f:f + 1])[0]
        assert (at_once[h // 2:] != new[f][h // 2:]).any(), f"frame {f} cannot show it"
    r = run_video(sim, TOP, model, words.astype(np.uint64), tmp_path, timing=timing,
                  reg_writes=writes)
    assert [r[f"group{i}"]["frames"] for i in range(3)] == [1, 1, 1] and r["err"] == 0


@pytest.mark.full
def test_full_frame_1280x1024(sim, tmp_path):
    """The demosaicked rendered default scene with colour_disc's marks (and a band of motion
    marks), the default docking areas and three windows; the harness writes the PNG, which
    equals the model's picture in 8 bits."""
    import cv2
    from models.colour_disc import colour_disc
    from models.demosaic import demosaic
    from models.opc import pack_rgb
    from models.render import render_default_scene
    from models.overlay import DEFAULT_DOCKS, DEFAULT_ENABLE, to_8bit
    raw = render_default_scene(1280, 1024, seed=3).bayer("GRBG")
    rgb = demosaic(raw, "GRBG", "linear").astype(np.int64)
    m = colour_disc(pack_rgb(rgb))
    motion = np.zeros(m.shape[:2], bool)
    motion[100:103, 320:384] = True
    wins = ((600, 500, 700, 600), (0, 0, 1279, 1023), (1200, 1000, 1400, 1100))
    rects = DEFAULT_DOCKS + wins
    r = run_case(sim, tmp_path, rgb[None], [motion[None], m[None, ..., 0], m[None, ..., 1]],
                 DEFAULT_ENABLE, rects, mon_in=False, max_frames=1,
                 timing={"hblank": 32, "fv_pre": 8, "fv_post": 8}, save_png=str(tmp_path))
    assert r["group0"]["samples"] == 1280 * 1024 and r["err"] == 0
    want = overlay(pack_input(rgb, motion, m[..., 0], m[..., 1]), DEFAULT_ENABLE,
                   rects[:3], rects[3:])[0]
    assert (want == np.array(BLUE)).all(-1).sum() > 1000, "no blue marks painted"
    png = cv2.cvtColor(cv2.imread(str(tmp_path / "frame0.png")), cv2.COLOR_BGR2RGB)
    assert np.array_equal(png, to_8bit(want))
