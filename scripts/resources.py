#!/usr/bin/env python3
"""docs/RESOURCES.md: our hardware figures per block beside Yu 2011 Table 8.1 (logic elements
per block) and Table 7.1 (registers, memory bits, multipliers), from the ECP5 flow of
tb/synth.py and the place and route of tb/pnr.py (both cached under build/).

    python scripts/resources.py           (make resources / make docs) rewrites docs/RESOURCES.md
    python scripts/resources.py --check   prints the doc, writes nothing

Every registry core with a synthesis configuration (tb/cores.py) gets a row in the per-core
table; the block table maps the cores to Y's blocks by name (:data:`BLOCKS`), so a core added
later appears in the per-core table at once and in its block as soon as its name matches.
Exit status: 0 written, 1 a core failed synthesis or P&R, 3 a tool is missing.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tb import cores as registry  # noqa: E402
from tb import docstamp, pnr  # noqa: E402
from tb.synth import SynthError, jobs as synth_jobs, yosys_version  # noqa: E402
from scripts.pnr import run_all  # noqa: E402

DOC = ROOT / "docs" / "RESOURCES.md"


@dataclass(frozen=True)
class Block:
    """A row of Y's Table 8.1 and the registry cores that make it up in our design."""
    label: str
    y_les: int | None
    members: tuple            # (core name, {param: value} the config must have, how many)
    planned: tuple = ()       # parts of the block that no registry core implements yet:
                              # (what, registry names that would implement it)


# Yu 2011 Table 8.1 (logic elements per block, Cyclone II EP2C70) and Table 7.1 (whole design)
BLOCKS = (
    Block("capture / demosaic / VGA", 1779,
          (("cam_rx", {}, 1), ("demosaic", {"ALGO": 1}, 1)),
          (("VGA output", ("vga", "overlay", "display")),)),
    Block("green + blue discrimination", 4215,
          (("noise_filter", {}, 1),),
          (("colour discrimination", ("colour_disc", "color_disc", "discrimination",
                                      "colour_discrimination", "disc")),)),
    Block("motion detection (OPC)", 373, (),
          (("OPC", ("opc", "motion")),)),
    Block("tracking of three robots", 2141, (),
          (("tracker", ("tracker", "tracking")),)),   # the core, not the track chain
    Block("two PPIR", 15998, (("ppir", {}, 2),)),
    Block("steering and formation (three robots)", 23845,
          (("sbala", {}, 2), ("formation_speed", {}, 2)),
          (("formation control beyond the speed controller", ("formation",)),)),
)
Y_TOTAL_LES = 48351
Y_REGISTERS = 8319
Y_MEMORY_BITS = 128868
Y_MULT9 = 108
M4K_BITS = 4608            # a Cyclone II M4K block: 4,096 data + 512 parity bits

KIND = {
    "les": "Cyclone II LE = one 4-input LUT + one register (+ carry logic); ours: ECP5 LUT4 + "
           "2 per CCU2C carry cell, and TRELLIS_FF, counted apart. *LE estimate* = max(LUT "
           "equivalents, FFs): a lower bound that assumes every FF packs with a LUT",
    "regs": "registers: Quartus' count vs TRELLIS_FF cells (both one bit each)",
    "mem": "memory bits: Y's M4K bits used vs the bits of the memories inferred from our RTL "
           "(the DP16KD block RAMs, 18,432 bits each, hold them with unused space)",
    "mult": "multipliers: Y's 9-bit embedded multiplier elements (an 18x18 uses two) vs our "
            "MULT18X18D 18x18 blocks, counted here as two 9-bit elements each",
}


def _match(job, name, params):
    return job.name == name and all(job.params.get(k) == v for k, v in params.items())


def _find(rows, name, params):
    for r in rows:
        if _match(r["job"], name, params):
            return r
    return None


def _present(names):
    """Registry cores that implement a planned part (by name or prefix); a core that is some
    block's member already (formation_speed, a first piece of formation control) is not."""
    have = {c.name for c in registry.CORES}
    members = {m[0] for b in BLOCKS for m in b.members}
    return sorted(n for n in have - members if any(n == a or n.startswith(a) for a in names))


