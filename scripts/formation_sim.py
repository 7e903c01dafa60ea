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
    for f, pin in TR.ppir_inputs(res, s, edge_w=0, edge_l=0):     # exact boxes: no edge lost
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


FORM_CM = LABEL_CM           # "formed": both followers within one label of their slot ...
FORM_HOLD_S = 1.0            # ... for one second
SETTLE_S = 5.0               # the hold figures start this long after the leader's start


def run(seed=1, shape=0, duration=18.0, settings=None, scenario=None, log=False, size=None,
        leader_y=None, at_standby=False, ppir_tri=(0, 0), tol_steps=FM.TOL_STEPS):
    """One run; returns its figures (see the module docstring). ``at_standby``: the followers
    start on their standby points (so the run measures the maintenance of the shape alone)."""
    sc = copy.deepcopy(scenario or SCENARIO)
    if leader_y is not None:
        sc["robots"][0]["y_cm"] = float(leader_y)
    if at_standby:
        s0 = FM.Settings(**{k: v for k, v in (settings or {}).items()})
        le = sc["robots"][0]
        for f, (lat, lon) in enumerate(FM.follower_offsets(shape, s0.spacing, s0.ac)):
            x, y = slot((le["x_cm"], le["y_cm"], le["heading_deg"]), lat / 100 * LABEL_CM,
                        lon / 100 * LABEL_CM)
            sc["robots"][f + 1].update(x_cm=x, y_cm=y, heading_deg=le["heading_deg"])
    if size:
        sc["camera"]["width_px"], sc["camera"]["height_px"] = size
    sc["seed"] = seed
    sc["duration_s"] = duration
    room = Room(sc)
    cam = room.camera()
    fps = sc["fps"]
    st = dict(enable=1, shape=shape)
    st.update(settings or {})
    ctl = FM.Formation(st, tol_steps=tol_steps)
    offs = FM.follower_offsets(shape, ctl.settings.spacing, ctl.settings.ac)
    n = int(round(duration * fps))
    k_go = k_ready = None
    rows = []                       # per maintenance frame: per follower (slot, lat, lon) cm
    sends = 0
    in_view = True
    for k in range(n):
        poses = room.poses()
        recs = ideal_records(cam, poses)
        if any(r["lost"] for r in recs):
            in_view = False
        res, pp = ideal_ppir(recs, dict(TR.BASE, ppir_tri=tuple(ppir_tri)))
        out = ctl.frame(res, pp)
        if k_ready is None and out[2]["phase"] == "ready":
            k_ready = k
        if k_go is None and out[0]["phase"] == "maintain":
            k_go = k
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
        if k_go is not None and in_view:
            x, y, th = poses[0]
            t = math.radians(th)
            ux, uy = math.cos(t), math.sin(t)
            row = []
            for f in range(2):
                lat, lon = (v / 100 * LABEL_CM for v in offs[f])
                sx, sy = slot(poses[0], lat, lon)
                fx, fy, _ = poses[f + 1]
                flat = (fx - x) * uy - (fy - y) * ux
                flon = (fx - x) * ux + (fy - y) * uy
                row.append((math.hypot(fx - sx, fy - sy), flat - lat, flon - lon))
            rows.append(row)
        if log and k % fps == 0:
            print(k / fps, [o["phase"] for o in out], [o["motion"] for o in out],
                  [o.get("b") for o in out[1:]],
                  [f"{p[0]:.0f},{p[1]:.0f},{p[2]:.0f}" for p in poses])
        room.step(1.0 / fps)
    out = dict(seed=seed, shape=FM.SHAPE_NAMES[shape], camera=[cam.width_px, cam.height_px],
               fps=fps, t_ready_s=None if k_ready is None else round(k_ready / fps, 2),
               t_start_s=None if k_go is None else round(k_go / fps, 2),
               ir_commands=sends, outside=room.outside())
    if not rows:
        return dict(out, formed=False)
    e = np.array(rows)                              # (frames, follower, (slot, lat, lon))
    ok = (e[:, :, 0] < FORM_CM).all(axis=1)
    hold = int(round(FORM_HOLD_S * fps))
    k_form = next((k for k in range(len(ok) - hold + 1) if ok[k:k + hold].all()), None)
    out.update(formed=k_form is not None, maintained_s=round(len(e) / fps, 2),
               t_form_s=None if k_form is None else round(k_form / fps, 2))
    h = e[int(SETTLE_S * fps):]
    if len(h):
        rms = lambda a: [round(float(np.sqrt((a[:, f] ** 2).mean())), 2) for f in range(2)]  # noqa: E731
        out.update(hold_s=round(len(h) / fps, 2), slot_rms_cm=rms(h[:, :, 0]),
                   slot_max_cm=[round(float(h[:, f, 0].max()), 2) for f in range(2)],
                   lateral_rms_cm=rms(h[:, :, 1]), longitudinal_rms_cm=rms(h[:, :, 2]))
    return out


