"""The closed loop (algorithms §10-12, issue 11): the room, the camera's timing and clock, and
the chip (its golden models or its RTL) steering three Eyebots over the infrared link.

One frame of the loop::

    bayer = loop.next_frame()        # the room rendered now (models.room), 12-bit GRBG
    out = engine.frame(bayer)        # the chip: models.chip.ChipModel, or the RTL (tb.chip)
    loop.apply(out)                  # each robot's IR pin edges -> the room's receivers,
                                     # the room advanced by 1/fps, everything logged

**Timing** (:class:`LoopTiming`): the camera plays the frame with the chain's blanking
(``hblank`` 8, ``fv_pre`` / ``fv_post`` 4, the kit's default vertical blanking, one pixel per
clock), so a frame is ``frame_clocks`` clocks, and the clock is chosen so that those clocks last
exactly 1/fps: ``clk_hz = frame_clocks * fps``. Clock ``c`` of frame ``f`` (counted from the
frame's first clock) is at ``(f + c / frame_clocks) / fps`` seconds. The RC-5 transmitters'
timing (:class:`models.rc5.Timing`: carrier, half bit, repeat interval in clocks) is derived
from that clock with the RC-5 defaults (36 kHz, 889 us, 113.778 ms) by
:meth:`models.rc5.Timing.physical`.

**Scenario**: the room's (:func:`models.room.check_scenario`) plus two optional objects of the
loop, refused when a field is unknown or out of range (:class:`models.room.ScenarioError`
naming the field)::

    "formation": {"shape": "line", "spacing_labels": 4, "t_reset_s": 1.5},
    "registers": {"trk_lost_min": 4}       # any other register of models/regmap.py by name

and every robot's label must be inside the camera's picture at the start (the tracker locks
on it there): the docking rectangle of robot i is a box around its label's projection
(:func:`docks`), written to the chip's ``dock<i>_p0`` / ``dock<i>_p1`` registers.

**What the loop records** (for the report and the metrics, all from the room's true poses, not
from what the chip measured): the poses at every frame start, the receivers' log (every
accepted command, repeat and rejected frame, with its time), per frame the formation's outputs
when the engine gives them, the spacing error of each follower against the shape's target
position (:func:`targets`), contacts between robots, robots outside the room and labels
outside the picture. :func:`metrics` reduces them.

Deterministic from the scenario's seed: the room's robots, the renderer's noise and the
engine are all seeded, so the same scenario gives the same frames, commands and trajectories
with either engine (tests/test_loop.py).
"""
from __future__ import annotations

import copy
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from models import rc5
from models.robot import SPEEDS
from models.room import BODY_RADIUS_CM, Room, ScenarioError
from models.room import check_scenario as check_room
from models.room import load_scenario as load_room_scenario
from models.stream import CameraTiming, atomic_write, default_vblank

__all__ = ["SHAPES", "DEMO_SCENARIO", "LoopTiming", "loop_timing", "check_scenario",
           "load_scenario", "docks", "chip_settings", "targets", "ClosedLoop", "metrics",
           "model_engine", "feeder", "run_rtl", "scenario_for", "STARTS",
           "LABEL_CM", "ESTABLISHED_CM", "ESTABLISHED_S"]

SHAPES = ("line", "column", "wedge", "square", "diamond")   # fc_formation 0..4
LABEL_CM = 6.0                  # the blue disc's diameter: one label unit
ESTABLISHED_CM = LABEL_CM       # formation established: both spacing errors within one label ...
ESTABLISHED_S = 2.0             # ... for this long without a break
PICTURE_MAX_W = 320             # kept monitor pictures are at most this wide (subsampled)
PROGRESS_ENV = "UBIBOT_LOOP_PROGRESS"   # a file the loop writes its progress into (RTL runs)

# The blanking the camera plays each frame with (the chain's: models/stream.py; the tracker,
# PPIR and formation results are final well inside the vertical blanking).
BLANKING = {"fv_pre": 4, "hblank": 8, "fv_post": 4}

# the formation's settings in a scenario; None: the chip's default (models/formation.py Settings)
REGMAP_FPS = 34.0               # the frame rate the register map's frame counts are set for
RC5_REPEAT_S = 113.778e-3       # the RC-5 repeat interval

FORMATION_DEFAULT = {"shape": "line", "spacing_labels": 4.0, "look_ahead_labels": None,
                     "t_reset_s": None}

