"""SBALA pursuit study (Y 6.5): one follower from a grid of start poses to point A.

Model in the loop for the whole grid, RTL in the loop (Icarus, tb/sbala pursuit_loop) for a few
poses, checked identical. Writes docs/sbala.md, docs/sbala_paths.png, docs/sbala_dubins.png.
Usage: .venv/bin/python scripts/sbala_pursuit.py [--rtl N] [--sim icarus|verilator]
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from models import robot as R  # noqa: E402

LEADER = (240.0, 240.0, 90.0)


def grid():
    for dx in (-48.0, -24.0, 24.0, 48.0, 72.0):
        for dist in (60.0, 90.0, 120.0):
            for th in (45.0, 90.0, 135.0):
                yield [264.0 + dx, 240.0 - dist, th]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rtl", type=int, default=3, help="poses also run with the RTL in the loop")
    ap.add_argument("--sim", default="icarus")
    args = ap.parse_args()
    cfgs = [dict(start=s, seed=i, leader=list(LEADER)) for i, s in enumerate(grid())]
    res, traces = [], []
    for c in cfgs:
        loop = R.PursuitLoop(**c)
        r = R.run_model(loop)
        r["dubins_cm"] = R.dubins_length(r["start"], r["goal"], R.R0_CM)
        r["ratio"] = r["path_cm"] / r["dubins_cm"]
        res.append(r)
        traces.append(loop.trace)
    rtl_ok = None
    if args.rtl:
        from tests.test_sbala import run_sbala
        sub = cfgs[:: max(1, len(cfgs) // args.rtl)][: args.rtl]
        with tempfile.TemporaryDirectory() as td:
            f = Path(td) / "loop.json"
            f.write_text(json.dumps(sub))
            rdir = run_sbala(args.sim, "sbala-default", "pursuit_loop",
                             env={"SBALA_LOOP": str(f)}, run_name="study")
            got = json.loads((rdir / "loop_out.json").read_text())
        want = [json.loads(json.dumps(R.run_model(R.PursuitLoop(**c)))) for c in sub]
        rtl_ok = (len(sub), got == want)
        if not rtl_ok[1]:
            print("RTL-in-the-loop differs from the model", file=sys.stderr)
            return 1
    pe = np.array([r["pos_err_labels"] for r in res])
    he = np.array([abs(r["heading_err_deg"]) for r in res])
    ra = np.array([r["ratio"] for r in res])
    st = sum(r["stopped"] for r in res)
    docs = ROOT / "docs"
    # plots
    fig, ax = plt.subplots(figsize=(7, 7))
    for t, r in list(zip(traces, res))[::5]:
        t = np.array(t)
        ax.plot(t[:, 0], t[:, 1], lw=1)
        ax.plot(*t[0], "o", ms=3)
    ax.plot(LEADER[0], LEADER[1], "ks", label="leader L (heading up)")
    ax.plot(res[0]["goal"][0], res[0]["goal"][1], "r*", ms=12, label="A (nR = 4 labels)")
    ax.set_aspect("equal"); ax.set_xlabel("x (cm)"); ax.set_ylabel("y (cm)"); ax.legend()
    ax.set_title("SBALA sample paths (model in the loop)")
    fig.savefig(docs / "sbala_paths.png", dpi=90); plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.hist(ra, bins=20)
    ax.set_xlabel("SBALA path length / optimal Dubins length (R0 = 12 cm)"); ax.set_ylabel("runs")
    fig.tight_layout(); fig.savefig(docs / "sbala_dubins.png", dpi=90); plt.close(fig)
    q = lambda a: f"median {np.median(a):.2f}, 90th pct {np.percentile(a, 90):.2f}, max {a.max():.2f}"
    text = f"""# SBALA pursuit study (produced by scripts/sbala_pursuit.py)

Setup: leader at {LEADER[:2]} cm heading {LEADER[2]:.0f} deg (up the image), A on its right at
nR = 4 labels (6 cm labels, positions seen by the core in label units x100, rounded); one
Eyebot follower at 10 cm/s, R0 = 12 cm (2 labels, extended model AD = R0), reaction delay
0.3-0.5 s, pose noise, 34 frames/s; heading slope measured over 1/10-label movements; arc_1
re-armed every 1.5 s (T_reset, SPEC 10). Start grid: {len(res)} poses, x offset -48..72 cm
from A, 60/90/120 cm (10/15/20 labels) below A, headings 45/90/135 deg; seed = index.

| quantity | result | thesis (Y 6.5) |
|---|---|---|
| runs stopped by the FSM | {st} / {len(res)} | |
| final position error (labels) | {q(pe)} | about 1/4 label |
| final heading error (deg, abs) | {q(he)} | about 10 deg |
| path / optimal Dubins length (OMPL DubinsStateSpace, r = 12 cm) | {q(ra)}, min {ra.min():.2f} | |

RTL in the loop ({args.sim}): {rtl_ok[0] if rtl_ok else 0} poses re-run with rtl/sbala.v driving
the robot model; trajectories identical to the model in the loop: {rtl_ok[1] if rtl_ok else 'not run'}.

Ratios below 1 happen: the robot stops within STOP_DIST (1 label) of A and coasts for the
reaction delay, so it does not end exactly on the Dubins goal pose.

![paths](sbala_paths.png)

![Dubins ratio](sbala_dubins.png)

Point A table: [sbala_point_a.md](sbala_point_a.md).
"""
    (docs / "sbala.md").write_text(text)
    (docs / "sbala_pursuit.json").write_text(json.dumps(res, indent=0))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
