"""Golden model of rtl/demosaic.v: values bit-exact, and the clock of every output.

docs/algorithms.md §2. Integer arithmetic exactly as the RTL: division by 2 or 4 truncates
(right shift); malvar works in sixteenths, rounds (+8 >> 4) and saturates to 0..4095.
Borders are mirror-reflected about the edge pixel (numpy ``pad(mode="reflect")``).

The window (line buffers, borders, fill and flush) is rtl/stream_window.v with BORDER 0; its
model, models/window.py, gives the border-resolved frame (``padded``, from which the neighbour
P(dy, dx) of every site is a strided view) and the window clocks used here.

Timing (see the RTL header): with t(n) the clock input sample n was taken on, the output of
raster index k is taken by the next core on clock ``t(k + D) + LATENCY`` where
``D = R * width + R`` (R = 1 for the 3x3 algorithms, 2 for malvar); for ``k + D >= N`` the
core advances by itself one clock after another from ``t(N - 1) + 1``. That is the window's
clock (models.window.window_clocks, the clock demosaic's output register takes the window)
plus one for the output register.
"""
from __future__ import annotations

import numpy as np

from models import window
from models.bayer import (MAX_VALUE, PATTERNS, cfa_channels, check_frame, name_index, pattern_index,
                          red_phase)
from models.pipeline import Stage, fields

ALGOS = ("nearest", "linear", "bilinear", "malvar")
LATENCY = 2   # window register + output register
WINDOW_BORDER = "reflect"   # stream_window BORDER 0


def algo_index(algo: str | int) -> int:
    """Index of an algorithm (the RTL ``ALGO`` parameter); accepts a name or an index."""
    return name_index(algo, ALGOS, "demosaic algorithm")


def radius(algo: str | int) -> int:
    """Window radius: 1 (3x3) or 2 (5x5, malvar)."""
    return 2 if algo_index(algo) == 3 else 1


def window_size(algo: str | int) -> int:
    """K: the window is K x K (3, or 5 for malvar)."""
    return 2 * radius(algo) + 1


def lag(width: int, algo: str | int) -> int:
    """D: how many samples the window centre trails the newest input sample."""
    k = window_size(algo)
    return window.lag(width, k, k)


def min_vblank(width: int, algo: str | int) -> int:
    """Clocks between a frame's last sample and the next frame's first that the flush needs."""
    k = window_size(algo)
    return window.min_vblank(width, k, k)


def demosaic(raw: np.ndarray, pattern: str | int, algo: str | int) -> np.ndarray:
    """(H, W) 12-bit Bayer -> (H, W, 3) uint16 RGB, exactly as the RTL computes it."""
    raw = check_frame(raw)
    out = np.empty(raw.shape + (3,), np.uint16)
    _demosaic_into(out, raw, pattern, algo)
    return out


