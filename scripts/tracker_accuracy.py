#!/usr/bin/env python3
"""Tracker accuracy against the renderer's ground truth: centre and label-size error in pixels
of models/tracker.py (bit-exact and clock-exact with rtl/tracker.v by tests/test_tracker.py),
fed by the chained models demosaic -> colour_disc -> noise_filter, versus the label's
distance from the camera.

    python scripts/tracker_accuracy.py            writes docs/tracker_accuracy.md (make docs)
    python scripts/tracker_accuracy.py --print    prints the table, writes nothing

Scenes (models/render.py default scene at WIDTH x HEIGHT: camera 150 cm high at 45 deg, the
bluish-green carpet, light gradient, cast shadows, sensor noise): three robots side by side,
their label centres projected onto row v of the image at the centres of the three column
thirds, for each row of ROWS and each noise seed of SEEDS. The tracker's docking rectangles are
the three column thirds over the full height (no truth used to place them), lock threshold as
the default; one frame from reset, so the measured box is the locking frame's.

Reference: the renderer's true blue-disc mask (pixels at least half covered by the visible
disc), its bounding box from cv2.connectedComponentsWithStats (the union of the components);
the errors are tracker minus reference: centre ((xmin + xmax) >> 1, as the RTL, against the
reference box's centre (x0 + x1) / 2), width xmax - xmin + 1 and length ymax - ymin + 1 against
the reference box's. Also the projected (analytic) disc box centre, for the mask's own
discretisation. Deterministic (the renderer is seeded): no machine figures in the doc.

Two more sections:

* End-to-end PPIR: three robots in an echelon (leader left, follower 1 in the middle D cm
  behind it, follower 2 right 2D cm behind), 35 cm apart across, the formation's middle at
  floor y = Y; for each (Y, D) of SWEEP and each seed of PPIR_SEEDS the chain's own boxes
  -> ppir_meas -> PPIR (models/tracker.py ppir_inputs, models/ppir.py ppir_int: the RTL's
  arithmetic) against the renderer's true floor distances, and against PPIR fed the exact
  projected disc boxes (models/ppir_scene.py measure: the static Table 5.1 way).
* Window reach: the three robots driving up the field at REACH_SPEEDS from rows
  REACH_ROWS, tracked over REACH_FRAMES frames with each win_k of REACH_WIN_K: how often the
  window keeps the label.
* Box outliers: every locked robot-frame of the tests' reference scenes (tb/scenes.py), of
  the table above and of the 1280 x 1024 default scene with its default docks, the
  tracker's box against the cv2 box of the true disc mask: how often a side lies more than
  OUTLIER px outside it and by how much; and two candidate rules evaluated on the same marks
  (what-if, the tracker is unchanged).
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import tracker as tm  # noqa: E402
from models.colour_disc import ColourDisc  # noqa: E402
from models.demosaic import Demosaic  # noqa: E402
from models.noise_filter import NoiseFilter  # noqa: E402
from models.pipeline import Chain  # noqa: E402
from models.render import Robot, default_scene, render  # noqa: E402
from tb.docstamp import stamped  # noqa: E402

DOC = ROOT / "docs" / "tracker_accuracy.md"
WIDTH, HEIGHT = 320, 256
ROWS = (40, 80, 120, 160, 200, 236)
SEEDS = (0, 1, 2, 3, 4)
HBLANK = 8


def docks(w: int, h: int):
    return tuple((r * w // 3, (r + 1) * w // 3 - 1, 0, h - 1) for r in range(3))


def frame(v: float, seed: int):
    sc = default_scene(WIDTH, HEIGHT, seed=seed)
    z = sc.robots[0].body_height_cm
    robots = []
    for x0, x1, _, _ in docks(WIDTH, HEIGHT):
        p = sc.camera.ray(np.array([(x0 + x1) / 2]), np.array([float(v)]), plane_z=z)
        robots.append(Robot(float(p[0][0]), float(p[0][1]), 90.0))
    return render(dataclasses.replace(sc, robots=robots))


def mask_box(mask: np.ndarray):
    import cv2
    n, _, st, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    if n <= 1:
        return None
    st = st[1:]
    return (int(st[:, 0].min()), int(st[:, 1].min()), int((st[:, 0] + st[:, 2]).max() - 1),
            int((st[:, 1] + st[:, 3]).max() - 1))


def measure():
    """Rows of the table: per image row v, over robots and seeds."""
    settings = {"docks": docks(WIDTH, HEIGHT)}
    chain = Chain(Demosaic("GRBG", "linear"), ColourDisc(), NoiseFilter(("green", "blue")))
    trk = tm.Tracker(WIDTH, HEIGHT, settings)
    clk = (np.arange(HEIGHT)[:, None] * (WIDTH + HBLANK) + np.arange(WIDTH)[None, :])[None]
    out = []
    for v in ROWS:
        acc = {k: [] for k in ("dcx", "dcy", "dw", "dl", "acx", "acy", "dist", "tw", "tl")}
        locked = n = 0
        for seed in SEEDS:
            r = frame(v, seed)
            s, vals, c = chain.taps(r.bayer("GRBG")[None].astype(np.int64), clk)[-1]
            res = trk.records(s.pack(vals).astype(np.int64), c)[0]
            cam = r.scene.camera
            for rb, t, robot in zip(res.robots, r.truth, r.scene.robots):
                n += 1
                box = mask_box(t.disc_mask)
                if box is None or not rb["locked"]:
                    continue
                locked += 1
                x0, y0, x1, y1 = box
                acc["dcx"].append(rb["cx"] - (x0 + x1) / 2)
                acc["dcy"].append(rb["cy"] - (y0 + y1) / 2)
                acc["dw"].append(rb["w"] - (x1 - x0 + 1))
                acc["dl"].append(rb["l"] - (y1 - y0 + 1))
                acc["acx"].append(rb["cx"] - t.box_centre_uv[0])
                acc["acy"].append(rb["cy"] - t.box_centre_uv[1])
                acc["tw"].append(x1 - x0 + 1)
                acc["tl"].append(y1 - y0 + 1)
                acc["dist"].append(float(np.sqrt((robot.x_cm - cam.x_cm) ** 2 +
                                                 (robot.y_cm - cam.y_cm) ** 2 +
                                                 (cam.height_cm - robot.body_height_cm) ** 2)))
        out.append((v, locked, n, {k: np.array(x, float) for k, x in acc.items()}))
    return out


# ---------------------------------------------------------------- end-to-end PPIR
SWEEP_Y = (-40.0, 0.0, 40.0, 80.0)     # the formation's middle, floor y (cm)
SWEEP_D = (10.0, 20.0, 40.0)           # longitudinal step between the robots (cm)
LATERAL = 35.0                          # lateral step (cm)
PPIR_SEEDS = (0, 1, 2)


def echelon(y: float, d: float, seed: int):
    from tb.scenes import echelon as scene
    return render(scene(WIDTH, HEIGHT, y, d, seed, LATERAL))


def true_r(lead, fol, unit: float) -> tuple[float, float]:
    """(centre distance, edge distance) in label units x 100 on the floor: the edge gaps per
    axis between the two discs' squares (models/ppir_scene.py Scene.true_edge's rule)."""
    dx, dy = abs(fol.x_cm - lead.x_cm), abs(fol.y_cm - lead.y_cm)
    edge = float(np.hypot(max(dx - unit, 0.0), max(dy - unit, 0.0)))
    return 100.0 * float(np.hypot(dx, dy)) / unit, 100.0 * edge / unit


def ppir_sweep():
    from models.ppir import ppir_int
    from models.ppir_scene import measure as exact_measure
    settings = {"docks": docks(WIDTH, HEIGHT)}
    chain = Chain(Demosaic("GRBG", "linear"), ColourDisc(), NoiseFilter(("green", "blue")))
    trk = tm.Tracker(WIDTH, HEIGHT, settings)
    clk = (np.arange(HEIGHT)[:, None] * (WIDTH + HBLANK) + np.arange(WIDTH)[None, :])[None]
    rows = []
    for y in SWEEP_Y:
        for d in SWEEP_D:
            per = {f: {"rc": [], "rs": [], "rc_a": [], "rc_ar": []} for f in (1, 2)}
            missing = {1: 0, 2: 0}
            for seed in PPIR_SEEDS:
                r = echelon(y, d, seed)
                s, vals, c = chain.taps(r.bayer("GRBG")[None].astype(np.int64), clk)[-1]
                mk = s.pack(vals).astype(np.int64)
                res = trk.records(mk, c)[0]
                # the boxes as measured (no edges given back: the chain before the chip's
                # corrections), rule A alone, and rule A with the edges given back (the chip)
                got = {f + 1: pin for f, pin in tm.ppir_inputs(res, trk.settings, 0, 0)}
                # what-if: rule A (horizontal pairs) between the noise filter and the tracker
                mka = (mk & 2) | rule_pair((mk & 1).astype(bool)[0])[None].astype(np.int64)
                res_a = trk.records(mka, c)[0]
                got_a = {f + 1: pin for f, pin in tm.ppir_inputs(res_a, trk.settings, 0, 0)}
                got_ar = {f + 1: pin for f, pin in tm.ppir_inputs(res_a, trk.settings)}
                for f in (1, 2):
                    if f in got_a:
                        p = got_a[f]
                        per[f]["rc_a"].append(ppir_int(p.x0, p.y0, p.x1, p.y1, p.d, p.s, p.n,
                                                       p.triangle, p.beta_x100)["Rc"])
                        # and the edges given back (models/tracker.py EDGE_W, EDGE_L: widths
                        # + 1, lengths + 2, the gaps - 1 / - 2), as rtl/ppir_meas.v does
                        p = got_ar[f]
                        per[f]["rc_ar"].append(ppir_int(p.x0, p.y0, p.x1, p.y1, p.d, p.s, p.n,
                                                        p.triangle, p.beta_x100)["Rc"])
                    if f not in got:
                        missing[f] += 1
                        continue
                    p = got[f]
                    q = ppir_int(p.x0, p.y0, p.x1, p.y1, p.d, p.s, p.n, p.triangle, p.beta_x100)
                    per[f]["rc"].append(q["Rc"])
                    per[f]["rs"].append(q["Rs"])
            rob = r.scene.robots
            unit = 2 * rob[0].disc_radius_cm
            cam = r.scene.camera
            for f in (1, 2):
                tc, te = true_r(rob[0], rob[f], unit)
                m = exact_measure(cam, rob[f].label_centre, rob[0].label_centre,
                                  rob[0].disc_radius_cm).ints
                q = ppir_int(m.x0, m.y0, m.x1, m.y1, m.d, m.s, m.n, m.triangle, m.beta_x100)
                rows.append({"y": y, "d": d, "f": f, "true_rc": tc, "true_rs": te,
                             "exact_rc": q["Rc"], "exact_rs": q["Rs"],
                             "rc": np.array(per[f]["rc"], float),
                             "rc_a": np.array(per[f]["rc_a"], float),
                             "rc_ar": np.array(per[f]["rc_ar"], float),
                             "rs": np.array(per[f]["rs"], float), "missing": missing[f],
                             "dist": float(np.hypot(rob[f].x_cm - cam.x_cm,
                                                    rob[f].y_cm - cam.y_cm))})
    return rows


def _pct(v: float, t: float) -> str:
    return f"{100.0 * (v - t) / t:+.0f} %" if t else "-"


def ppir_table(rows) -> str:
    lines = ["| Y, cm | D, cm | follower | floor distance to camera, cm | true Rc | "
             "PPIR on exact boxes: Rc (err) | chain: Rc mean (err), min..max | true Rs | "
             "PPIR on exact boxes: Rs (err) | chain: Rs mean (err) | PPIR results | "
             "what-if rule A: Rc mean (err) | rule A + edges given back (the chip): Rc mean (err) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        n = r["rc"].size
        if n:
            rc = (f"{r['rc'].mean():.0f} ({_pct(r['rc'].mean(), r['true_rc'])}), "
                  f"{r['rc'].min():.0f}..{r['rc'].max():.0f}")
            rs = f"{r['rs'].mean():.0f} ({_pct(r['rs'].mean(), r['true_rs'])})"
        else:
            rc = rs = "-"
        lines.append(f"| {r['y']:.0f} | {r['d']:.0f} | {r['f']} | {r['dist']:.0f} | "
                     f"{r['true_rc']:.0f} | {r['exact_rc']} "
                     f"({_pct(r['exact_rc'], r['true_rc'])}) | {rc} | {r['true_rs']:.0f} | "
                     f"{r['exact_rs']} ({_pct(r['exact_rs'], r['true_rs'])}) | {rs} | "
                     f"{n}/{n + r['missing']} | " +
                     "".join(f"{r[k].mean():.0f} ({_pct(r[k].mean(), r['true_rc'])}) | "
                             if r[k].size else "- | " for k in ("rc_a", "rc_ar")).rstrip())
    return "\n".join(lines)


def ppir_summary(rows) -> str:
    e = np.array([100.0 * (r["rc"].mean() - r["true_rc"]) / r["true_rc"] for r in rows
                  if r["rc"].size])
    x = np.array([100.0 * (r["exact_rc"] - r["true_rc"]) / r["true_rc"] for r in rows
                  if r["rc"].size])
    ea = np.array([100.0 * (r["rc_a"].mean() - r["true_rc"]) / r["true_rc"] for r in rows
                   if r["rc"].size and r["rc_a"].size])
    ear = np.array([100.0 * (r["rc_ar"].mean() - r["true_rc"]) / r["true_rc"] for r in rows
                    if r["rc"].size and r["rc_ar"].size])
    return (f"Rc against the true centre distance, over the {e.size} of {len(rows)} follower "
            f"positions with a PPIR result: the chain {np.mean(np.abs(e)):.0f} % mean absolute "
            f"error (max {np.max(np.abs(e)):.0f} %), PPIR on the exact boxes "
            f"{np.mean(np.abs(x)):.0f} % (max {np.max(np.abs(x)):.0f} %), the chain with "
            f"rule A (below) {np.mean(np.abs(ea)):.0f} % (max {np.max(np.abs(ea)):.0f} %), "
            f"with rule A and the edges given back (the chip now) "
            f"{np.mean(np.abs(ear)):.0f} % (max {np.max(np.abs(ear)):.0f} %).")


# ---------------------------------------------------------------- box outliers
OUTLIER = 1            # a side more than this many px outside the true disc mask's box


def cv2_mask_box(mask: np.ndarray):
    b = mask_box(mask)
    return None if b is None else (b[0], b[2], b[1], b[3])     # x0, x1, y0, y1


def _boxes(marks_blue: np.ndarray, region):
    """(count, x0, x1, y0, y1) of the blue marks in region, as the tracker takes them."""
    x0, x1, y0, y1 = region
    m = marks_blue[y0:y1 + 1, x0:x1 + 1]
    ys, xs = np.nonzero(m)
    if xs.size == 0:
        return None
    return xs.size, x0 + xs.min(), x0 + xs.max(), y0 + ys.min(), y0 + ys.max()


def rule_pair(blue: np.ndarray) -> np.ndarray:
    """Candidate A: a blue mark counts only beside another (horizontal pair: this pixel and
    its left or right neighbour), one register per colour after the noise filter."""
    left = np.zeros_like(blue)
    left[:, 1:] = blue[:, :-1]
    right = np.zeros_like(blue)
    right[:, :-1] = blue[:, 1:]
    return blue & (left | right)


def rule_support(blue: np.ndarray, region, k: int = 2):
    """Candidate B: xmin/xmax over the columns, ymin/ymax over the rows of the region that
    hold at least k blue marks (per-column counters over the region's width)."""
    x0, x1, y0, y1 = region
    m = blue[y0:y1 + 1, x0:x1 + 1]
    cols = np.flatnonzero(m.sum(axis=0) >= k)
    rows_ = np.flatnonzero(m.sum(axis=1) >= k)
    if cols.size == 0 or rows_.size == 0:
        return None
    return (int(m.sum()), x0 + cols[0], x0 + cols[-1], y0 + rows_[0], y0 + rows_[-1])


def _excess(box, tb) -> int:
    """The largest distance of a side of box outside the true box tb (0: inside)."""
    _, x0, x1, y0, y1 = box
    return int(max(tb[0] - x0, x1 - tb[1], tb[2] - y0, y1 - tb[3], 0))


def outlier_cases():
    """[(set, Render, marks (H, W) packed, records FrameResult)] of every case measured."""
    from tb import scenes as S
    out = []
    for c in S.cases():
        rs = S.render_case(c)
        o = S.model_outputs(c, rs)
        trk = S.chain().stages[-1]
        res = trk.records(o["marks"].astype(np.int64),
                          np.arange(o["marks"].size).reshape(o["marks"].shape) +
                          np.arange(len(rs))[:, None, None] * 1000)
        for k, r in enumerate(rs):
            out.append((f"test scenes 96x72 ({c.name})", r, o["marks"][k], res[k]))
    settings = {"docks": docks(WIDTH, HEIGHT)}
    chain = Chain(Demosaic("GRBG", "linear"), ColourDisc(), NoiseFilter(("green", "blue")))
    trk = tm.Tracker(WIDTH, HEIGHT, settings)
    clk = (np.arange(HEIGHT)[:, None] * (WIDTH + HBLANK) + np.arange(WIDTH)[None, :])[None]
    for v in ROWS:
        for seed in SEEDS:
            r = frame(v, seed)
            s, vals, cl = chain.taps(r.bayer("GRBG")[None].astype(np.int64), clk)[-1]
            mk = s.pack(vals).astype(np.int64)
            out.append((f"{WIDTH}x{HEIGHT} table above", r, mk[0], trk.records(mk, cl)[0]))
    w, h = 1280, 1024
    sc = default_scene(w, h, seed=3)
    robots = []
    for x0, x1, y0, y1 in tm.default_docks(w, h):
        p = sc.camera.ray(np.array([(x0 + x1) / 2]), np.array([(y0 + y1) / 2]),
                          plane_z=sc.robots[0].body_height_cm)
        robots.append(Robot(float(p[0][0]), float(p[0][1]), 90.0))
    r = render(dataclasses.replace(sc, robots=robots))
    trk = tm.Tracker(w, h)
    clk = (np.arange(h)[:, None] * (w + 32) + np.arange(w)[None, :])[None]
    s, vals, cl = chain.taps(r.bayer("GRBG")[None].astype(np.int64), clk)[-1]
    mk = s.pack(vals).astype(np.int64)
    out.append(("1280x1024 default scene, default docks", r, mk[0], trk.records(mk, cl)[0]))
    return out


def outliers():
    """Per case set: robot-frames, outliers (tracker, rule A, rule B), max excess, and the
    worst examples."""
    sets: dict = {}
    for name, r, mk, res in outlier_cases():
        blue = (np.asarray(mk) & 1).astype(bool)
        pair = rule_pair(blue)
        a = sets.setdefault(name, {"n": 0, "trk": [], "A": [], "B": [], "worst": [],
                                   "size": {"trk": [], "A": [], "B": []}})
        for i, (rb, t) in enumerate(zip(res.robots, r.truth)):
            tb = cv2_mask_box(t.disc_mask)
            if tb is None or not rb["locked"] or not rb["count"]:
                continue
            reg = (rb["rx0"], rb["rx1"], rb["ry0"], rb["ry1"])
            a["n"] += 1
            bt = (rb["count"], rb["xmin"], rb["xmax"], rb["ymin"], rb["ymax"])
            ex = _excess(bt, tb)
            a["trk"].append(ex)
            ba = _boxes(pair, reg)
            a["A"].append(_excess(ba, tb) if ba else -1)
            bb = rule_support(blue, reg)
            a["B"].append(_excess(bb, tb) if bb else -1)
            for k, b in (("trk", bt), ("A", ba), ("B", bb)):
                if b:
                    a["size"][k].append(abs((b[2] - b[1]) - (tb[1] - tb[0])) +
                                        abs((b[4] - b[3]) - (tb[3] - tb[2])))
            a["worst"].append((ex, i, rb["w"], tb[1] - tb[0] + 1, rb["l"], tb[3] - tb[2] + 1,
                               a["A"][-1], a["B"][-1]))
    return sets


def outlier_table(sets) -> str:
    lines = [f"| case set | locked robot-frames | tracker: sides > {OUTLIER} px out | max px | "
             f"rule A: > {OUTLIER} px (lost) | max px | rule B: > {OUTLIER} px (lost) | "
             "max px | mean abs size err, px: tracker / A / B | "
             "worst outlier: robot, w (true), l (true); its excess under A, B |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, a in sets.items():
        t, ra, rb = (np.array(a[k]) for k in ("trk", "A", "B"))
        wr = max(a["worst"]) if a["worst"] else None
        worst = (f"r{wr[1]}: {wr[2]} ({wr[3]}), {wr[4]} ({wr[5]}); A {wr[6]} px, B {wr[7]} px"
                 if wr and wr[0] > OUTLIER else "-")
        lines.append(
            f"| {name} | {a['n']} | {int((t > OUTLIER).sum())} | {int(t.max()) if t.size else 0} | "
            f"{int((ra > OUTLIER).sum())} ({int((ra < 0).sum())}) | "
            f"{int(ra.max()) if ra.size else 0} | {int((rb > OUTLIER).sum())} "
            f"({int((rb < 0).sum())}) | {int(rb.max()) if rb.size else 0} | "
            + " / ".join(f"{np.mean(a['size'][k]):.1f}" if a["size"][k] else "-"
                         for k in ("trk", "A", "B")) + f" | {worst} |")
    return "\n".join(lines)


# ---------------------------------------------------------------- window reach
REACH_ROWS = (40, 120, 200)            # the labels' starting image row
REACH_SPEEDS = (1.4, 2.8)              # cm per frame up the field (1.4: the design speed)
REACH_WIN_K = (tm.BASE["win_k"], 24, 32)
REACH_FRAMES = 6                       # frame 0 locks in the docks, 1..5 are tracked
REACH_TOL = 2.0                        # px: the tracked centre on the label


def reach_frames(v: float, speed: float, seed: int):
    """Renders of the three robots abreast at row v, driving up the field (+y) by speed cm
    a frame."""
    sc = default_scene(WIDTH, HEIGHT, seed=seed)
    z = sc.robots[0].body_height_cm
    start = []
    for x0, x1, _, _ in docks(WIDTH, HEIGHT):
        p = sc.camera.ray(np.array([(x0 + x1) / 2]), np.array([float(v)]), plane_z=z)
        start.append((float(p[0][0]), float(p[0][1])))
    out = []
    for k in range(REACH_FRAMES):
        robots = [Robot(x, y + k * speed, 90.0) for x, y in start]
        out.append(render(dataclasses.replace(sc, robots=robots, seed=seed * 100 + k)))
    return out


def reach():
    """{(v, speed, win_k): (kept, tracked robot-frames, clipped)}."""
    chain = Chain(Demosaic("GRBG", "linear"), ColourDisc(), NoiseFilter(("green", "blue")))
    period = HEIGHT * (WIDTH + HBLANK) + 4 * WIDTH
    clk = (np.arange(REACH_FRAMES)[:, None, None] * period +
           np.arange(HEIGHT)[None, :, None] * (WIDTH + HBLANK) + np.arange(WIDTH)[None, None, :])
    out = {}
    for v in REACH_ROWS:
        for speed in REACH_SPEEDS:
            rs = reach_frames(v, speed, 1)
            raw = np.stack([r.bayer("GRBG") for r in rs]).astype(np.int64)
            s, vals, c = chain.taps(raw, clk)[-1]
            mk = s.pack(vals).astype(np.int64)
            for wk in REACH_WIN_K:
                trk = tm.Tracker(WIDTH, HEIGHT, {"docks": docks(WIDTH, HEIGHT), "win_k": wk})
                res = trk.records(mk, c)
                kept = n = clipped = 0
                for k in range(1, REACH_FRAMES):
                    for rb, t in zip(res[k].robots, rs[k].truth):
                        box = mask_box(t.disc_mask)
                        if box is None:
                            continue
                        n += 1
                        ty = (box[1] + box[3]) / 2
                        tx = (box[0] + box[2]) / 2
                        if (rb["locked"] and not rb["lost"] and abs(rb["cy"] - ty) <= REACH_TOL
                                and abs(rb["cx"] - tx) <= REACH_TOL):
                            kept += 1
                        if box[1] < rb["ry0"] or box[3] > rb["ry1"]:
                            clipped += 1
                out[(v, speed, wk)] = (kept, n, clipped)
    return out


def reach_table(res) -> str:
    lines = ["| start row v | speed, cm/frame | " +
             " | ".join(f"win_k {k}: kept (true disc cut by the window)" for k in REACH_WIN_K)
             + " |", "|---|---|" + "---|" * len(REACH_WIN_K)]
    for v in REACH_ROWS:
        for speed in REACH_SPEEDS:
            cells = []
            for wk in REACH_WIN_K:
                kept, n, clipped = res[(v, speed, wk)]
                cells.append(f"{kept}/{n} ({clipped})")
            lines.append(f"| {v} | {speed:.1f} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def reach_section(res) -> list[str]:
    if res is None:
        return []
    return [
        "## Window reach: following a moving label", "",
        f"The same chain at {WIDTH}x{HEIGHT}; the three robots abreast (as in the first table) "
        f"start at image row v and drive straight up the field (+y, away from the camera) by "
        f"the speed each frame, {REACH_FRAMES} frames (noise seeds 100..105): frame 0 locks "
        "in the docking thirds, frames 1.. are searched in the window re-centred on the "
        "previous frame. 'kept': robot-frames 1.. locked, not lost and with the centre within "
        f"{REACH_TOL:.0f} px of the true disc mask's box centre (of all robot-frames whose "
        "disc is in view); in brackets the robot-frames whose true disc mask reaches outside "
        f"the window searched. win_k {tm.BASE['win_k']} is the default, sized for "
        f"{tm.SPEED_LABELS_PER_S:.0f} labels/s at {tm.FPS:.0f} fps ({tm.SPEED_LABELS_PER_S * 6 / tm.FPS:.1f} cm "
        "a frame with the 6 cm disc); the window's half height is "
        "max(win_min, l * win_k / 16 + 1) from the measured length l, which the noise "
        "filter's three-row AND makes two rows short, so the window is smaller than the rule "
        "intends, most for the far (small) labels.", "",
        reach_table(res), "", reach_reading(res), ""]


def reach_reading(res) -> str:
    k0 = REACH_WIN_K[0]
    tot = {wk: [sum(res[(v, sp, wk)][i] for v in REACH_ROWS for sp in REACH_SPEEDS)
                for i in range(3)] for wk in REACH_WIN_K}
    far_fast = res[(REACH_ROWS[0], REACH_SPEEDS[-1], k0)]
    return ("Reading: over all rows and speeds win_k " + ", ".join(
        f"{wk} keeps {t[0]}/{t[1]} (true disc cut {t[2]})" for wk, t in tot.items()) +
        f". A larger window takes in more stray marks (the box outliers above), which move "
        f"the centre, so it keeps fewer labels here although it cuts fewer discs; at "
        f"{REACH_SPEEDS[-1]:.1f} cm a frame the default window cuts the far disc (v = "
        f"{REACH_ROWS[0]}) in {far_fast[2]} of {far_fast[1]} robot-frames. A bigger win_k is "
        "worth it only with an outlier rule. The window rule uses the measured box with the "
        "edges given back (w + 1, l + 2: models/tracker.py EDGE_W, EDGE_L, as rtl/tracker.v).")


def fmt(a: np.ndarray) -> str:
    if a.size == 0:
        return "-"
    return f"{a.mean():+.2f} / {np.abs(a).max():.1f}"


def table(rows) -> str:
    lines = ["| row v | distance to camera, cm | locked | true disc box w x l, px | "
             "centre x err | centre y err | width err | length err | "
             "centre x err vs projected | centre y err vs projected |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for v, locked, n, a in rows:
        dist = f"{a['dist'].mean():.0f}" if a["dist"].size else "-"
        size = (f"{a['tw'].mean():.1f} x {a['tl'].mean():.1f}" if a["tw"].size else "-")
        lines.append(f"| {v} | {dist} | {locked}/{n} | {size} | {fmt(a['dcx'])} | "
                     f"{fmt(a['dcy'])} | {fmt(a['dw'])} | {fmt(a['dl'])} | {fmt(a['acx'])} | "
                     f"{fmt(a['acy'])} |")
    return "\n".join(lines)


def document(rows, prow=None, sets=None, reach_res=None) -> str:
    return "\n".join([
        "# Tracker accuracy against the renderer's truth", "",
        f"Generated by `scripts/tracker_accuracy.py` (models only: demosaic (linear, GRBG) -> "
        f"colour_disc (register-map defaults, adaptive) -> noise_filter -> tracker, the "
        f"chain tests/test_tracker.py proves equal to the RTL). Scene: the default scene at "
        f"{WIDTH}x{HEIGHT} (camera 150 cm high, 45 deg tilt, carpet, light gradient, cast "
        f"shadows, sensor noise), three robots side by side with their label centres "
        f"projected onto image row v at the centres of the three column thirds; noise seeds "
        f"{', '.join(map(str, SEEDS))}; the tracker's docking rectangles are the column "
        f"thirds over the full height; one frame from reset.", "",
        "Errors are the tracker's value minus the reference, in pixels, as `mean / max abs` "
        "over the locked robots of all seeds. Reference: the bounding box of the renderer's "
        "true disc mask (pixels at least half covered), from "
        "`cv2.connectedComponentsWithStats`; centre = the box's (x0 + x1) / 2, (y0 + y1) / 2; "
        "width and length = the box's sides. The tracker's centre is `(xmin + xmax) >> 1` "
        "(a floor: -0.25 px on average from the rounding alone). The last two columns compare "
        "the centre with the analytic projected disc box centre instead of the mask's.", "",
        table(rows), "",
        "Reading: a stray blue mark inside the region (a colour fringe at the robot's white "
        "top edge, a noise pixel that survives the noise filter) widens the box by its "
        "distance from the disc; the tracker has no outlier rejection, so the max columns "
        "show single outliers while the means show the bias.", "",
        *ppir_section(prow), *outlier_section(sets), *reach_section(reach_res)])


def ppir_section(prow) -> list[str]:
    if prow is None:
        return []
    return [
        "## End-to-end PPIR distance against the renderer's truth", "",
        f"The same chain and tracker settings at {WIDTH}x{HEIGHT}; three robots in an echelon "
        f"(leader = robot 0 left at x = -{LATERAL:.0f} cm, follower 1 at x = 0 D cm behind it, "
        f"follower 2 at x = +{LATERAL:.0f} cm 2D cm behind; the middle at floor y = Y, the "
        f"camera at y = -150 cm), noise seeds {', '.join(map(str, PPIR_SEEDS))}. The chain's "
        "own boxes -> ppir_meas -> PPIR (models/tracker.py ppir_inputs, models/ppir.py "
        "ppir_int, PPIR n = 3, beside mode; the RTL computes the same: "
        "tests/test_scenes.py::test_rtl_ppir_sweep (make slow) plays these frames (noise "
        "seed 0) through the RTL chain, every record and PPIR result exact). Truth in label units x 100 (label = the 6 cm blue disc): "
        "Rc = the floor centre distance, Rs = the edge distance (per-axis gaps between the "
        "discs' squares, models/ppir_scene.py's rule). 'PPIR on exact boxes' feeds PPIR the "
        "integer boxes of the exact projected discs (models/ppir_scene.py measure, the static "
        "Table 5.1 reproduction of docs/ppir.md), so it separates PPIR's own error from the "
        "chain's measurement error. A follower has a PPIR result only when the leader and it "
        "are locked and not lost; the rows without one are the sweep's corners, where the "
        "leader (Y = 80) or follower 2 (Y = -40, D = 40) is outside the frame. The what-if "
        "columns feed PPIR the chain's boxes with the outlier rule A of the next section "
        "between the noise filter and the tracker, and then also give back the edges the "
        "chain loses (the two rows the noise filter's three-row AND takes off every label "
        "and about a column: lengths + 2, widths + 1, the gaps - 2 / - 1; models/tracker.py "
        "EDGE_L, EDGE_W). Both are in the chip now (rtl/chip.v: rtl/noise_filter.v's mark "
        "support on blue, rtl/ppir_meas.v W_ADD / L_ADD); the 'chain' columns are the boxes "
        "as measured, without either.", "",
        ppir_table(prow), "", ppir_summary(prow), "",
        "Reading: the chain's large negative errors are box outliers (a stray "
        "mark widens the leader's or the follower's box, shrinking the gaps d', s'); with them "
        "removed, what is left is a positive bias that grows with the gap, from the labels "
        "measured two rows short (PPIR divides the gaps by the label lengths); with both "
        "corrected the chain comes within a few per cent of PPIR on the exact boxes.", ""]


def outlier_section(sets) -> list[str]:
    if sets is None:
        return []
    return [
        "## Box outliers", "",
        "The tracker's box is the min/max of every blue mark in the region, so one stray mark "
        "that survives the noise filter (a colour fringe at the white top's edge, a carpet "
        "noise streak three rows tall) moves a side. Below, every locked robot-frame with "
        f"marks: the tracker's box against the cv2 box of the true disc mask; an outlier is a "
        f"side more than {OUTLIER} px outside it (the max column: the largest such distance). "
        "Case sets: the tests' eight reference scenes (tb/scenes.py, 96x72, column-third "
        f"docks, lock_thr 4), the {WIDTH}x{HEIGHT} table above (all rows and seeds), and the "
        "1280x1024 default scene (seed 3, three robots at the default docks' centres, the "
        "tracker's default settings: the full-frame test's scene).", "",
        "Two candidate rules, evaluated on the same marks and regions (a what-if: the "
        "tracker is unchanged): **A** a blue mark counts only if its left or right neighbour "
        "is marked too (one register per colour after the noise filter: it removes the "
        "1-px-wide vertical streaks the three-row AND lets through); **B** xmin/xmax over the "
        "region's columns and ymin/ymax over its rows that hold at least 2 blue marks "
        "(per-column counters over the region). '(lost)': robot-frames where the rule leaves "
        "no mark. The size error is |w - w_true| + |l - l_true| of the box against the true "
        "disc mask's box (the noise filter's row loss included, so it is not 0 even without "
        "outliers).", "",
        outlier_table(sets), ""]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--print", action="store_true", help="print the table, write nothing")
    a = ap.parse_args(argv)
    rows = measure()
    prow = ppir_sweep()
    sets = outliers()
    rr = reach()
    if a.print:
        print(table(rows))
        print(ppir_table(prow))
        print(ppir_summary(prow))
        print(outlier_table(sets))
        print(reach_table(rr))
        return 0
    DOC.write_text(stamped("docs/tracker_accuracy.md", document(rows, prow, sets, rr)))
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
