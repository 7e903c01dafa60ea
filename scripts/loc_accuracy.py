#!/usr/bin/env python3
"""Position error of the localization pipeline (Ghorbel 2012, 2013) on rendered 640x480
scenes against their ground truth in mm, with the pipeline's clocks and memory per frame.

    python scripts/loc_accuracy.py            writes docs/loc_accuracy.md and docs/loc_speed.md
    python scripts/loc_accuracy.py --print    prints them, writes nothing
    python scripts/loc_accuracy.py --synth    runs Yosys (tb/synth.py) on the pipeline's
                                              stages first, for the memory bits
    python scripts/loc_accuracy.py --pnr      runs synth_ecp5 and nextpnr (tb/pnr.py) on
                                              them first, for the fmax (minutes)

Engine: the golden models (models/localize.py reference_chain, tracking_chain: grayscale ->
sobel -> threshold [-> erosion] -> hough_circle), which tests/test_loc_hough.py and
tests/test_hough_circle.py show equal to the RTL, values and clocks, on both simulators
(small frames and 70x70 windows on both, one full 640x480 tracking frame on Verilator). The
reference (landmarks, Kx, Ky) is taken from the reference image of each condition; the robot
is then found in each robot image. Scenes: models/loc_scene.py (2 mm per pixel, landmarks
1100 x 800 mm apart, robot 55 mm across), robot positions on a seeded uniform draw over the
work area. Deterministic: no machine figures in docs/loc_accuracy.md.

docs/loc_speed.md, the speed table: clocks per frame of the RTL chain from the models' clock
counts (models.pipeline.Chain.clocks) and the stages' stated minimum vertical blanking; time
per frame at 50 MHz and at the fmax nextpnr gave (tb/pnr.py cache under build/pnr, read only:
"not placed yet" when there is none); memory bits from the Yosys runs of tb/synth.py (their
build/synth/<tag>/mem.il, read only unless --synth), else the RTL headers' formulas, said so;
the papers' figures; the same pipeline in Python/OpenCV timed on this machine (median of
runs; the machine is shared, the figure says so). This doc has machine figures.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import hough_circle as hc  # noqa: E402
from models import localize as loc  # noqa: E402
from models.loc_scene import Layout, Scene, render  # noqa: E402
from tb.docstamp import stamped  # noqa: E402

DOC = ROOT / "docs/loc_accuracy.md"
SPEED_DOC = ROOT / "docs/loc_speed.md"
CV_RUNS = 30                  # OpenCV pipeline timings: median of this many runs
N_POS = 10                    # robot positions per condition


def conditions():
    return [
        ("plain", {}, {}),
        ("dim light (gain 0.7)", {"gain": 0.7}, {"gain": 0.7}),
        ("bright light (gain 1.3), no gradient", {"gain": 1.3, "gradient": 0.0},
         {"gain": 1.3, "gradient": 0.0}),
        ("distractor disc r 40 mm", {}, {"distractor_mm": (550.0, 400.0, 40.0)}),
        ("landmark 3 partly hidden", {"hide": 3}, {"hide": 3}),
    ]


def run() -> tuple[list, dict]:
    lay = Layout()
    cfg = loc.Config.for_layout(lay)
    ref_chain, trk_chain = loc.reference_chain(cfg), loc.tracking_chain(cfg)
    rows = []
    for ci, (name, ref_kw, img_kw) in enumerate(conditions()):
        ref = loc.reference(loc.model_peaks(ref_chain, render(Scene(robot_mm=None, seed=100 + ci,
                                                                    **ref_kw))), cfg)
        lm_err = max(np.hypot(a[0] - b[0], a[1] - b[1]) for a, b in
                     zip(ref.landmarks, [lay.to_pixel(*m) for m in lay.landmarks_mm()]))
        rng = np.random.default_rng(ci)
        ex, ey, miss = [], [], 0
        for k in range(N_POS):
            pos = (float(rng.uniform(0, lay.dx_mm)), float(rng.uniform(0, lay.dy_mm)))
            kw = dict(img_kw)
            if "distractor_mm" in kw and np.hypot(pos[0] - 550, pos[1] - 400) < 120:
                pos = (pos[0], (pos[1] + 400) % lay.dy_mm)          # keep them apart
            fix = loc.track(loc.model_peaks(trk_chain, render(Scene(robot_mm=pos, seed=k,
                                                                    **kw))), ref, cfg)
            if fix is None:
                miss += 1
                continue
            ex.append(fix["x_cm"] * 10 - pos[0])
            ey.append(fix["y_cm"] * 10 - pos[1])
        ex, ey = np.array(ex), np.array(ey)
        rows.append({"condition": name, "n": N_POS, "missed": miss,
                     "landmark_px": lm_err, "kx": ref.kx, "ky": ref.ky,
                     "mean_x": np.abs(ex).mean(), "max_x": np.abs(ex).max(),
                     "mean_y": np.abs(ey).mean(), "max_y": np.abs(ey).max(),
                     "max_d": np.hypot(ex, ey).max()})
    w, h = lay.width, lay.height
    mem = {
        "sobel line RAM (WIDTH x 2 x 8)": w * 16,
        "erosion line RAM (WIDTH x 4 x 1)": w * 4,
        f"hough_acc, robot: {2 * cfg.robot_r + 1} rows x WIDTH x {hc.vote_bits(cfg.robot_r)}":
            (2 * cfg.robot_r + 1) * w * hc.vote_bits(cfg.robot_r),
        f"hough_peak line RAM (WIDTH x {2 * cfg.nms_r} x {hc.vote_bits(cfg.robot_r)})":
            w * 2 * cfg.nms_r * hc.vote_bits(cfg.robot_r),
    }
    # the chain's clocks on one frame at one pixel per clock (no blanking): how long after
    # the last input pixel the last {peak, votes} output is taken (models.pipeline.Chain)
    t_in = np.arange(w * h, dtype=np.int64).reshape(1, h, w)
    tail = int(trk_chain.clocks(t_in).max() - t_in.max())
    return rows, {"mem": mem, "cfg": cfg, "w": w, "h": h, "tail": tail}


def render_doc(rows, info) -> str:
    cfg, w, h = info["cfg"], info["w"], info["h"]
    out = ["# Localization accuracy on rendered scenes", "",
           "Made by `scripts/loc_accuracy.py` (`python scripts/loc_accuracy.py`). Robot position "
           "error in mm against the renderer's ground truth (models/loc_scene.py: 640x480, 2 mm "
           "per pixel, landmarks 1100 x 800 mm apart of radius 20 mm, Khepera II robot 55 mm "
           "across with a striped top), through the golden models of the whole pipeline "
           "(grayscale -> Sobel (exact root) -> threshold "
           f"{cfg.thresh} -> [erosion 5x5 diamond] -> circle Hough, landmark radius "
           f"{cfg.landmark_r} px, robot radius {cfg.robot_r} px, 5x5 suppression, least votes "
           f"{cfg.vmin_frac:.0%} of the perimeter) and models/localize.py. The models equal the "
           "RTL exactly (values and clocks; tests/test_loc_hough.py, tests/test_hough_circle.py). "
           f"{N_POS} robot positions per condition, seeded uniform over the work area; the "
           "reference (landmarks, Kx, Ky) from each condition's own reference image.", "",
           "| condition | fixes | missed | landmark error (px, max) | Kx, Ky (cm/px) | "
           "mean abs x err (mm) | max abs x err (mm) | mean abs y err (mm) | "
           "max abs y err (mm) | max distance (mm) |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['condition']} | {r['n'] - r['missed']} | {r['missed']} | "
                   f"{r['landmark_px']:.2f} | {r['kx']:.4f}, {r['ky']:.4f} | "
                   f"{r['mean_x']:.2f} | {r['max_x']:.2f} | {r['mean_y']:.2f} | "
                   f"{r['max_y']:.2f} | {r['max_d']:.2f} |")
    total = sum(info["mem"].values())
    out += ["", "The centre is found on the pixel grid (0.5 px = 1 mm of quantisation); the "
            "eroded blob of the striped top is up to a pixel off centre across the stripes "
            "(x). The tests' stated tolerance, 3 mm per axis, holds for the plain and distractor "
            "conditions; with lighting changes and a hidden landmark the largest x error is "
            "about 4 to 5 mm, and in dim light a robot can be missed (its eroded blob too small "
            "for the least-votes level): the threshold T is fixed, not adapted to the light.",
            "",
            "## Clocks and memory per frame", "",
            f"One pixel per clock, no frame store: a {w}x{h} frame is {w * h:,} input clocks "
            f"plus blanking; the last peak of a frame leaves the chain "
            f"{info['tail']:,} clocks after the frame's last pixel (the tracking chain's model "
            "clocks, models.pipeline.Chain.clocks, one pixel per clock). At 50 MHz a frame of "
            f"{w * h:,} pixels takes {w * h / 50e6 * 1e3:.2f} ms of pixel clocks (Ghorbel 2013: "
            "30 ms on the PowerPC 440 with its accelerator; Ghorbel 2012: 16.6 s on the Nios II "
            "with the Sobel accelerator). The speed table (blanking, fmax, synthesized memory, "
            "the papers and OpenCV timed here) is docs/loc_speed.md.", "",
            "Memory of the tracking chain, from the RTL headers' formulas (not synthesis):", "",
            "| block | bits |", "|---|---|"]
    for k, v in info["mem"].items():
        out.append(f"| {k} | {v:,} |")
    out += [f"| total | {total:,} |", f"| a {w}x{h}x8 frame store, for comparison | "
            f"{w * h * 8:,} |"]
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------------ the speed table
PAPERS = [
    ("Ghorbel 2012: Nios II/f on Cyclone III with FPU and Sobel accelerator, 640x480",
     "16.6 s"),
    ("Ghorbel 2012: the same, 70x70 window", "3.89 s"),
    ("Ghorbel 2013: PowerPC 440 on Virtex-5 with APU FPU and SQUARE accelerator, 640x480",
     "30 ms"),
    ("Ghorbel 2013: MATLAB on a PC", "480 ms"),
    ("Ghorbel 2013: C/OpenCV on a PC (Core 2 Duo 2 GHz)", "9 ms"),
    ("needed for fluid navigation (Ghorbel 2012 / Ghorbel 2013)", "< 0.1 s / < 0.48 s"),
]


def synth_jobs(cfg):
    """The Yosys jobs of the pipeline's stages with memories, at the chain's parameters."""
    from tb import synth
    return [("sobel (exact root)", synth.select("sobel", {"MODE": 0})[0]),
            ("erosion", synth.select("erosion", {})[0]),
            (f"hough_circle, robot r {cfg.robot_r}",
             synth.select("hough_circle", {"RADIUS": cfg.robot_r,
                                           "VOTE_W": hc.vote_bits(cfg.robot_r),
                                           "NMS_R": cfg.nms_r, "VMIN": cfg.vmin(cfg.robot_r)})[0]),
            (f"hough_circle, landmarks r {cfg.landmark_r}",
             synth.select("hough_circle", {"RADIUS": cfg.landmark_r,
                                           "VOTE_W": hc.vote_bits(cfg.landmark_r),
                                           "NMS_R": cfg.nms_r,
                                           "VMIN": cfg.vmin(cfg.landmark_r)})[0])]


def synth_mem(job, run: bool):
    """(memory bits, LUTs or None) of a Yosys run of tb/synth.py: read from its build
    directory (mem.il, stat.json), or run it first with ``run``; None when there is none."""
    from tb import synth
    work = synth.BUILD / job.tag
    if run:
        r = synth.synth_core(job)
        return r.mem_bits, r.luts
    mem, stat = work / "mem.il", work / "stat.json"
    if not (mem.is_file() and stat.is_file()):
        return None
    bits = sum(c["params"]["WIDTH"] * c["params"]["SIZE"] for c in synth.parse_cells(
        mem.read_text()))
    luts = sum(n for k, n in synth._module_stats(stat).items() if k.startswith("$lut"))
    return bits, luts


def placed_fmax(jobs, run: bool = False):
    """[(stage, fmax MHz or None: no register-to-register path, PnrResult)] from tb/pnr.py's
    cache (read only; with ``run``, synth_ecp5 and nextpnr first, minutes); None when a stage
    has not been placed."""
    try:
        from tb import pnr, synth
        jobs = list(jobs) + [("grayscale", synth.select("grayscale", {})[0]),
                             ("threshold", synth.select("threshold", {})[0])]
        out = []
        for name, job in jobs:
            if run:
                r = pnr.place_and_route(synth.synth_ecp5(job), 50.0)
                out.append((name, r.fmax, r))
                continue
            if not (synth.ECP5_BUILD / job.tag).is_dir():
                return None
            r = pnr.place_and_route(synth.synth_ecp5(job, use_cache=True), 50.0,
                                    cached_only=True)
            out.append((name, r.fmax, r))
        return out
    except Exception as e:             # not cached, no tool: no fmax
        if run:
            raise
        print(f"no fmax: {e}", file=sys.stderr)
        return None


def chain_clocks(chain, w: int, h: int, vblank: int) -> dict:
    t_in = np.arange(w * h, dtype=np.int64).reshape(1, h, w)
    tail = int(chain.clocks(t_in).max() - t_in.max())
    return {"pixels": w * h, "vblank": vblank, "period": w * h + vblank, "tail": tail}


def opencv_times(runs: int = CV_RUNS) -> dict:
    """The same pipeline in Python/OpenCV on an 8-bit 640x480 scene and a 70x70 window:
    median seconds per stage and for the whole, over ``runs`` runs."""
    import cv2
    from models.loc_scene import window
    lay = Layout()
    rgb = (render(Scene(robot_mm=(400.0, 300.0), seed=1)) >> 4).astype(np.uint8)
    win, _ = window(rgb, lay.to_pixel(400.0, 300.0))
    kern = cv2.getStructuringElement(cv2.MORPH_DIAMOND, (5, 5))
    thr = loc.THRESH - 1                      # f >= T is f > T - 1 on integers

    def stages(img):
        g = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
        gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3)
        gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3)
        m = cv2.magnitude(gx, gy)
        _, b = cv2.threshold(m, thr, 255, cv2.THRESH_BINARY)
        b = b.astype(np.uint8)
        e = cv2.erode(b, kern, borderType=cv2.BORDER_CONSTANT, borderValue=255)
        c = cv2.HoughCircles(e, cv2.HOUGH_GRADIENT, dp=1, minDist=20, param1=100, param2=10,
                             minRadius=10, maxRadius=14)
        return [g, (gx, gy, m), b, e, c]

    names = ["cvtColor", "Sobel x, y + magnitude", "threshold", "erode (5x5 diamond)",
             "HoughCircles"]

    def timed(img):
        per = {n: [] for n in names + ["whole pipeline"]}
        for _ in range(runs):
            t0 = time.perf_counter()
            g = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
            t1 = time.perf_counter()
            gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3)
            gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3)
            m = cv2.magnitude(gx, gy)
            t2 = time.perf_counter()
            _, b = cv2.threshold(m, thr, 255, cv2.THRESH_BINARY)
            b = b.astype(np.uint8)
            t3 = time.perf_counter()
            e = cv2.erode(b, kern, borderType=cv2.BORDER_CONSTANT, borderValue=255)
            t4 = time.perf_counter()
            cv2.HoughCircles(e, cv2.HOUGH_GRADIENT, dp=1, minDist=20, param1=100, param2=10,
                             minRadius=10, maxRadius=14)
            t5 = time.perf_counter()
            for n, a, b_ in zip(names, (t0, t1, t2, t3, t4), (t1, t2, t3, t4, t5)):
                per[n].append(b_ - a)
            per["whole pipeline"].append(t5 - t0)
        res = {n: statistics.median(v) for n, v in per.items()}
        res["whole min"] = min(per["whole pipeline"])
        return res

    found = stages(rgb)[-1]
    centre = None if found is None else tuple(float(v) for v in found[0][0][:2])
    # the golden models of this repo, for comparison (a few runs: they are slow)
    cfg = loc.Config.for_layout(lay)
    trk = loc.tracking_chain(cfg)
    ts = []
    for _ in range(3):
        t0 = time.perf_counter()
        loc.model_peaks(trk, (rgb.astype(np.int64) << 4))
        ts.append(time.perf_counter() - t0)
    return {"full": timed(rgb), "window": timed(win), "centre": centre,
            "truth": lay.to_pixel(400.0, 300.0), "threads": cv2.getNumThreads(),
            "version": cv2.__version__, "model": statistics.median(ts), "names": names}


def speed_run(run_synth: bool = False, run_pnr: bool = False) -> dict:
    from models import erosion as er
    from models import window as win
    lay = Layout()
    cfg = loc.Config.for_layout(lay)
    w, h = lay.width, lay.height
    vb = lambda ww, r: max(win.min_vblank(ww, 3, 3), er.min_vblank(ww),  # noqa: E731
                           hc.min_vblank(ww, r, cfg.nms_r))
    c70 = loc.Config.for_layout(Layout(width=70, height=70))
    clocks = {
        f"tracking {w}x{h}": chain_clocks(loc.tracking_chain(cfg), w, h, vb(w, cfg.robot_r)),
        f"reference {w}x{h}": chain_clocks(loc.reference_chain(cfg), w, h,
                                            vb(w, cfg.landmark_r)),
        "tracking 70x70 window": chain_clocks(loc.tracking_chain(c70), 70, 70,
                                              vb(70, c70.robot_r)),
    }
    jobs = synth_jobs(cfg)
    mem = [(name, job, synth_mem(job, run_synth)) for name, job in jobs]
    return {"clocks": clocks, "mem": mem, "fmax": placed_fmax(jobs, run_pnr),
            "cv": opencv_times(),
            "cfg": cfg, "w": w, "h": h}


def render_speed(sp: dict) -> str:
    from ubibot.machine import describe
    cfg, w, h, cv = sp["cfg"], sp["w"], sp["h"], sp["cv"]
    fm = sp["fmax"]
    fmin = None if fm is None else min(f for _, f, _ in fm if f is not None)
    out = ["# Localization pipeline: speed and memory beside the papers", "",
           "Made by `scripts/loc_accuracy.py` (`python scripts/loc_accuracy.py`), with "
           "docs/loc_accuracy.md. The RTL chain takes one pixel per clock and keeps no frame; "
           "its clocks are the golden models' (models.pipeline.Chain.clocks), which equal the "
           "RTL's on both simulators (tests/test_loc_hough.py). A frame's period is its pixels "
           "plus the least vertical blanking the stages need (their stated minimum: the "
           "windows' flush, the Hough's is the longest, about r rows); *latency* is from the "
           "frame's last pixel in to its last {peak, votes} out. No horizontal blanking "
           "counted: with a camera the period is the camera's (G13's capture ran at 25 "
           "frames/s, 40 ms).", "",
           "| chain | pixel clocks | least vertical blanking | clocks per frame | latency "
           "(clocks) | ms per frame at 50 MHz | ms per frame at nextpnr fmax |",
           "|---|---|---|---|---|---|---|"]
    for name, c in sp["clocks"].items():
        at_f = "not placed yet" if fmin is None else f"{c['period'] / fmin / 1e3:.3f} " \
            f"({fmin:.1f} MHz)"
        out.append(f"| {name} | {c['pixels']:,} | {c['vblank']:,} | {c['period']:,} | "
                   f"{c['tail']:,} | {c['period'] / 50e3:.3f} | {at_f} |")
    if fmin is None:
        out += ["", "fmax: not placed yet (no nextpnr result for these stages under build/pnr; "
                "`python scripts/loc_accuracy.py --pnr` places them, tb/pnr.py)."]
    else:
        out += ["", "fmax per stage (nextpnr-ecp5 on an LFE5U-85F, tb/pnr.py, each stage "
                "placed on its own at a 50 MHz constraint, seed 1, by `python "
                "scripts/loc_accuracy.py --pnr`; threshold at its registry parameters): "
                + ", ".join(f"{n} " + ("no register-to-register path" if f is None
                                       else f"{f:.1f} MHz") for n, f, _ in fm) +
                "; the chain is taken at the least of them (the whole chain was not placed "
                "as one)."]
        slow = min((x for x in fm if x[1] is not None), key=lambda x: x[1])
        r = slow[2]
        out += ["", f"The slowest stage, {slow[0]}: critical path {r.start} -> {r.end}, "
                f"{r.path_cells} cells, {r.path_ns:.1f} ns ({r.path_logic_ns:.1f} ns of it "
                "logic, the rest routing)"
                + (": it does not meet 50 MHz, so the 50 MHz column is what the chain would "
                   "do once that path is pipelined, not what it does now." if not r.meets(50.0)
                   else ".")]
    out += ["", "## Memory", "",
            "Bits in memories ($mem cells, block-RAM candidates) of each stage with one, at the "
            f"chain's parameters ({w}x{h}, 8-bit grey), from the Yosys runs of tb/synth.py "
            "(generic flow, `memory -nomap`) where they have been made, else the RTL headers' "
            "formula (said so). Grayscale and threshold have no memory. The tracking chain "
            "holds Sobel, erosion and the robot's Hough; the reference chain Sobel and the "
            "landmarks' Hough.", "",
            "| stage | memory bits | source | LUT4 (generic synthesis) |", "|---|---|---|---|"]
    formula = {"sobel (exact root)": w * 16, "erosion": w * 4}
    r_of = {}
    for name, job, m in sp["mem"]:
        r = job.params.get("RADIUS")
        f = formula.get(name)
        if f is None:
            vw = hc.vote_bits(r)
            f = (2 * r + 1) * w * vw + w * 2 * cfg.nms_r * vw
        r_of[name] = m[0] if m else f
        src = "Yosys (build/synth/" + job.tag + ")" if m else "formula (not synthesized yet)"
        out.append(f"| {name} | {r_of[name]:,} | {src} | {m[1] if m else '-'} |")
    names = [n for n, _, _ in sp["mem"]]
    trk = r_of[names[0]] + r_of[names[1]] + r_of[names[2]]
    ref = r_of[names[0]] + r_of[names[3]]
    store = w * h * 8
    out += [f"| tracking chain, total | {trk:,} | | |",
            f"| reference chain, total | {ref:,} | | |",
            f"| a {w}x{h}x8 grey frame store | {store:,} | | |",
            f"| a {w}x{h}x24 colour frame store | {w * h * 24:,} | | |",
            "", f"The tracking chain holds {trk / store:.1%} of one 8-bit frame store; the "
            "papers' software keeps several whole frames (colour, grey, edges, binary, eroded, "
            "the Hough accumulator) in DDR memory (Ghorbel 2013, table II: 2,610 KB of the "
            "Virtex-5's memory used by the whole system, capture and display included).", "",
            "## Beside the papers and OpenCV on this machine", "",
            "| implementation | time per 640x480 frame |", "|---|---|"]
    for n, t in PAPERS:
        out.append(f"| {n} | {t} |")
    c = sp["clocks"][f"tracking {w}x{h}"]
    out.append(f"| this RTL chain at 50 MHz, one pixel per clock (clocks per frame / 50 MHz) | "
               f"{c['period'] / 50e3:.2f} ms |")
    if fmin is not None:
        out.append(f"| this RTL chain at its nextpnr fmax {fmin:.1f} MHz | "
                   f"{c['period'] / fmin / 1e3:.2f} ms |")
    out.append(f"| Python/OpenCV {cv['version']} on this machine, whole pipeline "
               f"(median of {CV_RUNS}; fastest run) | {cv['full']['whole pipeline'] * 1e3:.2f} "
               f"ms ({cv['full']['whole min'] * 1e3:.2f} ms) |")
    out.append(f"| the same, 70x70 window | {cv['window']['whole pipeline'] * 1e3:.3f} ms "
               f"({cv['window']['whole min'] * 1e3:.3f} ms) |")
    out.append(f"| this repo's golden models (numpy, clock-exact; median of 3) | "
               f"{cv['model']:.2f} s |")
    out += ["", f"Python/OpenCV per stage (ms, median of {CV_RUNS} runs; full frame / 70x70 "
            "window): " + "; ".join(f"{n} {cv['full'][n] * 1e3:.3f} / "
                                    f"{cv['window'][n] * 1e3:.3f}" for n in cv["names"]) + ".",
            "", "The OpenCV pipeline: `cvtColor(RGB2GRAY)`, `Sobel` x and y (3x3, float32) "
            f"and `magnitude`, `threshold` at T - 1 = {loc.THRESH - 1} (`THRESH_BINARY` is "
            "f > t), `erode` with `MORPH_DIAMOND` 5x5 (constant border 255), `HoughCircles` "
            "(HOUGH_GRADIENT, dp 1, radii 10 to 14, on the eroded image; it runs its own Canny "
            "and the gradient Hough, not our fixed-radius ring), on an 8-bit copy of "
            "a rendered scene (robot at (400, 300) mm, pixel "
            f"({cv['truth'][0]:.1f}, {cv['truth'][1]:.1f})); it found "
            + ("no circle" if cv["centre"] is None else
               f"a circle at ({cv['centre'][0]:.1f}, {cv['centre'][1]:.1f})") + ". "
            f"OpenCV threads: {cv['threads']}.", "",
            f"Machine: {describe()}; **shared with other sessions and loaded** while this was "
            "measured, so the OpenCV and model times are upper figures of this machine, not "
            "a benchmark. The RTL figures are clock counts, not measured."]
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--print", action="store_true", help="print, write nothing")
    ap.add_argument("--synth", action="store_true",
                    help="run Yosys on the stages first (memory bits)")
    ap.add_argument("--pnr", action="store_true",
                    help="run synth_ecp5 + nextpnr on the stages first (fmax; minutes)")
    a = ap.parse_args(argv)
    text = render_doc(*run())
    speed = render_speed(speed_run(a.synth, a.pnr))
    if a.print:
        print(text)
        print(speed)
    else:
        DOC.write_text(stamped(DOC, text))
        SPEED_DOC.write_text(stamped(SPEED_DOC, speed))
        print(f"wrote {DOC.relative_to(ROOT)}, {SPEED_DOC.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
