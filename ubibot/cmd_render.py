"""`ubibot render`: render a scene to a 12-bit Bayer frame (.npy) with its ground truth.

    ubibot render OUTPUT.npy [--width 1280 --height 1024 --seed 0 --pattern GRBG]

Writes OUTPUT.npy (uint16 Bayer), OUTPUT.json (ground truth: label centres and sizes in
pixels) and OUTPUT.png (the noiseless RGB, 8-bit) -- the default three-robot scene.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from models.bayer import PATTERNS


def add_parser(sub):
    p = sub.add_parser("render", help="render the default scene to a Bayer frame",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("output", type=Path, help="OUTPUT.npy")
    p.add_argument("--width", type=int, default=1280)
    p.add_argument("--height", type=int, default=1024)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--pattern", choices=PATTERNS, default="GRBG")
    p.set_defaults(func=main)
    return p


def truth_dict(r) -> list[dict]:
    out = []
    for t in r.truth:
        out.append({"centre_uv": [float(v) for v in t.centre_uv],
                    "box_centre_uv": [float(v) for v in t.box_centre_uv],
                    "width_px": float(t.width_px), "length_px": float(t.length_px),
                    "in_view": bool(t.in_view)})
    return out


def main(args) -> int:
    import io

    from models.render import render_default_scene
    from models.stream import atomic_write
    from ubibot.io import save_rgb

    out = args.output
    if out.suffix.lower() != ".npy":
        print(f"ubibot render: {out}: the output must be a .npy file", file=sys.stderr)
        return 2
    if args.width < 4 or args.height < 4 or args.width % 2 or args.height % 2:
        print(f"ubibot render: {args.width}x{args.height}: sizes must be even and >= 4",
              file=sys.stderr)
        return 2
    if not out.parent.exists():
        print(f"ubibot render: {out.parent}: no such folder", file=sys.stderr)
        return 2
    r = render_default_scene(args.width, args.height, seed=args.seed)
    buf = io.BytesIO()
    np.save(buf, r.bayer(args.pattern))
    atomic_write(out, buf.getvalue())
    atomic_write(out.with_suffix(".json"), json.dumps(
        {"width": args.width, "height": args.height, "pattern": args.pattern,
         "seed": args.seed, "labels": truth_dict(r)}, indent=2).encode())
    save_rgb(out.with_suffix(".png"), np.clip(r.rgb_clean * 4095 + 0.5, 0, 4095).astype(np.uint16))
    print(f"wrote {out}, {out.with_suffix('.json')}, {out.with_suffix('.png')}")
    return 0
