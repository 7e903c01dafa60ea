"""Formation speed controller (algorithms §10, Yu 2011 7.3): rtl/formation_speed.v ==
models/formation_speed.py on every level and clock on both simulators; the model against
hand-worked threshold cases and against the float projection on the true heading.

Float-reference tolerance (stated): the integer error is 8 dot / h8 - ac, where h8 is the
shift-add hypotenuse of (800, 8 m) (within -2.9 % .. +0.7 % of 8 |u|) and u is SBALA's
clamped slope direction (m in 5..2000 and rounding: within 0.6 degrees of the heading
except near the axes, where the clamp leaves up to 2.9 degrees). So the levels agree
whenever the float error is farther from every threshold than 3 % of the projection plus
5 % of |B->A'| (the direction's share) plus 1.
"""
from __future__ import annotations

import math
import random

import pytest

from models import formation_speed as FS
from models.formation_speed import SpeedIn, level, level_float
from models.sbala import leader_inputs
from tb.formation_speed.bench import run_formation_speed
from tb.runner import SimulationFailed


def along_x(e, ac=400):
    """Leader heading +x (m = 5, h8 = 800 exactly): B at the origin, A' at x = ac + e, so the
    integer error is e + e_y where the y term is 5 * 0 = 0."""
    return SpeedIn(ac + e, 0, 0, 0, 5, 0, 0, ac)


@pytest.mark.parametrize("e,want", [(0, 2), (50, 2), (51, 3), (150, 3), (151, 4), (900, 4),
                                    (-50, 2), (-51, 1), (-150, 1), (-151, 0), (-900, 0)])
def test_thresholds_by_hand(e, want):
    assert level(along_x(e)) == want
    # the same along -x (nx = 1): A' at x = -(ac + e)
    v = along_x(e)
    assert level(SpeedIn(-v.ax, 0, 0, 0, 5, 1, 0, v.ac)) == want


def test_hand_worked_diagonal():
    # heading 45 deg: m = 100, u = (100, 100), h8 = hyp(800, 800) = 800 - 100 + 400 = 1100
    # B at (0, 0), A' at (300, 300): dot = 60000, 8 dot / h8 = 436.36..; ac = 400 -> e = 36.4
    v = SpeedIn(300, 300, 0, 0, 100, 0, 0, 400)
    assert abs(FS.error_x100(v) - (480000 / 1100 - 400)) < 1e-9
    assert level(v) == 2
    assert level(SpeedIn(300, 300, 0, 0, 100, 0, 0, 300)) == 3      # e = 136.4
    assert level(SpeedIn(300, 300, 0, 0, 100, 0, 0, 250)) == 4      # e = 186.4
    assert level(SpeedIn(300, 300, 0, 0, 100, 1, 1, 0)) == 0        # A' behind: e = -436


def random_vectors(rng, n):
    out = []
    for _ in range(n):
        th = rng.uniform(0, 360)
        m, nx, ny = leader_inputs(th)
        bx, by = rng.randrange(-3000, 3000), rng.randrange(-3000, 3000)
        ac = rng.randrange(0, 1200)
        d = ac + rng.choice([rng.uniform(-300, 300), rng.uniform(-60, 60) + rng.choice([-150, -50, 50, 150])])
        side = rng.uniform(-300, 300)
        t = math.radians(th)
        ax = int(round(bx + d * math.cos(t) - side * math.sin(t)))
        ay = int(round(by + d * math.sin(t) + side * math.cos(t)))
        out.append((SpeedIn(ax, ay, bx, by, m, nx, ny, ac).check(), th))
    return out


def extreme_vectors():
    M = (1 << 17) - 1
    out = []
    for m in (0, 5, 2000, 2047):
        for nx in (0, 1):
            for ny in (0, 1):
                out += [SpeedIn(M, M, -M - 1, -M - 1, m, nx, ny, 16383),
                        SpeedIn(-M - 1, -M - 1, M, M, m, nx, ny, 0),
                        SpeedIn(M, -M - 1, -M - 1, M, m, nx, ny, 150),
                        SpeedIn(0, 0, 0, 0, m, nx, ny, 0)]
    return out


def test_model_against_float_projection():
    rng = random.Random(7)
    checked = 0
    for v, th in random_vectors(rng, 4000):
        lf, ef = level_float(v.ax, v.ay, v.bx, v.by, th, v.ac)
        proj = ef + v.ac
        r = math.hypot(v.ax - v.bx, v.ay - v.by)
        tol = 0.03 * abs(proj) + 0.05 * r + 1
        if min(abs(ef - k) for k in (-150, -50, 50, 150)) > tol:
            assert level(v) == lf, (v, th, ef, FS.error_x100(v))
            checked += 1
    assert checked > 1000, checked


def test_extremes_do_not_overflow_the_model_widths():
    for v in extreme_vectors():
        v.check()
        dot8 = 8 * ((v.ax - v.bx) * (-100 if v.nx else 100) + (v.ay - v.by) * (-v.m if v.ny else v.m))
        assert abs(dot8) < 2 ** (FS.COORD_W + FS.SLOPE_W + 6)


def test_rtl_random_and_extremes(sim, tmp_path):
    seed = 20261218
    print(f"seed {seed}")
    rng = random.Random(seed)
    vecs = [v for v, _ in random_vectors(rng, 300)] + extreme_vectors()
    vecs += [along_x(e) for e in (0, 50, 51, 150, 151, -50, -51, -150, -151)]
    run_formation_speed(sim, vecs, tmp_path, "random", seed=seed)


def test_rtl_back_to_back(sim, tmp_path):
    rng = random.Random(3)
    run_formation_speed(sim, [v for v, _ in random_vectors(rng, 100)], tmp_path, "b2b",
                        idle="none")


def test_a_wrong_level_is_reported(sim, tmp_path):
    vecs = [along_x(e) for e in (0, 60, 200, -60, -200)]
    with pytest.raises(SimulationFailed, match=r"formation_speed: 1 of 5 records differ in value; "
                       r"first: record 3 field level expected 0 got 1 .*inputs: vector 3 "):
        run_formation_speed(sim, vecs, tmp_path, "poison", env={"FS_POISON": "3"})