def _le(s):
    lut = s["lut4"] + 2 * s["ccu2c"]
    return lut, max(lut, s["ffs"])


def block_rows(rows):
    out = []
    used = set()
    tot = {"lut": 0, "le": 0, "ff": 0, "mem": 0, "mult": 0, "y": 0}
    for b in BLOCKS:
        parts, missing, fig = [], [], {"lut": 0, "le": 0, "ff": 0, "mem": 0, "mult": 0}
        for name, params, k in b.members:
            r = _find(rows, name, params)
            if r is None or "error" in r:
                missing.append(name)
                continue
            used.add(r["job"].tag)
            s = r["synth"]
            lut, le = _le(s)
            for key, v in (("lut", lut), ("le", le), ("ff", s["ffs"]), ("mem", s["mem_bits"]),
                           ("mult", s["mult18"])):
                fig[key] += k * v
            parts.append(f"{k} x {name}" if k > 1 else name)
        for what, names in b.planned:
            got = _present(names)
            if got:
                for n in got:
                    if not any(r["job"].name == n for r in rows):
                        missing.append(f"{what} ({n} has no synthesis configuration in "
                                       "tb/cores.py)")
                    for r in rows:
                        if r["job"].name == n and "error" not in r and r["job"].tag not in used:
                            used.add(r["job"].tag)
                            s = r["synth"]
                            lut, le = _le(s)
                            fig["lut"] += lut
                            fig["le"] += le
                            fig["ff"] += s["ffs"]
                            fig["mem"] += s["mem_bits"]
                            fig["mult"] += s["mult18"]
                            parts.append(n)
                            break
            else:
                missing.append(what)
        if not parts:
            status = "not built yet"
            ours = "not built yet"
        else:
            status = ("built" if not missing else
                      f"partly built; not built yet: {', '.join(missing)}")
            ours = (f"{fig['le']:,} (LUT eq. {fig['lut']:,}, FF {fig['ff']:,}, "
                    f"{fig['mem']:,} memory bits, {fig['mult']} MULT18X18D)")
            for key in tot:
                if key != "y":
                    tot[key] += fig[key]
        tot["y"] += b.y_les or 0
        out.append(f"| {b.label} | {b.y_les:,} LEs | {' + '.join(parts) or '-'} | {ours} "
                   f"| {status} |")
    others = [r for r in rows if r["job"].tag not in used and "error" not in r]
    return out, tot, others


def core_table(rows):
    lines = ["| core / parameters | LUT4 | CCU2C | FF | inferred memory bits | DP16KD | "
             "MULT18X18D | LE estimate | fmax (P&R) | its clock | meets it | meets 77 MHz | "
             "critical path (start -> end, delay) | synth / P&R time |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|---:|"]
    for r in rows:
        j = r["job"]
        if "error" in r:
            lines.append(f"| {j.label} | failed: {r['error']} |" + " |" * 12)
            continue
        s, p = r["synth"], r["pnr"]
        lut, le = _le(s)
        if p is None:
            lines.append(f"| {j.label} | {s['lut4']:,} | {s['ccu2c']:,} | {s['ffs']:,} "
                         f"| {s['mem_bits']:,} | {s['dp16kd']} | {s['mult18']} | {le:,} "
                         f"| not placed and routed yet | {j.clock_mhz:g} MHz | - | - | - "
                         f"| {s['seconds']:.0f} s / - |")
            continue
        f = p["fmax"]
        lines.append(
            f"| {j.label} | {s['lut4']:,} | {s['ccu2c']:,} | {s['ffs']:,} | {s['mem_bits']:,} "
            f"| {s['dp16kd']} | {s['mult18']} | {le:,} | {pnr.fmt_fmax(f)}"
            f"{' (out of context)' if p.get('mode') == 'out-of-context' else ''} "
            f"| {j.clock_mhz:g} MHz "
            f"| {'yes' if pnr.fmax_meets(f, j.clock_mhz) else '**no**'} "
            f"| {'yes' if pnr.fmax_meets(f, pnr.PIXEL_MHZ) else '**no**'} "
            + (f"| `{p['start']}` -> `{p['end']}`, {p['path_ns']:.1f} ns "
               f"({p['path_logic_ns']:.1f} ns logic) " if p["start"] else "| - ")
            + f"| {s['seconds']:.0f} s / {p['seconds']:.0f} s |")
    return lines


