"""The formation model steering the room's robots with ideal measurements (docs/formation.md).

models/room.py's three Eyebots (reaction delay, pose noise, seeded) are driven by
models/formation.py's :class:`Formation`; each frame the tracker's records are made from the true
poses as the tracker would report them (the blue disc projected with models/camera.py: the box
of the pixels whose centres lie inside its exact image, xmin = ceil(umin), xmax = floor(umax);
locked, never lost) and the PPIR results by models/ppir.py on those boxes (models/tracker.py
ppir_inputs). A command the controller sends is given to the robot at once (its reaction delay
still applies; the IR frame's own 25 ms is not modelled: the closed loop with the RTL pin and
the receiver is the `loop` branch's). No rendering.

Reported per run: time of the maintenance start, time to form (from the start of maintenance
until both followers stay within half a label, 3 cm, of their slot for 1 s), and while held
(after forming) the slot error RMS / max per follower (cm: the follower's distance to its slot
beside/behind the leader's true pose), and the lateral spacing RMS error (line: |lateral
offset| - 24 cm).

    python scripts/formation_sim.py [--shape line] [--seeds 1 2 3] [--duration 40] [--json F]
"""
from __future__ import annotations

import argparse
import copy
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from models import formation as FM  # noqa: E402
from models import tracker as TR  # noqa: E402
from models import ppir as PP  # noqa: E402
from models.robot import SPEEDS, LABEL_CM  # noqa: E402
from models.room import Room, DEFAULT_SCENARIO  # noqa: E402


class _Res:
    def __init__(self, ok, robots):
        self.ok, self.robots = ok, robots


def ideal_records(cam, poses, label_h_cm=12.0, disc_r_cm=3.0):
    """The tracker's per-robot record fields from true poses [(x, y, heading deg)]."""
    recs = []
    for x, y, _ in poses:
        try:
            e = cam.disc_extent((x, y, label_h_cm), disc_r_cm)
        except ValueError:
            e = None
        if e is None or e.umin < -0.5 or e.vmin < -0.5 or e.umax > cam.width_px - 0.5 \
                or e.vmax > cam.height_px - 0.5:
            recs.append(dict(locked=1, lost=1, count=0, xmin=0, xmax=0, ymin=0, ymax=0,
                             cx=0, cy=0, w=0, l=0))
            continue
        x0, x1 = math.ceil(e.umin), math.floor(e.umax)
        y0, y1 = math.ceil(e.vmin), math.floor(e.vmax)
        recs.append(dict(locked=1, lost=0, count=(x1 - x0 + 1) * (y1 - y0 + 1), xmin=x0,
                         xmax=x1, ymin=y0, ymax=y1, cx=(x0 + x1) >> 1, cy=(y0 + y1) >> 1,
                         w=x1 - x0 + 1, l=y1 - y0 + 1))
    return recs


def ideal_ppir(recs, settings=None):
    s = settings or TR.BASE
    res = _Res(True, [dict(r, ok=1) for r in recs])
    out = [None, None]
    for f, pin in TR.ppir_inputs(res, s):
        r = PP.ppir_int(pin.x0, pin.y0, pin.x1, pin.y1, pin.d, pin.s, pin.n, pin.triangle,
                        pin.beta_x100)
        out[f] = dict(rv=r["Rv"], rh=r["Rh"])
    return res, out


def slot(leader, lat_cm, lon_cm):
    x, y, th = leader
    t = math.radians(th)
    ux, uy = math.cos(t), math.sin(t)
    return x + lon_cm * ux + lat_cm * uy, y + lon_cm * uy - lat_cm * ux


# The room's default scenario with the followers 8 cm further forward: at y = 20 cm their labels
# reach below the default camera's last row (v = 128.0 > 127.5), so the tracker would not see them.
SCENARIO = copy.deepcopy(DEFAULT_SCENARIO)
SCENARIO["robots"][1]["y_cm"] = SCENARIO["robots"][2]["y_cm"] = 28.0


