"""Golden model of rtl/stream_window.v: the window of every centre and the clock it is taken.

Values: ``neighbourhood(frame, rows, cols, border, value)`` is the (H, W, rows, cols) array of
the window around each centre, border-resolved, exactly what ``w_data`` holds (element (i, j)
is the pixel at row offset ``i - (rows-1)//2`` and column offset ``j - (cols-1)//2``). The
borders are computed here from an index map per axis (no ``np.pad``; tests/test_window_model.py
checks them against ``np.pad``):

* ``reflect``  (BORDER 0) mirror about the edge pixel: index -v below 0, 2(N-1) - v above
  N-1 (numpy ``pad(mode="reflect")``); needs N > radius on each axis, as the RTL does.
* ``constant`` (BORDER 1) ``value`` outside the frame (numpy ``mode="constant"``).
* ``replicate``(BORDER 2) the edge pixel, index clipped to 0..N-1 (numpy ``mode="edge"``).

Timing (see the RTL header): with t(n) the clock input sample n of a frame was taken on
(N = width * height samples), centre k completes at the window advance ``k + D``,
``D = lag(width, rows, cols) = RY * width + RX``; that advance is on clock ``t(k + D)`` or, in
the flush after the frame, ``t(N-1) + (k + D - N + 1)``. The consuming core's register takes
the window of centre k on the clock after the advance: ``window_clocks`` returns that clock.
A core with one output register (demosaic) puts its result on the stream one clock later.
"""
from __future__ import annotations

import numpy as np

from models.bayer import name_index

BORDERS = ("reflect", "constant", "replicate")


def border_index(border: str | int) -> int:
    """Index of a border mode (the RTL ``BORDER`` parameter); accepts a name or an index."""
    return name_index(border, BORDERS, "window border mode")


def _check_shape(rows: int, cols: int) -> tuple[int, int]:
    for name, v in (("rows", rows), ("cols", cols)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1 or v % 2 != 1:
            raise ValueError(f"window {name} must be an odd integer >= 1, got {v!r}")
    return (int(rows) - 1) // 2, (int(cols) - 1) // 2


def radii(rows: int, cols: int) -> tuple[int, int]:
    """(RY, RX): the window radius in rows and in columns."""
    return _check_shape(rows, cols)


def lag(width: int, rows: int, cols: int) -> int:
    """D: how many samples (window advances) the centre trails the newest input sample."""
    ry, rx = radii(rows, cols)
    return ry * int(width) + rx


def min_vblank(width: int, rows: int, cols: int) -> int:
    """Clocks from a frame's last sample to the next frame's first that the flush needs."""
    return lag(width, rows, cols) + 1


def _index_map(n: int, r: int, mode: int) -> tuple[np.ndarray, np.ndarray]:
    """Source index along one axis for positions -r .. n-1+r, and a mask of the positions
    inside the frame (used by the constant mode)."""
    v = np.arange(-r, n + r)
    inside = (v >= 0) & (v < n)
    if mode == 0:
        if n <= r:
            raise ValueError(f"reflect border needs a frame larger than the window radius "
                             f"({n} <= {r})")
        idx = np.where(v < 0, -v, np.where(v > n - 1, 2 * (n - 1) - v, v))
    else:
        idx = np.clip(v, 0, n - 1)
    return idx, inside


def padded(frame: np.ndarray, rows: int, cols: int, border: str | int = "reflect",
           value: int = 0, dtype=np.int64) -> np.ndarray:
    """The frame grown by the window radius on every side, border-resolved (int64, or
    ``dtype``).

    The frame is copied into the middle; the border columns, then the border rows (corners
    included) are copied from the positions the per-axis index maps name, or set to
    ``value`` outside the frame in the constant mode."""
    f = np.asarray(frame)
    if f.ndim != 2 or f.shape[0] < 1 or f.shape[1] < 1:
        raise ValueError(f"expected a non-empty (H, W) frame, got shape {f.shape}")
    if not np.issubdtype(f.dtype, np.integer):
        raise ValueError(f"expected integer samples, got {f.dtype}")
    ry, rx = radii(rows, cols)
    mode = border_index(border)
    h, w = f.shape
    yi, _ = _index_map(h, ry, mode)
    xi, _ = _index_map(w, rx, mode)
    out = np.empty((h + 2 * ry, w + 2 * rx), dtype)
    out[ry:ry + h, rx:rx + w] = f
    for j in [*range(rx), *range(rx + w, w + 2 * rx)]:       # border columns
        out[ry:ry + h, j] = value if mode == 1 else out[ry:ry + h, rx + xi[j]]
    for i in [*range(ry), *range(ry + h, h + 2 * ry)]:       # border rows, corners with them
        if mode == 1:
            out[i] = value
        else:
            out[i] = out[ry + yi[i]]
    return out


def neighbourhood(frame: np.ndarray, rows: int, cols: int, border: str | int = "reflect",
                  value: int = 0) -> np.ndarray:
    """(H, W, rows, cols) int64: the window of every centre, as ``w_data`` holds it.

    A read-only strided view of :func:`padded` (no copy per centre).
    """
    pad = padded(frame, rows, cols, border, value)
    return np.lib.stride_tricks.sliding_window_view(pad, (int(rows), int(cols)))


def window_clocks(in_clocks: np.ndarray, width: int, height: int, rows: int,
                  cols: int) -> np.ndarray:
    """(H*W,) int64: the clock on which the consuming register takes the window of each
    centre (raster order), from the N = width * height clocks the inputs were taken on."""
    t = np.asarray(in_clocks, np.int64).reshape(-1)
    n = int(width) * int(height)
    if t.size != n:
        raise ValueError(f"expected {n} input clocks, got {t.size}")
    d = lag(width, rows, cols)
    # centre k's advance: the clock of input k + D while there is one (k < N - D), then the
    # flush, one clock after another from t(N - 1) + 1
    m = max(n - d, 0)
    adv = np.empty(n, np.int64)
    np.add(t[d:d + m], 1, out=adv[:m])
    adv[m:] = np.arange(m + d - n + 1, d + 1, dtype=np.int64) + (t[-1] + 1)
    return adv


def check_vblank(in_clock_frames: np.ndarray, width: int, rows: int, cols: int,
                 what: str = "window") -> None:
    """Raise ValueError if a frame starts before the previous one has flushed (the RTL
    would set err_o). ``in_clock_frames`` is (F, ...) with each frame's input clocks."""
    t = np.asarray(in_clock_frames, np.int64)
    if t.ndim < 2 or t.shape[0] < 2:
        return
    flat = t.reshape(t.shape[0], -1)
    gap = flat[1:, 0] - flat[:-1, -1]
    need = min_vblank(width, rows, cols)
    if (gap < need).any():
        raise ValueError(f"vertical blanking of {int(gap.min())} clocks is shorter than the "
                         f"{need} the {what} needs to flush")


__all__ = ["BORDERS", "border_index", "radii", "lag", "min_vblank", "padded", "neighbourhood",
           "window_clocks", "check_vblank"]
