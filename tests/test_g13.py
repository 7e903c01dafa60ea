"""The drive of Ghorbel 2013 in simulation (models/g13.py, docs/algorithms.md 13.9): the fuzzy
controller's rules worked by hand, the differential-drive arc against geometry, determinism
from the seed, the no-slip drive reaching the target, and camera fixes beating odometry under
the stated slip. Models only (the camera is the golden model of the tracking chain, which
tests/test_loc_hough.py shows equal to the RTL); no simulator."""
from __future__ import annotations

import math

import pytest

from models import g13

CTL = g13.Fuzzy()


# ------------------------------------------------------------------ fuzzy rules, by hand
@pytest.mark.parametrize("d, e, v, w", [
    # far, straight on: rule (FA, ZE) alone -> cruise 40 mm/s, no turn
    (200.0, 0.0, 40.0, 0.0),
    # far, e = 15 deg: e is ZE 0.5 and PS 0.5 -> v = .5*40 + .5*20, w = .5*0 + .5*0.5
    (200.0, 15.0, 30.0, 0.25),
    # d = 65 mm: NE (100-65)/70 = 0.5, FA 0.5; e = 0 -> v = .5*20 + .5*40, w = 0
    (65.0, 0.0, 30.0, 0.0),
    # d = 15: ZE 0.5, NE 0.5; e = -60: NB 0.5, NS 0.5; four rules of strength 0.25:
    # v: (NE,NS) S = 10 only -> 2.5; w: NB -1.5 (NE,NB), NS -0.5 three times -> -0.75
    (15.0, -60.0, 2.5, -0.75),
    # target behind (e = 180, PB shoulder), far: turn on the spot to the left
    (200.0, 180.0, 0.0, 1.5),
    (200.0, -120.0, 0.0, -1.5),
    # on the target: nothing moves
    (0.0, 0.0, 0.0, 0.0),
    # on the target, e = 45 deg: ZE row only, PS 0.75 and PB 0.25 both map to PS 0.5 rad/s
    (0.0, 45.0, 0.0, 0.5),
])
def test_fuzzy_rule_cases(d, e, v, w):
    got = CTL(d, e)
    assert got == pytest.approx((v, w), abs=1e-12)


def test_memberships_partition_of_unity():
    for d in (0, 7, 30, 31, 64.5, 100, 350):
        md, _ = CTL.memberships(d, 0.0)
        assert sum(md.values()) == pytest.approx(1.0)
    for e in (-180, -90, -61, -30, -1, 0, 12, 30, 89, 90, 180):
        _, me = CTL.memberships(0.0, e)
        assert sum(me.values()) == pytest.approx(1.0)


def test_wrap_and_arc_geometry():
    assert g13.wrap_deg(190) == -170 and g13.wrap_deg(-180) == 180 and g13.wrap_deg(540) == 180
    # straight ahead at 30 deg
    x, y, th = g13.arc(1.0, 2.0, math.radians(30), 10.0, 10.0)
    assert (x, y, th) == pytest.approx((1 + 10 * math.cos(math.radians(30)),
                                        2 + 10 * math.sin(math.radians(30)), math.radians(30)))
    # pivot about the still left wheel (at (0, B/2)) by 90 deg: the centre goes to (B/2, B/2)
    b = g13.WHEEL_BASE_MM
    assert g13.arc(0.0, 0.0, 0.0, 0.0, b * math.pi / 2) == pytest.approx((b / 2, b / 2,
                                                                          math.pi / 2))
    # turning on the spot moves nothing
    assert g13.arc(5.0, 6.0, 0.0, -3.0, 3.0)[:2] == pytest.approx((5.0, 6.0))


# ------------------------------------------------------------------------------ the drive
def test_deterministic_from_seed():
    a, b, c = g13.drive(3), g13.drive(3), g13.drive(4)
    assert a.truth == b.truth and a.est == b.est
    assert a.truth != c.truth


@pytest.mark.parametrize("th0", [0.0, math.pi / 2, math.pi, -2.0])
def test_no_slip_reaches_target(th0):
    """Without slip the odometry is exact to the encoder tick; the controller stops within
    its stop radius plus half a millimetre (stated tolerance), well before the time limit."""
    r = g13.drive(0, g13.NO_SLIP, th0=th0)
    assert r.arrived and r.t[-1] < 30.0
    assert r.miss_mm() <= g13.STOP_MM + 0.5
    assert r.final_error_mm() < 0.5


def test_slip_makes_odometry_drift():
    """The stated slip (left 5 %, right 1 %, sigma 2 %): the odometry-only robot believes it
    arrived but really stops more than 20 mm off."""
    r = g13.drive(0)
    assert r.arrived and r.miss_mm() > 20.0 and r.final_error_mm() > 20.0


@pytest.fixture(scope="module")
def camera():
    return g13.Camera()


@pytest.mark.parametrize("seed", [0, 1])
def test_fused_beats_odometry(camera, seed):
    odo, fu = g13.drive(seed), g13.drive(seed, camera=camera)
    assert fu.arrived and len(fu.fixes) >= 5 and fu.missed == 0
    # the fixes against the truth recorded beside them: the camera's stated tolerance
    for _, fx, fy, tx, ty in fu.fixes:
        assert math.hypot(fx - tx, fy - ty) <= 6.0
    assert fu.miss_mm() < odo.miss_mm() / 4
    assert fu.final_error_mm() < odo.final_error_mm() / 4
    assert fu.miss_mm() <= 6.0
