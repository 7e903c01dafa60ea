"""Formation controller (SPEC 10, Yu 2011 ch. 7): the bit-exact, clock-exact golden model of
rtl/formation.v. docs/formation.md states every rule below with its source reading; the
**[choice]** marks there are ours (SPEC is silent).

Once per frame, when the tracker's records and both PPIR results are final, the controller
takes per robot (0 leader, 1 right follower, 2 left follower) the tracker's record (frame
``ok``, ``locked``, ``lost``, the box ``xmin..ymax``, ``w``, ``l``) and per follower the PPIR
result (``rv``, ``rh`` or none), and gives per robot the motion (stop / straight / left /
right), the speed level (index into models.robot.SPEEDS), the command to send
(models.rc5.COMMANDS index) and whether to send it now, and its phase.

Plane (PPIR label units x100, SBALA's): the leader is the origin, x to the image's right, y to
the image's top (the camera's forward; models/camera.py), so the plane is right-handed and
SBALA's left/right are the robot's.

* valid robot: ``ok and locked and not lost``.
* follower position B (f = 1, 2), with PPIR present: per axis, if the boxes are apart on it
  (gap > 0, as rtl/ppir_meas.v computes it) the magnitude is the PPIR ratio + 100 (edge to edge
  + one label = centre to centre, Y 5.22), else (boxes overlap) it is
  ``div(100 |sf - sl|, size_f + size_l, 14)`` with ``s = min + max`` (twice the box centre)
  and ``size`` the label width (x) or length (y); the sign from the box centres
  (x negative iff sx_f < sx_l, y negative iff sy_f > sy_l).
* heading (every robot): ``(nx, ny, m)`` SBALA's slope form; ``head0`` until the robot has
  moved; each valid frame, with ``dx = sx - rsx``, ``dy = sy - rsy`` (half pixels, from the
  reference point) scaled to labels by ``X = dx l``, ``Y = -dy w`` (both x ``2 w l``): if
  ``100 hyp(X, Y) >= head_min * 2 w l`` the heading becomes ``sbala.slope_of(X, Y)`` and the
  reference the current centre. The first valid frame only sets the reference.
* shape offsets (lateral ``lat`` right-positive, longitudinal ``lon`` ahead-positive; S =
  spacing, AC = look-ahead): :data:`SHAPES`. Follower f pursues, with SBALA (extended, R0),
  the point A of the leader point ``L' = (lon + (AC in maintenance)) u`` (u the leader's
  direction, offsets rounded as SBALA's D: ``(|o| 800 + h8m/2) / h8m`` and
  ``(|o| 8M + h8m/2) / h8m``), nR = |lat|, side = lat < 0. A' (maintenance) = that A.
* speed (maintenance): models.formation_speed.level(A', B, leader direction, AC), shifted by
  the leader's level: ``clamp(lead_speed + level - 2, 0, 4)``.
* phases and re-planning: :meth:`Formation._final` (docking -> init -> ready -> maintain; start
  order leader, right, left; re-arm on T_reset frames in arc_1/straight, on facing D, on SBALA's
  stop).
* send: per robot at most one command every ``cmd_gap`` frames: the motion when it differs
  from the last motion sent, else the speed when it differs from the last speed sent; while
  disabled (``enable`` 0, register fc_start) nothing is sent and both are forgotten, so the
  first frame enabled sends the motion, the next allowed one the speed.

Timing (:func:`latency`): ``start_i`` sampled by edge t -> outputs and ``valid_o`` written by
edge ``t + latency()``; a monitor records them on clock ``t + latency() + 1``. A new start is
accepted when ``busy_o`` is low (``latency() + 1`` clocks after the previous one at the
earliest, :func:`min_period`).
"""
from __future__ import annotations

from dataclasses import dataclass, asdict, fields

from models import sbala as S
from models import formation_speed as FS
from models import regmap as RM

__all__ = ["Settings", "REGISTERS", "Formation", "SHAPES", "SHAPE_NAMES", "PHASES", "MOTIONS", "latency",
           "output_clock", "min_period", "follower_offsets", "DIV_BPC"]