def misses(rows):
    out = []
    for r in rows:
        if "error" in r:
            continue
        j, p = r["job"], r["pnr"]
        if p is None:
            out.append(f"- **{j.label}**: not placed and routed yet (`make pnr`)")
            continue
        # one line per core: its own thesis clock first (SBALA's is 38.5 MHz), else the 77 MHz
        # pixel clock that a core at a lower thesis clock is not held to
        if not pnr.fmax_meets(p["fmax"], j.clock_mhz):
            what = ("Y's 77 MHz pixel clock" if j.clock_mhz == pnr.PIXEL_MHZ else
                    f"its thesis clock {j.clock_mhz:g} MHz (and Y's 77 MHz pixel clock)")
        elif not pnr.fmax_meets(p["fmax"], pnr.PIXEL_MHZ):
            what = (f"Y's 77 MHz pixel clock (it meets its thesis clock "
                    f"{j.clock_mhz:g} MHz)")
        else:
            continue
        out.append(f"- **{j.label}** misses {what}: {p['fmax']:.1f} MHz; critical path "
                   f"`{p['start']}` -> `{p['end']}` ({p['path_ns']:.1f} ns, "
                   f"{p['path_cells']} cells)")
    return out


def _short(version: str) -> str:
    """'Yosys 0.70 (git sha1 28ba3cb92, Release, Clang ...)' -> 'Yosys 0.70 (git sha1 28ba3cb92)';
    nextpnr's banner -> 'nextpnr-0.11.1'."""
    m = re.search(r"(Yosys [\d.]+(?:\+\d+)? \(git sha1 \w+)", version)
    if m:
        return m.group(1) + ")"
    m = re.search(r"Version (nextpnr-[\w.+-]+)", version)
    return m.group(1) if m else version.strip().strip('"')


def commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True,
                              capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _others(others) -> str:
    """The configurations in no block: the chains (one netlist each, already counted in their
    cores' blocks) apart from the alternatives and the cores Table 8.1 does not list."""
    kind = {c.name: c.kind for c in registry.CORES}
    chains = [r for r in others if kind.get(r["job"].name) == "chain"]
    rest = [r for r in others if r not in chains]
    out = []
    if rest:
        out.append("Configurations in no block above (alternatives to the one Y used, or cores "
                   "Table 8.1 does not list): " + "; ".join(r["job"].label for r in rest) + ".")
    if chains:
        out.append("Chains, each synthesized and placed and routed as one netlist (their cores "
                   "are counted in the blocks above, so they are not added again): "
                   + "; ".join(r["job"].label for r in chains) + ".")
    return "\n".join(out)


def chip_row(rows) -> str:
    """The chip top (rtl/chip.v, tb/cores.py 'chip'), each configuration synthesized as one
    netlist, beside Y's whole-design total; empty when the registry has no chip."""
    out = []
    for r in rows:
        if r["job"].name != "chip":
            continue
        if "error" in r:
            out.append(f"| **the chip top** (rtl/chip.v, one netlist) | {Y_TOTAL_LES:,} LEs | "
                       f"chip | synthesis failed: {r['error']} | {r['job'].label} |")
            continue
        s = r["synth"]
        lut, le = _le(s)
        out.append(f"| **the chip top** (rtl/chip.v, one netlist) | {Y_TOTAL_LES:,} LEs | chip | "
                   f"{le:,} (LUT eq. {lut:,}, FF {s['ffs']:,}, {s['mem_bits']:,} memory bits, "
                   f"{s['mult18']} MULT18X18D) | the whole chip as built: {r['job'].label} |")
    return "\n".join(out)


