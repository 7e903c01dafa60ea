"""Golden model of rtl/noise_filter.v: the three-row vertical noise filter of the colour marks.

Yu 2011, eq. 4.5 (docs/algorithms.md, "Noise filter"): a mark survives only if the same
column is marked in three consecutive rows. Centre-aligned, bitwise per colour, rows outside
the frame unmarked:

    out(y, x) = M(y-1, x) & M(y, x) & M(y+1, x)

which is the source's causal M(i) & M(i-1) & M(i-2) one row earlier (its row i = our row i-1).

Mark support ("rule A", ``support``: the colours it applies to; none by default): a filtered
mark of such a colour survives only if its left or right neighbour survived too,
``out(y, x) = v(y, x) & (v(y, x-1) | v(y, x+1))`` with v the three-row AND above and columns
outside the frame unmarked (rtl/noise_filter.v SUPPORT).

Timing: the stream window's (3 x 1, lag D = width; with support 3 x 3, D = width + 1) plus the
output register: latency 2.
"""
from __future__ import annotations

import numpy as np

from models import window as win
from models.pipeline import Field, Stage, as_frames

ROWS, COLS = 3, 1
LATENCY = 2        # window register + output register


def noise_filter(mask: np.ndarray, support: int = 0) -> np.ndarray:
    """(H, W) integer marks (any number of bits, each filtered on its own) -> (H, W).
    ``support``: bit mask of the bits with the mark support rule (0: none)."""
    m = np.asarray(mask)
    if m.ndim != 2:
        raise ValueError(f"a mask frame is (H, W), got shape {m.shape}")
    nb = win.neighbourhood(m.astype(np.int64), ROWS, COLS, "constant", 0)[..., 0]
    v = nb[..., 0] & nb[..., 1] & nb[..., 2]
    if not support:
        return v
    left = np.zeros_like(v)
    right = np.zeros_like(v)
    left[:, 1:] = v[:, :-1]
    right[:, :-1] = v[:, 1:]
    return v & (~np.int64(support) | left | right)


def window_cols(support: int = 0) -> int:
    """The stream window's width: 3 with the mark support rule, else 1."""
    return 3 if support else COLS


def output_clocks(in_clocks: np.ndarray, width: int, height: int,
                  support: int = 0) -> np.ndarray:
    """Clock of each output (raster order) from the clocks the inputs were taken on."""
    return win.window_clocks(in_clocks, width, height, ROWS, window_cols(support)) \
        + (LATENCY - 1)


def min_vblank(width: int, support: int = 0) -> int:
    return win.min_vblank(width, ROWS, window_cols(support))


class NoiseFilter(Stage):
    """The noise filter as a pipeline stage: one mark bit per colour in, filtered marks out
    (first colour most significant, as the RTL's s_data / m_data); ``support``: the colours
    with the mark support rule (rtl/noise_filter.v SUPPORT)."""

    name = "noise_filter"

    def __init__(self, colours: tuple[str, ...] | list[str] = ("green", "blue"),
                 name: str = "noise_filter", support: tuple[str, ...] | list[str] = ()):
        self.name = name                          # two filters in one chain need two names
        self.colours = tuple(colours)
        if not self.colours:
            raise ValueError("the noise filter needs at least one colour")
        self.in_bits = len(self.colours)
        self.out_fields = tuple(Field(c, 1) for c in self.colours)
        self.support = tuple(support)
        for c in self.support:
            if c not in self.colours:
                raise ValueError(f"support: {c!r} is not one of the colours {self.colours}")
        # first colour most significant
        self.support_bits = sum(1 << (self.in_bits - 1 - self.colours.index(c))
                                for c in set(self.support))

    def args(self) -> dict:
        a = {"colours": list(self.colours), "name": self.name}
        if self.support:
            a["support"] = list(self.support)
        return a

    def hdl_params(self) -> dict:
        p = {"DATA_W": self.in_bits}
        if self.support_bits:                     # the plain filter keeps its builds
            p["SUPPORT"] = self.support_bits
        return p

    def values(self, frames):
        f = as_frames(frames)                    # the packed marks, s_data
        out = np.stack([noise_filter(fr, self.support_bits) for fr in f])
        shifts = np.arange(self.in_bits - 1, -1, -1)
        return (out[..., None] >> shifts) & 1     # one channel per colour

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        _, h, w = c.shape
        return np.stack([output_clocks(fr, w, h, self.support_bits).reshape(h, w) for fr in c])

    def check_timing(self, in_clocks):
        c = np.asarray(in_clocks)
        win.check_vblank(c, c.shape[-1], ROWS, window_cols(self.support_bits), "noise filter")