PH_DOCKING, PH_INIT, PH_READY, PH_MAINTAIN = 0, 1, 2, 3
PHASES = ("docking", "init", "ready", "maintain")
MOTIONS = ("stop", "straight", "left", "right")          # = models.rc5 command indices 0..3
SPEED_CMD0 = 4                                            # models.rc5: speed_5 is command 4
SHAPE_NAMES = ("line", "column", "wedge", "square", "diamond")
READY_DIST = 100                                          # "within one label" (Y 7.4)
# SBALA's heading-to-BD alignment tolerance in the formation (rtl/formation.v TOL_STEPS, passed
# to both sbala instances; SBALA's own default is 1): a heading measured every head_min = half a
# label turns by 14 degrees between measurements on an R0 = 12 cm arc, so a +-1-step (5-degree)
# window is stepped over and the robot circles; 3 steps (15 degrees) catch it (docs/formation.md).
TOL_STEPS = 3
DIV_BPC = 7                                               # quotient bits per clock, own dividers
TIMER_MAX = 1023
GO_MAX = 511
MISS_MAX = 255

# (lat, lon) of followers 1 (right) and 2 (left), as (k_S, k_AC) pairs: value = k_S*S + k_AC*AC
SHAPES = {
    0: (((1, 0), (0, 0)), ((-1, 0), (0, 0))),            # line: beside the leader
    1: (((0, 0), (-1, 0)), ((0, 0), (-2, 0))),           # column: behind, one and two spacings
    2: (((1, 0), (0, -1)), ((-1, 0), (0, -1))),          # wedge: line pulled back by one AC
    3: (((1, 0), (0, 0)), ((0, 0), (-1, 0))),            # square: 3 corners (leader front-left)
    4: (((1, 0), (-1, 0)), ((0, 0), (-2, 0))),           # diamond: front, right, rear vertices
}


# Settings field -> register of models/regmap.py (the defaults live there); head0 is one
# register {ny, nx, m}.
REGISTERS = {"enable": "fc_start", "shape": "fc_formation", "spacing": "fc_spacing",
             "ac": "fc_ac", "r0": "fc_r0", "t_reset": "fc_t_reset",
             "lead_speed": "fc_lead_speed", "head_min": "fc_head_min", "head0": "fc_head0",
             "start_gap": "fc_start_gap", "cmd_gap": "fc_cmd_gap", "lost_max": "fc_lost_max"}
_D = {k: RM.BY_NAME[r].default for k, r in REGISTERS.items()}


@dataclass
class Settings:
    """The controller's settings: the registers fc_* of models/regmap.py (:data:`REGISTERS`,
    defaults from its table), the ports of rtl/formation.v (widths :attr:`WIDTHS`)."""
    enable: int = _D["enable"]          # 0 -> everything stops, phases back to docking
    shape: int = _D["shape"]            # 0 line, 1 column, 2 wedge, 3 square, 4 diamond
    spacing: int = _D["spacing"]        # label x100 (4 labels = 24 cm)
    ac: int = _D["ac"]                  # look-ahead AC (8 labels, Y 6.5 minimum look-ahead)
    r0: int = _D["r0"]                  # first turning radius (12 cm = 2 labels)
    t_reset: int = _D["t_reset"]        # frames (0.5 s at 34 frames/s: Y's T_reaction bound)
    lead_speed: int = _D["lead_speed"]  # level 0..4 (10 cm/s)
    head_min: int = _D["head_min"]      # label x100 moved before a heading is re-measured
    head0_m: int = _D["head0"] & 0x7FF          # } heading before a robot has moved
    head0_nx: int = (_D["head0"] >> 11) & 1     # } (up the image)
    head0_ny: int = (_D["head0"] >> 12) & 1     # }
    start_gap: int = _D["start_gap"]    # frames between the starts of leader, right, left
    cmd_gap: int = _D["cmd_gap"]        # frames between two commands to one robot
    lost_max: int = _D["lost_max"]      # frames without a position before a robot stops

    WIDTHS = dict(enable=1, shape=3, spacing=14, ac=14, r0=14, t_reset=10, lead_speed=3,
                  head_min=8, head0_m=11, head0_nx=1, head0_ny=1, start_gap=8, cmd_gap=4,
                  lost_max=8)

    def check(self) -> "Settings":
        for f in fields(self):
            v = getattr(self, f.name)
            w = self.WIDTHS[f.name]
            if not isinstance(v, int) or not 0 <= v < (1 << w):
                raise ValueError(f"formation setting {f.name} = {v!r}: must be an integer in "
                                 f"0..{(1 << w) - 1}")
        if self.shape > 4:
            raise ValueError(f"formation setting shape = {self.shape}: must be 0..4 "
                             f"({', '.join(SHAPE_NAMES)})")
        if self.lead_speed > 4:
            raise ValueError(f"formation setting lead_speed = {self.lead_speed}: must be 0..4")
        return self

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_registers(cls, regs: dict) -> "Settings":
        """From register values {name: value} (models.regmap names; missing ones default)."""
        d = {}
        for k, r in REGISTERS.items():
            v = int(regs.get(r, RM.BY_NAME[r].default))
            if k == "head0":
                d.update(head0_m=v & 0x7FF, head0_nx=(v >> 11) & 1, head0_ny=(v >> 12) & 1)
            else:
                d[k] = v
        return cls(**d).check()

    def registers(self) -> dict:
        """{register name: value} of these settings."""
        out = {r: getattr(self, k) for k, r in REGISTERS.items() if k != "head0"}
        out["fc_head0"] = self.head0_m | (self.head0_nx << 11) | (self.head0_ny << 12)
        return out