def run(seed=1, shape=0, duration=40.0, settings=None, scenario=None, log=False, size=None):
    sc = copy.deepcopy(scenario or SCENARIO)
    if size:
        sc["camera"]["width_px"], sc["camera"]["height_px"] = size
    sc["seed"] = seed
    sc["duration_s"] = duration
    room = Room(sc)
    cam = room.camera()
    fps = sc["fps"]
    st = dict(enable=1, shape=shape)
    st.update(settings or {})
    ctl = FM.Formation(st)
    offs = FM.follower_offsets(shape, ctl.settings.spacing, ctl.settings.ac)
    n = int(round(duration * fps))
    t_go = None
    errs = [[], []]
    lat_err = [[], []]
    phases = []
    sends = 0
    for k in range(n):
        poses = room.poses()
        recs = ideal_records(cam, poses)
        res, pp = ideal_ppir(recs)
        out = ctl.frame(res, pp)
        phases.append([o["phase"] for o in out])
        if t_go is None and out[0]["phase"] == "maintain":
            t_go = k / fps
        for i, o in enumerate(out):
            if o["send"]:
                sends += 1
                c = o["cmd"]
                b = room.bots[i]
                if c < 4:
                    b.command(FM.MOTIONS[c])
                else:
                    mo = b.queue[-1][1] if b.queue else b.cmd
                    b.command(mo, SPEEDS[c - 4])
        if t_go is not None:
            for f in range(2):
                lat, lon = offs[f]
                sx, sy = slot(poses[0], lat / 100 * LABEL_CM, lon / 100 * LABEL_CM)
                fx, fy, _ = poses[f + 1]
                errs[f].append(math.hypot(fx - sx, fy - sy))
                x, y, th = poses[0]
                t = math.radians(th)
                lat_err[f].append(abs((fx - x) * math.sin(t) - (fy - y) * math.cos(t))
                                  - abs(lat) / 100 * LABEL_CM)
        if log and k % fps == 0:
            print(k / fps, [o["phase"] for o in out], [o["motion"] for o in out],
                  [o.get("b") for o in out[1:]], [f"{p[0]:.0f},{p[1]:.0f},{p[2]:.0f}" for p in poses])
        room.step(1.0 / fps)
    out = dict(seed=seed, shape=FM.SHAPE_NAMES[shape], duration_s=duration, fps=fps,
               t_maintain_s=t_go, commands=sends, outside=room.outside())
    if t_go is None:
        out.update(formed=False)
        return out
    e = np.array(errs).T                       # (frames, 2)
    tail = e[int(5 * fps):]
    if len(tail):
        out.update(rms_after_5s_cm=[round(float(np.sqrt((tail[:, f] ** 2).mean())), 2)
                                    for f in range(2)])
    ok = (e < 0.5 * LABEL_CM).all(axis=1)
    hold = int(fps)
    t_form = None
    for k in range(len(ok) - hold):
        if ok[k:k + hold].all():
            t_form = k
            break
    out.update(formed=t_form is not None)
    if t_form is not None:
        h = e[t_form:]
        la = np.array(lat_err).T[t_form:]
        out.update(t_form_s=round(t_form / fps, 2), held_s=round(len(h) / fps, 2),
                   slot_rms_cm=[round(float(np.sqrt((h[:, f] ** 2).mean())), 2) for f in range(2)],
                   slot_max_cm=[round(float(h[:, f].max()), 2) for f in range(2)],
                   lateral_rms_cm=[round(float(np.sqrt((la[:, f] ** 2).mean())), 2)
                                   for f in range(2)])
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--shape", default="line", choices=FM.SHAPE_NAMES)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--log", action="store_true")
    ap.add_argument("--size", type=int, nargs=2, metavar=("W", "H"), help="camera pixels")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a formation setting (models.formation.Settings)")
    a = ap.parse_args(argv)
    t0 = time.process_time()
    st = {}
    for kv in a.set:
        k, _, v = kv.partition("=")
        st[k] = int(v)
    rows = [run(s, FM.SHAPE_NAMES.index(a.shape), a.duration, st, log=a.log, size=a.size)
            for s in a.seeds]
    for r in rows:
        print(json.dumps(r))
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1) + "\n")
    print(f"# {len(rows)} runs, {time.process_time() - t0:.1f} CPU s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
