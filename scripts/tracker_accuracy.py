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


def document(rows) -> str:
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
        "show single outliers while the means show the bias.", ""])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--print", action="store_true", help="print the table, write nothing")
    a = ap.parse_args(argv)
    rows = measure()
    if a.print:
        print(table(rows))
        return 0
    DOC.write_text(stamped("docs/tracker_accuracy.md", document(rows)))
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