# The demo: three robots in their docking areas at the bottom of the picture, the leader in
# the middle, the followers behind it and outside; the followers initialise (SBALA to their
# standby points beside the leader, right first), the leader drives straight at 7 cm/s, the
# team holds a line at 4 labels (24 cm). 160x128 pixels through a 10 mm lens (labels 7 to
# 10 pixels wide; the floor seen from 28 to 157 cm ahead of the room's edge, 89 to 141 cm
# wide), 34 frames/s, 13 s: the leader stays in the picture to the end.
# [choice] (session 6, measured in docs/formation_metrics.md): the leader at 7 cm/s (speed
# level 1; Y drove at 10) and the followers set off one frame apart (fc_start_gap 1, the
# order still leader, right, left; the register's default is 0.5 s): with 10 cm/s and the
# 0.5 s gap both followers fell 7..15 cm behind at the start and the line was held 0..23 %
# of the maintenance time; at 7 cm/s the speed levels 10 / 12 / 15 cm/s catch up faster
# relative to the leader and the reaction delay costs less distance.
DEMO_SPEED_CM_S = 7
DEMO_REGISTERS = {"fc_start_gap": 1}
DEMO_CAMERA = {"width_px": 160, "height_px": 128, "height_cm": 150.0, "tilt_deg": 45.0,
               "focal_mm": 10.0, "x_cm": 150.0, "y_cm": -60.0}
DEMO_SCENARIO = {
    "seed": 1, "fps": 34, "duration_s": 13.0,
    "room": {"width_cm": 300.0, "depth_cm": 300.0},
    "camera": dict(DEMO_CAMERA),
    "robots": [
        {"name": "leader", "x_cm": 150.0, "y_cm": 45.0, "heading_deg": 90.0,
         "speed_cm_s": DEMO_SPEED_CM_S},
        {"name": "right", "x_cm": 185.0, "y_cm": 33.0, "heading_deg": 90.0,
         "speed_cm_s": DEMO_SPEED_CM_S},
        {"name": "left", "x_cm": 115.0, "y_cm": 33.0, "heading_deg": 90.0,
         "speed_cm_s": DEMO_SPEED_CM_S},
    ],
    "formation": dict(FORMATION_DEFAULT),
    "registers": dict(DEMO_REGISTERS),
}

# Where the robots start for each shape (x, y cm of leader, right, left; all heading up the
# picture), and the camera: the line is the demo; the shapes whose followers end behind the
# leader start with the leader further up the picture, seen through the room's wider 8 mm lens
# (the floor from 18 to 185 cm), so that the standby points behind it are in view and the
# leader stays in view for most of the run.
WIDE_CAMERA = dict(DEMO_CAMERA, focal_mm=8.0)
STARTS = {
    "line": (DEMO_CAMERA, ((150.0, 45.0), (185.0, 33.0), (115.0, 33.0))),
    "column": (WIDE_CAMERA, ((150.0, 85.0), (185.0, 62.0), (115.0, 62.0))),
    "wedge": (WIDE_CAMERA, ((150.0, 85.0), (190.0, 62.0), (110.0, 62.0))),
    "square": (WIDE_CAMERA, ((150.0, 70.0), (190.0, 50.0), (110.0, 50.0))),
    "diamond": (WIDE_CAMERA, ((150.0, 85.0), (190.0, 62.0), (110.0, 62.0))),
}


def scenario_for(shape: str, seed: int = 1, base: dict | None = None) -> dict:
    """The demo scenario (or ``base``) with the shape, its camera and start positions, and
    the seed."""
    sc = copy.deepcopy(base or DEMO_SCENARIO)
    sc["seed"] = seed
    sc.setdefault("formation", {})["shape"] = shape
    cam, starts = STARTS[shape]
    sc["camera"] = dict(cam)
    for r, (x, y) in zip(sc["robots"], starts):
        r.update(x_cm=x, y_cm=y)
    return sc


