"""`ubibot sbala --json GEOMETRY.json [--engine rtl|model]`: points A, C, D, F and the first turn.

GEOMETRY.json (label units x100; slopes x100 as magnitude + flags nx: dx<0, ny: dy<0):
  {"x0": 4000, "y0": 4000, "m": 2000, "nx": 1, "ny": 0, "side": 0, "nr": 400,
   "x2": 4400, "y2": 2000, "h_m": 2000, "h_nx": 0, "h_ny": 0, "extended": 1, "r0": 200}
side 0 = A to the right of the leader's direction, 1 = left. A list of such objects is accepted.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

KEYS = ("x0", "y0", "m", "nx", "ny", "side", "nr", "x2", "y2", "h_m", "h_nx", "h_ny")


def add_parser(subparsers):
    p = subparsers.add_parser("sbala", help="SBALA points A, C, D, F and the first turn")
    p.add_argument("--json", required=True, help="geometry file (see ubibot/cmd_sbala.py)")
    p.add_argument("--engine", choices=("model", "rtl"), default="model")
    p.add_argument("--sim", default="icarus", help="simulator for --engine rtl")
    p.set_defaults(func=main)
    return p


def _load(path: str) -> list[dict]:
    data = json.loads(Path(path).read_text())
    geoms = data if isinstance(data, list) else [data]
    for g in geoms:
        missing = [k for k in KEYS if k not in g]
        if missing:
            raise ValueError(f"geometry is missing {', '.join(missing)}")
        g.setdefault("extended", 0)
        g.setdefault("r0", 200)
        for k in KEYS + ("extended", "r0"):
            g[k] = int(g[k])
    return geoms


def main(args) -> int:
    try:
        geoms = _load(args.json)
    except (OSError, ValueError) as e:
        print(f"ubibot sbala: {e}", file=sys.stderr)
        return 2
    if args.engine == "model":
        from models import sbala as M
        out = [M.compute(g) for g in geoms]
    else:
        from tb.sbala.bench import run_sbala_json
        try:
            out = run_sbala_json(args.sim, "job_file", "SBALA_JOB", geoms, "job_out.json",
                                 run_name="cli")
        except Exception as e:  # simulator missing or failed
            print(f"ubibot sbala: RTL run failed: {e}", file=sys.stderr)
            return 1
    print(json.dumps(out if len(out) > 1 else out[0], indent=1))
    return 0


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(prog="ubibot")
    add_parser(ap.add_subparsers(dest="cmd", required=True))
    a = ap.parse_args()
    sys.exit(a.func(a))
