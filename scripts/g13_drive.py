#!/usr/bin/env python3
"""The drive of Ghorbel 2013 in simulation: (0, 0) -> (250, 250) mm under the fuzzy
go-to-target controller, odometry only vs fused with camera fixes at re-timing points
(models/g13.py; docs/algorithms.md section 13.9).

    python scripts/g13_drive.py            writes docs/g13_drive.md and docs/g13_drive.png
    python scripts/g13_drive.py --print    prints the table, writes nothing

Camera fixes come from the golden models of the localization pipeline (models/loc_scene.py
renders the robot at its true position, models/localize.py tracking chain finds it on a 70x70
window around the estimate); the models equal the RTL exactly (tests/test_loc_hough.py).
Deterministic from the seeds: no machine figures in the doc.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import g13  # noqa: E402
from tb.docstamp import stamped  # noqa: E402

DOC = ROOT / "docs/g13_drive.md"
PNG = ROOT / "docs/g13_drive.png"
SEEDS = (0, 1, 2, 3, 4)
PLOT_SEED = 0


def run():
    cam = g13.Camera()
    rows, runs = [], {}
    for s in SEEDS:
        ns = g13.drive(s, g13.NO_SLIP)
        od = g13.drive(s)
        fu = g13.drive(s, camera=cam)
        runs[s] = (od, fu)
        rows.append({"seed": s, "noslip_miss": ns.miss_mm(), "noslip_t": ns.t[-1],
                     "odo_err": od.final_error_mm(), "odo_miss": od.miss_mm(), "odo_t": od.t[-1],
                     "fu_err": fu.final_error_mm(), "fu_miss": fu.miss_mm(), "fu_t": fu.t[-1],
                     "fixes": len(fu.fixes), "missed": fu.missed,
                     "fix_err": max(np.hypot(f[1] - f[3], f[2] - f[4]) for f in fu.fixes)})
    return rows, runs, cam.full_frames


def plot(runs, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    od, fu = runs[PLOT_SEED]
    fig, ax = plt.subplots(figsize=(7, 7), constrained_layout=True)
    a = np.array
    ax.plot(*a(od.est)[:, :2].T, "tab:orange", ls="--", label="odometry only: estimate")
    ax.plot(*a(od.truth)[:, :2].T, "tab:orange", label="odometry only: truth")
    ax.plot(*a(fu.est)[:, :2].T, "tab:blue", ls="--", lw=0.9, label="fused: estimate")
    ax.plot(*a(fu.truth)[:, :2].T, "tab:blue", label="fused: truth")
    f = a(fu.fixes)
    ax.plot(f[:, 1], f[:, 2], "k+", ms=9, label=f"camera fixes ({len(f)})")
    ax.plot(*g13.TARGET_MM, "r*", ms=14, label="target (250, 250) mm")
    ax.plot(0, 0, "ko", ms=5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"G13 drive, seed {PLOT_SEED}: slip left {g13.Slip().bias_l:.0%}, right "
                 f"{g13.Slip().bias_r:.0%}, sigma {g13.Slip().sigma:.0%}", fontsize=10)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def render_doc(rows, full_frames) -> str:
    sl = g13.Slip()
    out = ["# The drive of Ghorbel 2013 in simulation", "",
           "Made by `scripts/g13_drive.py` (`python scripts/g13_drive.py`); the model is "
           "`models/g13.py`, our reading of the paper in docs/algorithms.md section 13.9 (G13 "
           "gives no membership functions, rule table, slip model or re-timing rule: those are "
           "ours). A Khepera II-like robot (wheel base "
           f"{g13.WHEEL_BASE_MM:g} mm, {g13.MM_PER_TICK:g} mm per encoder tick, cruise 40 mm/s, "
           f"control every {g13.DT_S:g} s) starts at (0, 0) heading along +x and drives to "
           "(250, 250) mm under the zero-order Sugeno fuzzy controller; it stops when its "
           f"estimate is within {g13.STOP_MM:g} mm of the target. Wheel slip: each wheel's "
           f"ground travel is its rotation times (1 - s), s = bias + N(0, sigma), left bias "
           f"{sl.bias_l:g}, right bias {sl.bias_r:g}, sigma {sl.sigma:g}, per wheel per period "
           "from `numpy.random.default_rng(seed)`. Fused: a camera fix every "
           f"{g13.FIX_EVERY_MM:g} mm of odometry path and on each arrival (a 640x480 frame "
           "rendered with the robot at its true position, the golden models of the tracking "
           "chain on a 70x70 window around the estimate; the models equal the RTL). The fix "
           "replaces the position estimate and turns the heading by the angle between the "
           "camera's and the odometry's chords since the previous fix.", "",
           "Errors in mm. *estimate error*: |estimate - truth| at the end; *miss*: |truth - "
           "target| at the end, where the robot really stopped.", "",
           "| seed | no slip: miss | odometry only: estimate error | odometry only: miss | "
           "fused: estimate error | fused: miss | fixes (missed) | largest fix error | "
           "time no slip / odometry / fused (s) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['seed']} | {r['noslip_miss']:.2f} | {r['odo_err']:.1f} | "
                   f"{r['odo_miss']:.1f} | {r['fu_err']:.2f} | {r['fu_miss']:.2f} | "
                   f"{r['fixes']} ({r['missed']}) | {r['fix_err']:.2f} | "
                   f"{r['noslip_t']:.1f} / {r['odo_t']:.1f} / {r['fu_t']:.1f} |")
    odo = np.array([r["odo_miss"] for r in rows])
    fu = np.array([r["fu_miss"] for r in rows])
    out += ["", f"Over the {len(rows)} seeds the odometry-only robot stops {odo.min():.0f} to "
            f"{odo.max():.0f} mm from the target while believing it is there (the paper's "
            "figure 10: \"the robot was not able to reach the desired target\"); with the "
            f"camera fixes it stops {fu.min():.1f} to {fu.max():.1f} mm from it, within the "
            "camera's own error: the fixes are on the 2 mm pixel grid (pairs of tied peaks "
            "give odd mm), and the eroded striped top is up to a pixel off centre "
            "(docs/loc_accuracy.md; the largest fix error is the column above). Without "
            "slip the odometry is exact to the encoder tick and the controller stops within "
            "its 2 mm stop radius. "
            f"Full-frame fallbacks (no robot in the 70x70 window): {full_frames}.", "",
            f"![the drive, seed {PLOT_SEED}](g13_drive.png)", ""]
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--print", action="store_true", help="print, write nothing")
    a = ap.parse_args(argv)
    rows, runs, full = run()
    text = render_doc(rows, full)
    if a.print:
        print(text)
        return 0
    plot(runs, PNG)
    DOC.write_text(stamped(DOC, text))
    print(f"wrote {DOC.relative_to(ROOT)}, {PNG.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