# --------------------------------------------------------------------------- timing
@dataclass(frozen=True)
class LoopTiming:
    """The camera's stream timing and the clock of one loop (see the module doc)."""
    width: int
    height: int
    fps: float
    camera: CameraTiming         # resolved (vblank filled in)
    gap: int                     # clocks of a frame before the camera's fval (models.chip.GAP)
    frame_clocks: int            # clocks per frame: gap + the camera's frame period
    clk_hz: float                # frame_clocks * fps
    rc5: rc5.Timing              # the transmitters' timing at clk_hz

    def seconds(self, frame: int, clocks) -> np.ndarray:
        """Time (s) of clock(s) ``clocks`` of frame ``frame`` (from the frame's first clock)."""
        return (frame + np.asarray(clocks, np.float64) / self.frame_clocks) / self.fps

    @property
    def chip(self):
        """The same as a :class:`models.chip.ChipTiming` (what the chip's model and bench
        take)."""
        from models.chip import ChipTiming
        return ChipTiming(self.camera, self.rc5, self.clk_hz)

    def as_dict(self) -> dict:
        c = self.camera
        return {"width": self.width, "height": self.height, "fps": self.fps,
                "fv_pre": c.fv_pre, "hblank": c.hblank, "fv_post": c.fv_post,
                "vblank": c.vblank, "gap": self.gap, "frame_clocks": self.frame_clocks,
                "clk_hz": self.clk_hz, "rc5": self.rc5.params(),
                "carrier_hz": self.clk_hz / self.rc5.CARRIER_CLKS,
                "half_bit_us": 1e6 * self.rc5.HALF_BIT_CLKS / self.clk_hz}


def loop_timing(width: int, height: int, fps: float) -> LoopTiming:
    from models.chip import GAP
    cam = CameraTiming(**BLANKING, vblank=default_vblank(width))
    n = GAP + cam.frame_period(width, height)
    clk = n * float(fps)
    return LoopTiming(width, height, float(fps), cam, GAP, n, clk, rc5.Timing.physical(clk))


# --------------------------------------------------------------------------- scenario
LOOP_FIELDS = ("formation", "registers")


def _room_part(sc: dict) -> dict:
    return {k: v for k, v in sc.items() if k not in LOOP_FIELDS}


def _room_view(sc: dict):
    """(camera, [(u0, v0, u1, v1) of each robot's label disc at the start])."""
    from models.render import Robot
    room = Room(_room_part(sc))
    cam = room.camera()
    out = []
    for x, y, th in room.poses():
        rb = Robot(x, y, th, body_radius_cm=BODY_RADIUS_CM)
        try:
            e = cam.disc_extent(rb.label_centre, rb.disc_radius_cm)
        except ValueError:
            out.append(None)
            continue
        out.append((e.umin, e.vmin, e.umax, e.vmax))
    return cam, out


def docks(sc: dict) -> list[tuple[int, int, int, int]]:
    """Robot i's docking rectangle (x0, y0, x1, y1), inclusive: the pixels its label disc
    covers at the start, widened by half the disc's size on every side, inside the frame."""
    w, h = sc["camera"]["width_px"], sc["camera"]["height_px"]
    _, ext = _room_view(sc)
    out = []
    for e in ext:
        u0, v0, u1, v1 = e
        mu, mv = max(2.0, (u1 - u0) / 2), max(2.0, (v1 - v0) / 2)
        out.append((max(0, int(math.floor(u0 - mu))), max(0, int(math.floor(v0 - mv))),
                    min(w - 1, int(math.ceil(u1 + mu))), min(h - 1, int(math.ceil(v1 + mv)))))
    return out


