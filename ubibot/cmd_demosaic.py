"""`ubibot demosaic`: one Bayer frame through the demosaicker, RTL or golden model.

    ubibot demosaic INPUT OUTPUT --algo {nearest,linear,bilinear,malvar}
                    --pattern {RGGB,GRBG,GBRG,BGGR} --engine {rtl,model} [--sim {icarus,verilator}]

INPUT: a .npy 2-D uint16 array of 12-bit Bayer samples, or an image file (mosaiced with the
pattern, 8-bit values shifted left by 4). OUTPUT: .npy (H, W, 3) uint16 12-bit RGB, or .png
(8-bit). ``--engine rtl`` plays the frame through rtl/demosaic.v in the cocotb harness; the
harness scores every output against the golden model (values and clocks), so a result is only
written if RTL and model agree exactly.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from models.bayer import PATTERNS
from models.demosaic import ALGOS


def add_parser(sub):
    p = sub.add_parser("demosaic", help="demosaic one Bayer frame (RTL or model)",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("input", type=Path, help=".npy uint16 Bayer frame or an image file")
    p.add_argument("output", type=Path, help=".npy (12-bit RGB) or .png (8-bit)")
    p.add_argument("--algo", choices=ALGOS, default="linear")
    p.add_argument("--pattern", choices=PATTERNS, default="GRBG")
    p.add_argument("--engine", choices=("rtl", "model"), default="model")
    p.add_argument("--sim", choices=("icarus", "verilator"), default="verilator",
                   help="simulator for --engine rtl (default verilator)")
    p.set_defaults(func=main)
    return p


def run_rtl(raw: np.ndarray, pattern: str, algo: str, sim: str, timing: dict | None = None,
            run_name: str = "cli") -> tuple[np.ndarray, dict]:
    """Play one frame through the RTL bench; returns (rgb, bench summary)."""
    from tb.demosaic.bench import run_demosaic

    with tempfile.TemporaryDirectory() as td:
        td = Path(td)
        summary = run_demosaic(sim, td, raw, pattern, algo, max_frames=1, mon_in=False,
                               timing=timing or {"hblank": 32, "fv_pre": 8, "fv_post": 8},
                               run_name=run_name, save_output=str(td / "rgb.npy"))
        rgb = np.load(td / "rgb.npy")[0]
    return rgb, summary


def main(args) -> int:
    from tb.runner import SimulationFailed, SimulatorMissing, check_simulator
    from ubibot.io import UserError, check_output_path, load_bayer, save_rgb

    try:
        check_output_path(args.output)
        raw = load_bayer(args.input, args.pattern)
        t = time.perf_counter()
        if args.engine == "model":
            from models.demosaic import demosaic
            rgb = demosaic(raw, args.pattern, args.algo)
            how = "golden model"
        else:
            check_simulator(args.sim)
            rgb, summary = run_rtl(raw, args.pattern, args.algo, args.sim)
            how = f"RTL on {args.sim}, equal to the golden model in every value and clock"
        save_rgb(args.output, rgb)
    except UserError as e:
        print(f"ubibot demosaic: {e}", file=sys.stderr)
        return 2
    except SimulatorMissing as e:
        print(f"ubibot demosaic: {e}", file=sys.stderr)
        return 3
    except SimulationFailed as e:
        print(f"ubibot demosaic: the RTL run failed: {str(e)[:2000]}", file=sys.stderr)
        return 1
    h, w = raw.shape
    print(f"wrote {args.output} ({w}x{h}, {args.algo}, {args.pattern}; {how}; "
          f"{time.perf_counter() - t:.1f} s)")
    return 0
