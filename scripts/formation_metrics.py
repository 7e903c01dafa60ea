#!/usr/bin/env python3
"""Formation metrics of the closed loop (models/loop.py) for the shapes and several seeds,
beside Y's reported behaviour (Yu 2011 7.4): writes docs/formation_metrics.md.

    python scripts/formation_metrics.py                       model in the loop, every shape
                                                              x SEEDS, plus the RTL
                                                              (Verilator) on the line, seed 1
    python scripts/formation_metrics.py --print               print the table, write nothing
    python scripts/formation_metrics.py --shapes line --seeds 1 2 --rtl none

Each run is models/loop.py's closed loop: the room (three Eyebots, reaction delay 0.3..0.5 s,
pose noise, seeded), the camera rendering every frame, the chip (models.chip.ChipModel: the
chained golden models of the whole chip; with ``--rtl``, the RTL through tb.chip) deciding the
commands, sent over the RC-5 link and decoded by the receiver model. The metrics come from the
room's true poses, not from the chip's measurements (models/loop.py metrics): time to
establish the formation (both followers within one label of their targets for 2 s), spacing
error RMS and max per follower during maintenance (from establishment to the end), final
heading error, IR commands per second, contacts and robots that left the room or the picture.
The scenarios: models/loop.py scenario_for(shape, seed) (the demo's camera, resolution, frame
rate and duration; the start positions per shape).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import loop as L  # noqa: E402
from models import tracker as TR  # noqa: E402

DOC = ROOT / "docs" / "formation_metrics.md"
SHAPES = ("line", "column", "wedge", "square", "diamond")
DEFAULT_SHAPES = SHAPES
SEEDS = (1, 2, 3)

# Y 7.4 (what the thesis reports of its experiments; no figures beyond these)
Y_REPORTED = [
    ("set-up", "TRDB-D5M camera at 34 frames/s, about 45 deg to the floor; 6 cm blue labels; "
               "spacing 24 cm (4 labels) from the leader's centre to point A; turning radius "
               "12 cm; leader and followers at 10 cm/s; lagging 12 / 15 cm/s, leading "
               "7 / 5 cm/s; T_reset 1.5 s"),
    ("initialisation", "each follower pursues its standby point with SBALA (L, S, R without "
                       "interruption) and stops within about one label of it; this 'might make "
                       "the follower stop before the destination with less accuracy and keep a "
                       "deviation angle'; start order leader, right, left"),
    ("two robots, line", "the follower caught up with the leader in line formation; a turn "
                         "to the wrong side at the start of following (blamed on a PPIR "
                         "mis-measurement) was corrected quickly (Fig. 7.5)"),
    ("three robots, line", "both followers initialised in turn; the left one, last to set "
                           "out, accelerated with the speed control, caught up and kept the "
                           "line (Fig. 7.6 (a)-(h)); no spacing error, time or count is given"),
    ("other shapes", "described as possible within the clearance rectangle (column, wedge, "
                     "square, diamond); no experiment reported"),
]


def one(args) -> dict:
    shape, seed, engine, sim = args
    sc = L.scenario_for(shape, seed)
    lp = L.ClosedLoop(sc)
    t0 = time.perf_counter()
    if engine == "model":
        lp.run(L.model_engine(lp))
    else:
        import tempfile
        with tempfile.TemporaryDirectory() as td:
            lp, _ = L.run_rtl(lp, sim, Path(td), run_name=f"metrics-{shape}-{seed}")
    m = L.metrics(lp)
    m.update(seed=seed, engine=engine if engine == "model" else f"rtl ({sim})",
             wall_s=round(time.perf_counter() - t0, 1))
    return m


def fmt(v, nd=1) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def table(runs: list[dict]) -> list[str]:
    rows = ["| shape | engine | seed | maintenance from s | established s | held | right RMS / max cm | left RMS / "
            "max cm | final heading error deg (right, left) | IR commands/s | contacts | left "
            "room / picture | wall s |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in runs:
        fr, fl = m["followers"]["right"], m["followers"]["left"]
        rows.append(
            f"| {m['shape']} | {m['engine']} | {m['seed']} | {fmt(m['maintenance_s'], 2)} | "
            f"{fmt(m['established_s'], 2)} | "
            + ("-" if m["held_share"] is None else f"{100 * m['held_share']:.0f} %") + " | "
            f"{fmt(fr.get('rms_cm'))} / {fmt(fr.get('max_cm'))} | "
            f"{fmt(fl.get('rms_cm'))} / {fmt(fl.get('max_cm'))} | "
            f"{fmt(fr['final_heading_error_deg'])}, {fmt(fl['final_heading_error_deg'])} | "
            f"{fmt(m['ir_commands_per_s'], 2)} | {m['contacts']} | "
            f"{m['left_room']} / {m['left_picture']} | {m['wall_s']:.0f} |")
    return rows


def summary(runs: list[dict]) -> list[str]:
    import numpy as np
    rows = ["| shape | engine | runs | established (of runs) | time to establish s, median "
            "(max) | spacing RMS cm, mean of followers (worst) | max cm (worst) | contacts | "
            "left room / picture |",
            "|---|---|---|---|---|---|---|---|---|"]
    keys = []
    for m in runs:
        k = (m["shape"], m["engine"])
        if k not in keys:
            keys.append(k)
    for k in keys:
        g = [m for m in runs if (m["shape"], m["engine"]) == k]
        est = [m["established_s"] for m in g if m["established_s"] is not None]
        rms = [f["rms_cm"] for m in g for f in m["followers"].values() if "rms_cm" in f]
        mx = [f["max_cm"] for m in g for f in m["followers"].values() if "max_cm" in f]
        rows.append(
            f"| {k[0]} | {k[1]} | {len(g)} | {len(est)} | "
            + (f"{np.median(est):.2f} ({max(est):.2f})" if est else "-") + " | "
            + (f"{np.mean(rms):.1f} ({max(rms):.1f})" if rms else "-") + " | "
            + (f"{max(mx):.1f}" if mx else "-") + " | "
            f"{sum(m['contacts'] for m in g)} | {sum(m['left_room'] for m in g)} / "
            f"{sum(m['left_picture'] for m in g)} |")
    return rows


def reading(runs: list[dict]) -> list[str]:
    """What the runs show, in sentences made from the figures."""
    out = []
    for shape in dict.fromkeys(m["shape"] for m in runs):
        g = [m for m in runs if m["shape"] == shape and m["engine"] == "model"]
        if not g:
            continue
        mt = [m["maintenance_s"] for m in g if m["maintenance_s"] is not None]
        est = [m for m in g if m["established_s"] is not None]
        held = [m["held_share"] for m in g if m["held_share"] is not None]
        s = (f"- **{shape}**: maintenance (both followers in the chip's maintain phase) reached "
             f"in {len(mt)} of {len(g)} runs"
             + (f", at {min(mt):.1f}..{max(mt):.1f} s" if mt else "")
             + f"; established (one label, {L.ESTABLISHED_S:g} s without a break) in "
             f"{len(est)}")
        if held:
            s += (f"; during maintenance both followers were within one label "
                  f"{100 * min(held):.0f}..{100 * max(held):.0f} % of the time")
        lat = [(m["followers"]["right"].get("lateral_mean_cm"),
                m["followers"]["left"].get("lateral_mean_cm")) for m in g
               if "lateral_mean_cm" in m["followers"]["right"]]
        if lat:
            s += ("; mean lateral error during maintenance (right positive) right "
                  + ", ".join(f"{a:+.1f}" for a, _ in lat) + " cm, left "
                  + ", ".join(f"{b:+.1f}" for _, b in lat) + " cm")
        s += f"; {sum(m['contacts'] for m in g)} contacts in all."
        out.append(s)
    for r in [m for m in runs if m["engine"] != "model"]:
        twin = [m for m in runs if m["engine"] == "model" and m["shape"] == r["shape"]
                and m["seed"] == r["seed"]]
        if twin:
            keys = [k for k in r if k not in ("engine", "wall_s")]
            same = all(r[k] == twin[0][k] for k in keys)
            out.append(f"- **{r['shape']}, seed {r['seed']}, {r['engine']}**: every figure "
                       + ("equal to the model-in-the-loop run of the same seed (the RTL "
                          "decides the same commands frame by frame; tests/test_loop.py checks "
                          "it clock for clock on a short run)." if same else
                          "DIFFERS from the model-in-the-loop run of the same seed."))
    return out


def ppir_check() -> list[str]:
    """The chip's lateral PPIR ratio against the truth with the followers at their line
    standby points (24 cm beside the leader) in the demo's picture: one frame of the models."""
    import copy
    sc = copy.deepcopy(L.DEMO_SCENARIO)
    y = sc["robots"][0]["y_cm"]
    x = sc["robots"][0]["x_cm"]
    s = sc["formation"]["spacing_labels"] * L.LABEL_CM
    for r, xx in zip(sc["robots"], (x, x + s, x - s)):
        r.update(x_cm=xx, y_cm=y)
    lp = L.ClosedLoop(sc, frames=2)
    eng = L.model_engine(lp)
    rows = []
    while not lp.done:
        p = lp.pose_array()[-1]                 # the poses the frame is rendered from
        o = eng.frame(lp.next_frame())
        r = lp._last_render.truth
        lp.apply(o)
    tr = o.records["tracker"]["robots"]
    for f, n in ((1, "right"), (2, "left")):
        pp = o.records["ppir"][f - 1]
        if pp is None:
            continue
        true = 100 * (abs(p[f, 0] - p[0, 0]) - L.LABEL_CM) / L.LABEL_CM
        rows.append(f"| {n} | {true:.0f} | {pp['rh']} | {100 * (pp['rh'] - true) / true:+.0f} % | "
                    f"{tr[f]['w']} + {TR.EDGE_W} / {r[f].disc_extent.width:.2f} | "
                    f"{tr[0]['w']} + {TR.EDGE_W} / {r[0].disc_extent.width:.2f} |")
    return (["| follower | true edge-to-edge lateral gap, label x100 | chip's Rh | error | "
             "follower label width px, box + given back / true | leader's |",
             "|---|---|---|---|---|---|"]
            + rows)