def check_scenario(sc: Any, where: str = "scenario") -> dict:
    """The loop's scenario with defaults filled in; :class:`ScenarioError` naming the field
    on anything wrong (the room's checks, the loop's objects, labels outside the picture,
    overlapping docking rectangles)."""
    from models import regmap
    if not isinstance(sc, dict):
        raise ScenarioError(f"{where}: expected an object, got {type(sc).__name__}")
    sc = copy.deepcopy(sc)
    form = sc.pop("formation", {})
    regs = sc.pop("registers", {})
    try:
        top = check_room(sc, where)
    except ScenarioError as e:
        msg = str(e)
        if "unknown field (allowed:" in msg:      # name the loop's fields too
            msg = msg[:-1] + ", formation, registers)"
        raise ScenarioError(msg) from None
    if not isinstance(form, dict):
        raise ScenarioError(f"{where}.formation: expected an object, got {type(form).__name__}")
    for k in form:
        if k not in FORMATION_DEFAULT:
            raise ScenarioError(f"{where}.formation.{k}: unknown field (allowed: "
                                f"{', '.join(FORMATION_DEFAULT)})")
    f = {**FORMATION_DEFAULT, **form}
    if f["shape"] not in SHAPES:
        raise ScenarioError(f"{where}.formation.shape: {json.dumps(f['shape'])} is not one of "
                            f"{', '.join(SHAPES)}")
    for k, lo, hi in (("spacing_labels", 1.5, 20.0), ("look_ahead_labels", 1.0, 100.0),
                      ("t_reset_s", 0.05, 30.0)):
        v = f[k]
        if v is None and FORMATION_DEFAULT[k] is None:
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ScenarioError(f"{where}.formation.{k}: expected a number, got {json.dumps(v)}")
        if not lo <= v <= hi:
            raise ScenarioError(f"{where}.formation.{k}: {v} is outside {lo:g}..{hi:g}")
        f[k] = float(v)
    top["formation"] = f
    if not isinstance(regs, dict):
        raise ScenarioError(f"{where}.registers: expected an object, got {type(regs).__name__}")
    for k, v in regs.items():
        r = regmap.BY_NAME.get(k)
        if r is None:
            raise ScenarioError(f"{where}.registers.{k}: unknown register (docs/registers.md)")
        if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < (1 << r.bits):
            raise ScenarioError(f"{where}.registers.{k}: {json.dumps(v)} is not an integer "
                                f"0..{(1 << r.bits) - 1}")
    top["registers"] = dict(regs)
    w, h = top["camera"]["width_px"], top["camera"]["height_px"]
    _, ext = _room_view(top)
    for i, e in enumerate(ext):
        if e is None or not (e[0] >= 0 and e[1] >= 0 and e[2] <= w - 1 and e[3] <= h - 1):
            raise ScenarioError(f"{where}.robots[{i}]: its label is not inside the camera's "
                                f"{w}x{h} picture at the start"
                                + ("" if e is None else f" (u {e[0]:.1f}..{e[2]:.1f}, "
                                                        f"v {e[1]:.1f}..{e[3]:.1f})"))
    dk = docks(top)
    for i in range(3):
        for j in range(i):
            a, b = dk[i], dk[j]
            if a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]:
                raise ScenarioError(f"{where}.robots[{i}]: its docking rectangle {a} overlaps "
                                    f"robots[{j}]'s {b} in the picture (move them apart)")
    return top


def load_scenario(path: str | Path) -> dict:
    """Read a loop scenario file and check it (:func:`check_scenario`); one-line
    :class:`ScenarioError` naming the file and field."""
    return load_room_scenario(path, check=check_scenario)


def chip_settings(sc: dict) -> dict[str, int]:
    """The chip's register settings for a checked scenario, as writes before frame 0 (only
    the registers that differ from the register map's defaults at the frame size): the
    docking rectangles around the robots, the formation's settings, then the scenario's
    ``registers``. Only registers the map has are set (names of models/regmap.py)."""
    from models import regmap
    w, h = sc["camera"]["width_px"], sc["camera"]["height_px"]
    base = regmap.defaults(w, h)
    image = dict(base)
    want: dict[str, int] = {}
    for k, (x0, y0, x1, y1) in enumerate(docks(sc)):
        want[f"dock{k}_p0"] = (y0 << 16) | x0
        want[f"dock{k}_p1"] = (y1 << 16) | x1
    f = sc["formation"]
    want["fc_formation"] = want["fc_shape"] = SHAPES.index(f["shape"])
    want["fc_spacing"] = int(round(100 * f["spacing_labels"]))
    if f["look_ahead_labels"] is not None:
        want["fc_ac"] = int(round(100 * f["look_ahead_labels"]))
    if f["t_reset_s"] is not None:
        want["fc_t_reset"] = int(round(f["t_reset_s"] * sc["fps"]))    # frames
    want["fc_start"] = 1
    want["fc_lead_speed"] = SPEEDS.index(sc["robots"][0]["speed_cm_s"])
    # settings counted in frames are the table's at 34 frames/s: the same times at this rate
    fps = float(sc["fps"])
    if fps != REGMAP_FPS:
        for k in ("fc_t_reset", "fc_start_gap", "fc_lost_max"):
            if k in base and k not in want:
                want[k] = max(1, int(round(base[k] * fps / REGMAP_FPS)))
        if "fc_cmd_gap" in base:        # at least the RC-5 repeat interval
            want["fc_cmd_gap"] = max(1, math.ceil(RC5_REPEAT_S * fps - 1e-9))
        if "trk_win_k" in base:
            from models import tracker as tm
            want["trk_win_k"] = tm.win_k(tm.SPEED_LABELS_PER_S, fps)
    for k, v in want.items():
        if k in image:
            image[k] = v & ((1 << regmap.BY_NAME[k].bits) - 1)
    image.update(sc["registers"])
    return {k: v for k, v in image.items() if base[k] != v}


