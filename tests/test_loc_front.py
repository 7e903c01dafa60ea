"""The front of the localization pipeline (Ghorbel 2012, 2013; docs/algorithms.md section 13)
as one chain on the kit: {R, G, B} -> grayscale -> sobel -> threshold -> erosion, every stage
boundary scored (values and clocks) on both simulators (tb/loc_front/tb_loc_front.v).

Scenes are drawn with cv2.circle: four dark landmark discs near the corners and a round robot
with a striped top (its electronics: edges everywhere inside it) on a lit floor, with a light
gradient and sensor noise. Besides the per-stage scoring, the chain's edge map is checked
against an independent pipeline (cv2.Sobel on the grey, math.isqrt, >= T, cv2.erode with
MORPH_DIAMOND): the edges are where the circles' rims are, and the erosion keeps the robot and
removes the landmarks' thin rims (what Ghorbel 2012 C.4 uses it for).
"""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from models.erosion import Erosion
from models.erosion import min_vblank as erosion_vblank
from models.grayscale import Grayscale, pack_rgb
from models.pipeline import Chain
from models.sobel import Sobel
from models.stream import Stimulus
from models.threshold import Threshold
from tb.kit import BenchTop, run_video
from tb.runner import SimulationFailed

# the bench top holds the chain top rtl/loc_front.v itself
TOP = BenchTop("loc_front", rtl=("loc_front", "grayscale", "sobel", "stream_window", "isqrt",
                                 "threshold", "erosion"),
               cam_rx=False, taps=("grayscale", "sobel", "threshold"))
VBLANK = erosion_vblank(64) + 4
T = 120                       # on the 8-bit-grey Sobel magnitude (full scale 1442)


def chain(mode: str = "exact", level: int = T) -> Chain:
    return Chain(Grayscale(8), Sobel(8, mode), Threshold(level, value_bits=11, in_bits=33),
                 Erosion())


def scene(w: int, h: int, seed: int, robot: tuple[int, int] | None = None):
    """(rgb12 (h, w, 3), discs [(cx, cy, r)]): landmarks near the corners, a robot."""
    rng = np.random.default_rng(seed)
    s = w / 64
    img = np.zeros((h, w, 3), np.uint16)
    ramp = np.linspace(0.8, 1.0, w)[None, :, None]
    img[:] = (np.array([1500, 1900, 1300]) * ramp).astype(np.uint16)     # lit floor
    r_l = max(3, round(4 * s))
    m = r_l + 3
    discs = [(m, h - 1 - m, r_l), (w - 1 - m, h - 1 - m, r_l), (w - 1 - m, m, r_l), (m, m, r_l)]
    for cx, cy, r in discs:
        cv2.circle(img, (cx, cy), r, (300, 250, 700), -1)               # dark blue landmarks
    rx, ry = robot or (w // 2 + int(rng.integers(-w // 8, w // 8)), h // 2)
    r_r = max(4, round(6 * s))
    cv2.circle(img, (rx, ry), r_r, (3800, 3600, 3400), -1)             # bright robot
    top = np.zeros((h, w), np.uint8)
    cv2.circle(top, (rx, ry), r_r - 1, 1, -1)
    stripes = (np.arange(w) // 2 % 2 == 0)[None, :] & (top > 0)         # 2-pixel stripes
    img[stripes] = (900, 1000, 1100)
    discs.append((rx, ry, r_r))
    noise = rng.normal(0, 20, img.shape)
    return np.clip(img + noise, 0, 4095).astype(np.int64), discs


def frames(n: int, w: int = 64, h: int = 48, seed: int = 0) -> np.ndarray:
    return np.stack([pack_rgb(scene(w, h, seed + i)[0]) for i in range(n)])


def independent_edges(grey: np.ndarray, level: int) -> tuple[np.ndarray, np.ndarray]:
    """cv2.Sobel (BORDER_REFLECT_101) on the grey, math.isqrt of the sum of squares, >= T;
    then cv2.erode with the 5x5 MORPH_DIAMOND, outside the frame 1."""
    g = grey.astype(np.float32)
    gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3, borderType=cv2.BORDER_REFLECT_101)
    gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3, borderType=cv2.BORDER_REFLECT_101)
    mag = np.vectorize(lambda a, b: math.isqrt(int(a) ** 2 + int(b) ** 2))(gx, gy)
    edges = (mag >= level).astype(np.uint8)
    k = cv2.getStructuringElement(cv2.MORPH_DIAMOND, (5, 5))
    eroded = cv2.erode(edges, k, borderType=cv2.BORDER_CONSTANT, borderValue=1)
    return edges.astype(np.int64), eroded.astype(np.int64)


