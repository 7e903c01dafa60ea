"""Circle Hough transform (Ghorbel 2012 C.5; docs/algorithms.md section 13.6):
rtl/hough_circle.v (hough_acc + hough_peak) == models/hough_circle.py on whole frames and
clocks -- the votes (tap), {peak, votes} (output) and the peak records (tb.records) -- on both
simulators, and the model against independent references:

* the perimeter table is skimage.draw.circle_perimeter's pixel set (skimage lists the axis
  points twice; we count every pixel once);
* the accumulator equals skimage.transform.hough_circle(normalize=False) exactly, after
  removing skimage's double votes (the correlation with its repeated perimeter points,
  computed from skimage's own table);
* the peaks of well-separated circles equal skimage's hough_circle_peaks (same pixel) and
  OpenCV's HoughCircles finds the same centres within 2 pixels;
* ties: a mirrored frame gives the mirrored peaks (model and RTL).
"""
from __future__ import annotations

from collections import Counter

import cv2
import numpy as np
import pytest
from skimage.draw import circle_perimeter
from skimage.transform import hough_circle as sk_hough_circle
from skimage.transform import hough_circle_peaks

from models import hough_circle as hc
from models.stream import Stimulus
from tb.hough_circle.bench import run_hough
from tests.hough_frames import ring_frames



# ---------------------------------------------------------------- independent references
@pytest.mark.parametrize("r", [1, 3, 5, 8, 12, 20])
def test_perimeter_is_skimage_circle_perimeter(r):
    rr, cc = circle_perimeter(0, 0, r)
    assert set(hc.perimeter(r)) == set(zip(rr.tolist(), cc.tolist()))
    # every pixel of the table is at distance r +- 0.5 and the table is symmetric
    d = np.hypot(*np.array(hc.perimeter(r)).T)
    assert np.all(np.abs(d - r) <= 0.5 + 1e-9)
    assert set(hc.perimeter(r)) == {(-a, -b) for a, b in hc.perimeter(r)}


@pytest.mark.parametrize("r, seed", [(3, 0), (8, 1), (5, 2)])
def test_accumulator_equals_skimage(r, seed):
    rng = np.random.default_rng(seed)
    edges = (rng.random((40, 52)) < 0.08).astype(np.uint8)
    cv2.circle(edges, (20, 18), r, 1, 1)
    sk = sk_hough_circle(edges.astype(bool), [r], normalize=False)[0]
    # skimage's repeated perimeter points vote twice: remove them (its own table)
    rr, cc = circle_perimeter(0, 0, r)
    dup = [p for p, n in Counter(zip(rr.tolist(), cc.tolist())).items() for _ in range(n - 1)]
    h, w = edges.shape
    pad = np.zeros((h + 2 * r, w + 2 * r), np.int64)
    pad[r:r + h, r:r + w] = edges
    extra = sum(pad[r + a:r + a + h, r + b:r + b + w] for a, b in dup)
    assert np.array_equal(sk.astype(np.int64) - extra, hc.votes(edges, r))


