"""`ubibot still`: one rendered still frame through the RTL (what `ubibot demo` showed before
the closed loop; `ubibot demo` now runs the loop).

A rendered scene -- the default scene's camera, carpet and lighting, with its three robots
(bull's-eye labels) standing in the tracker's three docking rectangles, 320x256 by default
(labels about 13 x 9 pixels; the whole demo takes about 15 s of Verilator after its first
build) -- is mosaiced to 12-bit GRBG Bayer and played as a D5M camera stream through the RTL in
the cocotb harness, twice, each run scored clock for clock against the chained golden models:

1. cam_rx + demosaic: the RTL's RGB written as PNG, with the renderer's true label boxes;
2. the chip, as 'ubibot frame --engine rtl' runs it: cam_rx -> demosaic -> colour_disc
   -> noise_filter -> tracker -> ppir_meas -> 2 x PPIR and the overlay branch; the chip's
   overlay picture and the result JSON, with the renderer's ground truth beside it.

Writes into --out: scene_truth.png (the noiseless scene), bayer_grbg.npy (the 12-bit GRBG
frame) with bayer_grbg.json (its record, as 'ubibot render' writes), rtl_ALGO.png and
rtl_ALGO.npy (the RTL's 12-bit RGB), rtl_ALGO_truth.png (with the true label boxes),
overlay.png, result.json and run.json (as 'ubibot frame' writes them; see 'ubibot frame
--help'), truth.json (per robot: the renderer's projected label centre and disc box centre,
width and length, pixels; per follower: the true centre-to-centre distance to the leader and
its longitudinal and lateral parts, in label units x 100 (a label unit is the blue disc's
diameter, 6 cm), beside the RTL's Rc, Rv, Rh), and demo.json (scene, simulator, output clocks,
wall time).
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from models.demosaic import ALGOS
from ubibot.cmd_render import MAX_SIZE
from ubibot.validate import (EXIT_CODES_HELP, HelpFormatter, UserError, add_sim_arg, command,
                             int_arg, require_simulator)


def add_parser(sub):
    p = sub.add_parser("still", help="render a still scene and play it through the RTL chain",
                       description=__doc__.split("\n", 2)[2].strip() + "\n\n" + EXIT_CODES_HELP,
                       formatter_class=HelpFormatter)
    p.add_argument("--out", type=Path, default=Path("out/still"), help="output folder")
    add_sim_arg(p, "that runs the RTL")
    p.add_argument("--algo", choices=ALGOS, default="linear", help="demosaic algorithm")
    p.add_argument("--width", type=int_arg(8, MAX_SIZE, even=True), default=320,
                   help="frame width, pixels")
    p.add_argument("--height", type=int_arg(8, MAX_SIZE, even=True), default=256,
                   help="frame height, pixels")
    p.add_argument("--seed", type=int_arg(0, 2**32 - 1), default=0, help="noise seed")
    p.set_defaults(func=main)
    return p


def draw_truth(rgb8: np.ndarray, truth) -> np.ndarray:
    """White boxes around the labels' exact projected extents, a cross at each centre."""
    img = rgb8.copy()
    h, w = img.shape[:2]
    for t in truth:
        if not t.in_view or t.disc_extent is None:
            continue
        e = t.disc_extent
        u0, u1 = int(np.floor(e.umin)), int(np.ceil(e.umax))
        v0, v1 = int(np.floor(e.vmin)), int(np.ceil(e.vmax))
        u0, u1, v0, v1 = max(u0, 0), min(u1, w - 1), max(v0, 0), min(v1, h - 1)
        img[v0, u0:u1 + 1] = img[v1, u0:u1 + 1] = 255
        img[v0:v1 + 1, u0] = img[v0:v1 + 1, u1] = 255
        cu, cv = (int(round(c)) for c in t.centre_uv)
        img[max(cv - 4, 0):cv + 5, min(max(cu, 0), w - 1)] = (255, 0, 255)
        img[min(max(cv, 0), h - 1), max(cu - 4, 0):cu + 5] = (255, 0, 255)
    return img


def docked_scene(width: int, height: int, seed: int = 0):
    """The default scene with its three robots moved so their label centres project onto the
    centres of the tracker's default docking rectangles (leader first)."""
    import dataclasses

    from models import tracker as tm
    from models.render import Robot, default_scene, render
    sc = default_scene(width, height, seed=seed)
    robots = []
    for x0, x1, y0, y1 in tm.default_docks(width, height):
        u, v = (x0 + x1) / 2, (y0 + y1) / 2
        p = sc.camera.ray(np.array([u]), np.array([v]), plane_z=sc.robots[0].body_height_cm)
        robots.append(Robot(float(p[0][0]), float(p[0][1]), 90.0))
    return render(dataclasses.replace(sc, robots=robots))


