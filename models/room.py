"""The room simulator (algorithms §12): three Eyebots on a floor, driven over the IR link, seen
by the overhead camera. Deterministic from the scenario's seed.

* **Robots**: :class:`models.robot.Eyebot` (differential drive, speeds 5/7/10/12/15 cm/s,
  12 cm turning radius, a reaction delay drawn from 0.3..0.5 s, pose noise), one per scenario
  entry, in the order leader, right follower, left follower. Robot i's random stream is
  seeded from ``(seed, i)``.
* **IR link**: each robot has its own receiver channel. :meth:`Room.ir` takes the pin's edges
  (seconds, level after each edge) of a stretch of time, e.g. the RTL's ``ir_o`` converted
  with its clock; the edges are decoded by the receiver model :mod:`models.rc5_rx` alone (a
  frame is decoded once a 6-half-bit idle space follows it). An accepted frame whose toggle
  differs from the last accepted one is a new key press: its command (the button's RC-5
  command, looked up in the one command table :data:`models.rc5.COMMANDS`) is given to the
  robot at the time the frame ends (27 half bits after its first mark starts), and takes effect after the robot's reaction delay. A repeat
  (same toggle: a held key) and a rejected frame change nothing; both are logged.
  **[choice]** ``start`` drives straight on; a speed button changes the speed and keeps the
  current motion.
* **Camera**: :meth:`Room.scene` describes the current poses as a :class:`models.render.Scene`
  (label height, body and label sizes of :class:`models.render.Robot`), :meth:`Room.render`
  renders it.

Scenario (JSON object; :func:`load_scenario` / :func:`check_scenario` refuse unknown fields,
missing or mistyped ones, robots outside the room or overlapping, and speeds the Eyebot has
not, with a :class:`ScenarioError` naming the field)::

    {"seed": 1, "fps": 34, "duration_s": 20,
     "room": {"width_cm": 300, "depth_cm": 300},
     "camera": {"width_px": 160, "height_px": 128, "height_cm": 150, "tilt_deg": 45,
                "focal_mm": 8, "x_cm": 150, "y_cm": -60},
     "robots": [{"name": "leader", "x_cm": 150, "y_cm": 40, "heading_deg": 90,
                 "speed_cm_s": 10}, ... three in all]}

``camera`` and its fields, ``seed``, ``fps``, ``duration_s`` and a robot's ``speed_cm_s``
(10) may be left out; the room is the floor rectangle 0..width_cm x 0..depth_cm (x right, y
forward, as models.camera).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from models import rc5, rc5_rx
from models.robot import CMDS, SPEEDS, Eyebot

__all__ = ["ScenarioError", "check_scenario", "load_scenario", "Room", "BODY_RADIUS_CM",
           "DEFAULT_SCENARIO"]

BODY_RADIUS_CM = 7.5            # models.render.Robot's default body (the Eyebot's footprint)

DEFAULT_SCENARIO = {
    "seed": 1, "fps": 34, "duration_s": 20.0,
    "room": {"width_cm": 300.0, "depth_cm": 300.0},
    "camera": {"width_px": 160, "height_px": 128, "height_cm": 150.0, "tilt_deg": 45.0,
               "focal_mm": 8.0, "x_cm": 150.0, "y_cm": -60.0},
    "robots": [
        {"name": "leader", "x_cm": 150.0, "y_cm": 40.0, "heading_deg": 90.0, "speed_cm_s": 10},
        {"name": "right", "x_cm": 190.0, "y_cm": 20.0, "heading_deg": 90.0, "speed_cm_s": 10},
        {"name": "left", "x_cm": 110.0, "y_cm": 20.0, "heading_deg": 90.0, "speed_cm_s": 10},
    ],
}


class ScenarioError(ValueError):
    """A bad scenario: the message names the field (the CLI prints it and exits 2)."""


def _num(v: Any, where: str, lo: float | None = None, hi: float | None = None,
         integer: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(f"{where}: expected a number, got {json.dumps(v)}")
    if not math.isfinite(v):
        raise ScenarioError(f"{where}: {v} is not finite")
    if integer and (not isinstance(v, int)):
        raise ScenarioError(f"{where}: expected an integer, got {v}")
    if lo is not None and v < lo or hi is not None and v > hi:
        raise ScenarioError(f"{where}: {v} is outside {lo}..{hi}")
    return v


def _obj(v: Any, where: str, allowed: dict, required: Sequence[str]) -> dict:
    if not isinstance(v, dict):
        raise ScenarioError(f"{where}: expected an object, got {type(v).__name__}")
    for k in v:
        if k not in allowed:
            raise ScenarioError(f"{where}.{k}: unknown field (allowed: {', '.join(allowed)})")
    for k in required:
        if k not in v:
            raise ScenarioError(f"{where}.{k}: missing")
    out = {}
    for k, default in allowed.items():
        out[k] = v.get(k, default)
    return out


def check_scenario(sc: Any, where: str = "scenario") -> dict:
    """The scenario with defaults filled in; :class:`ScenarioError` on anything wrong."""
    top = _obj(sc, where, {"seed": 1, "fps": 34, "duration_s": 20.0, "room": None,
                           "camera": {}, "robots": None}, ("room", "robots"))
    top["seed"] = int(_num(top["seed"], f"{where}.seed", 0, 2**32 - 1, integer=True))
    top["fps"] = _num(top["fps"], f"{where}.fps", 1, 200)
    top["duration_s"] = _num(top["duration_s"], f"{where}.duration_s", 0.01, 3600)
    room = _obj(top["room"], f"{where}.room", {"width_cm": None, "depth_cm": None},
                ("width_cm", "depth_cm"))
    for k in room:
        room[k] = _num(room[k], f"{where}.room.{k}", 4 * BODY_RADIUS_CM, 10000)
    top["room"] = room
    cam = _obj(top["camera"], f"{where}.camera", dict(DEFAULT_SCENARIO["camera"],
                                                       x_cm=room["width_cm"] / 2), ())
    for k in ("width_px", "height_px"):
        cam[k] = int(_num(cam[k], f"{where}.camera.{k}", 8, 4096, integer=True))
        if cam[k] % 2:
            raise ScenarioError(f"{where}.camera.{k}: {cam[k]} is odd (the Bayer stream "
                                "needs even sizes)")
    cam["height_cm"] = _num(cam["height_cm"], f"{where}.camera.height_cm", 20, 1000)
    cam["tilt_deg"] = _num(cam["tilt_deg"], f"{where}.camera.tilt_deg", 0, 80)
    cam["focal_mm"] = _num(cam["focal_mm"], f"{where}.camera.focal_mm", 0.5, 100)
    for k in ("x_cm", "y_cm"):
        cam[k] = _num(cam[k], f"{where}.camera.{k}", -10000, 10000)
    top["camera"] = cam
    robots = top["robots"]
    if not isinstance(robots, list) or len(robots) != 3:
        raise ScenarioError(f"{where}.robots: expected a list of 3 robots (leader, right, "
                            f"left), got {len(robots) if isinstance(robots, list) else robots!r}")
    out = []
    for i, r in enumerate(robots):
        w = f"{where}.robots[{i}]"
        r = _obj(r, w, {"name": None, "x_cm": None, "y_cm": None, "heading_deg": 90.0,
                        "speed_cm_s": 10}, ("name", "x_cm", "y_cm"))
        if not isinstance(r["name"], str) or not r["name"]:
            raise ScenarioError(f"{w}.name: expected a non-empty string")
        for k in ("x_cm", "y_cm", "heading_deg"):
            r[k] = float(_num(r[k], f"{w}.{k}"))
        sp = _num(r["speed_cm_s"], f"{w}.speed_cm_s")
        if float(sp) not in SPEEDS:
            raise ScenarioError(f"{w}.speed_cm_s: {sp} cm/s is not an Eyebot speed "
                                f"({', '.join(f'{s:g}' for s in SPEEDS)})")
        r["speed_cm_s"] = float(sp)
        for k, lim in (("x_cm", room["width_cm"]), ("y_cm", room["depth_cm"])):
            if not BODY_RADIUS_CM <= r[k] <= lim - BODY_RADIUS_CM:
                raise ScenarioError(f"{w}.{k}: {r[k]:g} cm puts the robot (radius "
                                    f"{BODY_RADIUS_CM:g} cm) outside the room (0..{lim:g} cm)")
        out.append(r)
    names = [r["name"] for r in out]
    if len(set(names)) != 3:
        raise ScenarioError(f"{where}.robots: names repeat ({', '.join(names)})")
    for i in range(3):
        for j in range(i):
            d = math.hypot(out[i]["x_cm"] - out[j]["x_cm"], out[i]["y_cm"] - out[j]["y_cm"])
            if d < 2 * BODY_RADIUS_CM:
                raise ScenarioError(f"{where}.robots[{i}]: overlaps robots[{j}] ({d:.1f} cm "
                                    f"apart, bodies {2 * BODY_RADIUS_CM:g} cm)")
    top["robots"] = out
    return top


def load_scenario(path: str | Path, check=None) -> dict:
    """Read and check a scenario file (``check``: the checking function, default
    :func:`check_scenario`; models/loop.py passes its own, which adds the loop's fields)."""
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as e:
        raise ScenarioError(f"{p}: cannot read ({e.strerror})") from None
    try:
        sc = json.loads(text)
    except json.JSONDecodeError as e:
        raise ScenarioError(f"{p}: not JSON ({e.msg} at line {e.lineno})") from None
    return (check or check_scenario)(sc, where=str(p))


# the robot's side of the command table: RC-5 command -> (motion or None, speed or None)
def _actions() -> dict[int, tuple[str | None, float | None]]:
    out = {}
    for i, name, _, _ in rc5.COMMANDS:
        code = rc5.word(i, 0) & 0x3F
        if name in CMDS:
            out[code] = (name, None)
        elif name.startswith("speed_"):
            out[code] = (None, float(name.split("_")[1]))
        elif name == "start":
            out[code] = ("straight", None)
        else:
            raise AssertionError(name)
    return out


@dataclass
class _Channel:
    t: list = field(default_factory=list)       # buffered edges not decoded yet
    lv: list = field(default_factory=list)
    last_toggle: int | None = None


@dataclass
class Room:
    scenario: dict
    log: list = field(default_factory=list)     # (time, robot, event, detail)

    def __post_init__(self):
        self.scenario = check_scenario(self.scenario)
        sc = self.scenario
        self.t = 0.0
        self.bots = [Eyebot(r["x_cm"], r["y_cm"], math.radians(r["heading_deg"]),
                            speed=r["speed_cm_s"],
                            seed=int(np.random.SeedSequence([sc["seed"], i]).generate_state(1)[0]))
                     for i, r in enumerate(sc["robots"])]
        self.names = [r["name"] for r in sc["robots"]]
        self.ch = [_Channel() for _ in self.bots]
        self.actions = _actions()
        self.trace = [[(0.0, b.x, b.y, b.th)] for b in self.bots]
        self.idle_s = 6 * rc5_rx.UNIT_S

    # ---- the IR link
    def ir(self, robot: int, t: Sequence[float], levels: Sequence[int]) -> None:
        """Edges of robot ``robot``'s IR pin (seconds, the level after each edge), in order
        and not before the last ones given."""
        c = self.ch[robot]
        t = [float(x) for x in t]
        if c.t and t and t[0] < c.t[-1]:
            raise ValueError(f"robot {robot}: IR edges go back in time ({t[0]} < {c.t[-1]})")
        c.t += t
        c.lv += [int(v) for v in levels]

    def _pending_frames(self, now: float) -> list[tuple[float, int, rc5_rx.RxFrame | rc5_rx.Rejected]]:
        """Decode every channel's frames that an idle space has closed by ``now``."""
        out = []
        for i, c in enumerate(self.ch):
            if not c.t:
                continue
            t = np.array(c.t)
            t = t[:int(np.searchsorted(t, now, side="right"))]     # edges seen by now
            if not t.size:
                continue
            # the last edge after which an idle space has passed by now
            gaps = np.nonzero(np.diff(np.append(t, now)) >= self.idle_s)[0]
            if not gaps.size:
                continue
            k = int(gaps[-1]) + 1                       # edges [0, k) are closed frames
            if c.lv[k - 1] != 0:                        # still on: not closed
                continue
            rx = rc5_rx.decode(t[:k], c.lv[:k])
            # a frame is complete 27 half bits after its first mark's rising edge (the end of
            # its last half bit, whatever its level): the command is given then
            for m in rx.frames + rx.rejected:
                out.append((m.t_start + 27 * rc5_rx.UNIT_S, i, m))
            del c.t[:k], c.lv[:k]
        out.sort(key=lambda x: (x[0], x[1]))
        return out

    def _apply(self, te: float, i: int, m) -> None:
        c, b = self.ch[i], self.bots[i]
        if isinstance(m, rc5_rx.Rejected):
            self.log.append((te, self.names[i], "rejected", f"{m.reason}: {m.detail}"))
            return
        if m.toggle == c.last_toggle:
            self.log.append((te, self.names[i], "repeat", f"0x{m.word:04X}"))
            return
        c.last_toggle = m.toggle
        act = self.actions.get(m.command)
        if act is None or m.address != rc5.ADDRESS:
            self.log.append((te, self.names[i], "unknown", f"0x{m.word:04X}"))
            return
        motion, speed = act
        if motion is None:
            motion = b.queue[-1][1] if b.queue else b.cmd
        b.command(motion, speed)
        self.log.append((te, self.names[i], "command", f"0x{m.word:04X} {motion}"
                         + (f" {speed:g} cm/s" if speed else "")))

    # ---- time
    def step(self, dt: float) -> None:
        """Advance every robot by ``dt`` seconds, applying the IR commands decoded on the way
        at the time their frame ended."""
        t_end = self.t + dt
        for te, i, m in self._pending_frames(t_end):
            te = max(te, self.bots[i].t)
            if te > t_end:
                continue
            self.bots[i].step(te - self.bots[i].t)
            self._apply(te, i, m)
        for i, b in enumerate(self.bots):
            b.step(t_end - b.t)
            self.trace[i].append((t_end, b.x, b.y, b.th))
        self.t = t_end

    def poses(self) -> list[tuple[float, float, float]]:
        """(x cm, y cm, heading deg) of each robot."""
        return [(b.x, b.y, math.degrees(b.th)) for b in self.bots]

    def outside(self) -> list[str]:
        w, d = self.scenario["room"]["width_cm"], self.scenario["room"]["depth_cm"]
        return [n for n, b in zip(self.names, self.bots)
                if not (BODY_RADIUS_CM <= b.x <= w - BODY_RADIUS_CM
                        and BODY_RADIUS_CM <= b.y <= d - BODY_RADIUS_CM)]

    # ---- the camera
    def camera(self):
        from models.camera import Camera
        c = self.scenario["camera"]
        return Camera(height_cm=c["height_cm"], tilt_deg=c["tilt_deg"], focal_mm=c["focal_mm"],
                      pixel_pitch_um=4.4 * 1280.0 / c["width_px"], width_px=c["width_px"],
                      height_px=c["height_px"], x_cm=c["x_cm"], y_cm=c["y_cm"])

    def scene(self, frame: int = 0, **overrides):
        """The current poses as a :class:`models.render.Scene` (sensor noise seeded by the
        scenario's seed and the frame number; the floor texture fixed for the run)."""
        from models.render import Robot, Scene
        robots = [Robot(x, y, th, body_radius_cm=BODY_RADIUS_CM) for x, y, th in self.poses()]
        kw = dict(camera=self.camera(), robots=robots, floor="carpet", light_gradient=0.25,
                  gradient_deg=30.0, shadow=0.5, noise_sigma=6.0, shot_noise=0.5,
                  seed=(self.scenario["seed"] * 100003 + frame) % (2**32),
                  texture_seed=self.scenario["seed"])
        kw.update(overrides)
        return Scene(**kw)

    def render(self, frame: int = 0, **overrides):
        from models.render import render
        return render(self.scene(frame, **overrides))