DOC = Path(__file__).resolve().parents[1] / "docs" / "formation.md"
BEGIN, END = "<!-- formation_sim: begin -->", "<!-- formation_sim: end -->"
# (label, shape, kwargs of run, seeds)
DOC_CASES = (
    ("line from the docks, 160x128 (default settings)", 0, {}, (1, 2, 3, 4, 5)),
    ("line from the docks, 640x512", 0, dict(size=(640, 512)), (1, 2, 3)),
    ("line from the docks, 160x128, Y's T_reset 1.5 s (51 frames)", 0,
     dict(settings=dict(t_reset=51)), (1, 2, 3)),
    ("line from standby, leader at y 90", 0, dict(leader_y=90, at_standby=True), (1, 2, 3)),
    ("column from standby, leader at y 90", 1, dict(leader_y=90, at_standby=True), (1, 2, 3)),
    ("wedge from standby, leader at y 90", 2, dict(leader_y=90, at_standby=True), (1, 2, 3)),
    ("square from standby, leader at y 90", 3, dict(leader_y=90, at_standby=True), (1, 2, 3)),
    ("diamond from standby, leader at y 90", 4, dict(leader_y=90, at_standby=True), (1, 2, 3)),
    ("column from the docks, leader at y 90", 1, dict(leader_y=90), (1, 2, 3)),
    ("wedge from the docks, leader at y 90", 2, dict(leader_y=90), (1, 2, 3)),
    ("square from the docks, leader at y 90", 3, dict(leader_y=90), (1, 2, 3)),
    ("diamond from the docks, leader at y 90", 4, dict(leader_y=90), (1, 2, 3)),
    ("line from the docks, 160x128, SBALA's own tolerance (TOL_STEPS 1)", 0,
     dict(tol_steps=1), (1, 2, 3)),
    ("column from the docks, leader at y 90, TOL_STEPS 1", 1, dict(leader_y=90, tol_steps=1),
     (1, 2, 3)),
)


def _f(v, nd=1):
    return "-" if v is None else f"{v:.{nd}f}"


def doc_table() -> tuple[str, float]:
    t0 = time.process_time()
    lines = ["| case | seed | leader starts (s) | formed | time to form (s) | hold window (s) | slot RMS R / L "
             "(cm) | slot max R / L (cm) | lateral RMS R / L (cm) | longitudinal RMS R / L (cm) "
             "| IR commands |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, shape, kw, seeds in DOC_CASES:
        for sd in seeds:
            r = run(sd, shape, **kw)

            def pair(k):
                v = r.get(k)
                return "-" if v is None else f"{v[0]:.1f} / {v[1]:.1f}"
            lines.append(f"| {label} | {sd} | {_f(r['t_start_s'])} | "
                         f"{'yes' if r['formed'] else 'no'} | {_f(r.get('t_form_s'))} | "
                         f"{_f(r.get('hold_s'))} | {pair('slot_rms_cm')} | {pair('slot_max_cm')} | "
                         f"{pair('lateral_rms_cm')} | {pair('longitudinal_rms_cm')} | "
                         f"{r['ir_commands']} |")
    return "\n".join(lines), time.process_time() - t0


def write_doc() -> int:
    from tb.docstamp import stamped
    text = DOC.read_text()
    if BEGIN not in text or END not in text:
        print(f"{DOC}: no {BEGIN} ... {END} block", file=sys.stderr)
        return 2
    table, cpu = doc_table()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    block = (f"{BEGIN}\n{table}\n\n{cpu:.0f} CPU seconds for the {sum(len(c[3]) for c in DOC_CASES)} "
             f"runs (model only, no RTL), one core of the 2-core machine shared with other "
             f"sessions.\n{END}")
    DOC.write_text(stamped("docs/formation.md", head + block + tail))
    print(f"wrote {DOC}")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--doc", action="store_true",
                    help="rewrite the figures block of docs/formation.md (and its stamp)")
    ap.add_argument("--shape", default="line", choices=FM.SHAPE_NAMES)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--duration", type=float, default=18.0)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--log", action="store_true")
    ap.add_argument("--size", type=int, nargs=2, metavar=("W", "H"), help="camera pixels")
    ap.add_argument("--ppir-tri", type=int, nargs=2, default=(0, 0), metavar=("F1", "F2"),
                    help="the PPIR's triangle flags (virtual width) of the two followers")
    ap.add_argument("--at-standby", action="store_true",
                    help="the followers start on their standby points (maintenance alone)")
    ap.add_argument("--leader-y", type=float, help="the leader's start y (cm; default 40: "
                    "the shapes with followers behind need about 90 to keep them in view)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a formation setting (models.formation.Settings)")
    a = ap.parse_args(argv)
    if a.doc:
        return write_doc()
    t0 = time.process_time()
    st = {}
    for kv in a.set:
        k, _, v = kv.partition("=")
        st[k] = int(v)
    rows = [run(s, FM.SHAPE_NAMES.index(a.shape), a.duration, st, log=a.log, size=a.size,
                leader_y=a.leader_y, at_standby=a.at_standby, ppir_tri=a.ppir_tri)
            for s in a.seeds]
    for r in rows:
        print(json.dumps(r))
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1) + "\n")
    print(f"# {len(rows)} runs, {time.process_time() - t0:.1f} CPU s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