def _demosaic_into(out: np.ndarray, raw: np.ndarray, pattern: str | int,
                   algo: str | int) -> None:
    """Write the demosaiced frame of ``raw`` ((H, W), checked: even sizes, 0..4095) into
    ``out`` ((H, W, 3), any integer dtype).

    The four sites of the 2x2 Bayer cell are computed apart, each on its quarter of the
    frame (rows py::2, columns px::2), where the site's colour and its row parity are
    constants: each output channel is then one of the RTL's four candidates (below), and only
    the candidates a site uses are computed, in int32 (the largest intermediate, malvar's,
    is below 2**20)."""
    a = algo_index(algo)
    r = radius(a)
    h, w = raw.shape
    # the frame grown by r on every side, mirror-reflected about the edge pixel (the window's
    # border)
    pad = window.padded(raw, 2 * r + 1, 2 * r + 1, WINDOW_BORDER, dtype=np.int32)
    ry, _ = red_phase(pattern)
    cell = cfa_channels(2, 2, pattern)

    for py in (0, 1):
        for px in (0, 1):
            def P(dy: int, dx: int, py=py, px=px) -> np.ndarray:
                """The neighbour (dy, dx) of every site of this phase: a strided view."""
                y0, x0 = r + py + dy, r + px + dx
                return pad[y0:y0 + h - py:2, x0:x0 + w - px:2]

            site = int(cell[py, px])
            c = P(0, 0)
            # each algorithm gives four candidates (as the RTL): green at R/B (g_rb), the
            # opposite colour at R/B (x_rb), and at a green site the colour sampled left/right
            # (c_hor) and the one sampled above/below (c_ver)
            if a == 0:   # nearest: aligned 2x2 cell; green at R/B is the green on the same row
                same_row = (lambda: P(0, -1)) if px == 1 else (lambda: P(0, 1))
                g_rb = c_hor = same_row
                x_rb = (lambda: P(-1 if py == 1 else 1, -1 if px == 1 else 1))
                c_ver = (lambda: P(-1, 0)) if py == 1 else (lambda: P(1, 0))
            elif a in (1, 2):
                def c_hor():
                    return (P(0, -1) + P(0, 1)) >> 1

                def c_ver():
                    return (P(-1, 0) + P(1, 0)) >> 1
                if a == 1:   # Y's Table 4.1: rhombus (P4 + P6) / 2, square (P3 + P7) / 2
                    g_rb = c_hor

                    def x_rb():
                        return (P(-1, 1) + P(1, -1)) >> 1
                else:        # bilinear
                    def g_rb():
                        return (P(-1, 0) + P(1, 0) + P(0, -1) + P(0, 1)) >> 2

                    def x_rb():
                        return (P(-1, -1) + P(-1, 1) + P(1, -1) + P(1, 1)) >> 2
            else:        # malvar, sixteenths
                def clamp16(v):
                    return np.clip((v + 8) >> 4, 0, MAX_VALUE)

                def ax2():
                    return P(-2, 0) + P(2, 0) + P(0, -2) + P(0, 2)

                def dg():
                    return P(-1, -1) + P(-1, 1) + P(1, -1) + P(1, 1)

                def g_rb():
                    ax1 = P(-1, 0) + P(1, 0) + P(0, -1) + P(0, 1)
                    return clamp16(8 * c + 4 * ax1 - 2 * ax2())

                def x_rb():
                    return clamp16(12 * c + 4 * dg() - 3 * ax2())

                def c_hor():
                    h1, h2 = P(0, -1) + P(0, 1), P(0, -2) + P(0, 2)
                    return clamp16(10 * c + 8 * h1 - 2 * h2 - 2 * dg() + P(-2, 0) + P(2, 0))

                def c_ver():
                    v1, v2 = P(-1, 0) + P(1, 0), P(-2, 0) + P(2, 0)
                    return clamp16(10 * c + 8 * v1 - 2 * v2 - 2 * dg() + P(0, -2) + P(0, 2))
            if site == 0:                 # red site
                rgb = (c, g_rb(), x_rb())
            elif site == 2:               # blue site
                rgb = (x_rb(), g_rb(), c)
            elif py == ry:                # green on a red row: red left/right
                rgb = (c_hor(), c, c_ver())
            else:                         # green on a blue row: blue left/right
                rgb = (c_ver(), c, c_hor())
            q = out[py::2, px::2]
            for ch in range(3):
                q[:, :, ch] = rgb[ch]


def output_clocks(in_clocks: np.ndarray, width: int, height: int, algo: str | int) -> np.ndarray:
    """Clock of each output sample (raster order) from the clocks the inputs were taken on.

    ``in_clocks`` holds the N = width * height input clocks of one frame, in order.
    """
    k = window_size(algo)
    # the output register takes the window on window_clocks; the next core one clock later
    return window.window_clocks(in_clocks, width, height, k, k) + (LATENCY - 1)


def check_vblank(in_clocks_frames: np.ndarray, width: int, algo: str | int) -> None:
    """Raise if a frame starts before the previous one has flushed (the RTL would set err)."""
    k = window_size(algo)
    window.check_vblank(in_clocks_frames, width, k, k, what=f"{ALGOS[algo_index(algo)]} core")


class Demosaic(Stage):
    """The demosaicker as a pipeline stage (models.pipeline): 12-bit Bayer in, R, G, B out."""

    name = "demosaic"
    in_bits = 12
    out_fields = fields(("R", 12), ("G", 12), ("B", 12))

    def __init__(self, pattern: str | int = "GRBG", algo: str | int = "linear"):
        self.pattern = PATTERNS[pattern_index(pattern)]
        self.algo = ALGOS[algo_index(algo)]

    def args(self) -> dict:
        return {"pattern": self.pattern, "algo": self.algo}

    def hdl_params(self) -> dict:
        return {"PATTERN": pattern_index(self.pattern), "ALGO": algo_index(self.algo)}

    def values(self, frames):
        f = np.asarray(frames)
        f = f[None] if f.ndim == 2 else f
        if f.ndim != 3:
            raise ValueError(f"frames must be (H, W) or (F, H, W), got shape {f.shape}")
        out = np.empty(f.shape + (3,), np.int64)
        for fr, o in zip(f, out):
            _demosaic_into(o, check_frame(fr), self.pattern, self.algo)
        return out

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        _, h, w = c.shape
        return np.stack([output_clocks(fr, w, h, self.algo).reshape(h, w) for fr in c])

    def check_timing(self, in_clocks):
        check_vblank(np.asarray(in_clocks), np.asarray(in_clocks).shape[-1], self.algo)


__all__ = ["ALGOS", "LATENCY", "algo_index", "radius", "window_size", "lag", "min_vblank",
           "demosaic", "output_clocks", "check_vblank", "pattern_index", "Demosaic"]