def edge_check(frames: int = 102) -> list[str]:
    """The chain's label boxes against the exact ones over the demo's first frames (line,
    seed 1, models in the loop): per robot the mean of each side's error in pixels, the
    chain's box minus the box of the pixels whose centres lie inside the exact projected disc
    (scripts/formation_sim.py ideal_records). The cause of models/tracker.py EDGE_W / EDGE_L."""
    import math
    import numpy as np
    sys.path.insert(0, str(ROOT / "scripts"))
    import formation_sim as FS
    lp = L.ClosedLoop(L.scenario_for("line", 1), frames=frames)
    eng = L.model_engine(lp)
    cam = lp.room.camera()
    err = []
    while not lp.done:
        poses = [(b.x, b.y, math.degrees(b.th)) for b in lp.room.bots]
        o = eng.frame(lp.next_frame())
        ideal = FS.ideal_records(cam, poses)
        rb = o.records["tracker"]["robots"]
        err.append([[rb[r][k] - ideal[r][k] for k in ("xmin", "xmax", "ymin", "ymax")]
                    + [int(rb[r]["locked"] and not rb[r]["lost"] and not ideal[r]["lost"])]
                    for r in range(3)])
        lp.apply(o)
    e = np.array(err, float)
    rows = ["| robot | frames | xmin | xmax | ymin | ymax | width lost | length lost |",
            "|---|---|---|---|---|---|---|---|"]
    for r, n in enumerate(lp.names):
        ok = e[:, r, 4] > 0
        m = e[ok, r, :4].mean(axis=0)
        rows.append(f"| {n} | {int(ok.sum())} | {m[0]:+.2f} | {m[1]:+.2f} | {m[2]:+.2f} | "
                    f"{m[3]:+.2f} | {m[0] - m[1]:.2f} | {m[2] - m[3]:.2f} |")
    return rows