# --------------------------------------------------------------------------- timing
def _sbala_done() -> int:
    """Edges from the SBALA triggers (slope_ok, frame and arm on one edge = 0) to the edge that
    writes its frame outputs (frame_done_o), from the clocked SBALA model."""
    m = S.SbalaClocked(S.Params())
    inp = dict(slope_ok=1, frame=1, arm=1, x0=0, y0=0, m=2000, nx=0, ny=0, side=0, nr=400,
               x2=0, y2=-400, h_m=2000, h_nx=0, h_ny=0, extended=1, r0=200)
    for e in range(200):
        if "frame" in m.edge(inp if e == 0 else {}):
            return e
    raise AssertionError("SBALA did not finish")


def _iters(quot_w: int) -> int:
    return -(-quot_w // DIV_BPC)


# the stage schedule of rtl/formation.v, edges after the edge that samples start_i (= 0)
K_DIV1 = 1                                   # heading and position divisions start
K_MEAS = K_DIV1 + max(_iters(11), _iters(14)) + 1    # headings, B registered
K_DIV2 = K_MEAS + 1                          # L' divisions start
K_LP = K_DIV2 + _iters(16) + 1               # L' registered
K_SB = K_LP + 1                              # SBALA triggers (slope_ok, frame, arm)
K_SBD = K_SB + _sbala_done()                 # SBALA frame outputs written
K_SPD = K_SBD + 1                            # formation_speed start
K_OUT = K_SPD + FS.LATENCY + 1               # outputs registered, valid_o


def latency() -> int:
    """Edges from the edge sampling start_i to the edge writing the outputs (valid_o)."""
    return K_OUT


def output_clock(start_edge: int) -> int:
    """The clock a monitor records the outputs of a start sampled by ``start_edge``."""
    return start_edge + K_OUT + 1


def min_period() -> int:
    """Clocks between two accepted starts at the least (busy_o low again)."""
    return K_OUT + 1


# --------------------------------------------------------------------------- arithmetic
def follower_offsets(shape: int, spacing: int, ac: int) -> list[tuple[int, int]]:
    """[(lat, lon)] of followers 1 and 2 (label x100; lat > 0 right, lon > 0 ahead)."""
    out = []
    for (ls, la), (os_, oa) in SHAPES[shape]:
        out.append((ls * spacing + la * ac, os_ * spacing + oa * ac))
    return out


def along(off: int, m: int, nx: int, ny: int) -> tuple[int, int]:
    """``off`` (signed) along the direction (nx, ny, m), rounded as SBALA's point D."""
    M = S.clamp_slope(m)
    h8m = S.hyp(800, 8 * M)
    a = abs(off)
    ox, _ = S.div(a * 800 + (h8m >> 1), h8m, 16)
    oy, _ = S.div(a * 8 * M + (h8m >> 1), h8m, 16)
    neg = off < 0
    return (S.sat(-ox if (nx ^ neg) else ox), S.sat(-oy if (ny ^ neg) else oy))


def robot_valid(rec: dict, ok: bool) -> bool:
    return bool(ok) and bool(rec["locked"]) and not bool(rec["lost"])


def gaps(fo: dict, le: dict) -> tuple[int, int]:
    """(d', s') as rtl/ppir_meas.v computes them (rows, columns between the boxes)."""
    d = max(0, fo["ymin"] - le["ymax"] - 1, le["ymin"] - fo["ymax"] - 1)
    s = max(0, fo["xmin"] - le["xmax"] - 1, le["xmin"] - fo["xmax"] - 1)
    return d, s


def position(fo: dict, le: dict, rv: int, rh: int) -> tuple[int, int]:
    """Follower centre B relative to the leader (label x100, y up the image)."""
    d, s = gaps(fo, le)
    sxf, sxl = fo["xmin"] + fo["xmax"], le["xmin"] + le["xmax"]
    syf, syl = fo["ymin"] + fo["ymax"], le["ymin"] + le["ymax"]
    if s > 0:
        ax = rh + 100
    else:
        ax, _ = S.div(100 * abs(sxf - sxl), fo["w"] + le["w"], 14)
    if d > 0:
        ay = rv + 100
    else:
        ay, _ = S.div(100 * abs(syf - syl), fo["l"] + le["l"], 14)
    return (-ax if sxf < sxl else ax), (-ay if syf > syl else ay)


def _ratios(p) -> tuple[int, int]:
    """(rv, rh) of a PPIR result: a dict with rv/rh (or models.ppir.ppir_int's Rv/Rh), an
    object with rv/rh attributes, or a sequence (rv, rh, ...)."""
    if isinstance(p, dict):
        if "rv" in p:
            return int(p["rv"]), int(p["rh"])
        return int(p["Rv"]), int(p["Rh"])
    if hasattr(p, "rv"):
        return int(p.rv), int(p.rh)
    return int(p[0]), int(p[1])


# --------------------------------------------------------------------------- the controller
@dataclass
class _Robot:
    ref_ok: int = 0
    h_ok: int = 0             # a heading was measured (else head0 is used)
    rsx: int = 0
    rsy: int = 0
    hm: int = 2000
    hnx: int = 0
    hny: int = 0
    phase: int = PH_DOCKING
    motion: int = 0
    speed: int = 2
    miss: int = 0
    sent_ok: int = 0          # bit 0 a motion was sent, bit 1 a speed
    sent_motion: int = 0
    sent_speed: int = 0
    hold: int = 0


@dataclass
class _Follower:
    fsm: S.Fsm = None
    timer: int = 0
    arm_next: int = 1
    bx: int = 0
    by: int = 0
    ax: int = 0
    ay: int = 0
    level: int = 2
    h_ab: int = 0


class Formation:
    """``Formation(settings)``; :meth:`frame` once per frame -> one dict per robot.

    ``settings``: a :class:`Settings` or a dict of its fields (missing ones default). The
    settings may be changed between frames (``self.settings``), as the registers are.
    ``tol_steps``: the RTL's TOL_STEPS parameter (:data:`TOL_STEPS`)."""

    def __init__(self, settings: Settings | dict | None = None, tol_steps: int = TOL_STEPS):
        self.settings = self._settings(settings)
        self.tol_steps = int(tol_steps)
        self.reset()

    @staticmethod
    def _settings(s) -> Settings:
        if s is None:
            return Settings().check()
        if isinstance(s, Settings):
            return s.check()
        known = {f.name for f in fields(Settings)}
        extra = sorted(set(s) - known)
        if extra:
            raise ValueError(f"unknown formation setting(s): {', '.join(extra)}")
        return Settings(**s).check()

    def reset(self) -> None:
        st = self.settings
        self.rob = [_Robot() for _ in range(3)]
        self.fol = [_Follower(fsm=S.Fsm(S.Params(TOL_STEPS=self.tol_steps))) for _ in range(2)]
        self.going = 0
        self.go_cnt = 0
        self.frames = 0

    # ------------------------------------------------------------------ one frame
    def frame(self, result, ppir) -> list[dict]:
        """``result``: models.tracker.FrameResult (or any object with ``ok`` and ``robots``,
        three dicts with locked, lost, xmin, xmax, ymin, ymax, w, l); ``ppir``: two entries
        (follower 1, follower 2), each None (PPIR did not run) or its (rv, rh): a dict with rv,
        rh (or Rv, Rh as models.ppir.ppir_int gives), an object with rv, rh, or a tuple.
        Returns [leader, right, left] dicts (see :meth:`_outputs`)."""
        st = self.settings.check()
        ok = bool(result.ok)
        recs = list(result.robots)
        if len(recs) != 3:
            raise ValueError(f"robots: 3 records needed, got {len(recs)}")
        pp = list(ppir) if ppir is not None else [None, None]
        if len(pp) != 2:
            raise ValueError(f"ppir: 2 entries needed (followers 1, 2), got {len(pp)}")
        valid = [robot_valid(r, ok) for r in recs]
        # --- stage 1: headings and positions
        self._headings(recs, valid, st)
        bok = [False, False]
        for f in range(2):
            p = pp[f]
            if p is None or not (valid[0] and valid[f + 1]):
                continue
            rv, rh = _ratios(p)
            fo = self.fol[f]
            fo.bx, fo.by = position(recs[f + 1], recs[0], int(rv), int(rh))
            bok[f] = True
        # --- stage 2: L', SBALA, speed
        lnx, lny, lm = self.heading(0)
        offs = follower_offsets(st.shape, st.spacing, st.ac)
        ran = [False, False]
        armed = [False, False]
        facing = [False, False]
        for f in range(2):
            fo, rb = self.fol[f], self.rob[f + 1]
            if not (st.enable and rb.phase in (PH_INIT, PH_MAINTAIN) and bok[f]):
                continue
            lat, lon = offs[f]
            o = lon + (st.ac if rb.phase == PH_MAINTAIN else 0)
            lx, ly = along(o, lm, lnx, lny)
            a = S.point_a(lx, ly, lm, lnx, lny, int(lat < 0), abs(lat))
            hnx, hny, hm = self.heading(f + 1)
            fr = S.frame(a, fo.bx, fo.by, hnx, hny, hm, 1, st.r0)
            al = S.aligned_for(fr, hnx, hny, hm, fo.fsm.p.TOL_STEPS)
            if fo.arm_next:
                fo.fsm.arm()
                armed[f] = True
            s0, c0 = fo.fsm.state, fo.fsm.cmd
            fo.fsm.update(fr, al)
            facing[f] = (s0 == S.ST_ARC1 and c0 in (S.CMD_LEFT, S.CMD_RIGHT)
                         and fo.fsm.state == S.ST_STRAIGHT)
            fo.ax, fo.ay, fo.h_ab = a["x1"], a["y1"], fr["h_ab"]
            fo.level = FS.level(FS.SpeedIn(a["x1"], a["y1"], fo.bx, fo.by, a["M"], lnx, lny,
                                           st.ac))
            ran[f] = True
        out = self._final(st, valid, bok, ran, armed, facing)
        self.frames += 1
        return out

    def _headings(self, recs, valid, st: Settings) -> None:
        for r, rec, v in zip(self.rob, recs, valid):
            if not v:
                continue
            sx, sy = rec["xmin"] + rec["xmax"], rec["ymin"] + rec["ymax"]
            if not r.ref_ok:
                r.ref_ok, r.rsx, r.rsy = 1, sx, sy
                continue
            w, l = rec["w"], rec["l"]
            X, Y = (sx - r.rsx) * l, -(sy - r.rsy) * w
            if 100 * S.hyp(X, Y) >= st.head_min * 2 * w * l:
                r.hnx, r.hny, r.hm = S.slope_of(X, Y)
                r.h_ok, r.rsx, r.rsy = 1, sx, sy

    def heading(self, i: int) -> tuple[int, int, int]:
        """(nx, ny, m) of robot i: measured, or head0 before it has moved."""
        r, st = self.rob[i], self.settings
        return (r.hnx, r.hny, r.hm) if r.h_ok else (st.head0_nx, st.head0_ny, st.head0_m)

    def _final(self, st, valid, bok, ran, armed, facing) -> list[dict]:
        R = self.rob
        F = self.fol
        meas = [valid[0], bok[0], bok[1]]
        for r, m in zip(R, meas):
            r.miss = 0 if m else min(r.miss + 1, MISS_MAX)
        stale = [r.miss > st.lost_max for r in R]
        old = [r.phase for r in R]
        # SBALA bookkeeping (frames it ran)
        for f in range(2):
            if ran[f]:
                fo = F[f]
                fo.timer = 1 if armed[f] else min(fo.timer + 1, TIMER_MAX)
                if armed[f]:
                    fo.arm_next = 0
        new = list(old)
        if not st.enable:
            new = [PH_DOCKING] * 3
            self.going, self.go_cnt = 0, 0
        else:
            all_valid = valid[0] and valid[1] and valid[2]
            if new[0] == PH_DOCKING and all_valid:
                new[0] = PH_READY
            if new[1] == PH_DOCKING and all_valid:
                new[1] = PH_INIT
            for f in range(2):
                if new[f + 1] == PH_INIT and ran[f] and F[f].h_ab < READY_DIST:
                    new[f + 1] = PH_READY
                if f == 0 and new[2] == PH_DOCKING and new[1] == PH_READY:
                    new[2] = PH_INIT
            go_now = (not self.going) and new[0] == PH_READY and new[1] == PH_READY \
                and new[2] == PH_READY
            if go_now:
                self.going, self.go_cnt = 1, 0
            elif self.going:
                self.go_cnt = min(self.go_cnt + 1, GO_MAX)
            if self.going:
                if new[0] == PH_READY:
                    new[0] = PH_MAINTAIN
                if new[1] == PH_READY and self.go_cnt >= st.start_gap:
                    new[1] = PH_MAINTAIN
                if new[2] == PH_READY and self.go_cnt >= 2 * st.start_gap:
                    new[2] = PH_MAINTAIN
        # motions and speeds
        for i, r in enumerate(R):
            ph, entered = new[i], new[i] != old[i]
            if ph in (PH_DOCKING, PH_READY):
                mo, sp = S.CMD_STOP, st.lead_speed
            elif stale[i]:
                mo, sp = S.CMD_STOP, r.speed
            elif i == 0:
                mo, sp = S.CMD_STRAIGHT, st.lead_speed
            elif ran[i - 1]:
                fo = F[i - 1]
                mo = fo.fsm.cmd
                if ph == PH_MAINTAIN:
                    if mo == S.CMD_STOP:
                        mo = S.CMD_STRAIGHT
                    sp = max(0, min(4, st.lead_speed + fo.level - 2))
                else:
                    sp = st.lead_speed
            elif entered and ph == PH_MAINTAIN:
                mo, sp = S.CMD_STRAIGHT, st.lead_speed
            elif entered:
                mo, sp = S.CMD_STOP, st.lead_speed
            else:
                mo, sp = r.motion, r.speed
            r.motion, r.speed = mo, sp
        # re-planning for the next frame
        for f in range(2):
            fo, ph = F[f], new[f + 1]
            if ph != old[f + 1]:
                fo.arm_next = 1
            elif ran[f] and ph in (PH_INIT, PH_MAINTAIN):
                s = fo.fsm.state
                if facing[f] or s == S.ST_STOP or (
                        fo.timer >= st.t_reset and s in (S.ST_ARC1, S.ST_STRAIGHT)):
                    fo.arm_next = 1
        for i, r in enumerate(R):
            r.phase = new[i]
        # commands
        out = []
        for i, r in enumerate(R):
            if r.hold:
                r.hold -= 1
            send, cmd = False, r.motion
            if not st.enable:               # disabled: nothing sent; all sent afresh on enable
                r.sent_ok = 0
            elif r.hold == 0:
                if not (r.sent_ok & 1) or r.sent_motion != r.motion:
                    send, cmd = True, r.motion
                    r.sent_motion, r.sent_ok = r.motion, r.sent_ok | 1
                elif not (r.sent_ok & 2) or r.sent_speed != r.speed:
                    send, cmd = True, SPEED_CMD0 + r.speed
                    r.sent_speed, r.sent_ok = r.speed, r.sent_ok | 2
            if send:
                r.hold = st.cmd_gap
            d = dict(motion=MOTIONS[r.motion], motion_code=r.motion, speed=r.speed,
                     send=send, cmd=cmd, phase=PHASES[r.phase], phase_code=r.phase,
                     heading=self.heading(i), stale=int(stale[i]))
            if i:
                fo = F[i - 1]
                d.update(ran=int(ran[i - 1]), arm=int(armed[i - 1]),
                         sbala_state=fo.fsm.state, b=(fo.bx, fo.by), b_ok=int(bok[i - 1]),
                         a=(fo.ax, fo.ay), level=fo.level, h_ab=fo.h_ab, timer=fo.timer)
            out.append(d)
        return out