def truth_doc(r, result: dict) -> dict:
    """The renderer's ground truth beside the chain's result."""
    from ubibot.cmd_render import truth_dict
    labels = truth_dict(r)
    rob = r.scene.robots
    unit = 2 * rob[0].disc_radius_cm
    followers = []
    for f in (1, 2):
        dx, dy = rob[f].x_cm - rob[0].x_cm, rob[f].y_cm - rob[0].y_cm
        got = result["followers"][f - 1]
        followers.append({"robot": f, "true_centre_distance_x100": round(100 * np.hypot(dx, dy) / unit, 1),
                          "true_longitudinal_x100": round(100 * abs(dy) / unit, 1),
                          "true_lateral_x100": round(100 * abs(dx) / unit, 1),
                          "rtl_Rc": got["Rc"], "rtl_Rv": got["Rv"], "rtl_Rh": got["Rh"]})
    robots = []
    for i, (t, rb) in enumerate(zip(labels, result["robots"])):
        robots.append({"robot": i, "floor_xy_cm": [round(rob[i].x_cm, 2), round(rob[i].y_cm, 2)],
                       **t, "rtl_centre": rb["centre"], "rtl_width": rb["width"],
                       "rtl_length": rb["length"]})
    return {"label_unit_cm": unit, "robots": robots, "followers": followers,
            "note": "Rv/Rh are edge-to-edge gaps over the label sizes; Rc is centre to centre "
                    "(compare it with true_centre_distance_x100)"}


@command("still")
def main(args) -> int:
    from PIL import Image

    from ubibot.cmd_frame import process, summary_lines, write_outputs
    from ubibot.cmd_demosaic import run_rtl
    from ubibot.cmd_render import truth_dict
    from ubibot.io import save_rgb

    out = args.out
    require_simulator(args.sim)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    print(f"rendering three robots in their docking rectangles, {args.width}x{args.height}, "
          f"seed {args.seed} ...", flush=True)
    r = docked_scene(args.width, args.height, seed=args.seed)
    raw = r.bayer("GRBG")
    np.save(out / "bayer_grbg.npy", raw)
    (out / "bayer_grbg.json").write_text(json.dumps(
        {"width": args.width, "height": args.height, "pattern": "GRBG", "seed": args.seed,
         "labels": truth_dict(r)}, indent=2))
    save_rgb(out / "scene_truth.png", np.clip(r.rgb_clean * 4095 + 0.5, 0, 4095).astype(np.uint16))
    print(f"playing it through cam_rx + demosaic ({args.algo}) on {args.sim} ...", flush=True)
    rgb, summary = run_rtl(raw, "GRBG", args.algo, args.sim, run_name="demo")
    save_rgb(out / f"rtl_{args.algo}.png", rgb)
    np.save(out / f"rtl_{args.algo}.npy", rgb)
    img = draw_truth((np.minimum(rgb, 4095) >> 4).astype(np.uint8), r.truth)
    Image.fromarray(img).save(out / f"rtl_{args.algo}_truth.png")
    print(f"playing it through the chain to the tracker and 2 x PPIR on {args.sim} ...",
          flush=True)
    img, result, run = process(raw, "GRBG", args.algo, {}, "rtl", args.sim,
                               run_name="demo-frame")
    result["input"] = str(out / "bayer_grbg.npy")
    write_outputs(out, img, result, run)
    truth = truth_doc(r, result)
    (out / "truth.json").write_text(json.dumps(truth, indent=2) + "\n")
    g = summary["group0"]
    report = {"scene": {"width": args.width, "height": args.height, "seed": args.seed,
                        "pattern": "GRBG", "labels": truth_dict(r)},
              "rtl": {"simulator": args.sim, "algo": args.algo, "samples": g["samples"],
                      "first_output_clock": g["first_clock"], "last_output_clock": g["last_clock"],
                      "equal_to_model": True, "frame_wall_s": round(summary["wall_s"], 2)},
              "chain": {"simulator": args.sim, "equal_to_model": True,
                        "frame_wall_s": run["wall_s"]},
              "wall_s": round(time.perf_counter() - t0, 1)}
    (out / "demo.json").write_text(json.dumps(report, indent=2))
    print(f"RTL == golden model on all {g['samples']} pixels, values and clocks "
          f"(outputs on clocks {g['first_clock']}..{g['last_clock']})")
    print("the chip (RTL == models/chip.py, every tap and record):")
    print("\n".join(summary_lines(result)))
    for t in truth["robots"]:
        print(f"  truth robot {t['robot']}: disc box centre "
              f"[{t['box_centre_uv'][0]:.1f}, {t['box_centre_uv'][1]:.1f}], "
              f"{t['width_px']:.1f}x{t['length_px']:.1f} px")
    for t in truth["followers"]:
        print(f"  truth follower {t['robot']}: centre distance {t['true_centre_distance_x100']} "
              f"(RTL Rc {t['rtl_Rc']}), label units x 100")
    for name in ("scene_truth.png", f"rtl_{args.algo}.png", f"rtl_{args.algo}_truth.png",
                 "overlay.png", "result.json", "run.json", "truth.json",
                 "bayer_grbg.npy", "bayer_grbg.json", "demo.json"):
        print(f"  {out / name}")
    print(f"done in {report['wall_s']} s")
    return 0
