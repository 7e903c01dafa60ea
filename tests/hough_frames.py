"""Edge frames for the Hough tests (tests/test_hough_circle.py)."""
from __future__ import annotations

import numpy as np

from models import hough_circle as hc


def ring_frames(w: int, h: int, r: int, seed: int) -> np.ndarray:
    """(h, w) 0/1 edges: a perimeter ring, a ring union one pixel apart (a tie), sparse
    noise."""
    rng = np.random.default_rng(seed)
    e = (rng.random((h, w)) < 0.04).astype(np.int64)
    pts = hc.perimeter(r)
    cy = h // 2
    for cx in (r + 1, w // 2):
        for dy, dx in pts:
            if 0 <= cy + dy < h and 0 <= cx + dx < w:
                e[cy + dy, cx + dx] = 1
    for dy, dx in pts:
        for cx in (w - r - 3, w - r - 2):
            if 0 <= cy + dy < h and 0 <= cx + dx < w:
                e[cy + dy, cx + dx] = 1
    return e
