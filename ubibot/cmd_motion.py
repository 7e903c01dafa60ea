"""`ubibot motion`: OPC motion detection on a sequence of RGB frames, RTL or golden model."""
from __future__ import annotations

import io
import json
import time
from pathlib import Path

import numpy as np

from models.opc import DEFAULTS
from ubibot.validate import (EXIT_CODES_HELP, HelpFormatter, UserError, add_engine_args, command,
                             int_arg, require_simulator)

MAX_FRAMES = 64

DESCRIPTION = f"""\
Motion detection by one-page comparison (OPC, docs/algorithms.md section 7, docs/opc.md):
each frame is compared with the previous one through 5-bit per-colour slot values, the
moving slots are kept only where three consecutive lines agree, and the survivors are marked.
The first frame has nothing to compare with: it never has marks.

input (FRAME1 FRAME2 [...], 2..{MAX_FRAMES} frames, all the same size, the width a multiple of
  --slot-w):
  a .npy file: a 3-D uint16 array (height, width, 3) of 12-bit R, G, B 0..4095, e.g. what
      'ubibot demosaic IN OUT.npy' writes;
  or an image file (.png .jpg .bmp .tif .ppm): its 8-bit RGB shifted left by 4 to 12 bits.
settings: --k, the minimum change of a slot value's three low bits (0..31, default
  {DEFAULTS['k']}; a change of the two high bits always counts); slots of --slot-w pixels
  (default {DEFAULTS['slot_w']}); bands: a pixel counts for colour c when
  {DEFAULTS['bands'][0][0]} <= c <= {DEFAULTS['bands'][0][1]} (the core's defaults, every colour).

output (--out DIR, made if missing; its parent must exist):
  frame_000.png, frame_001.png, ...: each frame (8-bit, >> 4) with its motion marks white;
  motion.gif: those overlays as an animated GIF (500 ms a frame, looping);
  motion.json: {{"width", "height", "slot_w", "k", "bands", "engine", "frames": [{{"index",
      "input", "count", "moving_slots": [[row, slot], ...]}}, ...]}}: per frame the marked
      slots (slot s of row y covers columns s*slot_w .. s*slot_w + slot_w-1), count = how
      many (what the core's per-frame count_o gives).
  With --engine rtl the frames are played through rtl/opc.v -> rtl/overlay.v in the cocotb
  harness (tb/opc_overlay; K and the bands through the register map, the overlay's motion
  layer only): the PNGs and the GIF are the RTL overlay's picture, the JSON the RTL's marks,
  every mark and pixel scored against the models, value and clock; nothing is written unless
  they agree.
  Nothing is written on an error.

example:
  ubibot motion f0.png f1.png f2.png --out motion/
  ubibot motion f0.npy f1.npy f2.npy --out motion/ --k 2 --engine rtl --sim icarus
  prints one line: wrote motion/ (3 frames WxH, K 2, 32-pixel slots; moving slots per frame
  0, n1, n2; the engine)

{EXIT_CODES_HELP}"""


def add_parser(sub):
    p = sub.add_parser("motion", help="OPC motion detection on RGB frames (RTL or model)",
                       description=DESCRIPTION, formatter_class=HelpFormatter)
    p.add_argument("frames", type=Path, nargs="+", metavar="FRAME",
                   help=".npy (H, W, 3) uint16 12-bit RGB or an image file; two or more")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--k", type=int_arg(0, 31), default=DEFAULTS["k"],
                   help="minimum low-bit change of a slot value (the core's k_i)")
    p.add_argument("--slot-w", type=int_arg(1, 1024), default=DEFAULTS["slot_w"],
                   help="pixels per slot")
    add_engine_args(p, "rtl/opc.v -> rtl/overlay.v in the cocotb harness, scored against "
                       "the models")
    p.set_defaults(func=main)
    return p


def load_rgb(path: Path) -> np.ndarray:
    """(H, W, 3) int64 12-bit RGB from a .npy or an 8-bit image."""
    from ubibot.io import IMAGE_EXTS
    path = Path(path)
    if not path.exists():
        raise UserError(f"{path}: no such file")
    if path.suffix.lower() == ".npy":
        try:
            rgb = np.load(path, allow_pickle=False)
        except Exception as e:  # corrupt or not an .npy
            raise UserError(f"{path}: not a readable .npy file ({e})") from None
        if rgb.ndim != 3 or rgb.shape[2] != 3:
            raise UserError(f"{path}: an RGB frame is a (height, width, 3) array, this one has "
                            f"shape {rgb.shape}")
        if rgb.dtype != np.uint16:
            raise UserError(f"{path}: expected dtype uint16 (12-bit samples), got {rgb.dtype}")
        if int(rgb.max(initial=0)) > 4095:
            raise UserError(f"{path}: sample value {int(rgb.max())} is over 4095 (12-bit)")
    elif path.suffix.lower() in IMAGE_EXTS:
        from PIL import Image
        try:
            rgb = np.asarray(Image.open(path).convert("RGB")).astype(np.uint16) << 4
        except Exception as e:
            raise UserError(f"{path}: cannot read the image ({e})") from None
    else:
        raise UserError(f"{path}: unknown input type {path.suffix!r}; give a .npy RGB frame "
                        f"or an image ({', '.join(sorted(IMAGE_EXTS))})")
    if rgb.shape[0] < 1 or rgb.shape[1] < 1:
        raise UserError(f"{path}: an empty frame ({rgb.shape[1]}x{rgb.shape[0]})")
    return rgb.astype(np.int64)


