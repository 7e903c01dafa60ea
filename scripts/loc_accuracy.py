#!/usr/bin/env python3
"""Position error of the localization pipeline (Ghorbel 2012, 2013) on rendered 640x480
scenes against their ground truth in mm, with the pipeline's clocks and memory per frame.

    python scripts/loc_accuracy.py            writes docs/loc_accuracy.md
    python scripts/loc_accuracy.py --print    prints it, writes nothing

Engine: the golden models (models/localize.py reference_chain, tracking_chain: grayscale ->
sobel -> threshold [-> erosion] -> hough_circle), which tests/test_loc_hough.py and
tests/test_hough_circle.py show equal to the RTL, values and clocks, on both simulators
(small frames and 70x70 windows on both, one full 640x480 tracking frame on Verilator). The
reference (landmarks, Kx, Ky) is taken from the reference image of each condition; the robot
is then found in each robot image. Scenes: models/loc_scene.py (2 mm per pixel, landmarks
1100 x 800 mm apart, robot 55 mm across), robot positions on a seeded uniform draw over the
work area. Deterministic: no machine figures in the doc.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import hough_circle as hc  # noqa: E402
from models import localize as loc  # noqa: E402
from models.loc_scene import Layout, Scene, render  # noqa: E402
from tb.docstamp import stamped  # noqa: E402

DOC = ROOT / "docs/loc_accuracy.md"
N_POS = 10                    # robot positions per condition


def conditions():
    return [
        ("plain", {}, {}),
        ("dim light (gain 0.7)", {"gain": 0.7}, {"gain": 0.7}),
        ("bright light (gain 1.3), no gradient", {"gain": 1.3, "gradient": 0.0},
         {"gain": 1.3, "gradient": 0.0}),
        ("distractor disc r 40 mm", {}, {"distractor_mm": (550.0, 400.0, 40.0)}),
        ("landmark 3 partly hidden", {"hide": 3}, {"hide": 3}),
    ]


def run() -> tuple[list, dict]:
    lay = Layout()
    cfg = loc.Config.for_layout(lay)
    ref_chain, trk_chain = loc.reference_chain(cfg), loc.tracking_chain(cfg)
    rows = []
    for ci, (name, ref_kw, img_kw) in enumerate(conditions()):
        ref = loc.reference(loc.model_peaks(ref_chain, render(Scene(robot_mm=None, seed=100 + ci,
                                                                    **ref_kw))), cfg)
        lm_err = max(np.hypot(a[0] - b[0], a[1] - b[1]) for a, b in
                     zip(ref.landmarks, [lay.to_pixel(*m) for m in lay.landmarks_mm()]))
        rng = np.random.default_rng(ci)
        ex, ey, miss = [], [], 0
        for k in range(N_POS):
            pos = (float(rng.uniform(0, lay.dx_mm)), float(rng.uniform(0, lay.dy_mm)))
            kw = dict(img_kw)
            if "distractor_mm" in kw and np.hypot(pos[0] - 550, pos[1] - 400) < 120:
                pos = (pos[0], (pos[1] + 400) % lay.dy_mm)          # keep them apart
            fix = loc.track(loc.model_peaks(trk_chain, render(Scene(robot_mm=pos, seed=k,
                                                                    **kw))), ref, cfg)
            if fix is None:
                miss += 1
                continue
            ex.append(fix["x_cm"] * 10 - pos[0])
            ey.append(fix["y_cm"] * 10 - pos[1])
        ex, ey = np.array(ex), np.array(ey)
        rows.append({"condition": name, "n": N_POS, "missed": miss,
                     "landmark_px": lm_err, "kx": ref.kx, "ky": ref.ky,
                     "mean_x": np.abs(ex).mean(), "max_x": np.abs(ex).max(),
                     "mean_y": np.abs(ey).mean(), "max_y": np.abs(ey).max(),
                     "max_d": np.hypot(ex, ey).max()})
    w, h = lay.width, lay.height
    mem = {
        "sobel line RAM (WIDTH x 2 x 8)": w * 16,
        "erosion line RAM (WIDTH x 4 x 1)": w * 4,
        f"hough_acc, robot: {2 * cfg.robot_r + 1} rows x WIDTH x {hc.vote_bits(cfg.robot_r)}":
            (2 * cfg.robot_r + 1) * w * hc.vote_bits(cfg.robot_r),
        f"hough_peak line RAM (WIDTH x {2 * cfg.nms_r} x {hc.vote_bits(cfg.robot_r)})":
            w * 2 * cfg.nms_r * hc.vote_bits(cfg.robot_r),
    }
    # the chain's clocks on one frame at one pixel per clock (no blanking): how long after
    # the last input pixel the last {peak, votes} output is taken (models.pipeline.Chain)
    t_in = np.arange(w * h, dtype=np.int64).reshape(1, h, w)
    tail = int(trk_chain.clocks(t_in).max() - t_in.max())
    return rows, {"mem": mem, "cfg": cfg, "w": w, "h": h, "tail": tail}


def render_doc(rows, info) -> str:
    cfg, w, h = info["cfg"], info["w"], info["h"]
    out = ["# Localization accuracy on rendered scenes", "",
           "Made by `scripts/loc_accuracy.py` (`python scripts/loc_accuracy.py`). Robot position "
           "error in mm against the renderer's ground truth (models/loc_scene.py: 640x480, 2 mm "
           "per pixel, landmarks 1100 x 800 mm apart of radius 20 mm, Khepera II robot 55 mm "
           "across with a striped top), through the golden models of the whole pipeline "
           "(grayscale -> Sobel (exact root) -> threshold "
           f"{cfg.thresh} -> [erosion 5x5 diamond] -> circle Hough, landmark radius "
           f"{cfg.landmark_r} px, robot radius {cfg.robot_r} px, 5x5 suppression, least votes "
           f"{cfg.vmin_frac:.0%} of the perimeter) and models/localize.py. The models equal the "
           "RTL exactly (values and clocks; tests/test_loc_hough.py, tests/test_hough_circle.py). "
           f"{N_POS} robot positions per condition, seeded uniform over the work area; the "
           "reference (landmarks, Kx, Ky) from each condition's own reference image.", "",
           "| condition | fixes | missed | landmark error (px, max) | Kx, Ky (cm/px) | "
           "mean abs x err (mm) | max abs x err (mm) | mean abs y err (mm) | "
           "max abs y err (mm) | max distance (mm) |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['condition']} | {r['n'] - r['missed']} | {r['missed']} | "
                   f"{r['landmark_px']:.2f} | {r['kx']:.4f}, {r['ky']:.4f} | "
                   f"{r['mean_x']:.2f} | {r['max_x']:.2f} | {r['mean_y']:.2f} | "
                   f"{r['max_y']:.2f} | {r['max_d']:.2f} |")
    total = sum(info["mem"].values())
    out += ["", "The centre is found on the pixel grid (0.5 px = 1 mm of quantisation); the "
            "eroded blob of the striped top is up to a pixel off centre across the stripes "
            "(x). The tests' stated tolerance, 3 mm per axis, holds for the plain and distractor "
            "conditions; with lighting changes and a hidden landmark the largest x error is "
            "about 4 to 5 mm, and in dim light a robot can be missed (its eroded blob too small "
            "for the least-votes level): the threshold T is fixed, not adapted to the light.",
            "",
            "## Clocks and memory per frame", "",
            f"One pixel per clock, no frame store: a {w}x{h} frame is {w * h:,} input clocks "
            f"plus blanking; the last peak of a frame leaves the chain "
            f"{info['tail']:,} clocks after the frame's last pixel (the tracking chain's model "
            "clocks, models.pipeline.Chain.clocks, one pixel per clock). At 50 MHz a frame of "
            f"{w * h:,} pixels takes {w * h / 50e6 * 1e3:.2f} ms of pixel clocks (Ghorbel 2013: "
            "30 ms on the PowerPC 440 with its accelerator; Ghorbel 2012: 16.6 s on the Nios II "
            "with the Sobel accelerator). fmax of this chain was not measured here.", "",
            "Memory of the tracking chain, from the RTL headers' formulas (not synthesis):", "",
            "| block | bits |", "|---|---|"]
    for k, v in info["mem"].items():
        out.append(f"| {k} | {v:,} |")
    out += [f"| total | {total:,} |", f"| a {w}x{h}x8 frame store, for comparison | "
            f"{w * h * 8:,} |"]
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--print", action="store_true", help="print, write nothing")
    a = ap.parse_args(argv)
    text = render_doc(*run())
    if a.print:
        print(text)
    else:
        DOC.write_text(stamped(DOC, text))
        print(f"wrote {DOC.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
