"""`ubibot localize`: landmarks and robot position in cm from a reference image and robot
images, through the localization pipeline (golden models or RTL)."""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np

from ubibot.validate import (EXIT_CODES_HELP, HelpFormatter, UserError, add_engine_args,
                             command, note, require_simulator)

DESCRIPTION = f"""\
Find the four landmarks in a reference image, then the robot in each image, and print their
positions as JSON (Ghorbel 2012, 2013; docs/algorithms.md section 13). Each frame goes
through grayscale -> Sobel (exact root) -> threshold -> [erosion, robot images only] ->
circle Hough (ring accumulator, non-maximum suppression); the landmark reference and the
pixel-to-centimetre transform (Kx, Ky) are computed from the Hough stage's peak records.

input (REFERENCE, IMAGE ...): 640x480 colour frames, each
  a .npy file: a (480, 640, 3) uint16 array of 12-bit R, G, B (0..4095), e.g. a frame of
      models/loc_scene.py; or an image file (.png .jpg .bmp .tif .ppm): its 8-bit RGB
      shifted left by 4 to 12 bits.
  Landmarks: four circular discs at the corners of the work area, radius --landmark-r pixels;
  landmark 1 (the origin) is the bottom-left one, 2 bottom-right, 3 top-right, 4 top-left.
  The robot: a round robot whose eroded edge blob has radius --robot-r pixels.

output (stdout, JSON):
  reference.landmarks_px  [{{n, j, i}}]: landmark n's column j and row i (pixels)
  reference.kx_cm_per_px, reference.ky_cm_per_px: Kx = Dx / (j2 - j1), Ky = Dy / (i4 - i1)
      (Ky < 0: rows grow downwards, y grows up the picture)
  images[]: {{file, robot}}; robot = {{j, i (pixels), votes, x_cm, y_cm}} with
      x = (j - j1) Kx, y = (i - i1) Ky, or null when no robot circle was found
  engine: "model", or "rtl/<sim>" (every stage and the peak records equal to the model)
  --out PNG: the last image annotated (landmarks blue, robot red).
A reference with fewer than four landmark circles, coincident landmarks or a degenerate
spacing is refused with a one-line message (exit 2), as is a frame of another size.

example:
  ubibot localize ref.npy robot1.npy robot2.png --out robot2_found.png
  ubibot localize ref.png robot.png --engine rtl --sim verilator

{EXIT_CODES_HELP}"""


def add_parser(sub):
    p = sub.add_parser("localize", help="landmarks and robot position in cm (RTL or model)",
                       description=DESCRIPTION, formatter_class=HelpFormatter)
    p.add_argument("reference", type=Path, help="the reference image (no robot)")
    p.add_argument("images", type=Path, nargs="+", help="robot images")
    p.add_argument("--dx-cm", type=float, default=110.0, help="landmark spacing along x (cm)")
    p.add_argument("--dy-cm", type=float, default=80.0, help="landmark spacing along y (cm)")
    p.add_argument("--landmark-r", type=int, default=10, help="landmark radius (pixels)")
    p.add_argument("--robot-r", type=int, default=12, help="eroded robot blob radius (pixels)")
    p.add_argument("--out", type=Path, default=None, help="annotated PNG of the last image")
    add_engine_args(p, "the chain tb/loc_hough (reference and tracking modes) in the cocotb harness, scored "
                       "against the model")
    p.set_defaults(func=main)
    return p


def load_rgb(path: Path, width: int, height: int) -> np.ndarray:
    if not path.exists():
        raise UserError(f"{path}: no such file")
    if path.suffix.lower() == ".npy":
        try:
            a = np.load(path, allow_pickle=False)
        except Exception as e:
            raise UserError(f"{path}: not a readable .npy file ({e})") from None
        if a.dtype != np.uint16:
            raise UserError(f"{path}: dtype {a.dtype}, expected uint16 12-bit RGB")
        if a.size and a.max() > 4095:
            raise UserError(f"{path}: samples over 4095 (12-bit RGB expected)")
    else:
        import cv2
        img = cv2.imread(str(path), cv2.IMREAD_COLOR)
        if img is None:
            raise UserError(f"{path}: not a readable image file")
        a = img[..., ::-1].astype(np.uint16) << 4
    if a.ndim != 3 or a.shape[2] != 3:
        raise UserError(f"{path}: shape {a.shape}, expected (height, width, 3) RGB")
    if a.shape[:2] != (height, width):
        raise UserError(f"{path}: frame is {a.shape[1]}x{a.shape[0]}, the pipeline is built "
                        f"for {width}x{height}")
    return a.astype(np.int64)


def peaks(chain, rgb: np.ndarray, engine: str, sim: str, top) -> list:
    from models.grayscale import pack_rgb
    from models import localize as loc
    if engine == "model":
        return loc.model_peaks(chain, rgb)
    from tb.hough_circle.bench import run_hough
    w = rgb.shape[1]
    r = chain.stages[-2].radius
    from models import hough_circle as hc
    with tempfile.TemporaryDirectory() as td:
        res = run_hough(sim, chain, pack_rgb(rgb)[None], Path(td), run_name="cli", top=top,
                        mon_in=True, max_frames=1,
                        timing={"hblank": 16, "fv_pre": 8, "fv_post": 8,
                                "vblank": hc.min_vblank(w, r) + 8})
    return [(p["x"], p["y"], p["votes"]) for p in res["peaks"]]


@command("localize")
def main(args) -> int:
    from models import localize as loc
    cfg = loc.Config(landmark_r=args.landmark_r, robot_r=args.robot_r, dx_cm=args.dx_cm,
                     dy_cm=args.dy_cm)
    for name, v in (("--landmark-r", args.landmark_r), ("--robot-r", args.robot_r)):
        if not 1 <= v <= 60:
            raise UserError(f"{name} {v} is out of range 1..60 pixels")
    if args.out is not None and args.out.suffix.lower() != ".png":
        raise UserError(f"--out {args.out}: must be a .png file")
    ref_rgb = load_rgb(args.reference, cfg.width, cfg.height)
    imgs = [load_rgb(p, cfg.width, cfg.height) for p in args.images]
    if args.engine == "rtl":
        require_simulator(args.sim)
    from tb.hough_circle.bench import REF, TRACK
    t = time.perf_counter()
    try:
        ref = loc.reference(peaks(loc.reference_chain(cfg), ref_rgb, args.engine, args.sim,
                                  REF), cfg)
    except loc.LocalizeError as e:
        raise UserError(f"{args.reference}: {e}") from None
    out = {"engine": "model" if args.engine == "model" else f"rtl/{args.sim}",
           "reference": ref.as_dict(), "images": []}
    fix = None
    for path, rgb in zip(args.images, imgs):
        fix = loc.track(peaks(loc.tracking_chain(cfg), rgb, args.engine, args.sim, TRACK),
                        ref, cfg)
        if fix is None:
            note("localize", f"{path}: no robot circle found")
        out["images"].append({"file": str(path), "robot": fix})
    if args.out is not None:
        import cv2
        img = np.clip(imgs[-1] >> 4, 0, 255).astype(np.uint8)[..., ::-1].copy()
        for j, i in ref.landmarks:
            cv2.circle(img, (int(round(j)), int(round(i))), cfg.landmark_r + 3, (255, 0, 0), 1)
        if fix is not None:
            cv2.circle(img, (int(round(fix["j"])), int(round(fix["i"]))), cfg.robot_r + 3,
                       (0, 0, 255), 2)
        cv2.imwrite(str(args.out), img)
    out["seconds"] = round(time.perf_counter() - t, 2)
    print(json.dumps(out, indent=1))
    return 0
