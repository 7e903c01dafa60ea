"""Sobel (Ghorbel 2012 eq. 2; docs/algorithms.md section 13.2): rtl/sobel.v (with rtl/isqrt.v)
== models/sobel.py on whole frames and clocks, both simulators, for the three magnitudes;
the model against OpenCV (cv2.Sobel, ksize 3, BORDER_REFLECT_101: Gx and Gy exactly) and
math.isqrt (the exact magnitude), and hand-worked values of the two approximations.
"""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from models.sobel import (Sobel, gradients, isqrt, latency, magnitude, min_vblank,
                          output_clocks, root_stages, to_signed)
from models.stream import Stimulus
from tb.kit import BenchTop, random_frames, run_video
from tests.budget import icarus_sample

TOP = BenchTop("sobel", rtl=("sobel", "stream_window", "isqrt"), cam_rx=False)
ERR_SOBEL = 1


def cv_sobel(grey: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    g = grey.astype(np.float32)
    gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3, borderType=cv2.BORDER_REFLECT_101)
    gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3, borderType=cv2.BORDER_REFLECT_101)
    return gx.astype(np.int64), gy.astype(np.int64)


def disc_frame(h: int, w: int, bits: int = 8, seed: int = 0) -> np.ndarray:
    """A bright disc and a dark one on a mid background, plus mild noise (cv2.circle)."""
    top = (1 << bits) - 1
    img = np.full((h, w), top // 3, np.uint16)
    cv2.circle(img, (w // 3, h // 2), min(h, w) // 4, top, -1)
    cv2.circle(img, (2 * w // 3, h // 3), min(h, w) // 6, 0, -1)
    noise = np.random.default_rng(seed).integers(-2, 3, (h, w))
    return np.clip(img.astype(np.int64) + noise, 0, top)


@pytest.mark.parametrize("bits, seed", [(8, 0), (8, 1), (12, 2)])
def test_gradients_equal_opencv(bits, seed):
    grey = random_frames(seed, 1, 23, 31, bits=bits)[0]
    gx, gy = gradients(grey)
    cx, cy = cv_sobel(grey)
    assert np.array_equal(gx, cx) and np.array_equal(gy, cy)
    d = disc_frame(24, 32, bits)
    assert all(np.array_equal(a, b) for a, b in zip(gradients(d), cv_sobel(d)))


def test_exact_magnitude_is_math_isqrt():
    grey = random_frames(5, 1, 20, 24, bits=12)[0]
    gx, gy = gradients(grey)
    got = magnitude(gx, gy, "exact")
    ref = [[math.isqrt(int(a) ** 2 + int(b) ** 2) for a, b in zip(ra, rb)] for ra, rb in zip(gx, gy)]
    assert got.tolist() == ref


def test_isqrt_edges():
    n = np.array([0, 1, 2, 3, 4, 8, 9, 15, 16, 24, 25, (1 << 29) - 1, 2 * 16380 ** 2,
                  1020 ** 2 * 2, 4095 ** 2 - 1, 4095 ** 2])
    assert isqrt(n).tolist() == [math.isqrt(int(v)) for v in n]
    v = np.arange(1 << 16)
    assert np.array_equal(isqrt(v), np.array([math.isqrt(int(x)) for x in v]))


def test_hand_worked_magnitudes():
    gx, gy = np.array([40, -100, 7, -3, 0]), np.array([-30, 0, 7, 4, 0])
    # shift-add: (40, 30): 40 - 5 + 15 = 50; (100, 0): max(100, 88) = 100; (7, 7): 7 - 0 + 3;
    # (4, 3): 4 - 0 + 1
    assert magnitude(gx, gy, "shift_add").tolist() == [50, 100, 10, 5, 0]
    assert magnitude(gx, gy, "l1").tolist() == [70, 100, 14, 7, 0]
    assert magnitude(gx, gy, "exact").tolist() == [50, 100, 9, 5, 0]


def test_hand_worked_step_and_border():
    """A vertical step 0 | 255 between columns 2 and 3: Gx = 4 * 255 at columns 2 and 3, 0
    elsewhere (the reflected border makes no edge at the frame's sides); Gy = 0."""
    grey = np.zeros((5, 6), np.int64)
    grey[:, 3:] = 255
    gx, gy = gradients(grey)
    assert gx.tolist() == [[0, 0, 1020, 1020, 0, 0]] * 5 and not gy.any()
    ramp = np.tile(np.arange(6), (4, 1))                # slope 1 per column
    gx, _ = gradients(ramp)
    assert gx[:, 1:-1].tolist() == [[8] * 4] * 4 and not gx[:, 0].any() and not gx[:, -1].any()


def test_latency_constants_and_clocks():
    assert latency("l1", 8) == latency("shift_add", 8) == 3
    assert root_stages("exact", 8) == 12 and latency("exact", 8) == 14
    assert latency("exact", 12) == 18
    # 4x3 frame on consecutive clocks 10..21: centre k completes at advance k + 5
    t = np.arange(10, 22)
    assert output_clocks(t, 4, 3, "l1", 8).tolist() == list(range(18, 30))
    assert output_clocks(t, 4, 3, "exact", 8).tolist() == list(range(29, 41))
    assert min_vblank(4) == 6


def test_signed_fields():
    s = Sobel(8, "exact")
    v = s.values(np.array([[[0, 0, 255, 255]] * 3]))
    assert to_signed(v[0, ..., 0], 11).tolist() == [[0, 1020, 1020, 0]] * 3
    assert s.widths == [11, 11, 11] and s.in_bits == 8


def frames_for(bits, n=2, h=12, w=16, seed=3):
    f = random_frames(seed, n, h, w, bits=bits)
    f[-1] = disc_frame(h, w, bits, seed)
    return f


@pytest.mark.parametrize("mode", icarus_sample(["exact", "l1", "shift_add"], ["exact", "shift_add"]))
def test_rtl_modes(sim, tmp_path, mode):
    frames = frames_for(8)
    r = run_video(sim, TOP, Sobel(8, mode), frames, tmp_path,
                  timing={"hblank": 2, "vblank": min_vblank(16) + 1})
    assert r["group0"]["samples"] == frames.size and r["err"] == 0


def test_rtl_12_bit_exact(sim, tmp_path):
    """12-bit grey: radicands up to 2 * 16380^2 (29 bits), 16 root stages."""
    run_video(sim, TOP, Sobel(12, "exact"), frames_for(12), tmp_path,
              timing={"vblank": min_vblank(16)})


def test_rtl_random_idles(sim, tmp_path):
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=5, seed=77)
    r = run_video(sim, TOP, Sobel(8, "exact"), frames_for(8, n=3, seed=4), tmp_path,
                  stim=stim, timing={"vblank": min_vblank(16)})
    assert r["group0"]["frames"] == 3


def test_rtl_glitch_flagged_and_recovered(sim, tmp_path):
    r = run_video(sim, TOP, Sobel(8, "exact"), frames_for(8, seed=6), tmp_path,
                  stim=Stimulus(glitch=(0, 4, 5)), timing={"hblank": 3, "vblank": 64},
                  expect_err=ERR_SOBEL)
    assert r["group0"]["frames"] == 1