def render(rows) -> str:
    blocks, tot, others = block_rows(rows)
    ok = [r for r in rows if "error" not in r]
    all_ff = sum(r["synth"]["ffs"] for r in ok)
    y_rows = [
        f"| registers | {Y_REGISTERS:,} | {tot['ff']:,} (the built blocks above, at Y's "
        f"multiplicities) | {KIND['regs']} |",
        f"| memory bits | {Y_MEMORY_BITS:,} | {tot['mem']:,} | {KIND['mem']}"
        + ("" if any(r["job"].name == "opc" for r in ok) else
           "; the OPC frame memories (614,400 bits) are not built yet") + " |",
        f"| 9-bit multipliers | {Y_MULT9} | {2 * tot['mult']} ({tot['mult']} MULT18X18D) "
        f"| {KIND['mult']} |",
    ]
    miss = misses(rows)
    return f"""# Resources: our cores beside Yu 2011 Tables 8.1 and 7.1

Generated by `scripts/resources.py` (do not edit by hand; the stamp at the end names its
inputs); regenerate with `make resources` (or `make docs`). Made from commit `{commit()}`.

- Synthesis: `{_short(yosys_version())}`, `synth_ecp5 -json` (tb/synth.py; figures counted from the
  netlist JSON). The generic LUT4 figures are in [`docs/synth.md`](synth.md).
- Place and route: `{_short(pnr.nextpnr_version())}` on a Lattice **{pnr.DEVICE}** (speed
  {pnr.SPEED}) in the **{pnr.PACKAGE}** package, seed {pnr.SEED}, each core alone as the chip
  top with its ports on unconstrained pins, constrained to its thesis clock (77 MHz, Y's pixel
  clock; 38.5 MHz, Y's SBALA half clock). fmax and the critical path are register to register
  on the core's clock, from nextpnr's `--report` JSON (tb/pnr.py). A core with more port bits
  than the die's {pnr.IO_BELS} I/O sites is placed *out of context* (`--out-of-context`: ports
  not on pins, clock on local routing, not a global net).
- Date: {_dt.datetime.now().astimezone().strftime("%Y-%m-%d")}.

## Per core (thesis configurations, tb/cores.py)

{chr(10).join(core_table(rows))}

*LE estimate*: {KIND['les']}. nextpnr's placer and router work towards the constraint, so a
core constrained to 38.5 MHz (SBALA) may reach a lower fmax than it would against 77 MHz; its
*meets 77 MHz* column is that run's figure.

## Speed

{chr(10).join(miss) if miss else "- Every core meets 77 MHz (and its own thesis clock)."}

## Per block, beside Y's Table 8.1 (Cyclone II EP2C70)

| block | Y (Table 8.1) | our cores | ours: LE estimate (LUT equivalents, FF, memory bits, MULT18X18D) | state |
|---|---:|---|---|---|
{chr(10).join(blocks)}
| **total** | {Y_TOTAL_LES:,} LEs | | {tot['le']:,} (LUT eq. {tot['lut']:,}, FF {tot['ff']:,}) for the built parts | the blocks marked "not built yet" are missing from our total |
{chip_row(rows)}

How the counts differ in kind: {KIND['les']}. Y's figures are Quartus' after fitting (with
register packing and multipliers in the embedded blocks); ours are Yosys' before placement.
{_others(others)}

## Beside Y's Table 7.1 (whole design)

| resource | Y (Table 7.1) | ours | how they differ in kind |
|---|---:|---:|---|
{chr(10).join(y_rows)}

(All synthesized configurations together, demosaic's four algorithms included: {all_ff:,} FFs.)
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="print, do not write")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="parallel P&R runs (default 1)")
    ap.add_argument("--cached-pnr", action="store_true",
                    help="P&R figures only from build/pnr (make pnr); no nextpnr run")
    args = ap.parse_args(argv)
    try:
        yosys_version()
        pnr.nextpnr_version()
    except (SynthError, pnr.PnrError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    jobs = synth_jobs()      # the registry as it is now (a core added later included)
    raw = run_all(jobs, args.jobs, log=lambda m: print(m, file=sys.stderr),
                  cached_only=args.cached_pnr)
    rows = [dict(r, job=j) for r, j in zip(raw, jobs)]
    text = render(rows)
    bad = [r for r in rows if "error" in r]
    if args.check or bad:
        print(text)
        for r in bad:
            print(f"error: {r['error']}", file=sys.stderr)
        return 1 if bad else 0
    DOC.write_text(docstamp.stamped("docs/RESOURCES.md", text))
    print(text)
    print(f"wrote {DOC.relative_to(ROOT)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
