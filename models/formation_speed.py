"""Five-level speed controller of the formation (docs/algorithms.md §10, Yu 2011 7.3): golden
model of rtl/formation_speed.v, bit-exact and clock-exact, and a float reference.

All lengths in PPIR label units x100 (a label is 100). The follower B pursues the virtual
destination A'; the leader's direction is SBALA's (``m`` slope magnitude x100, 5..2000, ``nx``
dx < 0, ``ny`` dy < 0; models/sbala.py). The error is the projection of B->A' onto the
leader's direction minus the look-ahead AC; positive = the follower lags::

    u   = (nx ? -100 : 100, ny ? -m : m)
    dot = (ax - bx) * u_x + (ay - by) * u_y
    h8  = hyp(800, 8 m)            (models.sbala.hyp: |u| with three fraction bits)
    e   = 8 dot / h8 - ac          (never divided: the levels compare 8 dot with (ac + k) h8)

    level 4 (15 cm/s)  e > 150            lagging by more than 1.5 labels
    level 3 (12 cm/s)  50 < e <= 150
    level 2 (10 cm/s)  -50 <= e <= 50     |error| <= 0.5 label: the leader's speed
    level 1 ( 7 cm/s)  -150 <= e < -50
    level 0 ( 5 cm/s)  e < -150           leading by more than 1.5 labels

The thresholds are the parameters ``NEAR_X100`` (50) and ``FAR_X100`` (150). The level is the
speed button: command index ``4 + level`` of models/rc5.py.

Timing: ``start_i`` sampled by edge t (which also registers stage 1) gives ``valid_o`` /
``level_o`` written by edge t + :data:`LATENCY` (1); a monitor records them on clock t + 2.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from models.sbala import hyp

__all__ = ["LATENCY", "NEAR_X100", "FAR_X100", "SpeedIn", "level", "level_float", "error_x100",
           "COORD_W", "SLOPE_W", "LEN_W"]

LATENCY = 1
NEAR_X100 = 50
FAR_X100 = 150
COORD_W = 18        # signed coordinates (models.sbala)
SLOPE_W = 11        # m, 5..2000
LEN_W = 14          # ac, unsigned


@dataclass(frozen=True)
class SpeedIn:
    ax: int
    ay: int
    bx: int
    by: int
    m: int
    nx: int
    ny: int
    ac: int

    def check(self) -> "SpeedIn":
        lo, hi = -(1 << (COORD_W - 1)), (1 << (COORD_W - 1)) - 1
        for k in ("ax", "ay", "bx", "by"):
            if not lo <= getattr(self, k) <= hi:
                raise ValueError(f"{k} = {getattr(self, k)} outside {lo}..{hi}")
        if not 0 <= self.m < (1 << SLOPE_W):
            raise ValueError(f"m = {self.m} outside 0..{(1 << SLOPE_W) - 1}")
        if self.nx not in (0, 1) or self.ny not in (0, 1):
            raise ValueError("nx, ny must be 0 or 1")
        if not 0 <= self.ac < (1 << LEN_W):
            raise ValueError(f"ac = {self.ac} outside 0..{(1 << LEN_W) - 1}")
        return self


def _dot_h8(v: SpeedIn) -> tuple[int, int]:
    ux = -100 if v.nx else 100
    uy = -v.m if v.ny else v.m
    return (v.ax - v.bx) * ux + (v.ay - v.by) * uy, hyp(800, 8 * v.m)


def level(v: SpeedIn, near: int = NEAR_X100, far: int = FAR_X100) -> int:
    """The RTL's level, 0..4 (exact integer comparisons)."""
    dot, h8 = _dot_h8(v)
    d8 = 8 * dot
    if d8 > (v.ac + far) * h8:
        return 4
    if d8 > (v.ac + near) * h8:
        return 3
    if d8 >= (v.ac - near) * h8:
        return 2
    if d8 >= (v.ac - far) * h8:
        return 1
    return 0


def error_x100(v: SpeedIn) -> float:
    """The error the integer level stands for: 8 dot / h8 - ac (exact rational)."""
    dot, h8 = _dot_h8(v)
    return 8 * dot / h8 - v.ac


def level_float(ax, ay, bx, by, heading_deg, ac, near=NEAR_X100, far=FAR_X100) -> tuple[int, float]:
    """Reference: the projection on the true unit heading, float. Returns (level, error)."""
    t = math.radians(heading_deg)
    e = (ax - bx) * math.cos(t) + (ay - by) * math.sin(t) - ac
    if e > far:
        return 4, e
    if e > near:
        return 3, e
    if e >= -near:
        return 2, e
    if e >= -far:
        return 1, e
    return 0, e
