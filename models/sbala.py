"""SBALA golden model: bit-exact integer model of rtl/sbala.v, plus a float reference.

docs/algorithms.md §9 (Yu 2011 ch. 6) and 10 (Yu 2011 7.1, extended model). Everything is in PPIR label units x100
(a 4-label distance is 400). A direction is a slope magnitude ``m`` (x100, clamped to
5..2000) plus two sign flags ``nx`` (dx < 0) and ``ny`` (dy < 0); the signed slope is negative
when ``nx != ny``.

Integer rules (identical in the RTL; see the header of rtl/sbala.v):

* ``hyp(a, b) = max(a, a - (a >> 3) + (b >> 1))`` with ``a = max``, ``b = min`` (Yu 2011 5.21/6.17).
* divisions truncate toward zero and saturate to +-(2**QUOT_W - 1) on overflow (and divide by zero);
  coordinates saturate to the signed COORD_W-bit range.
* point A (Yu 2011 6.10-6.12): ``M' = clamp(10000 // M)``, ``h8 = hyp(800, 8 M')`` (the root of
  ``100^2 + M'^2`` with three fraction bits), ``|dx| = (nR*800 + h8/2) // h8``,
  ``|dy| = (nR*8*M' + h8/2) // h8``; A to the right of the leader's direction (side = 0) or to
  its left (side = 1).
* point C (Yu 2011 6.13), 4 fraction bits on x3: ``x3f = (16*(s*100*(y2-y1) + M x1 + M' x2)) / (M+M')``,
  ``x3 = (x3f + 8) >> 4``, ``y3 = y1 + (s*M*(x3f - 16 x1)) / 1600``.
* point D: ``AD = hyp(AC) >> 2`` (basic, Yu 2011 6.14) or ``R0`` (extended, Yu 2011 7.1), from A towards C,
  with ``h8m = hyp(800, 8 M)``.
* point F (Yu 2011 6.15-6.16): the centre of the circle through E (= the follower now) and A that is
  tangent at A to the leader's line: ``F = A + n * |EA|^2 / (2 n.(E-A))``, ``n = (100, -s M')``.
* turn rules: Table 6.2 (first arc, heading -> BD) and Table 6.3 (second arc, BD -> AD) as
  literal rule tables; ``cross_turn`` is the cross-product "shorter turn" rule they implement.

Timing (edges counted from the edge that samples the trigger, = clock 0): point A registered at
edge ``A_LAT = 8``; a frame trigger starts the frame sequencer, which waits while A is being
computed and then finishes ``frame_latency()`` edges after its first step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, asdict

import numpy as np

COORD_W = 18
COORD_MAX = (1 << (COORD_W - 1)) - 1
COORD_MIN = -(1 << (COORD_W - 1))
SLOPE_MIN = 5
SLOPE_MAX = 2000
LEN_W = 14                      # nR, R0, lengths (unsigned)
# LUT: 100*tan(5k - 2.5 deg), k = 1..18: angle index = number of thresholds <= m (5-deg bins).
# The two end thresholds are moved onto the slope clamp: round(100 tan 2.5) = 4 and
# round(100 tan 87.5) = 2290 lie outside 5..2000, which left bins 0 and 18 unreachable, so a
# heading along an axis read as 5 deg off it and the two sides of an axis were 2 bins (10 deg)
# apart (a -7 deg mean heading bias in the pursuit study). m = 5 (|slope| <= 0.05) -> bin 0,
# m = 2000 (|slope| >= 20) -> bin 18.
LUT_THRESH = [6, 13, 22, 32, 41, 52, 64, 77, 92, 109, 130, 157, 192, 241, 317, 451, 760, 2000]

LEFT, RIGHT = 1, 0
CMD_STOP, CMD_STRAIGHT, CMD_LEFT, CMD_RIGHT = 0, 1, 2, 3
ST_STOP, ST_ARC1, ST_STRAIGHT, ST_ARC2 = 0, 1, 2, 3
STATE_NAMES = {ST_STOP: "stop", ST_ARC1: "arc_1", ST_STRAIGHT: "straight", ST_ARC2: "arc_2"}
CMD_NAMES = {CMD_STOP: "stop", CMD_STRAIGHT: "straight", CMD_LEFT: "left", CMD_RIGHT: "right"}

A_LAT = 8


# --------------------------------------------------------------------------- arithmetic
def sat(v: int, lo: int = COORD_MIN, hi: int = COORD_MAX) -> int:
    return lo if v < lo else hi if v > hi else v


def clamp_slope(m: int) -> int:
    return sat(m, SLOPE_MIN, SLOPE_MAX)


def hyp(x: int, y: int) -> int:
    """Shift-add root of x^2 + y^2 (Yu 2011 5.21), integer shifts."""
    a, b = max(abs(x), abs(y)), min(abs(x), abs(y))
    return max(a, a - (a >> 3) + (b >> 1))


def div(n: int, d: int, wq: int) -> tuple[int, bool]:
    """Signed n / unsigned d, truncated toward zero; saturates to +-(2**wq-1) (ovf)."""
    qmax = (1 << wq) - 1
    mag = abs(n)
    if d <= 0 or (mag >> wq) >= d:
        q, ovf = qmax, True
    else:
        q, ovf = mag // d, False
    return (-q if n < 0 else q), ovf


def lut_angle(m: int) -> int:
    """5-degree bin (0..18) of slope magnitude m (x100)."""
    return sum(1 for t in LUT_THRESH if t <= m)


def full_angle(nx: int, ny: int, m: int) -> int:
    """Direction in 5-degree steps 0..71 (counter-clockwise from +x)."""
    a = lut_angle(m)
    if not nx and not ny:
        return a
    if nx and not ny:
        return 36 - a
    if nx and ny:
        return 36 + a
    return (72 - a) % 72


def angle_diff(i: int, j: int) -> int:
    d = abs(i - j) % 72
    return min(d, 72 - d)


def slope_of(dx: int, dy: int) -> tuple[int, int, int]:
    """(nx, ny, m) of a vector, m = clamp(100|dy| / |dx|) (saturating division, QUOT_W = 11)."""
    q, ovf = div(100 * abs(dy), abs(dx), 11)
    m = SLOPE_MAX if ovf else clamp_slope(q)
    return int(dx < 0), int(dy < 0), m


def signed_slope(nx: int, ny: int, m: int) -> int:
    return -m if nx != ny else m


def dir_vector(nx: int, ny: int, m: int) -> tuple[int, int]:
    return (-100 if nx else 100), (-m if ny else m)


# --------------------------------------------------------------------------- turn rules
def cross_turn(h: tuple[int, int], t: tuple[int, int]) -> int | None:
    """Shorter turn from heading h towards bearing t: LEFT if h x t > 0, RIGHT if < 0."""
    c = h[0] * t[1] - h[1] * t[0]
    return None if c == 0 else (LEFT if c > 0 else RIGHT)


# Table 6.2 (first arc): key (sign m_BD >= 0, sign m_B >= 0, m_BD - m_B > 0)
#   -> turns for (D above B & robot up, D above & down, D below & up, D below & down)
L, R = LEFT, RIGHT
TABLE_6_2 = {
    (1, 1, 1): (L, R, R, L),
    (1, 1, 0): (R, L, L, R),
    (0, 0, 1): (L, R, R, L),
    (0, 0, 0): (R, L, L, R),     # "<= 0"
    (0, 1, 1): (L, R, R, L),     # m_BD < 0, m_B > 0: any difference
    (0, 1, 0): (L, R, R, L),
    (1, 0, 1): (R, L, L, R),     # m_BD > 0, m_B < 0
    (1, 0, 0): (R, L, L, R),
}


def slope_positive(nx, ny):
    """The sign of a slope, from its quadrant flags (positive when dx and dy have the same
    sign), as the RTL takes it: so a slope of 0 in the (+, -) quadrant counts as negative
    (-0), not as signed_slope's 0 >= 0. Unreachable in SBALA (every slope is clamped to 5..2000
    first); it makes the tables one function of every 11-bit input (tests/test_units.py)."""
    return 1 - (np.asarray(nx) ^ np.asarray(ny))


def _signed(nx, ny, m):
    nx, ny, m = (np.asarray(v, np.int64) for v in (nx, ny, m))
    return np.where(nx != ny, -m, m)


def _out(v):
    return int(v) if np.ndim(v) == 0 else v


_T62 = np.array([[[TABLE_6_2[(a, b, c)] for c in (0, 1)] for b in (0, 1)] for a in (0, 1)])


def turn1(h_nx, h_ny, m_b, bd_nx, bd_ny, m_bd):
    """First-arc turn (Table 6.2) from the heading slope m_B and the BD slope (ints, or numpy
    arrays of them: the same rule element-wise)."""
    sb, sbd = _signed(h_nx, h_ny, m_b), _signed(bd_nx, bd_ny, m_bd)
    key = (slope_positive(bd_nx, bd_ny), slope_positive(h_nx, h_ny), (sbd - sb > 0).astype(int))
    col = 2 * np.asarray(bd_ny) + np.asarray(h_ny)
    return _out(_T62[key[0], key[1], key[2], col])


# Table 6.3 (second arc): key (AD quadrant x<0, AD quadrant y<0, sign m_BD >= 0,
#   m_BD - m_AD > 0) -> turn for (D above B, D below B); the robot heads along BD.
TABLE_6_3 = {
    (0, 0, 1, 1): (R, L), (0, 0, 1, 0): (L, R), (0, 0, 0, 1): (L, R), (0, 0, 0, 0): (R, L),
    (1, 0, 1, 1): (L, R), (1, 0, 1, 0): (R, L), (1, 0, 0, 1): (R, L), (1, 0, 0, 0): (L, R),
    (1, 1, 1, 1): (L, R), (1, 1, 1, 0): (R, L), (1, 1, 0, 1): (R, L), (1, 1, 0, 0): (L, R),
    (0, 1, 1, 1): (R, L), (0, 1, 1, 0): (L, R), (0, 1, 0, 1): (L, R), (0, 1, 0, 0): (R, L),
}


_T63 = np.array([[[[TABLE_6_3[(a, b, c, d)] for d in (0, 1)] for c in (0, 1)] for b in (0, 1)]
                 for a in (0, 1)])


def turn2(bd_nx, bd_ny, m_bd, ad_nx, ad_ny, m_ad):
    """Second-arc turn (Table 6.3) from the BD slope towards the AD (leader) direction (ints,
    or numpy arrays of them)."""
    sbd, sad = _signed(bd_nx, bd_ny, m_bd), _signed(ad_nx, ad_ny, m_ad)
    key = (np.asarray(ad_nx), np.asarray(ad_ny), slope_positive(bd_nx, bd_ny),
           (sbd - sad > 0).astype(int))
    return _out(_T63[key[0], key[1], key[2], key[3], np.asarray(bd_ny)])


# --------------------------------------------------------------------------- parameters
@dataclass
class Params:
    FDIV_BPC: int = 5        # quotient bits per clock of the frame dividers (QUOT_W = 20)
    TOL_STEPS: int = 1       # heading vs BD alignment tolerance, in 5-degree LUT steps
    TOL_LEN: int = 25        # ||BD| - |AD|| tolerance for arc_2 (x100 label)
    STOP_DIST: int = 100     # stop when |AB| below this (one label)

    def as_hdl(self) -> dict:
        return asdict(self)


def frame_schedule(p: Params) -> dict:
    """Edges (relative to the first frame step, = 1) at which the frame sequencer acts."""
    it = -(-20 // p.FDIV_BPC)
    s = {"K_CAP": 1, "K_DC": 2, "K_DF": 3}
    s["K_X3F"] = s["K_DC"] + it + 1
    s["K_X3"] = s["K_X3F"] + 1
    s["K_DY3"] = s["K_X3"] + 1
    s["K_F"] = s["K_DF"] + it + 1
    s["K_Y3"] = s["K_DY3"] + it + 1
    s["K_NR3"] = s["K_Y3"] + 1
    s["K_DD"] = s["K_NR3"] + 1
    s["K_D"] = s["K_DD"] + it + 1
    s["K_BD"] = s["K_D"] + 1
    s["K_DBD"] = s["K_BD"] + 1
    s["K_MBD"] = s["K_DBD"] + it + 1
    s["K_TURN"] = s["K_MBD"] + 1
    s["K_DONE"] = s["K_TURN"] + 1
    return s


def frame_latency(p: Params) -> int:
    return frame_schedule(p)["K_DONE"]


# --------------------------------------------------------------------------- datapath
def point_a(x0: int, y0: int, m: int, nx: int, ny: int, side: int, nr: int) -> dict:
    """Point A (Yu 2011 6.10-6.12) and the slope constants the frame part uses."""
    M = clamp_slope(m)
    q, _ = div(10000, M, 12)
    Mp = clamp_slope(q)
    h8p = hyp(800, 8 * Mp)
    h8m = hyp(800, 8 * M)
    ox = (nr * 800 + (h8p >> 1)) // h8p
    oy = (nr * 8 * Mp + (h8p >> 1)) // h8p
    ax_neg = ny ^ side
    ay_neg = (1 - nx) ^ side
    x1 = sat(x0 - ox if ax_neg else x0 + ox)
    y1 = sat(y0 - oy if ay_neg else y0 + oy)
    return dict(x1=x1, y1=y1, M=M, Mp=Mp, h8p=h8p, h8m=h8m, nx=nx, ny=ny, ox=ox, oy=oy)


def sat_s(v: int, w: int) -> int:
    return sat(v, -(1 << (w - 1)), (1 << (w - 1)) - 1)


def frame(a: dict, x2: int, y2: int, h_nx: int, h_ny: int, h_m: int, extended: int,
          r0: int) -> dict:
    """Per-frame points C, D, F, BD slope, lengths and turn rules from A and B."""
    M, Mp, nx, ny, x1, y1 = a["M"], a["Mp"], a["nx"], a["ny"], a["x1"], a["y1"]
    s = -1 if nx != ny else 1
    # C
    nx3 = s * 100 * (y2 - y1) + M * x1 + Mp * x2
    x3f, _ = div(16 * nx3, M + Mp, 20)
    x3 = sat((x3f + 8) >> 4)
    dy3, _ = div(s * M * (x3f - 16 * x1), 1600, 20)
    y3 = sat(y1 + dy3)
    # F (E = B now)
    ex, ey = sat_s(x2 - x1, 17), sat_s(y2 - y1, 17)
    qe = ex * ex + ey * ey
    dot = 100 * ex - s * Mp * ey
    fx, ovx = div(50 * qe, abs(dot), 20)
    fy, ovy = div(Mp * qe, 2 * abs(dot), 20)
    sd = -1 if dot < 0 else 1
    x6 = sat(x1 + sd * fx)
    y6 = sat(y1 - s * sd * fy)
    f_inf = int(ovx or ovy)
    h_ab = hyp(ex, ey)
    # D
    h_ac = hyp(x3 - x1, y3 - y1)
    nr3 = r0 if extended else (h_ac >> 2)
    nr3 = min(nr3, (1 << LEN_W) - 1)
    dneg_x, dneg_y = int(x3 < x1), int(y3 < y1)
    h8m = a["h8m"]
    ox4 = (nr3 * 800 + (h8m >> 1)) // h8m
    oy4 = (nr3 * 8 * M + (h8m >> 1)) // h8m
    x4 = sat(x1 - ox4 if dneg_x else x1 + ox4)
    y4 = sat(y1 - oy4 if dneg_y else y1 + oy4)
    # BD
    bdx, bdy = x4 - x2, y4 - y2
    bd_nx, bd_ny, m_bd = slope_of(bdx, bdy)
    h_bd = hyp(bdx, bdy)
    hm = clamp_slope(h_m)
    t1 = turn1(h_nx, h_ny, hm, bd_nx, bd_ny, m_bd)
    t2 = turn2(bd_nx, bd_ny, m_bd, nx, ny, M)
    t_ad = turn1(h_nx, h_ny, hm, nx, ny, M)       # Table 6.2 again: heading -> AD
    aligned = int(angle_diff(full_angle(h_nx, h_ny, hm), full_angle(bd_nx, bd_ny, m_bd)) <= 1)
    return dict(x3=x3, y3=y3, x4=x4, y4=y4, x6=x6, y6=y6, f_inf=f_inf, nr3=nr3, h_ac=h_ac,
                h_ab=h_ab, h_bd=h_bd,
                bd_nx=bd_nx, bd_ny=bd_ny, m_bd=m_bd, ad_nx=nx, ad_ny=ny, m_ad=M, turn1=t1, turn2=t2, turn_ad=t_ad, aligned_raw=aligned)


def aligned_for(fr: dict, h_nx: int, h_ny: int, h_m: int, tol: int) -> int:
    """Heading within tol LUT steps of BD (bit 0) and of the leader direction AD (bit 1)."""
    ah = full_angle(h_nx, h_ny, clamp_slope(h_m))
    a1 = angle_diff(ah, full_angle(fr["bd_nx"], fr["bd_ny"], fr["m_bd"])) <= tol
    a2 = angle_diff(ah, full_angle(fr["ad_nx"], fr["ad_ny"], fr["m_ad"])) <= tol
    return int(a1) | (int(a2) << 1)


# --------------------------------------------------------------------------- FSM
@dataclass
class Fsm:
    """Manoeuvre state machine arc_1 -> straight -> arc_2 -> stop (re-arm by arm)."""
    p: Params = field(default_factory=Params)
    state: int = ST_STOP
    cmd: int = CMD_STOP
    t2_latched: int = RIGHT
    ab_min: int = (1 << 18) - 1

    def arm(self) -> None:
        self.state = ST_ARC1
        self.ab_min = (1 << 18) - 1

    def update(self, fr: dict, aligned: int) -> None:
        """aligned: bit 0 heading ~ BD, bit 1 heading ~ AD (the leader's direction)."""
        p = self.p
        if self.state == ST_ARC1:
            if aligned & 1:
                self.state, self.cmd = ST_STRAIGHT, CMD_STRAIGHT
            else:
                self.cmd = CMD_LEFT if fr["turn1"] == LEFT else CMD_RIGHT
        elif self.state == ST_STRAIGHT:
            if fr["h_bd"] <= fr["nr3"] + p.TOL_LEN:
                self.state, self.t2_latched = ST_ARC2, fr["turn2"]
                self.cmd = CMD_LEFT if fr["turn2"] == LEFT else CMD_RIGHT
                self.ab_min = fr["h_ab"]
            else:
                self.cmd = CMD_STRAIGHT
        elif self.state == ST_ARC2:
            if fr["h_ab"] < p.STOP_DIST or fr["h_ab"] > self.ab_min:
                self.state, self.cmd = ST_STOP, CMD_STOP
            else:
                self.ab_min = fr["h_ab"]
                if aligned & 2:     # the R0 arc has brought the heading onto AD: run it out
                    self.cmd = CMD_STRAIGHT
                else:               # (re-)turn towards AD from the measured heading
                    self.cmd = CMD_LEFT if fr["turn_ad"] == LEFT else CMD_RIGHT
        else:
            self.cmd = CMD_STOP


# --------------------------------------------------------------------------- clocked model
class SbalaClocked:
    """Clock-by-clock model of rtl/sbala.v's control (values from point_a/frame).

    ``edge(inp)`` advances one rising edge with the inputs sampled there and returns the list of
    events ("a", "frame") whose outputs were registered at that edge.
    """

    def __init__(self, p: Params | None = None):
        self.p = p or Params()
        self.sch = frame_schedule(self.p)
        self.a_cnt = 0
        self.f_cnt = 0
        self.a = point_a(0, 0, SLOPE_MIN, 0, 0, 0, 0)
        self.a_pending = None
        self.a_out = dict(x1=0, y1=0, Mp=0)
        self.fin = None
        self.fsm = Fsm(self.p)
        self.out = None

    def edge(self, inp: dict) -> list[str]:
        ev = []
        # A sequencer
        a_busy = self.a_cnt != 0
        if self.a_cnt == A_LAT:
            self.a = self.a_pending
            self.a_out = dict(x1=self.a["x1"], y1=self.a["y1"], Mp=self.a["Mp"])
            ev.append("a")
        # frame sequencer (acts on the value of f_cnt before this edge)
        if self.f_cnt == 1:
            if not (a_busy or inp.get("slope_ok", 0)):
                self.fa = self.a
                self.f_cnt = 2
        elif self.f_cnt == self.sch["K_DONE"]:
            fr = frame(self.fa, self.fin["x2"], self.fin["y2"], self.fin["h_nx"], self.fin["h_ny"],
                       self.fin["h_m"], self.fin["extended"], self.fin["r0"])
            aligned = aligned_for(fr, self.fin["h_nx"], self.fin["h_ny"], self.fin["h_m"],
                                  self.p.TOL_STEPS)
            if not inp.get("arm", 0):
                self.fsm.update(fr, aligned)
            self.out = dict(fr, aligned=aligned, aligned_bd=aligned & 1, state=self.fsm.state, cmd=self.fsm.cmd)
            self.f_cnt = 0
            ev.append("frame")
        elif self.f_cnt:
            self.f_cnt += 1
        if inp.get("frame", 0) and self.f_cnt == 0 and "frame" not in ev:
            self.fin = dict(x2=inp["x2"], y2=inp["y2"], h_nx=inp["h_nx"], h_ny=inp["h_ny"],
                            h_m=inp["h_m"], extended=inp["extended"], r0=inp["r0"])
            self.f_cnt = 1
        if inp.get("arm", 0):
            self.fsm.arm()
        # advance A counter
        if self.a_cnt == A_LAT:
            self.a_cnt = 0
        elif self.a_cnt:
            self.a_cnt += 1
        elif inp.get("slope_ok", 0):
            self.a_pending = point_a(inp["x0"], inp["y0"], inp["m"], inp["nx"], inp["ny"],
                                     inp["side"], inp["nr"])
            self.a_cnt = 1
        return ev


# --------------------------------------------------------------------------- references
def exact_point_a(x0: float, y0: float, theta_deg: float, side: int, nr: float) -> tuple:
    """Exact A for a leader heading theta (deg): nr to the right (side 0) or left."""
    t = math.radians(theta_deg)
    dx, dy = math.cos(t), math.sin(t)
    px, py = (dy, -dx) if side == RIGHT else (-dy, dx)
    return x0 + nr * px, y0 + nr * py


def exact_points(x0, y0, theta_deg, side, nr, x2, y2, extended, r0) -> dict:
    """Float reference for A, C (true perpendicular foot), D and F."""
    x1, y1 = exact_point_a(x0, y0, theta_deg, side, nr)
    t = math.radians(theta_deg)
    ux, uy = math.cos(t), math.sin(t)
    proj = (x2 - x1) * ux + (y2 - y1) * uy
    x3, y3 = x1 + proj * ux, y1 + proj * uy
    ac = abs(proj)
    ad = r0 if extended else ac / 4
    sgn = 1 if proj >= 0 else -1
    x4, y4 = x1 + sgn * ad * ux, y1 + sgn * ad * uy
    nxv, nyv = -uy, ux
    ex, ey = x2 - x1, y2 - y1
    d = ex * nxv + ey * nyv
    k = (ex * ex + ey * ey) / (2 * d) if d else math.inf
    return dict(x1=x1, y1=y1, x3=x3, y3=y3, x4=x4, y4=y4, x6=x1 + k * nxv, y6=y1 + k * nyv)


def leader_inputs(theta_deg: float) -> tuple[int, int, int]:
    """(m, nx, ny) for a leader heading theta (deg), slope x100 clamped as hardware sees it."""
    t = math.radians(theta_deg)
    dx, dy = math.cos(t), math.sin(t)
    dxi, dyi = int(round(dx * 10000)), int(round(dy * 10000))
    nx, ny, m = slope_of(dxi, dyi)
    return m, nx, ny


def compute(geom: dict, p: Params | None = None) -> dict:
    """One-shot evaluation (CLI): leader (x0, y0, m, nx, ny, side, nr), follower (x2, y2,
    h_m, h_nx, h_ny), extended, r0 -> points A, C, D, F and the first turn."""
    a = point_a(geom["x0"], geom["y0"], geom["m"], geom["nx"], geom["ny"], geom["side"],
                geom["nr"])
    fr = frame(a, geom["x2"], geom["y2"], geom["h_nx"], geom["h_ny"], geom["h_m"],
               geom.get("extended", 0), geom.get("r0", 200))
    return dict(A=(a["x1"], a["y1"]), C=(fr["x3"], fr["y3"]), D=(fr["x4"], fr["y4"]),
                F=(fr["x6"], fr["y6"]), f_inf=fr["f_inf"], m_perp=a["Mp"], m_bd=fr["m_bd"],
                first_turn="left" if fr["turn1"] == LEFT else "right",
                second_turn="left" if fr["turn2"] == LEFT else "right")