def doc(runs: list[dict], jobs: int) -> str:
    sc = L.check_scenario(L.scenario_for("line"))
    tm = L.loop_timing(sc["camera"]["width_px"], sc["camera"]["height_px"], sc["fps"])
    out = ["# Formation metrics: the closed loop, model and RTL in the loop", "",
           "Made by `python scripts/formation_metrics.py` on "
           f"{platform.machine()} ({os.cpu_count()} CPUs, shared with other sessions: the wall "
           f"times are long), {len(runs)} runs on {jobs} worker(s). Each run is the closed "
           "loop of models/loop.py: the room's three Eyebots (reaction delay 0.3..0.5 s, pose "
           "noise, seeded), the camera rendering every frame, the chip (its chained golden "
           "models, `model`; or its RTL through tb/chip, `rtl`) deciding every command, sent "
           "as RC-5 over each robot's IR pin and decoded by the receiver model.", "",
           f"Scenario: models/loop.py `scenario_for(shape, seed)`: {tm.width}x{tm.height} "
           f"pixels at {tm.fps:g} frames/s, {sc['duration_s']:g} s; camera "
           f"{sc['camera']['height_cm']:g} cm high, tilt {sc['camera']['tilt_deg']:g} deg, "
           f"focal {sc['camera']['focal_mm']:g} mm; spacing "
           f"{sc['formation']['spacing_labels']:g} labels "
           f"({sc['formation']['spacing_labels'] * L.LABEL_CM:g} cm), look-ahead AC "
           f"{L.look_ahead_labels(sc):g} labels; the robots at "
           f"{sc['robots'][0]['speed_cm_s']:g} cm/s (the leader's speed level); registers set "
           "by the scenario: " + ", ".join(f"{k} {v}" for k, v in sc["registers"].items())
           + " (models/loop.py DEMO_REGISTERS, a [choice] there: the followers set off one "
           "frame apart); the chip's other settings at their defaults "
           "(docs/registers.md); start positions per shape in models/loop.py STARTS.", "",
           "Measured against the room's true poses (not the chip's measurements):", "",
           "- **established**: the first time from which both followers stay within one label "
           f"({L.ESTABLISHED_CM:g} cm) of their target positions (the shape's place in the "
           f"leader's frame, models/formation.py SHAPES) for {L.ESTABLISHED_S:g} s;",
           "- **maintenance from**: the first frame with both followers in the chip's "
           "maintain phase (its formation outputs);",
           "- **held**: the share of the maintenance frames (from then to the end of the run) "
           "with both followers within one label of their targets;",
           "- **RMS / max**: each follower's distance to its target during maintenance;",
           "- **final heading error**: the follower's heading minus the leader's at the end;",
           "- **IR commands/s**: new commands accepted by the three receivers per second "
           "(repeats and rejected frames not counted);",
           "- **contacts**: two bodies (15 cm) overlapping; **left room / picture**: robots "
           "whose body left the room, labels that left the picture. Expected zero.", "",
           "## Summary", ""]
    out += summary(runs)
    out += ["", "Reading:", ""] + reading(runs)
    out += ["", "## What the chip measures", "",
            "The chain's label boxes against the exact ones: the first "
            "3 s of the line run, seed 1, models in the loop; per robot the mean error of "
            "each side of the tracker's box (pixels, the chain's minus the box of the pixels "
            "whose centres lie inside the exact projected blue disc, as scripts/formation_sim.py "
            "measures ideally), robot-frames with both locked and in view. Both ends lose "
            "pixels: the noise filter's three-row AND takes a row off each end of the length "
            "(the other half pixel a side is the colour discrimination's, as across: the edge "
            "pixels, mixed with the white top, are not blue enough). The chip gives back "
            "EDGE_W = 1 column and EDGE_L = 2 rows (models/tracker.py; rtl/ppir_meas.v W_ADD, "
            "L_ADD, to the widths, lengths and gaps the PPIR gets, and rtl/tracker.v EDGE_W, "
            "EDGE_L in the window rule); the box outliers (stray 1-px marks) are removed by the "
            "noise filter's mark support (rule A, blue) before the tracker:", ""]
    out += edge_check()
    out += ["", "The lateral spacing the chip sees with these corrections: the followers placed "
            "exactly at their line standby points (24 cm beside the leader, the demo's picture), "
            "one frame of the chip's models (before the corrections the chip read Rh 333 and "
            "344, +11 % and +15 %, which held the followers inwards):", ""]
    out += ppir_check()
    out += ["", "## Every run", ""]
    out += table(runs)
    out += ["", "## Beside Y's reported behaviour (Yu 2011 7.4)", "",
            "Y reports the formation experiments qualitatively (figures of video frames); "
            "there are no spacing errors, times or counts to compare with. What is reported:",
            ""]
    out += [f"- **{k}**: {v}." for k, v in Y_REPORTED]
    out += ["", "Here the same set-up is simulated (6 cm labels, 24 cm spacing, 12 cm radius, "
            "the five speed levels, start order leader, right, left), but the leader at "
            f"{sc['robots'][0]['speed_cm_s']:g} cm/s instead of 10 (models/loop.py: at 10 cm/s "
            "and the 0.5 s start gap this doc measured the line held 0..22 % of the time before "
            "session 6), with the camera "
            "at the resolution and frame rate above, and the figures the thesis does not give "
            "are measured.", ""]
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--shapes", nargs="+", choices=SHAPES, default=list(DEFAULT_SHAPES))
    ap.add_argument("--seeds", nargs="+", type=int, default=list(SEEDS))
    ap.add_argument("--rtl", default="line:1",
                    help="RTL-in-loop runs as SHAPE:SEED[,SHAPE:SEED] (Verilator), or none")
    ap.add_argument("--sim", default="verilator", choices=("verilator", "icarus"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--print", action="store_true", help="print the tables, write nothing")
    ap.add_argument("--json", type=Path, help="also write every run's metrics here")
    ap.add_argument("--from-json", type=Path,
                    help="make the doc from the runs a --json file holds (no runs)")
    a = ap.parse_args(argv)
    if a.from_json:
        runs = json.loads(a.from_json.read_text())
        return finish(a, runs)
    work = [(s, seed, "model", None) for s in a.shapes for seed in a.seeds]
    if a.rtl != "none":
        for item in a.rtl.split(","):
            s, seed = item.split(":")
            work.append((s, int(seed), "rtl", a.sim))
    with ProcessPoolExecutor(max_workers=a.jobs) as ex:
        runs = list(ex.map(one, work))
    for m in runs:
        print(json.dumps({k: m[k] for k in ("shape", "engine", "seed", "established_s",
                                             "contacts", "left_room", "wall_s")}), flush=True)
    if a.json:
        a.json.write_text(json.dumps(runs, indent=1))
    return finish(a, runs)


def finish(a, runs) -> int:
    text = doc(runs, a.jobs)
    if a.print:
        print(text)
        return 0
    from tb.docstamp import stamped
    DOC.write_text(stamped("docs/formation_metrics.md", text))
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
