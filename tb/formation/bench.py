"""Run the formation-controller bench (tb/formation/) from tests and scripts.

:func:`run_formation` writes the job (steps of tracker records, PPIR results and settings, or
resets; see tb/formation/test_formation.py) and runs it; :func:`room_steps` makes a scripted
closed-loop sequence from the room's robots driven by the model (ideal measurements,
scripts/formation_sim.py), :func:`random_steps` random records and settings.
"""
from __future__ import annotations

import copy
import json
import random
from pathlib import Path

from models import formation as FM
from tb.runner import TB, hdl, rtl, run

SOURCES = (hdl("clk_gen", "stream_monitor")
           + rtl("formation", "formation_head", "formation_speed", "sbala", "sbala_div",
                 "sbala_hypot", "sbala_lut", "sbala_turn1", "sbala_turn2", "sbala_fsm")
           + [TB / "formation/tb_formation.v"])
X_W, Y_W = 8, 7          # the bench's tracker widths: frames up to 256 x 128


WIDE = (11, 10)          # the thesis' 1280x1024 widths (rtl/formation.v's defaults)


def run_formation(sim: str, steps: list, work: Path, run_name: str, env: dict | None = None,
                  widths: tuple[int, int] = (X_W, Y_W), **kw) -> Path:
    """Run the steps on the bench built with the tracker widths ``widths`` (X_W, Y_W)."""
    xw, yw = widths
    job = Path(work) / f"{run_name}-job.json"
    job.write_text(json.dumps({"x_w": xw, "y_w": yw, "steps": steps}))
    e = {"FC_JOB": str(job)}
    e.update(env or {})
    name = "formation" if widths == (X_W, Y_W) else f"formation-{xw}x{yw}"
    return run(sim, "tb_formation", SOURCES, "tb.formation.test_formation", name=name,
               parameters={"X_W": xw, "Y_W": yw}, plusargs=["+mon_out=mon_out.bin"],
               extra_env=e, run_name=run_name, **kw)


def settings(**kw) -> dict:
    s = FM.Settings().as_dict()
    s.update(kw)
    return FM.Settings(**s).check().as_dict()


def room_steps(frames: int, schedule: dict | None = None, seed: int = 1,
               events: dict | None = None, idle: int = 0) -> list:
    """``frames`` frames of the room's robots driven by the model. ``schedule``: {frame:
    settings changes}; ``events``: {frame: callable(res, ppir) -> (res, ppir)} edits of that
    frame's measurements (lost robots, PPIR missing, a malformed frame) or "reset"."""
    from scripts import formation_sim as FSIM
    from models.room import Room
    sc = copy.deepcopy(FSIM.SCENARIO)
    sc["seed"] = seed
    room = Room(sc)
    cam = room.camera()
    st = settings(enable=1)
    ctl = FM.Formation(st)
    steps = []
    for k in range(frames):
        if schedule and k in schedule:
            st = settings(**{**st, **schedule[k]})
            ctl.settings = FM.Settings(**st)
        recs = FSIM.ideal_records(cam, room.poses())
        res, pp = FSIM.ideal_ppir(recs)
        rd = {"ok": 1, "robots": [dict(r, ok=1) for r in res.robots]}
        note = ""
        ev = (events or {}).get(k)
        if ev == "reset":
            steps.append({"reset": 1})
            ctl = FM.Formation(st)
        elif ev is not None:
            rd, pp, note = ev(rd, pp)
        out = ctl.frame(_Res(rd), pp)
        steps.append({"res": rd, "ppir": pp, "settings": dict(st), "idle": idle,
                      "note": f"room frame {k} {note}"})
        for i, o in enumerate(out):
            if o["send"]:
                c = o["cmd"]
                b = room.bots[i]
                if c < 4:
                    b.command(FM.MOTIONS[c])
                else:
                    from models.robot import SPEEDS
                    b.command(b.queue[-1][1] if b.queue else b.cmd, SPEEDS[c - 4])
        room.step(1.0 / sc["fps"])
    return steps


class _Res:
    def __init__(self, d):
        self.ok, self.robots = bool(d["ok"]), d["robots"]


def random_steps(n: int, seed: int = 1, widths: tuple[int, int] = (X_W, Y_W)) -> list:
    """Random records (boxes anywhere in a 2^X_W x 2^Y_W frame, locked / lost / ok at random,
    PPIR present or not with any 16-bit ratios) and random settings."""
    X_W, Y_W = widths
    rng = random.Random(seed)
    steps = []
    st = settings(enable=1)
    for k in range(n):
        if rng.random() < 0.1:
            st = settings(enable=int(rng.random() < 0.9), shape=rng.randrange(5),
                          spacing=rng.randrange(1 << 14), ac=rng.randrange(1 << 14),
                          r0=rng.randrange(1 << 14), t_reset=rng.randrange(1 << 10),
                          lead_speed=rng.randrange(5), head_min=rng.randrange(256),
                          head0_m=rng.randrange(1 << 11), head0_nx=rng.randrange(2),
                          head0_ny=rng.randrange(2), start_gap=rng.randrange(256),
                          cmd_gap=rng.randrange(16), lost_max=rng.randrange(256))
        robots = []
        for r in range(3):
            x0 = rng.randrange(1 << X_W)
            x1 = min((1 << X_W) - 1, x0 + rng.choice([0, 1, 3, 7, 15, 60, 300]))
            y0 = rng.randrange(1 << Y_W)
            y1 = min((1 << Y_W) - 1, y0 + rng.choice([0, 1, 3, 7, 15, 60, 300]))
            robots.append(dict(locked=int(rng.random() < 0.9), lost=int(rng.random() < 0.1),
                               xmin=x0, xmax=x1, ymin=y0, ymax=y1, w=x1 - x0 + 1, l=y1 - y0 + 1))
        pp = [dict(rv=rng.randrange(1 << 16) if rng.random() < 0.2 else rng.randrange(900),
                   rh=rng.randrange(1 << 16) if rng.random() < 0.2 else rng.randrange(900))
              if rng.random() < 0.85 else None for _ in range(2)]
        steps.append({"res": {"ok": int(rng.random() < 0.95), "robots": robots}, "ppir": pp,
                      "settings": dict(st), "idle": rng.choice([0, 0, 1, 5]),
                      "note": f"random frame {k}"})
    return steps
