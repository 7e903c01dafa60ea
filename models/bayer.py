"""Bayer colour-filter-array conventions shared by the renderer, the models and the RTL.

A pattern is named by its top-left 2x2 cell read row-major (``RGGB``, ``GRBG``, ``GBRG``,
``BGGR``).  The RTL parameter ``PATTERN`` is the pattern's index in :data:`PATTERNS`, which is
``2 * red_row + red_col``: the row and column parity of the red sample.

Channel indices are 0 = R, 1 = G, 2 = B everywhere (numpy arrays are (H, W, 3)).
"""
from __future__ import annotations

import numpy as np

PATTERNS = ("RGGB", "GRBG", "GBRG", "BGGR")
DATA_BITS = 12
MAX_VALUE = (1 << DATA_BITS) - 1


def name_index(value: str | int, names: tuple[str, ...], what: str) -> int:
    """Index of ``value`` in ``names`` (case-insensitive), or ``value`` itself if it is a valid
    index; ValueError naming ``what`` otherwise."""
    if isinstance(value, (int, np.integer)):
        if 0 <= int(value) < len(names):
            return int(value)
        raise ValueError(f"{what} index must be 0..{len(names) - 1}, got {value}")
    key = str(value).upper()
    upper = [n.upper() for n in names]
    if key not in upper:
        raise ValueError(f"unknown {what} {value!r}; expected one of {', '.join(names)}")
    return upper.index(key)


def pattern_index(pattern: str | int) -> int:
    """Index of a pattern (the RTL ``PATTERN`` parameter); accepts a name or an index."""
    return name_index(pattern, PATTERNS, "Bayer pattern")


def red_phase(pattern: str | int) -> tuple[int, int]:
    """(row parity, column parity) of the red sample."""
    p = pattern_index(pattern)
    return p >> 1, p & 1


def cfa_channels(height: int, width: int, pattern: str | int) -> np.ndarray:
    """(H, W) uint8 array: which channel (0 R, 1 G, 2 B) each sensor site samples."""
    ry, rx = red_phase(pattern)
    yy = (np.arange(height)[:, None] & 1)
    xx = (np.arange(width)[None, :] & 1)
    is_r = (yy == ry) & (xx == rx)
    is_b = (yy != ry) & (xx != rx)
    ch = np.ones((height, width), np.uint8)
    ch[is_r] = 0
    ch[is_b] = 2
    return ch


def mosaic(rgb: np.ndarray, pattern: str | int) -> np.ndarray:
    """Sample an (H, W, 3) image through the colour filter array: (H, W) array, same dtype."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"mosaic expects an (H, W, 3) image, got shape {rgb.shape}")
    ch = cfa_channels(rgb.shape[0], rgb.shape[1], pattern)
    return np.take_along_axis(rgb, ch[:, :, None].astype(np.intp), axis=2)[:, :, 0]


def check_frame(raw: np.ndarray, *, min_size: int = 4) -> np.ndarray:
    """Validate a raw Bayer frame (2-D, integer, 0..4095, even sizes >= ``min_size``).

    Returns the frame as uint16; raises ValueError with a message that names the problem.
    """
    raw = np.asarray(raw)
    if raw.ndim != 2:
        raise ValueError(f"a Bayer frame is a 2-D array, got {raw.ndim}-D shape {raw.shape}")
    if not np.issubdtype(raw.dtype, np.integer):
        raise ValueError(f"a Bayer frame holds integers, got dtype {raw.dtype}")
    h, w = raw.shape
    if h < min_size or w < min_size:
        raise ValueError(f"frame {w}x{h} is smaller than the minimum {min_size}x{min_size}")
    if h % 2 or w % 2:
        raise ValueError(f"frame {w}x{h} has an odd size; width and height must be even "
                         "(a Bayer cell is 2x2)")
    if raw.size and (raw.min() < 0 or raw.max() > MAX_VALUE):
        raise ValueError(f"Bayer samples must be 0..{MAX_VALUE} (12-bit), got range "
                         f"{int(raw.min())}..{int(raw.max())}")
    return raw.astype(np.uint16)