def test_model_chain_against_independent_pipeline():
    rgb, discs = scene(64, 48, 3)
    model = chain()
    f = pack_rgb(rgb)[None]
    taps = {s.name: v for s, v, _ in model.taps(f, np.arange(64 * 48)[None].reshape(1, 48, 64))}
    grey = taps["grayscale"][0, ..., 0]
    # grey within 1 LSB of OpenCV's 8-bit conversion of the 12-bit colours
    ref_grey = np.floor(cv2.cvtColor(rgb.astype(np.uint16), cv2.COLOR_RGB2GRAY) / 16 + 0.5)
    assert np.abs(grey - ref_grey).max() <= 1
    edges, eroded = taps["threshold"][0, ..., 0], taps["erosion"][0, ..., 0]
    ref_edges, ref_eroded = independent_edges(grey, T)
    assert np.array_equal(edges, ref_edges) and np.array_equal(eroded, ref_eroded)
    # every disc's rim is an edge, the floor away from the discs is not
    yy, xx = np.mgrid[:48, :64]
    near = np.zeros_like(edges, bool)
    for cx, cy, r in discs:
        d = np.hypot(xx - cx, yy - cy)
        assert edges[np.abs(d - r) < 0.7].mean() > 0.8, (cx, cy, r)
        near |= np.abs(d - r) < 2.5 if (cx, cy, r) != discs[-1] else d < r + 2.5
    assert not edges[~near].any()
    # erosion: only the robot (the last disc) is left
    cx, cy, r = discs[-1]
    robot = np.hypot(xx - cx, yy - cy) < r
    assert eroded[robot].sum() >= 10 and not eroded[~robot].any()


def test_rtl_chain_small_frames(sim, tmp_path):
    f = frames(2)
    r = run_video(sim, TOP, chain(), f, tmp_path, timing={"hblank": 2, "vblank": VBLANK})
    assert sorted(r["group0"]["taps"]) == ["erosion", "grayscale", "sobel", "source", "threshold"]
    assert r["group0"]["samples"] == f.size and r["err"] == 0


def test_rtl_chain_random_idles(sim, tmp_path):
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.25), idle_max=4, seed=5)
    r = run_video(sim, TOP, chain(), frames(2, seed=7), tmp_path, stim=stim,
                  timing={"vblank": VBLANK})
    assert r["group0"]["frames"] == 2


@pytest.mark.parametrize("stage, field", [("grayscale", 0), ("sobel", 2), ("threshold", 0)])
def test_rtl_chain_names_the_poisoned_stage(sim, tmp_path, stage, field):
    """One expected value flipped in one stage: the report names that stage first."""
    pattern = rf"first differing stage {stage}: 1 samples differ in value; first: frame 0 row 20"
    with pytest.raises(SimulationFailed, match=pattern):
        run_video(sim, TOP, chain(), frames(1, seed=9), tmp_path, run_name=f"poison-{stage}",
                  poison={"stage": stage, "frame": 0, "row": 20, "column": 30, "field": field})


@pytest.mark.full
def test_full_frame_640x480(sim, tmp_path):
    """One frame at the papers' size: four landmarks and the robot, every tap scored."""
    rgb, _ = scene(640, 480, 11, robot=(400, 260))
    r = run_video(sim, TOP, chain(), pack_rgb(rgb)[None], tmp_path, mon_in=False, max_frames=1,
                  timing={"hblank": 16, "fv_pre": 8, "fv_post": 8})
    assert r["group0"]["samples"] == 640 * 480
