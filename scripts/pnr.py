#!/usr/bin/env python3
"""Place and route of every registry core (tb/cores.py) at its thesis configuration with
nextpnr-ecp5 (LFE5U-85F, CABGA381): fmax against 77 MHz (38.5 MHz for SBALA), utilization and
the critical path (tb/pnr.py). Synthesizes first with the ECP5 flow (tb/synth.py, cached).

    python scripts/pnr.py                 every core: build/pnr/pnr.json and build/pnr/pnr.md
    python scripts/pnr.py --core ppir     one core (all its synthesis configurations)
    python scripts/pnr.py -j 2            two nextpnr processes at a time (default 1: the
                                          machine is shared; a big core takes minutes)

Results are cached under build/pnr/ by the job's synthesis inputs (tb/pnr.py cache_dir): a
core whose files did not change is not rerun.
Exit status: 0 done, 1 a core failed synthesis or P&R, 2 bad arguments, 3 a tool is missing.
"""
from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tb import pnr  # noqa: E402
from tb.synth import SynthError, _rel, jobs as synth_jobs, select, synth_ecp5, yosys_version  # noqa: E402

OUT_JSON = pnr.BUILD / "pnr.json"
OUT_MD = pnr.BUILD / "pnr.md"


def run_all(jobs, workers: int = 1, log=print, cached_only: bool = False) -> list[dict]:
    """Synthesize (ECP5) and place and route ``jobs``; a list of row dicts (an ``error`` key on
    failure), in job order. ``cached_only``: P&R results only from the cache; a job without one
    gets ``pnr`` None and a ``pending`` note instead of a run."""
    def one(job):
        row = {"name": job.name, "tag": job.tag, "label": job.label, "clock_mhz": job.clock_mhz}
        try:
            s = synth_ecp5(job)
            row["synth"] = s.as_dict()
            try:
                r = pnr.place_and_route(s, job.clock_mhz, cached_only=cached_only)
            except pnr.NotCached as e:
                row["pnr"], row["pending"] = None, str(e)
                log(f"  {job.tag}: {e}")
                return row
            row["pnr"] = r.as_dict()
            log(f"  {job.tag}: fmax {pnr.fmt_fmax(r.fmax)} vs {job.clock_mhz:g} MHz "
                f"({r.seconds:.0f} s{', cached' if r.cached else ''})")
        except (SynthError, pnr.PnrError) as e:
            row["error"] = str(e)
            log(f"  {job.tag}: error: {e}")
        return row
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        return list(pool.map(one, jobs))


def table(rows: list[dict]) -> str:
    out = ["| core / parameters | LUT4 | CCU2C | FF | DP16KD | MULT18X18D | fmax achieved "
           "| its clock | meets it | meets 77 MHz | critical path (start -> end) | P&R time |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|---:|"]
    for row in rows:
        if "error" in row:
            out.append(f"| {row['label']} | failed: {row['error']} |" + " |" * 10)
            continue
        s, p = row["synth"], row["pnr"]
        if p is None:
            out.append(f"| {row['label']} | {s['lut4']:,} | {s['ccu2c']:,} | {s['ffs']:,} "
                       f"| {s['dp16kd']} | {s['mult18']} | not placed and routed yet |"
                       + " |" * 5)
            continue
        f = p["fmax"]
        out.append(
            f"| {row['label']} | {s['lut4']:,} | {s['ccu2c']:,} | {s['ffs']:,} | {s['dp16kd']} "
            f"| {s['mult18']} | {pnr.fmt_fmax(f)} | {row['clock_mhz']:g} MHz "
            f"| {'yes' if pnr.fmax_meets(f, row['clock_mhz']) else '**no**'} "
            f"| {'yes' if pnr.fmax_meets(f, pnr.PIXEL_MHZ) else '**no**'} "
            f"| `{p['start']}` -> `{p['end']}` ({p['path_ns']:.1f} ns) | {p['seconds']:.0f} s |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    names = list(dict.fromkeys(c.name for c in synth_jobs()))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--core", choices=names, help="one core (default: all)")
    ap.add_argument("-j", "--jobs", type=int, default=1)
    args = ap.parse_args(argv)
    try:
        yosys_version()
        pnr.nextpnr_version()
    except (SynthError, pnr.PnrError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    jobs = select(args.core, {})
    print(f"place and route of {len(jobs)} job(s) on {pnr.DEVICE} {pnr.PACKAGE}",
          file=sys.stderr)
    rows = run_all(jobs, args.jobs, log=lambda m: print(m, file=sys.stderr))
    pnr.BUILD.mkdir(parents=True, exist_ok=True)
    out = OUT_JSON if args.core is None else pnr.BUILD / f"pnr_{args.core}.json"
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(json.dumps(rows, indent=1) + "\n")
    tmp.replace(out)
    text = table(rows)
    if args.core is None:
        OUT_MD.write_text(f"# Place and route ({pnr.DEVICE} {pnr.PACKAGE}, "
                          f"{pnr.nextpnr_version()})\n\n{text}\n")
    print(text)
    print(f"wrote {_rel(out)}", file=sys.stderr)
    return 1 if any("error" in r for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
