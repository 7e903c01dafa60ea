"""`ubibot` -- run a frame, a core or the demo without writing Python.

    ubibot demosaic INPUT OUTPUT [--algo A] [--pattern P] [--engine rtl|model] [--sim S]
    ubibot render OUTPUT.npy [--width W --height H --seed N --pattern P]
    ubibot ppir --json MEASUREMENTS.json [--engine rtl|model]
    ubibot sbala --json GEOMETRY.json [--engine rtl|model]
    ubibot demo [--out DIR] [--sim S] [--algo A]

Every command exits 0 on success and non-zero with a one-line message on stderr on bad input,
a missing simulator or an RTL/model mismatch; it never leaves a half-written output behind.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:   # an editable install puts it there; a plain checkout may not
    sys.path.insert(0, str(ROOT))


def build_parser() -> argparse.ArgumentParser:
    from ubibot import cmd_demo, cmd_demosaic, cmd_ppir, cmd_render, cmd_sbala

    ap = argparse.ArgumentParser(prog="ubibot", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for mod in (cmd_demosaic, cmd_render, cmd_ppir, cmd_sbala, cmd_demo):
        mod.add_parser(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("ubibot: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