def look_ahead_labels(sc: dict) -> float:
    """The look-ahead AC of a checked scenario, labels (the controller's default if unset)."""
    from models.formation import Settings
    a = sc["formation"]["look_ahead_labels"]
    return Settings().ac / 100 if a is None else a


def targets(shape: str, spacing_cm: float, ac_cm: float) -> list[tuple[float, float]]:
    """Each follower's target position relative to the leader, (longitudinal, lateral) cm in
    the leader's frame (longitudinal ahead positive, lateral to the leader's right positive):
    follower 1 is the right one, 2 the left one; the shapes of models/formation.py (SHAPES,
    SPEC 10: from the same rectangle of side ``spacing``, the wedge pulled back by one
    look-ahead AC)."""
    from models.formation import SHAPES as FS
    out = []
    for (ls, la), (os_, oa) in FS[SHAPES.index(shape)]:
        out.append((os_ * spacing_cm + oa * ac_cm, ls * spacing_cm + la * ac_cm))
    return out


def leader_frame(leader: np.ndarray, follower: np.ndarray) -> np.ndarray:
    """(..., 2) longitudinal and lateral (right positive) offset of the follower from the
    leader, in the leader's frame; poses (..., 3) as (x, y, heading rad)."""
    d = follower[..., :2] - leader[..., :2]
    c, s = np.cos(leader[..., 2]), np.sin(leader[..., 2])
    return np.stack([d[..., 0] * c + d[..., 1] * s, d[..., 0] * s - d[..., 1] * c], axis=-1)


# --------------------------------------------------------------------------- the loop
def _get(obj, name, default=None):
    if obj is None:
        return default
    if isinstance(obj, dict):
        return obj.get(name, default)
    return getattr(obj, name, default)


