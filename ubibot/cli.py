"""`ubibot` -- run a frame, a core or the demo without writing Python.

    ubibot demosaic INPUT OUTPUT [--algo A] [--pattern P] [--engine model|rtl] [--sim S]
    ubibot render OUTPUT.npy [--width W --height H --seed N --pattern P]
    ubibot ppir --json MEASUREMENTS.json [--engine model|rtl] [--sim S]
    ubibot sbala --json GEOMETRY.json [--engine model|rtl] [--sim S]
    ubibot frame INPUT --out DIR [--engine model|rtl] [--sim S] [--config FILE]
    ubibot demo [--scenario FILE] [--engine rtl|model] [--sim S] [--out DIR] [--frames N]
    ubibot still [--out DIR] [--sim S] [--algo A]
    ubibot motion FRAME1 FRAME2 [...] --out DIR [--k K] [--engine model|rtl] [--sim S]
    ubibot localize REFERENCE IMAGE [...] [--out PNG] [--engine model|rtl] [--sim S]

'ubibot COMMAND --help' shows each command's input format with an example, its defaults and
the meaning and units of every output field. The algorithms are described in
docs/algorithms.md. --engine defaults to model (demo: rtl); --sim to verilator (or icarus).

Exit codes, the same for every command: 0 success; 1 the RTL run failed (build, crash or
RTL != model); 2 bad input (a one-line message naming the field); 3 a missing tool (named).
No command leaves a half-written output behind.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:   # an editable install puts it there; a plain checkout may not
    sys.path.insert(0, str(ROOT))


# commands that are not one core's (the cores' come from the registry, tb/cores.py)
TOOL_COMMANDS = ("render", "frame", "demo", "still", "localize")


def command_modules() -> list[str]:
    """``ubibot.cmd_<name>`` of every subcommand: each core's CLI entry in the registry, then
    the tools."""
    from tb.cores import commands

    names = [cli for _, cli in commands()] + list(TOOL_COMMANDS)
    return [f"ubibot.cmd_{n}" for n in dict.fromkeys(names)]


def build_parser() -> argparse.ArgumentParser:
    import importlib

    from ubibot.validate import HelpFormatter

    ap = argparse.ArgumentParser(prog="ubibot", description=__doc__.split("\n", 1)[1],
                                 formatter_class=HelpFormatter)
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for mod in command_modules():
        importlib.import_module(mod).add_parser(sub)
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
