"""The drive of Ghorbel 2013 in simulation (docs/algorithms.md section 13.9): a Khepera II-like
differential robot goes from (0, 0) to (250, 250) mm under a fuzzy go-to-target controller,
with wheel-encoder odometry that drifts (wheel slip) and, in the fused run, camera fixes from
the localization pipeline (models/loc_scene.py renders the robot at its true position,
models/localize.py finds it) at re-timing points.

Ghorbel 2013 says only "with encoders to ensure relative positioning using the kinematic
model, a fuzzy controller is used to reach a target" and "a combination of these two methods
... by using retiming points in order to correct the encoders measurements by the visual
system measures"; it gives no membership functions, no rule table, no slip model and no
re-timing rule. Everything below that is not Khepera II data is therefore **[choice]**, ours,
stated in docs/algorithms.md 13.9:

* **Robot.** Wheel base ``WHEEL_BASE_MM`` = 53 mm, encoder ``MM_PER_TICK`` = 0.08 mm (Khepera
  II: 12 pulses per mm of wheel travel), cruise 40 mm/s (Ghorbel 2013: "40 mm/s as robot
  speed"), control period ``DT_S`` = 0.1 s. Wheel speed commands are not quantized.
* **Fuzzy controller** (zero-order Sugeno, :class:`Fuzzy`): inputs distance to the target
  ``d`` (mm) and heading error ``e`` (degrees, target bearing minus heading, wrapped to
  (-180, 180], positive = target to the left); triangular sets forming a partition of unity
  (ZE/NE/FA on d, NB/NS/ZE/PS/PB on e); rule strength the product of the two memberships;
  outputs the forward speed ``v`` and turn rate ``w`` as the strength-weighted mean of the
  rules' singletons (``RULES_V``, ``RULES_W``); wheels ``v -+ w * B / 2``.
* **Slip** (:class:`Slip`): a wheel's ground travel is its rotation times ``1 - s``, with
  ``s = bias + N(0, sigma)`` drawn every control period per wheel from the seeded generator,
  clipped to [0, 0.5]. The encoders count the rotation; the difference of the two wheels'
  slips turns the true heading away from the odometry's.
* **Odometry**: the ticks' travel per period, integrated by the exact arc of a differential
  drive (:func:`arc`), the same formula the truth is integrated by.
* **Re-timing points** (fused run): every ``FIX_EVERY_MM`` of odometry path, and whenever the
  controller believes it has arrived. At a fix the position estimate is replaced by the
  camera's; the heading is turned by the angle between the camera's chord since the previous
  fix and the odometry's chord over the same interval (when both are at least
  ``CHORD_MIN_MM`` long). A fix on arrival that shows the robot off target sets it going again
  (at most ``MAX_ARRIVALS`` arrivals); one within ``ARRIVE_FIX_MM`` (the camera's accuracy,
  docs/loc_accuracy.md) ends the drive. The camera's 30 ms latency is ignored: the fix is of the
  pose at the moment it is taken.
* **Stop**: the estimate within ``STOP_MM`` of the target, or ``T_MAX_S`` of simulated time.

Deterministic: one ``numpy.random.default_rng(seed)`` stream drives the slip; the camera
frame's sensor noise is seeded from (seed, fix number).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

WHEEL_BASE_MM = 53.0
MM_PER_TICK = 0.08
DT_S = 0.1
STOP_MM = 2.0
T_MAX_S = 60.0
FIX_EVERY_MM = 50.0
CHORD_MIN_MM = 20.0
MAX_ARRIVALS = 4
ARRIVE_FIX_MM = 5.0          # an arrival fix this close to the target ends the drive
TARGET_MM = (250.0, 250.0)
# the drive's (0, 0) in the work area of models/loc_scene.Layout (landmark 1 is the world's
# origin; a robot on it would cover the landmark)
START_WORLD_MM = (300.0, 200.0)


def tri(x: float, a: float, b: float, c: float) -> float:
    """Triangle membership: 0 at a, 1 at b, 0 at c; a == b (c == b) is a left (right) shoulder:
    1 for every x <= b (x >= b)."""
    if x <= b:
        if a == b:
            return 1.0
        return max(0.0, (x - a) / (b - a))
    if c == b:
        return 1.0
    return max(0.0, (c - x) / (c - b))


# ----------------------------------------------------------------------- fuzzy sets and rules
# distance to the target, mm: ZE (zero), NE (near), FA (far)
D_SETS = {"ZE": (0.0, 0.0, 30.0), "NE": (0.0, 30.0, 100.0), "FA": (30.0, 100.0, 100.0)}
# heading error, degrees: negative big/small, zero, positive small/big
E_SETS = {"NB": (-90.0, -90.0, -30.0), "NS": (-90.0, -30.0, 0.0), "ZE": (-30.0, 0.0, 30.0),
          "PS": (0.0, 30.0, 90.0), "PB": (30.0, 90.0, 90.0)}
V_OUT = {"Z": 0.0, "S": 10.0, "M": 20.0, "C": 40.0}       # forward speed singletons, mm/s
W_OUT = {"NB": -1.5, "NS": -0.5, "Z": 0.0, "PS": 0.5, "PB": 1.5}   # turn rate, rad/s
#            heading error:  NB    NS    ZE    PS    PB
RULES_V = {"FA": ("Z", "M", "C", "M", "Z"),
           "NE": ("Z", "S", "M", "S", "Z"),
           "ZE": ("Z", "Z", "Z", "Z", "Z")}
RULES_W = {"FA": ("NB", "NS", "Z", "PS", "PB"),
           "NE": ("NB", "NS", "Z", "PS", "PB"),
           "ZE": ("NS", "NS", "Z", "PS", "PS")}
E_ORDER = ("NB", "NS", "ZE", "PS", "PB")


@dataclass(frozen=True)
class Fuzzy:
    """The go-to-target controller: (d mm, e deg) -> (v mm/s, w rad/s)."""

    def memberships(self, d: float, e_deg: float) -> tuple[dict, dict]:
        return ({k: tri(d, *s) for k, s in D_SETS.items()},
                {k: tri(e_deg, *s) for k, s in E_SETS.items()})

    def __call__(self, d: float, e_deg: float) -> tuple[float, float]:
        md, me = self.memberships(d, e_deg)
        num_v = num_w = den = 0.0
        for dk, row_v in RULES_V.items():
            for n, ek in enumerate(E_ORDER):
                s = md[dk] * me[ek]
                if s == 0.0:
                    continue
                num_v += s * V_OUT[row_v[n]]
                num_w += s * W_OUT[RULES_W[dk][n]]
                den += s
        return (num_v / den, num_w / den) if den else (0.0, 0.0)


def wrap_deg(a: float) -> float:
    """a in degrees to (-180, 180]."""
    a = math.fmod(a, 360.0)
    if a <= -180.0:
        a += 360.0
    elif a > 180.0:
        a -= 360.0
    return a


def arc(x: float, y: float, th: float, dl: float, dr: float, base: float = WHEEL_BASE_MM
        ) -> tuple[float, float, float]:
    """Pose after the left and right wheels travel dl, dr (mm) on an arc (exact)."""
    ds, dth = (dl + dr) / 2.0, (dr - dl) / base
    if abs(dth) < 1e-12:
        return x + ds * math.cos(th), y + ds * math.sin(th), th
    r = ds / dth
    return (x + r * (math.sin(th + dth) - math.sin(th)),
            y - r * (math.cos(th + dth) - math.cos(th)), th + dth)


@dataclass(frozen=True)
class Slip:
    """Per-wheel slip fraction s = bias + N(0, sigma) each period, clipped to [0, 0.5]."""

    bias_l: float = 0.05
    bias_r: float = 0.01
    sigma: float = 0.02

    def draw(self, rng: np.random.Generator) -> tuple[float, float]:
        n = rng.normal(0.0, 1.0, 2)           # always drawn: the stream does not depend on sigma
        return (float(np.clip(self.bias_l + self.sigma * n[0], 0.0, 0.5)),
                float(np.clip(self.bias_r + self.sigma * n[1], 0.0, 0.5)))


NO_SLIP = Slip(0.0, 0.0, 0.0)


class Camera:
    """Camera fixes from the model pipeline: render the robot at its true position
    (models/loc_scene.py), find it with models/localize.py on a 70x70 tracking window
    around the estimate (Ghorbel 2012's window), on the full frame if the window has no
    robot. Positions in the drive's frame (mm)."""

    def __init__(self, start_world_mm=START_WORLD_MM, window: int = 70):
        from models import localize as loc
        from models.loc_scene import Layout, Scene, render
        self.loc, self.Scene, self.render = loc, Scene, render
        self.lay = Layout()
        self.start = start_world_mm
        self.cfg = loc.Config.for_layout(self.lay)
        self.win = window
        self.wcfg = replace(self.cfg, width=window, height=window)
        self.ref = loc.reference(loc.model_peaks(loc.reference_chain(self.cfg),
                                                 render(Scene(robot_mm=None, seed=999))),
                                 self.cfg)
        self._full = loc.tracking_chain(self.cfg)
        self._wchain = loc.tracking_chain(self.wcfg)
        self.full_frames = 0

    def __call__(self, true_xy, est_xy, seed: int) -> tuple[float, float] | None:
        from models.loc_scene import window
        loc = self.loc
        world = (true_xy[0] + self.start[0], true_xy[1] + self.start[1])
        rgb = self.render(self.Scene(robot_mm=world, seed=seed))
        guess = self.lay.to_pixel(est_xy[0] + self.start[0], est_xy[1] + self.start[1])
        crop, off = window(rgb, guess, self.win)
        fix = loc.track(loc.model_peaks(self._wchain, crop), self.ref, self.wcfg, off)
        if fix is None:
            self.full_frames += 1
            fix = loc.track(loc.model_peaks(self._full, rgb), self.ref, self.cfg)
        if fix is None:
            return None
        return (fix["x_cm"] * 10.0 - self.start[0], fix["y_cm"] * 10.0 - self.start[1])


@dataclass
class Drive:
    """One run: truth, estimate (odometry or fused) per control period, and the fixes."""

    t: list = field(default_factory=list)
    truth: list = field(default_factory=list)          # (x, y, th)
    est: list = field(default_factory=list)            # (x, y, th)
    fixes: list = field(default_factory=list)          # (t, fix x, fix y, true x, true y)
    missed: int = 0
    arrived: bool = False

    def final_error_mm(self) -> float:
        """|estimate - truth| at the end."""
        (tx, ty, _), (ex, ey, _) = self.truth[-1], self.est[-1]
        return math.hypot(ex - tx, ey - ty)

    def miss_mm(self, target=TARGET_MM) -> float:
        """|truth - target| at the end: how far from the target the robot really stopped."""
        tx, ty, _ = self.truth[-1]
        return math.hypot(tx - target[0], ty - target[1])


def drive(seed: int = 0, slip: Slip = Slip(), camera: Camera | None = None,
          target=TARGET_MM, th0: float = 0.0, t_max: float = T_MAX_S,
          fix_every_mm: float = FIX_EVERY_MM) -> Drive:
    """Drive from (0, 0), heading th0 (rad), to ``target`` (mm). ``camera`` None: odometry
    only; otherwise fused at the re-timing points."""
    rng = np.random.default_rng(seed)
    ctl = Fuzzy()
    tru = [0.0, 0.0, th0]
    est = [0.0, 0.0, th0]
    rot = [0.0, 0.0]                      # wheel rotation (mm of rim travel), exact
    ticks = [0, 0]
    out = Drive()
    path_since_fix, last_fix, est_at_last_fix = 0.0, (0.0, 0.0), (0.0, 0.0)
    arrivals, nfix = 0, 0
    t = 0.0

    def record():
        out.t.append(t)
        out.truth.append(tuple(tru))
        out.est.append(tuple(est))

    def take_fix():
        nonlocal last_fix, est_at_last_fix, path_since_fix, nfix
        f = camera(tru[:2], est[:2], seed * 1000 + nfix)
        nfix += 1
        path_since_fix = 0.0
        if f is None:
            out.missed += 1
            return
        out.fixes.append((t, f[0], f[1], tru[0], tru[1]))
        cam_ch = (f[0] - last_fix[0], f[1] - last_fix[1])
        odo_ch = (est[0] - last_fix[0], est[1] - last_fix[1])
        if math.hypot(*cam_ch) >= CHORD_MIN_MM and math.hypot(*odo_ch) >= CHORD_MIN_MM:
            est[2] += math.atan2(cam_ch[1], cam_ch[0]) - math.atan2(odo_ch[1], odo_ch[0])
        est[0], est[1] = f
        last_fix = f

    record()
    while t < t_max - 1e-9:
        dx, dy = target[0] - est[0], target[1] - est[1]
        d = math.hypot(dx, dy)
        if d < STOP_MM:
            if camera is None or arrivals >= MAX_ARRIVALS:
                out.arrived = True
                break
            arrivals += 1
            take_fix()
            dx, dy = target[0] - est[0], target[1] - est[1]
            d = math.hypot(dx, dy)
            if d <= ARRIVE_FIX_MM:
                out.arrived = True
                break
        e = wrap_deg(math.degrees(math.atan2(dy, dx) - est[2]))
        v, w = ctl(d, e)
        vl, vr = v - w * WHEEL_BASE_MM / 2.0, v + w * WHEEL_BASE_MM / 2.0
        sl, sr = slip.draw(rng)
        # the wheels turn as commanded; the ground moves (1 - s) of it
        rl, rr = vl * DT_S, vr * DT_S
        tru[:] = arc(*tru, rl * (1.0 - sl), rr * (1.0 - sr))
        rot[0] += rl
        rot[1] += rr
        new = [int(round(rot[0] / MM_PER_TICK)), int(round(rot[1] / MM_PER_TICK))]
        el, er = (new[0] - ticks[0]) * MM_PER_TICK, (new[1] - ticks[1]) * MM_PER_TICK
        ticks[:] = new
        est[:] = arc(*est, el, er)
        path_since_fix += abs(el + er) / 2.0
        t += DT_S
        if camera is not None and path_since_fix >= fix_every_mm:
            take_fix()
        record()
    return out


__all__ = ["WHEEL_BASE_MM", "MM_PER_TICK", "DT_S", "STOP_MM", "FIX_EVERY_MM", "TARGET_MM",
           "START_WORLD_MM", "ARRIVE_FIX_MM", "tri", "D_SETS", "E_SETS", "V_OUT", "W_OUT",
           "RULES_V", "RULES_W",
           "Fuzzy", "wrap_deg", "arc", "Slip", "NO_SLIP", "Camera", "Drive", "drive"]