@dataclass
class ClosedLoop:
    """The room, the camera timing and the clock of one closed-loop run (see the module doc).

    ``frames``: how many frames to run (default the scenario's ``duration_s * fps``);
    ``keep_pictures``: keep every k-th frame's monitor picture (the engine's overlay, else the
    camera's picture) for the animation, 0 for none; ``progress``: called with the loop after
    every frame."""
    scenario: dict
    frames: int | None = None
    keep_pictures: int = 0
    progress: Callable[["ClosedLoop"], None] | None = None

    def __post_init__(self):
        self.scenario = check_scenario(self.scenario)
        sc = self.scenario
        if self.frames is None:
            self.frames = max(1, int(round(sc["duration_s"] * sc["fps"])))
        self.room = Room(_room_part(sc))
        cam = sc["camera"]
        self.width, self.height = cam["width_px"], cam["height_px"]
        self.timing = loop_timing(self.width, self.height, sc["fps"])
        self.settings = chip_settings(sc)
        self.docks = docks(sc)
        self.names = list(self.room.names)
        self.frame = 0                      # frames applied so far
        self.poses = [self._poses()]        # (3, 3) x, y, heading rad at each frame start
        self.in_view: list[list[bool]] = []  # per rendered frame
        self.outputs: list[Any] = []        # per frame: the formation's outputs, if given
        self.ir_edges = [0, 0, 0]
        self.pictures: list[tuple[int, np.ndarray]] = []
        self._last_render = None
        self._rendered = -1
        self._progress_file = os.environ.get(PROGRESS_ENV)
        self._progress_t = 0.0
        self.t_wall = {"render": 0.0, "engine": 0.0, "apply": 0.0}
        self._t_engine0: float | None = None

    # ---- what the chip's bench reads (tb/chip/bench.py run_loop)
    @property
    def chip_timing(self):
        return self.timing.chip

    def __getstate__(self):                 # the RTL bench hands the loop back pickled
        d = dict(self.__dict__)
        d["_last_render"] = None
        d["progress"] = None
        return d

    # ---- state
    @property
    def t(self) -> float:
        """Simulated seconds so far (frame starts at frame / fps)."""
        return self.frame / self.timing.fps

    @property
    def done(self) -> bool:
        return self.frame >= self.frames

    def _poses(self) -> np.ndarray:
        return np.array([(b.x, b.y, b.th) for b in self.room.bots], np.float64)

    # ---- one frame
    def next_frame(self) -> np.ndarray:
        """The 12-bit GRBG Bayer frame (height, width) uint16 of the room now."""
        if self.done:
            raise RuntimeError(f"the loop is done ({self.frames} frames)")
        t0 = time.perf_counter()
        r = self.room.render(self.frame)
        self._last_render = r
        self._rendered = self.frame
        self.in_view.append([bool(t.in_view) for t in r.truth])
        raw = r.bayer("GRBG")
        t1 = time.perf_counter()
        self.t_wall["render"] += t1 - t0
        self._t_engine0 = t1
        return raw

    def apply(self, out) -> None:
        """The engine's output of the frame given by :meth:`next_frame`: each robot's IR pin
        edges (``out.ir[i] = (clocks, levels)``, clocks from the frame's first clock) go to
        its receiver, the room advances to the next frame's start, the frame is logged."""
        t0 = time.perf_counter()
        if self._t_engine0 is not None:
            self.t_wall["engine"] += t0 - self._t_engine0
            self._t_engine0 = None
        if self._rendered != self.frame:
            raise RuntimeError(f"apply() for frame {self.frame} before next_frame()")
        f = self.frame
        ir = _get(out, "ir")
        if ir is None or len(ir) != 3:
            raise ValueError("the engine's output has no IR edges for three robots")
        for i, (clk, lv) in enumerate(ir):
            clk = np.asarray(clk, np.int64)
            lv = np.asarray(lv, np.int64)
            if clk.shape != lv.shape or clk.ndim != 1:
                raise ValueError(f"robot {i}: IR clocks and levels differ in shape")
            if clk.size and (clk[0] < 0 or clk[-1] >= self.timing.frame_clocks
                             or np.any(np.diff(clk) <= 0)):
                raise ValueError(f"robot {i}: IR edge clocks must rise inside the frame's "
                                 f"0..{self.timing.frame_clocks - 1} (frame {f})")
            if clk.size:
                self.room.ir(i, self.timing.seconds(f, clk), lv)
                self.ir_edges[i] += int(clk.size)
        rec = _get(out, "records")
        self.outputs.append(_get(rec, "formation"))
        if self.keep_pictures and f % self.keep_pictures == 0:
            pic = _get(out, "overlay")
            if pic is None:                 # no overlay: the camera's picture
                pic = np.clip(self._last_render.rgb * 255 + 0.5, 0, 255).astype(np.uint8)
            else:
                pic = np.asarray(pic)
                if pic.dtype != np.uint8:   # 12-bit RGB
                    pic = (np.minimum(pic, 4095) >> 4).astype(np.uint8)
            k = -(-pic.shape[1] // PICTURE_MAX_W)    # large frames: every k-th pixel
            self.pictures.append((f, np.ascontiguousarray(pic[::k, ::k])))
        t_next = (f + 1) / self.timing.fps
        self.room.step(t_next - self.room.t)
        self.frame = f + 1
        self.poses.append(self._poses())
        self.t_wall["apply"] += time.perf_counter() - t0
        if self.progress is not None:
            self.progress(self)
        if self._progress_file:
            now = time.perf_counter()
            if now - self._progress_t > 0.5 or self.done:
                self._progress_t = now
                atomic_write(self._progress_file, json.dumps(
                    {"frames": self.frame, "of": self.frames, "t": self.t}).encode())

    def run(self, engine) -> "ClosedLoop":
        """Run to the end with ``engine.frame(bayer) -> ChipOut``."""
        while not self.done:
            self.apply(engine.frame(self.next_frame()))
        return self

    # ---- what the report needs
    def pose_array(self) -> np.ndarray:
        """(frames + 1, 3, 3): x cm, y cm, heading rad of each robot at each frame start."""
        return np.array(self.poses)

    def command_log(self) -> list[dict]:
        """The receivers' log: every accepted new command, repeat and rejected frame."""
        return [{"t": round(t, 6), "robot": r, "event": e, "detail": d}
                for t, r, e, d in self.room.log]

    def spacing(self) -> dict:
        """Per frame start and follower: (longitudinal, lateral) offset from the leader in its
        frame, its error against the shape's target, and the error's length (cm)."""
        p = self.pose_array()
        f = self.scenario["formation"]
        tg = np.array(targets(f["shape"], f["spacing_labels"] * LABEL_CM,
                              look_ahead_labels(self.scenario) * LABEL_CM))
        off = np.stack([leader_frame(p[:, 0], p[:, k]) for k in (1, 2)], axis=1)
        err = off - tg[None]
        return {"t": np.arange(p.shape[0]) / self.timing.fps, "offset": off, "error": err,
                "distance": np.hypot(err[..., 0], err[..., 1]), "target": tg}

    def contacts(self) -> list[dict]:
        """Every time two robots' bodies start to overlap (centres closer than a body)."""
        p = self.pose_array()
        out = []
        for i in range(3):
            for j in range(i):
                d = np.hypot(p[:, i, 0] - p[:, j, 0], p[:, i, 1] - p[:, j, 1])
                c = d < 2 * BODY_RADIUS_CM
                starts = np.nonzero(c & ~np.concatenate([[False], c[:-1]]))[0]
                out += [{"t": float(k / self.timing.fps), "robots": [self.names[j],
                                                                      self.names[i]],
                         "distance_cm": round(float(d[k]), 2)} for k in starts]
        return out

    def outside(self) -> dict:
        """Per robot: the first time it was outside the room, and outside the picture."""
        p = self.pose_array()
        w, d = self.scenario["room"]["width_cm"], self.scenario["room"]["depth_cm"]
        r = BODY_RADIUS_CM
        out = {}
        view = np.array(self.in_view, bool).reshape(-1, 3)
        for i, n in enumerate(self.names):
            bad = ~((p[:, i, 0] >= r) & (p[:, i, 0] <= w - r) & (p[:, i, 1] >= r)
                    & (p[:, i, 1] <= d - r))
            k = np.nonzero(bad)[0]
            v = np.nonzero(~view[:, i])[0]
            out[n] = {"left_room_s": float(k[0] / self.timing.fps) if k.size else None,
                      "left_picture_s": float(v[0] / self.timing.fps) if v.size else None}
        return out

    def phases(self) -> list[list[str]] | None:
        """Per frame each follower's phase, when the engine gives the formation's outputs."""
        out = []
        for o in self.outputs:
            if o is None:
                return None
            out.append([str(_get(o[k], "phase")) for k in (1, 2)])
        return out

    def record(self) -> dict:
        """Everything the report and the metrics are made from (JSON-able)."""
        sp = self.spacing()
        return {"scenario": self.scenario, "timing": self.timing.as_dict(),
                "settings": self.settings, "docks": [list(d) for d in self.docks],
                "frames": self.frame, "t_end": self.t, "names": self.names,
                "poses": np.round(self.pose_array(), 4).tolist(),
                "spacing_error": np.round(sp["error"], 3).tolist(),
                "target": sp["target"].tolist(),
                "commands": self.command_log(), "contacts": self.contacts(),
                "outside": self.outside(), "phases": self.phases(),
                "ir_edges": self.ir_edges, "metrics": metrics(self)}


# --------------------------------------------------------------------------- engines
def model_engine(loop: ClosedLoop):
    """The chip's chained golden models for this loop (``frame(bayer) -> ChipOut``)."""
    from models.chip import ChipModel
    return ChipModel(loop.width, loop.height, loop.settings, loop.timing.chip)


def feeder(scenario: dict) -> ClosedLoop:
    """The loop as the RTL bench builds it in the simulator's Python (tb.chip.bench.run_loop
    ``feeder="models.loop:feeder"``, which calls ``feeder(scenario=...)``): here
    ``scenario`` = {"scenario": the scenario, "frames": N or None, "keep_pictures": k},
    JSON-able."""
    return ClosedLoop(scenario["scenario"], frames=scenario.get("frames"),
                      keep_pictures=int(scenario.get("keep_pictures", 0)))


def run_rtl(loop: ClosedLoop, sim: str, work: Path, **kw) -> tuple[ClosedLoop, list]:
    """The same run as ``loop`` (its scenario, frames and pictures) with the chip's RTL in
    the loop (tb.chip), in the simulator's process: (the loop as the bench left it, the
    RTL's ChipOut per frame)."""
    from tb.chip.bench import run_loop
    spec = {"scenario": loop.scenario, "frames": loop.frames,
            "keep_pictures": loop.keep_pictures}
    outs, lp = run_loop(spec, sim, Path(work).resolve(), feeder="models.loop:feeder",
                        return_feeder=True, **kw)
    return lp, outs


# --------------------------------------------------------------------------- metrics
def metrics(loop: ClosedLoop) -> dict:
    """The formation metrics of a run, from the room's true poses (docs/formation_metrics.md):

    * ``established_s``: the first time from which both followers' spacing errors stay within
      :data:`ESTABLISHED_CM` (one label) for :data:`ESTABLISHED_S` seconds (None: never);
    * ``maintenance_s``: when maintenance starts: the first frame in which the chip reports
      both followers in its ``maintain`` phase (when the engine gives the formation's
      outputs), else the time of establishment;
    * during maintenance (from then to the end): per follower the spacing error's RMS and max
      (cm; the distance to its target position and its longitudinal and lateral parts, and
      their means: ahead / to the right of the target positive) and the share of frames
      within one label; ``held_share``: the share of those frames with
      both followers within one label;
    * ``final_heading_error_deg``: each follower's heading minus the leader's at the end;
    * ``ir``: new commands accepted per robot and per second, repeats, rejected frames;
    * ``contacts`` and robots that left the room or the picture (expected zero)."""
    sp = loop.spacing()
    fps = loop.timing.fps
    dist = sp["distance"]
    ok = np.all(dist <= ESTABLISHED_CM, axis=1)
    need = max(1, int(round(ESTABLISHED_S * fps)))
    k0 = None
    run = 0
    for i in range(ok.size):
        run = run + 1 if ok[i] else 0
        if run >= need:
            k0 = i - need + 1
            break
    ph = loop.phases()
    km = k0
    if ph:
        km = next((i for i, p in enumerate(ph) if p[0] == p[1] == "maintain"), None)
    out: dict[str, Any] = {"frames": loop.frame, "duration_s": round(loop.t, 4),
                           "shape": loop.scenario["formation"]["shape"],
                           "spacing_cm": loop.scenario["formation"]["spacing_labels"] * LABEL_CM,
                           "established_s": None if k0 is None else round(k0 / fps, 3),
                           "maintenance_s": None if km is None else round(km / fps, 3)}
    fol = {}
    for j, n in enumerate(loop.names[1:]):
        d = {}
        if km is not None:
            e = sp["error"][km:, j]
            dd = dist[km:, j]
            d = {"rms_cm": round(float(np.sqrt(np.mean(dd ** 2))), 3),
                 "max_cm": round(float(dd.max()), 3),
                 "within_label_share": round(float(np.mean(dd <= ESTABLISHED_CM)), 4),
                 "longitudinal_rms_cm": round(float(np.sqrt(np.mean(e[:, 0] ** 2))), 3),
                 "lateral_rms_cm": round(float(np.sqrt(np.mean(e[:, 1] ** 2))), 3),
                 "longitudinal_mean_cm": round(float(np.mean(e[:, 0])), 3),
                 "lateral_mean_cm": round(float(np.mean(e[:, 1])), 3)}
        p = loop.pose_array()[-1]
        dh = math.degrees(math.remainder(p[j + 1, 2] - p[0, 2], 2 * math.pi))
        d["final_heading_error_deg"] = round(dh, 2)
        d["final_spacing_error_cm"] = round(float(dist[-1, j]), 3)
        fol[n] = d
    out["followers"] = fol
    out["held_share"] = None if km is None else round(float(np.mean(ok[km:])), 4)
    log = loop.room.log
    t = max(loop.t, 1e-9)
    ir = {}
    for n in loop.names:
        c = sum(1 for x in log if x[1] == n and x[2] == "command")
        ir[n] = {"commands": c, "per_s": round(c / t, 3),
                 "repeats": sum(1 for x in log if x[1] == n and x[2] == "repeat"),
                 "rejected": sum(1 for x in log if x[1] == n and x[2] == "rejected")}
    out["ir"] = ir
    out["ir_commands_per_s"] = round(sum(v["commands"] for v in ir.values()) / t, 3)
    out["contacts"] = len(loop.contacts())
    o = loop.outside()
    out["left_room"] = sum(1 for v in o.values() if v["left_room_s"] is not None)
    out["left_picture"] = sum(1 for v in o.values() if v["left_picture_s"] is not None)
    if ph:
        first = {}
        for j, n in enumerate(loop.names[1:]):
            for name in ("ready", "maintain"):
                k = next((i for i, p in enumerate(ph) if p[j] == name), None)
                first[f"{n}_{name}_s"] = None if k is None else round(k / fps, 3)
        out["phases_first_s"] = first
    return out