def test_peaks_against_skimage_and_opencv():
    """Three circles, well apart: our peaks (one per circle after the tie merge) are
    skimage's hough_circle_peaks to the pixel, and OpenCV HoughCircles (HOUGH_GRADIENT on
    the grey picture) finds the same centres within 2 pixels."""
    r = 8
    img = np.full((72, 96), 200, np.uint8)
    centres = [(20, 20), (70, 25), (45, 52)]
    for x, y in centres:
        cv2.circle(img, (x, y), r, 40, -1)
    edges = (cv2.Canny(img, 50, 150) > 0).astype(np.int64)
    v = hc.votes(edges, r)
    pk = hc.nms(v, 2, len(hc.perimeter(r)) // 2)
    ys, xs = np.nonzero(pk)
    ours = sorted((int(x), int(y)) for x, y in zip(xs, ys))
    assert len(ours) >= 3
    sk = sk_hough_circle(edges.astype(bool), [r], normalize=False)
    _, sx, sy, _ = hough_circle_peaks(sk, [r], min_xdistance=5, min_ydistance=5,
                                      total_num_peaks=3)
    sk_set = sorted(zip(sx.tolist(), sy.tolist()))
    assert sk_set == sorted(centres)
    for c in centres:     # the strongest of our peaks near each centre is skimage's
        near = [(v[y, x], (x, y)) for x, y in ours if abs(x - c[0]) <= 2 and abs(y - c[1]) <= 2]
        assert near and max(near)[1] == c, (c, near)
    cv = cv2.HoughCircles(img, cv2.HOUGH_GRADIENT, dp=1, minDist=20, param1=150, param2=10,
                          minRadius=r - 1, maxRadius=r + 1)
    assert cv is not None
    found = cv[0, :, :2]
    for c in centres:
        assert np.min(np.hypot(*(found - np.array(c)).T)) <= 2.0, (c, found)


def test_tie_rule_keeps_plateaus_and_mirrors():
    """A circle centred between two pixels gives two equal maxima: both are peaks (the
    documented rule), and a mirrored frame gives exactly the mirrored peaks. The rule 'first
    in raster order wins' would not (it is shown to differ here)."""
    r = 5
    e = np.zeros((24, 31), np.int64)
    for dy, dx in hc.perimeter(r):                 # two rings one pixel apart, union
        e[12 + dy, 14 + dx] = e[12 + dy, 15 + dx] = 1
    v = hc.votes(e, r)
    pk = hc.nms(v, 2, 10)
    ys, xs = np.nonzero(pk)
    assert {(14, 12), (15, 12)} <= set(zip(xs.tolist(), ys.tolist()))
    assert v[12, 14] == v[12, 15]
    for flip in (np.fliplr, np.flipud):
        assert np.array_equal(hc.nms(hc.votes(flip(e), r), 2, 10), flip(pk))
    first = [(x, y) for x, y in zip(xs, ys) if v[y, x] == v[12, 14]][:1]
    mfirst = [(30 - x, y) for y, x in zip(*np.nonzero(np.fliplr(pk)))
              if v[y, 30 - x] == v[12, 14]][:1]
    assert first != mfirst


def test_vmin_is_inclusive_hand_worked():
    """VMIN is the least number of votes of a peak (>=, hand-worked): a lone maximum of exactly
    VMIN votes is a peak, one vote fewer is not (a model with > VMIN, or the RTL with it,
    would drop the first: tb/model_mutants.py hough_vmin_strict)."""
    v = np.zeros((7, 9), np.int64)
    v[3, 2], v[3, 6] = 10, 9                        # two lone maxima, 4 columns apart
    assert hc.nms(v, 1, 10).tolist() == [[int((y, x) == (3, 2)) for x in range(9)]
                                         for y in range(7)]
    assert hc.nms(v, 1, 9)[3, 6] == 1 and hc.nms(v, 1, 11).sum() == 0


def test_model_clock_formula_by_hand():
    """Stream without idles at one pixel per clock from clock 100: centre k's votes are
    taken on 100 + k + D + 3 (D = r*W + r) while k + D < N, then one per clock."""
    w, h, r = 10, 6, 2
    t = 100 + np.arange(w * h).reshape(1, h, w)
    c = hc.HoughAcc(r).clocks(t)[0].reshape(-1)
    d = r * w + r
    assert c[0] == 100 + d + 3 and np.all(np.diff(c) == 1)
    p = hc.HoughPeak(hc.vote_bits(r), 1, 1).clocks(c.reshape(1, h, w))[0].reshape(-1)
    assert p[0] == c[0] + (w + 1) + 2


# ---------------------------------------------------------------- RTL runs
def test_rtl_rings_and_mirror(sim, tmp_path):
    """32x12, radius 3: rings (one between pixels: a tie plateau), noise; the frame and its
    mirror image in one run. Votes, peaks and records exact; the mirror's peaks are the
    mirrored peaks."""
    f = ring_frames(32, 12, 3, seed=4)
    frames = np.stack([f, f[:, ::-1]])
    model = hc.hough_circle(3, 1, 8)
    r = run_hough(sim, model, frames, tmp_path,
                  timing={"hblank": 2, "vblank": hc.min_vblank(32, 3, 1) + 3})
    assert r["err"] == 0 and r["group0"]["frames"] == 2
    n = len(r["peaks"]) // 2
    a = {(p["x"], p["y"], p["votes"]) for p in r["peaks"][:n]}
    b = {(31 - p["x"], p["y"], p["votes"]) for p in r["peaks"][n:]}
    assert len(r["peaks"]) == 2 * n and n >= 2 and a == b


def test_rtl_rings_on_every_row(sim, tmp_path):
    """32x12, radius 3 (the build of the test above): one ring centred on each row 3..8, so
    that a centre of many votes falls in every one of the accumulator's 2r + 1 = 7 row slots
    (the test above centres its rings on row 6 only; make mutate: hough_circle)."""
    rng = np.random.default_rng(8)
    frames = (rng.random((2, 12, 32)) < 0.03).astype(np.int64)
    for k, (cx, cy) in enumerate(zip((4, 9, 14, 19, 24, 28), range(3, 9))):
        for dy, dx in hc.perimeter(3):
            frames[:, cy + dy, cx + dx] = 1
    frames[1] = frames[1, ::-1]                     # and upside down: rows 8..3
    model = hc.hough_circle(3, 1, 8)
    r = run_hough(sim, model, frames, tmp_path,
                  timing={"hblank": 2, "vblank": hc.min_vblank(32, 3, 1) + 3})
    assert r["err"] == 0 and r["group0"]["frames"] == 2
    assert len({p["y"] for p in r["peaks"]}) >= 6


def test_rtl_random_idles(sim, tmp_path):
    """Seeded idle clocks inside lines, no horizontal blanking, minimum vertical blanking."""
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=3, seed=11)
    frames = np.stack([ring_frames(16, 8, 2, seed=s) for s in (1, 2)])
    r = run_hough(sim, hc.hough_circle(2, 1, 5), frames, tmp_path, stim=stim,
                  timing={"hblank": 0, "vblank": hc.min_vblank(16, 2, 1)})
    assert r["group0"]["frames"] == 2 and r["peaks"]
