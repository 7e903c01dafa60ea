"""Golden model of rtl/hough_circle.v: fixed-radius circle Hough transform with peak picking
(Ghorbel 2012 C.5; docs/algorithms.md section 13.6).

Two stages, as the RTL has two cores (rtl/hough_acc.v, rtl/hough_peak.v):

* :class:`HoughAcc`: the vote of every centre ``(x0, y0)`` for a circle of radius ``R``,
  ``votes(y0, x0) = sum over (dy, dx) in P(R) of edge(y0 + dy, x0 + dx)``, edges outside the
  frame 0. ``P(R)`` is the perimeter table of :func:`perimeter`: the pixels of the midpoint
  (Bresenham) circle, the same as ``skimage.draw.circle_perimeter(0, 0, R)`` as a set (skimage
  lists its axis points twice; we count each pixel once). One output per centre, raster
  order; centre row ``y0`` is complete once the raster passes edge row ``y0 + R``, so the RTL
  keeps 2R + 1 accumulator rows. Output clock: the (2R+1)x(2R+1) window lag
  ``D = R*W + R`` and three registers (``models.window.window_clocks + 2``).
* :class:`HoughPeak`: non-maximum suppression over the (2Q+1)x(2Q+1) neighbourhood (outside
  the frame 0): a centre is a peak when ``votes >= VMIN`` and ``votes >=`` every neighbour.
  **Tie rule [choice]**: ties are kept, every centre of a plateau of equal maxima is a peak
  (a rule that mirroring the image maps onto itself, unlike "first in raster order wins";
  the localization step, models/localize.py, merges peaks within Q pixels by their mean).
  Output per centre ``{peak, votes}``; latency 2 after the window (like erosion).
  :func:`peak_records` gives the records ``(clock, x, y, votes)`` of the peak strobe.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from models import window as win
from models.pipeline import Chain, Field, Stage, as_frames

ACC_LATENCY = 3          # window advance -> stage-1 register -> output register -> next block
PEAK_LATENCY = 2


@lru_cache(maxsize=None)
def perimeter(r: int) -> tuple[tuple[int, int], ...]:
    """The perimeter table: sorted unique (dy, dx) of the midpoint circle of radius r >= 1.

    The integer algorithm skimage.draw.circle_perimeter(method="bresenham") uses:
    x = 0, y = r, d = 3 - 2r; while y >= x: the 8 points (+-y, +-x), (+-x, +-y); if d < 0:
    d += 4x + 6 else: d += 10 + 4(x - y), y -= 1; x += 1. rtl/hough_acc.v's constant
    function ring_row runs the same loop."""
    r = int(r)
    if r < 1:
        raise ValueError(f"radius must be >= 1, got {r}")
    pts = set()
    x, y, d = 0, r, 3 - 2 * r
    while y >= x:
        for a, b in ((y, x), (-y, x), (y, -x), (-y, -x), (x, y), (-x, y), (x, -y), (-x, -y)):
            pts.add((a, b))
        if d < 0:
            d += 4 * x + 6
        else:
            d += 10 + 4 * (x - y)
            y -= 1
        x += 1
    return tuple(sorted(pts))


def ring_mask(r: int) -> np.ndarray:
    """(2r+1, 2r+1) bool: the perimeter table as a mask, centre at (r, r)."""
    m = np.zeros((2 * r + 1, 2 * r + 1), bool)
    for dy, dx in perimeter(r):
        m[dy + r, dx + r] = True
    return m


def vote_bits(r: int) -> int:
    """Bits of a vote count: enough for every perimeter pixel set."""
    return int(len(perimeter(r))).bit_length()


def votes(edges: np.ndarray, r: int) -> np.ndarray:
    """(H, W) 0/1 edge map -> (H, W) int64 votes (sum of shifted copies, zero outside)."""
    e = np.asarray(edges)
    if e.ndim != 2:
        raise ValueError(f"an edge frame is (H, W), got shape {e.shape}")
    h, w = e.shape
    pad = np.zeros((h + 2 * r, w + 2 * r), np.int64)
    pad[r:r + h, r:r + w] = e.astype(np.int64) & 1
    out = np.zeros((h, w), np.int64)
    for dy, dx in perimeter(r):
        out += pad[r + dy:r + dy + h, r + dx:r + dx + w]
    return out


def nms(v: np.ndarray, q: int, vmin: int) -> np.ndarray:
    """(H, W) votes -> (H, W) 0/1 peaks: v >= vmin and v >= every neighbour within the
    (2q+1)x(2q+1) window (outside the frame 0); ties kept."""
    nb = win.neighbourhood(np.asarray(v, np.int64), 2 * q + 1, 2 * q + 1, "constant", 0)
    return ((v >= vmin) & (v >= nb.max(axis=(-2, -1)))).astype(np.int64)


class HoughAcc(Stage):
    """rtl/hough_acc.v: 1-bit edges in, the vote count of every centre out."""

    name = "hough_acc"
    in_bits = 1

    def __init__(self, radius: int = 8):
        self.radius = int(radius)
        perimeter(self.radius)
        self.vote_w = vote_bits(self.radius)
        self.out_fields = (Field("votes", self.vote_w),)

    def args(self):
        return {"radius": self.radius}

    def hdl_params(self):
        return {"RADIUS": self.radius, "VOTE_W": self.vote_w}

    @property
    def size(self) -> int:
        return 2 * self.radius + 1

    def values(self, frames):
        return np.stack([votes(f, self.radius) for f in as_frames(frames)])[..., None]

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        _, h, w = c.shape
        return np.stack([(win.window_clocks(f, w, h, self.size, self.size) +
                          (ACC_LATENCY - 1)).reshape(h, w) for f in c])

    def check_timing(self, in_clocks):
        c = np.asarray(in_clocks)
        _, h, w = c.shape
        if w < 4 or h < 1:
            raise ValueError(f"hough_acc needs frames at least 4 wide, got {w}x{h}")
        win.check_vblank(c, w, self.size, self.size, "hough_acc core")


class HoughPeak(Stage):
    """rtl/hough_peak.v: votes in, ``{peak, votes}`` out (non-maximum suppression)."""

    name = "hough_peak"

    def __init__(self, vote_w: int = 6, nms_radius: int = 2, vmin: int = 1):
        self.vote_w, self.nms_radius, self.vmin = int(vote_w), int(nms_radius), int(vmin)
        if self.nms_radius < 1:
            raise ValueError(f"nms_radius must be >= 1, got {self.nms_radius}")
        if not 1 <= self.vmin < (1 << self.vote_w):
            raise ValueError(f"vmin {self.vmin} must be 1 .. {(1 << self.vote_w) - 1}")
        self.in_bits = self.vote_w
        self.out_fields = (Field("peak", 1), Field("votes", self.vote_w))

    def args(self):
        return {"vote_w": self.vote_w, "nms_radius": self.nms_radius, "vmin": self.vmin}

    def hdl_params(self):
        return {"VOTE_W": self.vote_w, "NMS_R": self.nms_radius, "VMIN": self.vmin}

    @property
    def size(self) -> int:
        return 2 * self.nms_radius + 1

    def values(self, frames):
        f = as_frames(frames)
        return np.stack([np.stack([nms(v, self.nms_radius, self.vmin), v], -1) for v in f])

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        _, h, w = c.shape
        return np.stack([(win.window_clocks(f, w, h, self.size, self.size) +
                          (PEAK_LATENCY - 1)).reshape(h, w) for f in c])

    def check_timing(self, in_clocks):
        c = np.asarray(in_clocks)
        win.check_vblank(c, c.shape[-1], self.size, self.size, "hough_peak core")


def hough_circle(radius: int = 8, nms_radius: int = 2, vmin: int | None = None) -> Chain:
    """The two stages of rtl/hough_circle.v; ``vmin`` defaults to half the perimeter."""
    acc = HoughAcc(radius)
    n = len(perimeter(radius))
    return Chain(acc, HoughPeak(acc.vote_w, nms_radius, n // 2 if vmin is None else vmin))


def min_vblank(width: int, radius: int, nms_radius: int = 2) -> int:
    """Vertical blanking (clocks) the Hough stages need at their input."""
    return win.min_vblank(width, 2 * max(radius, nms_radius) + 1, 2 * max(radius, nms_radius) + 1)


def record_spec(width: int, height: int, vote_w: int) -> list[tuple[str, int, bool]]:
    """Fields of a peak record, as tb tops pack them: {x, y, votes}."""
    xw = max(1, (int(width) - 1).bit_length())
    yw = max(1, (int(height) - 1).bit_length())
    return [("x", xw, False), ("y", yw, False), ("votes", vote_w, False)]


def peak_records(values: np.ndarray, clocks: np.ndarray) -> tuple[np.ndarray, list[list[int]]]:
    """From the peak stage's (F, H, W, 2) values and (F, H, W) clocks: the clock and
    [x, y, votes] of every peak, raster order, frame after frame."""
    v = np.asarray(values)
    c = np.asarray(clocks)
    f, y, x = np.nonzero(v[..., 0])
    rows = [[int(a), int(b), int(n)] for a, b, n in zip(x, y, v[f, y, x, 1])]
    return c[f, y, x].astype(np.int64), rows


__all__ = ["ACC_LATENCY", "PEAK_LATENCY", "perimeter", "ring_mask", "vote_bits", "votes", "nms",
           "HoughAcc", "HoughPeak", "hough_circle", "min_vblank", "record_spec",
           "peak_records"]