def load_frames(paths, slot_w: int) -> np.ndarray:
    if len(paths) < 2:
        raise UserError(f"FRAME: give at least two frames (motion is a change between frames), "
                        f"got {len(paths)}")
    if len(paths) > MAX_FRAMES:
        raise UserError(f"FRAME: at most {MAX_FRAMES} frames, got {len(paths)}")
    frames = [load_rgb(p) for p in paths]
    h, w, _ = frames[0].shape
    for p, f in zip(paths, frames):
        if f.shape[:2] != (h, w):
            raise UserError(f"{p}: frame size {f.shape[1]}x{f.shape[0]} differs from the first "
                            f"frame's {w}x{h}")
    if w % slot_w:
        raise UserError(f"{paths[0]}: width {w} is not a multiple of --slot-w {slot_w}")
    if h < 2 or w < 2:
        raise UserError(f"{paths[0]}: frames must be at least 2x2 pixels, got {w}x{h}")
    return np.stack(frames)


def overlay(rgb: np.ndarray, marks: np.ndarray) -> np.ndarray:
    """(H, W, 3) 8-bit picture with the marks white."""
    img = (np.minimum(rgb, 4095) >> 4).astype(np.uint8)
    img[marks.astype(bool)] = 255
    return img


def write_outputs(out: Path, paths, rgb: np.ndarray, marks: np.ndarray, info: dict,
                  pictures: np.ndarray | None = None) -> list:
    """The overlays, the GIF and the JSON, each written atomically; returns the counts.
    ``pictures`` (F, H, W, 3) 12-bit: the overlays as made elsewhere (the RTL overlay's
    output); by default painted here (:func:`overlay`)."""
    from PIL import Image

    from models.stream import atomic_write
    out.mkdir(exist_ok=True)
    slot_w = info["slot_w"]
    images, frames = [], []
    for i, (p, f, m) in enumerate(zip(paths, rgb, marks)):
        img = Image.fromarray(overlay(f, m) if pictures is None else
                              (np.asarray(pictures[i], np.int64) >> 4).astype(np.uint8))
        buf = io.BytesIO()
        img.save(buf, "PNG")
        atomic_write(out / f"frame_{i:03d}.png", buf.getvalue())
        images.append(img)
        ys, ss = np.nonzero(m[:, ::slot_w])
        frames.append({"index": i, "input": str(p), "count": int(len(ys)),
                       "moving_slots": [[int(y), int(s)] for y, s in zip(ys, ss)]})
    buf = io.BytesIO()
    images[0].save(buf, "GIF", save_all=True, append_images=images[1:], duration=500, loop=0)
    atomic_write(out / "motion.gif", buf.getvalue())
    atomic_write(out / "motion.json", (json.dumps({**info, "frames": frames}, indent=1)
                                       + "\n").encode())
    return [f["count"] for f in frames]


@command("motion")
def main(args) -> int:
    from models.opc import Opc, pack_rgb

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: --out must be a folder, this is a file")
    if not out.parent.exists():
        raise UserError(f"{out.parent}: no such folder (the parent of --out)")
    rgb = load_frames(args.frames, args.slot_w)
    model = Opc(slot_w=args.slot_w, k=args.k)
    t = time.perf_counter()
    pictures = None
    if args.engine == "model":
        marks = model.marks(pack_rgb(rgb))
        how = "golden model"
    else:
        require_simulator(args.sim)
        from tb.opc.bench import run_overlay
        marks, pictures = run_overlay(args.sim, model, rgb)
        how = (f"RTL opc -> overlay on {args.sim}, equal to the golden models in every mark, "
               "pixel and clock")
    f, h, w, _ = rgb.shape
    info = {"width": w, "height": h, "slot_w": args.slot_w, "k": args.k,
            "bands": [list(b) for b in model.bands], "engine": args.engine}
    counts = write_outputs(out, args.frames, rgb, marks, info, pictures)
    print(f"wrote {out}/ ({f} frames {w}x{h}, K {args.k}, {args.slot_w}-pixel slots; moving "
          f"slots per frame {', '.join(map(str, counts))}; {how}; "
          f"{time.perf_counter() - t:.1f} s)")
    return 0
