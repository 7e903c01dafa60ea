#!/usr/bin/env python3
"""docs/CLAIMS.md: every claim of the checklist (docs/algorithms.md / SPEC section 14) that the
project can reach now, measured, beside the source's figure: from waveform dumps (tb/claims.py
on runs with ``waves=True``), the golden models and RTL runs, the elaborated design and the
synthesis / place-and-route results (tb/synth.py, tb/pnr.py, cached under build/).

    python scripts/claims.py                 (make claims) measure, rewrite docs/CLAIMS.md
    python scripts/claims.py --check         measure and compare, write nothing
    python scripts/claims.py --sim icarus    the simulator of the RTL runs (default verilator)
    python scripts/claims.py --only ppir_latency,sbala_point_a     some claims (no doc written)

A claim whose block is not built yet says "not built yet" (never "held"); one that is built in
part says so and what it held for. Exit status: 0 written; 1 a claim regressed against the
committed docs/CLAIMS.md (the doc is still written, so the diff shows it); 2 bad arguments; 3
a tool is missing. A claim regresses when it held and no longer holds; a claim of parts
(resources: per block, clock: per core) only when a part that held no longer holds its bound
(:func:`regressions`): a figure that moves within its bound, or a new core that misses it, is
not a regression.

Claims about cores read the registry (tb/cores.py): the clock claim and the resources claim list
every core with a synthesis configuration, so a core added later is measured without editing
this script; a claim whose block has no core yet turns into a measured one when its checker is
added to :data:`CLAIMS` (its ``needs`` names the registry cores it waits for).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tb import cores as registry  # noqa: E402
from tb import docstamp  # noqa: E402

DOC = ROOT / "docs" / "CLAIMS.md"
HELD, NOT_HELD, NOT_BUILT, PARTLY = "held", "not held", "not built yet", "partly built"
NOT_CHECKED = "built, not checked yet"


@dataclass
class Outcome:
    measured: str
    state: str          # HELD | NOT_HELD | PARTLY + ": held for ..." | NOT_BUILT
    how: str            # the command / code that measured it
    seconds: float = 0.0
    # a claim made of parts (one per block or per core): {part: held?}, each part judged on
    # its own bound; the doc keeps them (a comment) so that a later run can tell a part that
    # stopped holding (a regression) from a figure that moved within its bound or a part
    # that is new (neither is a regression)
    parts: dict | None = None


@dataclass(frozen=True)
class Claim:
    key: str
    claim: str
    source: str
    figure: str
    needs: tuple            # registry core names it needs (all of them)
    check: Callable | None  # (args) -> Outcome; None: no checker yet
    planned: tuple = ()     # parts not built yet (named in a partial result)


def _have(names) -> bool:
    have = {c.name for c in registry.CORES}
    return all(n in have for n in names)


CMD = "make claims (scripts/claims.py"


# ------------------------------------------------------------------------------ the checks
def check_pixel_per_clock(args) -> Outcome:
    from models import demosaic as dm
    from tb.claims import Dump, one_per_clock, stream_latency
    from tb.demosaic.bench import run_demosaic
    from tb.kit import random_frames
    w, h = 32, 24
    out = []
    with tempfile.TemporaryDirectory(dir=ROOT / "build") as td:
        for algo in ("linear", "malvar"):
            frames = random_frames(11, 1, h, w)
            r = run_demosaic(args.sim, Path(td) / algo, frames, "GRBG", algo, waves=True,
                             run_name=f"claims-{algo}", cam_rx=False,
                             timing={"hblank": 0, "fv_pre": 0, "fv_post": 0})
            d = Dump.find(r["run_dir"])
            s = d.sample("tb_demosaic.clk", ["tb_demosaic.s_valid", "tb_demosaic.m_valid"])
            sv, mv = s["tb_demosaic.s_valid"], s["tb_demosaic.m_valid"]
            stream_latency(sv, mv, offset=dm.lag(w, algo), latency=dm.LATENCY)
            one_per_clock(mv)
            out.append(f"{algo}: {int((mv == 1).sum())} pixels, one per clock, each "
                       f"{dm.LATENCY} clocks after its last input")
    return Outcome("; ".join(out) + f" ({w}x{h}, continuous input, dump read by tb/claims.py)",
                   HELD, f"{CMD} pixel_per_clock: tb.demosaic.bench.run_demosaic --sim "
                   f"{args.sim} waves, tb.claims.stream_latency + one_per_clock)")


def check_mark_one_clock(args) -> Outcome:
    """Yu 2011 4.3 (Fig. 4.3): the green / blue mark of a pixel comes one clock after it. From
    the dump of a colour_disc run with one pixel on every clock: the latency is *measured* (the
    one number of clocks L at which, for every pixel sampled on the input, the output is valid
    and carries that pixel's marks), with the marks of the rule read literally, pixel by pixel
    (tests/test_colour_disc.reference), not the model's LATENCY constant."""
    import numpy as np
    from models.colour_disc import DEFAULTS, ColourDisc
    from tb.claims import Dump
    from tb.kit import run_video
    from tests.test_colour_disc import TOP, label_like, pack, reference
    w, h = 24, 8
    rgb = label_like(13, 1, h, w)
    words = pack(rgb)
    with tempfile.TemporaryDirectory(dir=ROOT / "build") as td:
        r = run_video(args.sim, TOP, ColourDisc(), words.astype(np.uint64), Path(td),
                      waves=True, run_name="claims-mark",
                      timing={"hblank": 0, "fv_pre": 0, "fv_post": 0})
        d = Dump.find(r["run_dir"])
        top = "tb_colour_disc."
        s = d.sample(top + "clk", [top + n for n in ("s_valid", "s_data", "m_valid", "m_data")])
    sv, sd, mv, md = (s[top + n] for n in ("s_valid", "s_data", "m_valid", "m_data"))
    ie = np.nonzero(sv == 1)[0]
    if not np.array_equal(sd[ie], words.ravel()):
        raise AssertionError("the dump's input samples are not the frame played")
    ref = reference(rgb[0], DEFAULTS)
    want = (ref[..., 0] << 1 | ref[..., 1]).ravel()
    if not (want.any() and not want.all()):
        raise AssertionError("the frame's marks are all equal: the check would not discriminate")
    found = None
    for lat in range(0, 16):
        at = ie + lat
        if at[-1] >= mv.size:
            break
        if (mv[at] == 1).all() and np.array_equal(md[at], want) and \
                int((mv == 1).sum()) == ie.size:
            found = lat
            break
    return Outcome(f"marks on clock {found} after the pixel ({ie.size} pixels of a {w}x{h} "
                   f"frame, one per clock, {int(want.astype(bool).sum())} marked; every one, "
                   "values = the rule pixel by pixel)" if found is not None else
                   "no single latency gives every pixel's marks", 
                   HELD if found == 1 else NOT_HELD,
                   f"{CMD} mark_one_clock: tb.kit.run_video colour_disc --sim {args.sim} waves, "
                   "dump read by tb.claims.Dump)")


def check_localisation_time(args) -> Outcome:
    """G12/G13: localization under 0.1 s per 640x480 frame, as clocks per frame at a stated
    clock. The tracking chain (grayscale -> sobel -> threshold -> erosion -> hough_circle,
    steps 1-5 of docs/algorithms.md section 13; tests/test_loc_hough.py's full-frame scene) is
    run on one 640x480 frame, every tap and the peak records scored; the clocks are the
    bench's: from the clock the first pixel entered grayscale (the input monitor, mon_in.bin) to
    the clock the Hough stage's last output left (the output monitor), both counted by the
    harness, at Yu's 77 MHz pixel clock. Step 6, the pixel-to-centimetre transform, runs in
    software on the peak records (models/localize.py), as in the papers (section 13.7); its
    time on this machine is measured and added."""
    import time
    from models import localize as loc
    from models.grayscale import pack_rgb
    from models.loc_scene import Scene, render
    from tb.capture import read_capture
    from tb.hough_circle.bench import TRACK, run_hough
    from tests.test_loc_hough import CFG, LAY, timing
    w, h, mhz = 640, 480, 77.0
    rgb = render(Scene(robot_mm=(250.0, 250.0), seed=12))
    with tempfile.TemporaryDirectory(dir=ROOT / "build") as td:
        r = run_hough(args.sim, loc.tracking_chain(CFG), pack_rgb(rgb)[None], Path(td),
                      run_name="claims-loc", top=TRACK, mon_in=True, max_frames=1,
                      timing=timing(w, CFG.robot_r, 16))
        cin = read_capture(Path(r["run_dir"]) / "mon_in.bin", 36)
    if r["group0"]["samples"] != w * h or len(cin) != w * h:
        raise AssertionError(f"{len(cin)} pixels in, {r['group0']['samples']} out, not {w * h}")
    first_in, last_out = int(cin.cycle[0]), int(r["group0"]["last_clock"])
    clocks = last_out - first_in + 1
    ms = clocks / (mhz * 1e3)
    ref = loc.Reference(tuple(LAY.to_pixel(*m) for m in LAY.landmarks_mm()), 0.2, -0.2)
    peaks = [(p["x"], p["y"], p["votes"]) for p in r["peaks"]]
    t0 = time.perf_counter()
    for _ in range(100):
        fix = loc.track(peaks, ref, CFG)
    sw_ms = (time.perf_counter() - t0) * 10.0          # per call, ms
    if fix is None:
        raise AssertionError("the tracking chain found no robot in the claim's scene")
    total = ms + sw_ms
    measured = (f"steps 1-5 in RTL (grayscale -> sobel -> threshold -> erosion -> hough_circle, "
                f"tb/loc_hough ERODE 1): {clocks:,} clocks from the first pixel in to the last Hough "
                f"output of one {w}x{h} frame (hblank 16) = {ms:.2f} ms at {mhz:g} MHz; step 6 "
                f"(pixels to cm, software on the {len(peaks)} peak records, models/localize.py) "
                f"{sw_ms:.3f} ms on this machine; total {total:.2f} ms")
    ok = total < 100
    return Outcome(measured, HELD if ok else NOT_HELD,
                   f"{CMD} localisation_time: tb.hough_circle.bench.run_hough loc_hough tracking 640x480 "
                   f"--sim {args.sim}, clocks of mon_in.bin and the output monitor)",
                   parts={"steps 1-6": ok})


def _ppir_dump(args):
    from models.ppir import DIST_LATENCY, RATIO_LATENCY
    from tb.claims import Dump, pulse_latency
    from tests.test_ppir import _run, boundary_vectors, random_vectors
    vectors = random_vectors(3, 12) + boundary_vectors()[:4]
    with tempfile.TemporaryDirectory(dir=ROOT / "build") as td:
        rdir = _run(args.sim, "claim", vectors, Path(td), waves=True, run_name="claims")
        d = Dump.find(rdir)
        s = d.sample("tb_ppir.clk", ["tb_ppir.start", "tb_ppir.ratio_valid",
                                     "tb_ppir.dist_valid"])
    start, rv, dv = s["tb_ppir.start"], s["tb_ppir.ratio_valid"], s["tb_ppir.dist_valid"]
    # measured, not assumed: the one latency every trigger is answered with
    def measure(res):
        for lat in range(1, 40):
            try:
                pulse_latency(start, res, lat + 1)
                return lat
            except AssertionError:
                continue
        return None
    return len(vectors), measure(rv), measure(dv), RATIO_LATENCY, DIST_LATENCY


def check_ppir_latency(args) -> Outcome:
    n, r, q, _, _ = _ppir_dump(args)
    held = r == 8 and q == 9
    return Outcome(f"ratios on clock {r}, square roots on clock {q} after the trigger "
                   f"({n} triggers, every one)", HELD if held else NOT_HELD,
                   f"{CMD} ppir_latency: tests.test_ppir._run --sim {args.sim} waves, "
                   "tb.claims.pulse_latency)")


def _sbala_dump(args):
    from models import sbala as M
    from tb.claims import Dump, pulse_latency
    from tb.sbala.bench import run_sbala
    rdir = run_sbala(args.sim, "sbala-default", "same_edge_triggers", run_name="claims",
                     waves=True)
    d = Dump.find(rdir)
    names = ["tb_sbala.slope_ok", "tb_sbala.a_ready", "tb_sbala.frame", "tb_sbala.frame_done"]
    s = d.sample("tb_sbala.clk", names)
    slope_ok, a_ready, frame, done = (s[n] for n in names)

    def measure(trig, res):
        for lat in range(1, 200):
            try:
                pulse_latency(trig, res, lat + 1)
                return lat
            except AssertionError:
                continue
        return None
    return (int((slope_ok == 1).sum()), measure(slope_ok, a_ready), measure(frame, done),
            M.frame_latency(M.Params()))


_SB: dict = {}


def _sbala(args):
    if "v" not in _SB:
        _SB["v"] = _sbala_dump(args)
    return _SB["v"]


def check_sbala_point_a(args) -> Outcome:
    n, a, _, _ = _sbala(args)
    return Outcome(f"A on clock {a} after the slope trigger ({n} triggers, every one)",
                   HELD if a is not None and a <= 8 else NOT_HELD,
                   f"{CMD} sbala_point_a: tb.sbala.bench.run_sbala same_edge_triggers --sim "
                   f"{args.sim} waves, tb.claims.pulse_latency)")


def _tracker_dump(args):
    """The tracker's share of the per-frame control: clocks from each frame's closing sample
    (the last pixel, s_valid & s_eol on the last row) to its records (res_valid), measured on
    tb/tracker (the tracker and the two PPIRs) over tests/test_tracker.py's four blob frames."""
    from tb.claims import Dump, pulse_latency
    from tb.tracker.bench import TRACKER, run_tracking
    from models import tracker as tm
    from tests.test_tracker import SMALL, SMALL_SET, blob_frames
    frames = blob_frames()
    with tempfile.TemporaryDirectory(dir=ROOT / "build") as td:
        r = run_tracking(args.sim, TRACKER, tm.Tracker(*SMALL, SMALL_SET), frames, Path(td),
                         run_name="claims", waves=True, timing={"vblank": 40})
        d = Dump.find(r["run_dir"])
        names = ["tb_tracker.s_valid", "tb_tracker.s_eol", "tb_tracker.s_y",
                 "tb_tracker.res_valid"]
        s = d.sample("tb_tracker.clk", names)
    close = (s[names[0]] == 1) & (s[names[1]] == 1) & (s[names[2]] == SMALL[1] - 1)

    def measure(res):
        for lat in range(1, 70):
            try:
                pulse_latency(close, res, lat + 1)
                return lat
            except AssertionError:
                continue
        return None
    return int(close.sum()), measure(s[names[3]] == 1)


def check_control_70(args) -> Outcome:
    n, _, f, _ = _sbala(args)
    _, _, q, _, _ = _ppir_dump(args)
    nt, t = _tracker_dump(args) if _have(("tracker",)) else (0, None)
    ok = {"SBALA": f is not None and f <= 70, "PPIR": q is not None and q <= 70}
    if t is not None:
        ok["tracking"] = t <= 70
    parts = (f"SBALA: all points {f} clocks after the frame trigger ({n} frames); PPIR: {q} "
             f"clocks" + (f"; tracking: records {t} clocks after the frame's last pixel "
                          f"({nt} frames)" if t is not None else ""))
    # the formation block's own clocks are not measured here yet: a block that is built is
    # named as such (never counted as held), one that is not says so
    later = (("formation", "formation"),)
    missing = [what for what, name in later if not _have((name,))]
    unmeasured = [what for what, name in later if _have((name,))]
    state = (f"{PARTLY}: {'held' if all(ok.values()) else 'not held'} for "
             + ", ".join(ok)
             + (f"; built, not measured here yet: {', '.join(unmeasured)}" if unmeasured else "")
             + (f"; not built yet: {', '.join(missing)}" if missing else ""))
    return Outcome(parts, state, f"{CMD} control_70: run_sbala same_edge_triggers + "
                   f"tests.test_ppir._run + tb.tracker.bench.run_tracking --sim {args.sim} "
                   "waves)", parts=ok)


def check_ppir_table51(args) -> Outcome:
    from models.ppir_scene import table_rows
    rows = table_rows()
    errs = [abs(r["err3"]) for r in rows]
    worst = max(errs)
    inside = sum(e < 5.0 for e in errs)
    each = ", ".join(f"{r['name']} {r['err3']:+.2f} %" for r in rows)
    return Outcome(f"n = 3: {each}; within 5 % in {inside} of {len(rows)} Table 5.1 set-ups "
                   f"(scenes of known geometry, bit-exact integer model = RTL)",
                   HELD if worst < 5.0 else NOT_HELD,
                   f"{CMD} ppir_table51: models.ppir_scene.table_rows(); docs/ppir.md)")


POINT_A_THESIS = {"90 deg (up)": 0.5, "45 deg (left-forward)": 0.143, "0 deg (left)": 0.5}


def check_point_a_errors(args) -> Outcome:
    import json
    from models import sbala as M
    from tb.sbala.bench import run_sbala
    rdir = run_sbala(args.sim, "sbala-default", "point_a_thesis", run_name="claims-point-a")
    rows = json.loads((rdir / "point_a.json").read_text())
    out, ok = [], True
    for r in rows:
        ex, ey = M.exact_point_a(4000, 4000, r["theta"], 0, 400)
        err = max(abs(r["a_x"] - ex), abs(r["a_y"] - ey)) / 4000 * 100
        y = POINT_A_THESIS[r["name"]]
        ok &= err <= y
        out.append(f"{r['name']}: {err:.3f} % (Y {y} %)")
    return Outcome("; ".join(out) + " (RTL A against the exact point, error / 4000)",
                   HELD if ok else NOT_HELD,
                   f"{CMD} point_a_errors: run_sbala point_a_thesis --sim {args.sim}; "
                   "models.sbala.exact_point_a; docs/sbala_point_a.md)")


def _hw(args):
    from scripts.pnr import run_all
    from tb.synth import jobs as synth_jobs
    if "rows" not in _SB:
        jobs = synth_jobs()      # the registry as it is now (a core added later included)
        raw = run_all(jobs, args.jobs, log=lambda m: print(m, file=sys.stderr),
                      cached_only=args.cached_pnr)
        _SB["rows"] = [dict(r, job=j) for r, j in zip(raw, jobs)]
    return _SB["rows"]


def check_resources(args) -> Outcome:
    from scripts.resources import BLOCKS, block_rows
    rows = _hw(args)
    bad = [r for r in rows if "error" in r]
    if bad:
        return Outcome("synthesis failed: " + "; ".join(r["error"] for r in bad), NOT_HELD,
                       f"{CMD} resources: tb.synth.synth_ecp5)")
    lines, tot, _ = block_rows(rows)
    full, part = [], []
    for b, line in zip(BLOCKS, lines):
        state = line.rsplit("|", 2)[-2].strip()
        if state == "built":
            ours = int(line.split("|")[4].strip().split(" ")[0].replace(",", ""))
            full.append((b.label, ours, b.y_les))
        elif state.startswith("partly"):
            part.append(b.label)
    parts = {l: o <= y for l, o, y in full}       # each block built in full, on its bound
    held_for = [f"{l}: {o:,} vs {y:,}" for l, o, y in full if o <= y]
    not_for = [f"{l}: {o:,} vs {y:,}" for l, o, y in full if o > y]
    measured = (f"LE estimate of the built parts {tot['le']:,} (LUT eq. {tot['lut']:,}, FF "
                f"{tot['ff']:,}) against 48,351; blocks built in full: "
                + ("; ".join(f"{l}: {o:,} vs {y:,}" for l, o, y in full) or "none")
                + (f"; built in part: {', '.join(part)}" if part else ""))
    state = (f"{PARTLY}: " + ("held for " + ", ".join(held_for) if held_for else "")
             + ("; not held for " + ", ".join(not_for) if not_for else "")
             + "; see docs/RESOURCES.md")
    return Outcome(measured, state, f"{CMD} resources: tb.synth.synth_ecp5 netlist JSON; "
                   "scripts/resources.py)", parts=parts)


def check_clock(args) -> Outcome:
    rows = _hw(args)
    out, ok, pending, parts = [], True, [], {}
    for r in rows:
        if "error" in r:
            out.append(f"{r['job'].label}: failed ({r['error'][:80]})")
            ok = False
            parts[r["job"].label] = False
            continue
        if r["pnr"] is None:
            out.append(f"{r['job'].label}: not placed and routed yet")
            pending.append(r["job"].label)
            continue
        from tb import pnr
        f, mhz = r["pnr"]["fmax"], r["job"].clock_mhz
        ok &= pnr.fmax_meets(f, mhz)
        parts[r["job"].label] = pnr.fmax_meets(f, mhz)
        out.append(f"{r['job'].label}: {pnr.fmt_fmax(f)} (needs {mhz:g})")
    from tb import pnr
    state = HELD if ok else NOT_HELD
    slow = [k for k, v in parts.items() if not v]
    if slow:
        state = f"{NOT_HELD} for {len(slow)} of {len(parts)}: " + "; ".join(slow)
    if pending:
        state = (f"{PARTLY}: " + (f"not held for {len(slow)} of {len(parts)} placed and "
                                  f"routed: {'; '.join(slow)}" if slow else
                                  f"held for the {len(parts)} placed and routed")
                 + f"; not placed and routed yet: {len(pending)}")
    return Outcome("; ".join(out), state,
                   f"{CMD} clock: make pnr, nextpnr-ecp5 {pnr.DEVICE} {pnr.PACKAGE} --report)",
                   parts=parts)


def check_opc_memory(args) -> Outcome:
    """The page memory Yosys infers from the OPC core at its thesis configuration
    (tb/cores.py), over the three colours R, G, B of docs/algorithms.md section 7: exactly
    (width / 32) * height * 5 bits each, 204,800 at 1280x1024. The claim is about the page;
    the other memories of the core (the three-line noise filter's line buffers) are reported
    beside it, and the ECP5 flow's total and block RAMs too."""
    from tb.synth import jobs as synth_jobs, synth_core, synth_ecp5
    jobs = [j for j in synth_jobs() if j.name == "opc"]
    if not jobs:
        return Outcome("built, but tb/cores.py gives opc no synthesis configuration",
                       NOT_CHECKED, f"{CMD} opc_memory: tb/cores.py)")
    job = jobs[0]
    mems = synth_core(job).memories                 # (name, width, size, rd, wr)
    pages = [m for m in mems if "page" in m[0]]
    if len(pages) != 1:
        raise AssertionError(f"expected one page memory in opc, got {[m[0] for m in mems]}")
    name, width, size = pages[0][:3]
    page_bits = width * size
    per = page_bits / 3
    want = (job.params["WIDTH"] // 32) * job.params["HEIGHT"] * 5
    others = "; ".join(f"{n} {w * s_:,} bits" for n, w, s_, _, _ in mems if n != name) or "none"
    r = synth_ecp5(job)
    return Outcome(f"page `{name}` {width} x {size:,} = {page_bits:,} bits at {job.label} = "
                   f"{per:,.0f} per colour (R, G, B; (width/32) x height x 5 = {want:,}); other "
                   f"memories: {others}; ECP5: {r.mem_bits:,} bits in all, {r.dp16kd} DP16KD",
                   HELD if per == want == 204800 else NOT_HELD,
                   f"{CMD} opc_memory: tb.synth.synth_core elaboration, $mem cells by name)")


CLAIMS: tuple[Claim, ...] = (
    Claim("pixel_per_clock", "demosaiced colour within one pixel clock, one pixel per clock "
          "sustained", "Y 4.2", "1 pixel / clock", ("demosaic",), check_pixel_per_clock),
    Claim("mark_one_clock", "green/blue mark one clock after the pixel", "Y 4.3",
          "1 clock", ("colour_disc",), check_mark_one_clock),
    Claim("ppir_latency", "PPIR ratios 8 clocks after the last-row trigger, square root 1 "
          "clock more", "Y 5.3", "8 and 9 clocks", ("ppir",), check_ppir_latency),
    Claim("sbala_point_a", "SBALA point A within 8 clocks of the slope trigger", "Y 6.5",
          "<= 8 clocks", ("sbala",), check_sbala_point_a),
    Claim("control_70", "all per-frame control (tracking, PPIR, SBALA, formation) within 70 "
          "clocks at the last row", "Y 6.4", "<= 70 clocks", ("sbala", "ppir"),
          check_control_70),
    Claim("opc_memory", "OPC memory 204,800 bits per colour at 1280x1024", "Y 4.6",
          "204,800 bits", ("opc",), check_opc_memory),
    Claim("ppir_table51", "PPIR error < 5 % with n = 3 (Table 5.1)", "Y 5.3", "< 5 %",
          ("ppir",), check_ppir_table51),
    Claim("point_a_errors", "point A error at 90 / 45 / 0 deg", "Y 6.5",
          "0.5 % / 0.143 % / 0.5 %", ("sbala",), check_point_a_errors),
    Claim("formation", "3-robot line formation kept, spacing 4 labels", "Y 7.4",
          "spacing 4 labels", ("formation",), None),
    Claim("resources", "48,351 LEs for the whole design, 4-input-LUT class device", "Y 8.2, "
          "Table 8.1", "48,351 LEs", ("cam_rx",), check_resources),
    Claim("clock", "every core runs at the 77 MHz pixel clock (SBALA at the 38.5 MHz half "
          "clock)", "Y 3 (SPEC 1), Y 6", "77 / 38.5 MHz", ("cam_rx",), check_clock),
    Claim("localisation_time", "localization under 0.1 s per 640x480 frame (30 ms best on "
          "PowerPC)", "G12/G13", "< 0.1 s", ("loc_front", "hough_circle"), check_localisation_time),
)


# ------------------------------------------------------------------------------ the doc
ROW_RE = re.compile(r"^\| `(\w+)` \|.*\| ([^|]+) \| [^|]+ \|$")


def previous_states(text: str) -> dict:
    """{claim key: its state} from the table of a CLAIMS.md."""
    out = {}
    for line in text.splitlines():
        m = ROW_RE.match(line)
        if m:
            cells = [c.strip() for c in line.strip("|").split(" | ")]
            if len(cells) >= 7:
                out[m.group(1)] = cells[5]
    return out


PARTS_RE = re.compile(r"^<!-- claims-parts: (.*) -->$", re.M)


def previous_parts(text: str) -> dict:
    """{claim key: {part: held?}} from the parts comment of a CLAIMS.md ({} if it has none)."""
    import json
    m = PARTS_RE.search(text)
    if not m:
        return {}
    try:
        d = json.loads(m.group(1))
    except ValueError:
        return {}
    return {k: {p: bool(v) for p, v in ps.items()} for k, ps in d.items() if isinstance(ps, dict)}


def _still_held(state: str) -> bool:
    """HELD, or a partly built claim that held for every part measured."""
    return state == HELD or (state.startswith(PARTLY) and "not held" not in state)


def regressions(old: dict, new: dict, old_parts: dict | None = None,
                new_parts: dict | None = None) -> list[str]:
    """The claims that regressed from ``old`` ({key: state}, the committed doc) to ``new``.

    A claim of parts (resources: one per block built in full, on Y's LE figure; clock: one per
    core placed and routed, on its thesis clock) regresses only when a part that held before
    does not now: a figure that moves but stays within its bound, a part that is new and does
    not hold (a core added later), or a part not measured this run (not placed and routed
    yet) is not a regression. Without parts on both sides (an old doc), a claim regresses when
    it held (wholly, or a partly built one for every part it measured) and now does not (a
    partly built claim that still holds for every part measured is not a regression)."""
    old_parts, new_parts = old_parts or {}, new_parts or {}
    out = []
    for k, s in old.items():
        n = new.get(k)
        if n is None:
            continue            # not measured this run (--only)
        op, np_ = old_parts.get(k), new_parts.get(k)
        if op is not None and np_ is not None:
            lost = [p for p, ok in op.items() if ok and np_.get(p) is False]
            if lost:
                out.append(f"{k}: held before, not now, for {'; '.join(lost)}")
            continue
        if _still_held(s) and not _still_held(n):
            out.append(f"{k}: was '{s}', now '{n}'")
    return out


def _cell(s: str) -> str:
    return s.replace("|", "/").replace("\n", " ")


def render(results: list[tuple[Claim, Outcome]], args, commit: str) -> str:
    rows = ["| key | claim | source | its figure | ours (measured) | held | measured by |",
            "|---|---|---|---|---|---|---|"]
    for c, o in results:
        rows.append(f"| `{c.key}` | {_cell(c.claim)} | {c.source} | {_cell(c.figure)} "
                    f"| {_cell(o.measured)} | {_cell(o.state)} | {_cell(o.how)} |")
    times = ", ".join(f"{c.key} {o.seconds:.0f} s" for c, o in results if o.seconds >= 0.5)
    import json
    parts = json.dumps({c.key: o.parts for c, o in results if o.parts is not None},
                       sort_keys=True)
    return f"""# Claims: the thesis checklist, measured

Generated by `scripts/claims.py` (do not edit by hand; the stamp at the end names its inputs);
regenerate with `make claims`. Made from commit `{commit}`; RTL runs on {args.sim};
{_dt.datetime.now().astimezone().strftime("%Y-%m-%d")}.

The claims are those of the checklist in `docs/algorithms.md` (SPEC section 14), plus the clock
the camera needs. *held* means our design, measured as the last column says, reaches the
source's figure; *not built yet* means the block the claim is about has no core in `rtl/` yet
(`tb/cores.py`), not that it passed; *partly built* says what the figure held for; *built,
not checked yet* means the core exists but this script does not measure the claim yet. `make
claims` exits non-zero when a claim regresses against the committed copy of this file: a claim
that held no longer holds, or, for the claims of parts (resources per block, clock per core,
kept in the comment at the end), a part that held no longer reaches its bound (a figure that
moves within its bound, or a core added later that misses it, is not a regression).

{chr(10).join(rows)}

Notes:

- The dumps are read with `tb/claims.py` (pywellen), independently of the cocotb bench that
  made them; a latency is *measured*: the one number of clocks every trigger in the dump is
  answered with (none found: the claim does not hold).
- Resources and clock: ECP5 (`synth_ecp5`, nextpnr-ecp5) figures, per core and per block in
  [`docs/RESOURCES.md`](RESOURCES.md); LEs and LUT4s differ in kind (see there).
- Point A at 45 deg: the shift-add square root gives 400 / 1.375 = 291 for 283, an error of
  about 0.2 %, above Y's 0.143 % (docs/sbala_point_a.md).

Run times: {times or "-"}.

<!-- claims-parts: {parts} -->
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sim", default="verilator", choices=("verilator", "icarus"))
    ap.add_argument("--check", action="store_true", help="measure and compare; write nothing")
    ap.add_argument("--only", default="", help="comma-separated claim keys (writes nothing)")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="parallel P&R runs (default 1)")
    ap.add_argument("--cached-pnr", action="store_true",
                    help="P&R figures only from build/pnr (make pnr); no nextpnr run")
    args = ap.parse_args(argv)
    keys = [c.key for c in CLAIMS]
    only = [k for k in args.only.split(",") if k]
    for k in only:
        if k not in keys:
            print(f"error: --only {k}: not a claim; the claims are: {', '.join(keys)}",
                  file=sys.stderr)
            return 2
    (ROOT / "build").mkdir(exist_ok=True)
    results = []
    for c in CLAIMS:
        if only and c.key not in only:
            continue
        t0 = time.monotonic()
        if not _have(c.needs):
            missing = [n for n in c.needs if not _have((n,))]
            o = Outcome(f"not built yet (no core {', '.join(missing)} in tb/cores.py)",
                        NOT_BUILT, f"{CMD} {c.key}: looked up in tb/cores.py)")
        elif c.check is None:
            o = Outcome(f"{', '.join(c.needs)} is in tb/cores.py; scripts/claims.py has no "
                        "checker for this claim yet", NOT_CHECKED,
                        f"{CMD} {c.key}: looked up in tb/cores.py)")
        else:
            print(f"claim {c.key} ...", file=sys.stderr)
            try:
                o = c.check(args)
            except (ImportError, FileNotFoundError, OSError) as e:
                if "not installed" in str(e) or isinstance(e, ImportError):
                    print(f"error: {c.key}: {e}", file=sys.stderr)
                    return 3
                o = Outcome(f"error: {e}", NOT_HELD, f"{CMD} {c.key})")
            except Exception as e:                      # a failed run: the claim is not held
                traceback.print_exc()
                o = Outcome(f"failed: {type(e).__name__}: {str(e).splitlines()[0][:200] if str(e) else ''}",
                            NOT_HELD, f"{CMD} {c.key})")
        o.seconds = time.monotonic() - t0
        print(f"  {c.key}: {o.state} -- {o.measured} ({o.seconds:.0f} s)", file=sys.stderr)
        results.append((c, o))
    old_text = DOC.read_text() if DOC.is_file() else ""
    old, old_parts = previous_states(old_text), previous_parts(old_text)
    new = {c.key: o.state for c, o in results}
    regs = regressions(old, new, old_parts,
                       {c.key: o.parts for c, o in results if o.parts is not None})
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True,
                                capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    text = render(results, args, commit)
    if not (args.check or only):
        DOC.write_text(docstamp.stamped("docs/CLAIMS.md", text))
        print(f"wrote {os.path.relpath(DOC, ROOT)}", file=sys.stderr)
    print(text)
    for r in regs:
        print(f"error: claim regressed: {r}", file=sys.stderr)
    return 1 if regs else 0


if __name__ == "__main__":
    sys.exit(main())
