#!/usr/bin/env python3
"""Benchmark: one full 1280x1024 demosaic frame under the cocotb harness vs a bare HDL bench.

For each simulator and each chain (``--chain``: ``demosaic``, cam_rx + linear demosaic on
tb/demosaic/tb_demosaic.v; ``detect``, the longest chain, cam_rx + demosaic + colour_disc +
noise_filter with its two tap monitors on tb/detect/tb_detect.v) it measures, on the same RTL,
the same bench top and the same input file:

* core     -- (Verilator) the chain's cores alone (scripts/core_bench/core_<chain>.v), built
              without --timing and driven by a plain C++ loop (scripts/core_bench/core_main.cpp)
              that toggles the clock and plays the camera pins from memory: no file I/O in
              the loop, no VPI. The simulator's own bound for these cores.
* bare     -- the bench top alone (+bare: it loads the frame file with $fread, plays it,
              records every output with $fwrite and finishes); no Python, no VPI. The bound.
* harness  -- the kit's cocotb bench (tb/test_video.py): Python writes the frame file,
              pulses start, sleeps until done, reads the capture with numpy and scores it
              against the golden model clock for clock.

Figures, each the fastest of --repeat runs, builds excluded:

* one frame: wall seconds of the whole simulator process for one frame (start-up included),
  harness and bare, and their ratio;
* per frame in a long run: the same processes with N frames back to back (N = --frames,
  default 4 on Verilator, 2 on Icarus); the marginal cost (T_N - T_1) / (N - 1) is what a
  run of hundreds of frames pays per frame, and its ratio harness / bare;
* simulated clocks per wall second.

Results are printed and, with --write, written to docs/bench.md.

    python scripts/bench_demosaic.py [--sim verilator] [--algo linear] [--write]
    python scripts/bench_demosaic.py --chain detect --sim icarus --frames 2   # the longest chain
    python scripts/bench_demosaic.py --core [--chain detect] [--repeat 3]     # the C++-driven core
    python scripts/bench_demosaic.py --icarus --write   # the Icarus row (make bench-icarus, ~6 min)

The default is Verilator alone (or $SIM), with the renderer's figure at 1280x1024 (the
median of --render-frames renders of the bench's scene; scripts/bench_render.py measures
more sizes).

CPU seconds (the simulator process's, children included) are reported beside wall seconds:
on a shared machine wall time is noisy, CPU time much less.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from models.demosaic import ALGOS, Demosaic  # noqa: E402
from models.render import render_default_scene  # noqa: E402
from models.stream import CameraTiming, write_source_file  # noqa: E402
from tb import docstamp, runner  # noqa: E402
from tb.demosaic.bench import TOP as DEMOSAIC_TOP  # noqa: E402
from tb.kit import BenchTop, prepare  # noqa: E402
from ubibot.machine import describe  # noqa: E402

W, H = 1280, 1024
TARGETS = {"verilator": 1.3, "icarus": 1.5}   # issue 2: harness / bare, per frame
TIMING = CameraTiming(fv_pre=8, hblank=32, fv_post=8)
CHAINS = ("demosaic", "detect")


def chain_bench(chain: str, algo: str) -> tuple[BenchTop, object, tuple[str, ...]]:
    """(bench top, golden model, the rtl modules of the C++-driven core) of a chain."""
    if chain == "demosaic":
        return DEMOSAIC_TOP, Demosaic("GRBG", algo), ("cam_rx", "stream_window", "demosaic")
    if chain == "detect":
        from tb.detect.bench import TOP as DETECT_TOP, chain as detect_chain
        model = detect_chain()
        if algo != "linear":
            raise SystemExit("error: --chain detect has the linear demosaic only (--algo)")
        return DETECT_TOP, model, ("cam_rx", "stream_window", "demosaic", "colour_disc",
                                   "noise_filter")
    raise SystemExit(f"error: --chain must be one of {', '.join(CHAINS)}, got {chain!r}")


def params(algo: str, frames: int, chain: str = "demosaic") -> dict:
    top, model, _ = chain_bench(chain, algo)
    return top.params(model, W, H, frames)


def build_bare(sim: str, algo: str, bdir: Path, frames: int, vpi: bool = False,
               chain: str = "demosaic") -> list[str]:
    """Build the bench top without cocotb; returns the command that runs it. ``vpi`` builds
    the Verilator model with --vpi as cocotb's build has it (still no Python)."""
    bdir.mkdir(parents=True, exist_ok=True)
    top = chain_bench(chain, algo)[0]
    p = params(algo, frames, chain)
    sources = top.sources()
    if sim == "icarus":
        out = bdir / "bare.vvp"
        cmd = ["iverilog", "-g2012", "-o", str(out), "-s", top.toplevel] + \
            [f"-P{top.toplevel}.{k}={v}" for k, v in p.items()] + [str(s) for s in sources]
        subprocess.run(cmd, check=True, cwd=bdir)
        return ["vvp", "-n", str(out)]
    env = {**os.environ, **runner.verilator_env()}
    cmd = ["verilator", "--binary", "--timing"] + (["--vpi"] if vpi else []) + [ "-Wno-fatal", "-Wno-lint", "-Wno-style",
           "--top-module", top.toplevel, "-Mdir", str(bdir / "obj"), "-o", "Vbare",
           "-CFLAGS", "-std=c++20", "-CFLAGS", "-O2", "--x-assign", "fast",
           "--x-initial", "fast", "--timescale", "1ns/1ps", "-j", "2"] + \
        [f"-G{k}={v}" for k, v in p.items()] + [str(s) for s in sources]
    subprocess.run(cmd, check=True, cwd=bdir, env=env, stdout=subprocess.DEVNULL)
    return [str(bdir / "obj" / "Vbare")]


CORE = ROOT / "scripts" / "core_bench"


def build_core(algo: str, bdir: Path, chain: str = "demosaic") -> Path:
    """The chain's cores under the plain C++ loop (no --timing, no VPI); returns the binary."""
    bdir.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, **runner.verilator_env()}
    mods = chain_bench(chain, algo)[2]
    p = {k: v for k, v in params(algo, 1, chain).items()
         if k not in ("MAX_WORDS", "CAM_RX")}
    cmd = ["verilator", "--cc", "--exe", "--build", "-Wno-fatal", "-Wno-lint", "-Wno-style",
           "--top-module", f"core_{chain}", "--prefix", "Vcore", "-Mdir", str(bdir / "obj"),
           "-o", "Vcore", "-CFLAGS", "-std=c++20", "-CFLAGS", "-O2", "--x-assign", "fast",
           "--x-initial", "fast", "--timescale", "1ns/1ps", "-j", "2"] + \
        [f"-G{k}={v}" for k, v in p.items()] + [str(s) for s in runner.rtl(*mods)] + \
        [str(CORE / f"core_{chain}.v"), str(CORE / "core_main.cpp")]
    r = subprocess.run(cmd, cwd=bdir, env=env, capture_output=True, text=True)
    if r.returncode:
        raise RuntimeError(f"verilator build of the C++-driven core failed:\n{r.stderr[-3000:]}")
    return bdir / "obj" / "Vcore"


def bench_core(algo: str, repeat: int, nframes: int, raw: np.ndarray | None = None,
               chain: str = "demosaic") -> dict:
    """Per-frame wall seconds of the C++-driven core: the median frame of each run (the first
    frame, cold caches, excluded), the best of ``repeat`` runs; its outputs are checked against
    the golden model (count and checksum)."""
    work = runner.BUILD / "bench" / "core" / (algo if chain == "demosaic" else f"{chain}-{algo}")
    if work.exists():
        shutil.rmtree(work)
    exe = build_core(algo, work, chain)
    if raw is None:
        raw = render_default_scene(W, H, seed=3).bayer("GRBG")
    pix = work / "pixels.bin"
    np.ascontiguousarray(raw, "<u2").tofile(pix)
    model = chain_bench(chain, algo)[1]
    words = model.pack(model.values(raw[None]))[0].astype(np.uint64)
    yy, xx = np.mgrid[0:H, 0:W].astype(np.uint64)
    with np.errstate(over="ignore"):
        one = int(np.sum(words + ((yy * np.uint64(65536) + xx) << np.uint64(36)),
                         dtype=np.uint64))
    t = TIMING.resolved(W)
    want = (nframes * one) % (1 << 64)
    per, cpu = [], []
    for _ in range(repeat):
        r = subprocess.run([str(exe), str(pix), str(W), str(H), str(nframes), str(t.fv_pre),
                            str(t.hblank), str(t.fv_post), str(t.vblank)],
                           capture_output=True, text=True, check=True)
        out = json.loads(r.stdout)
        if out["outputs"] != nframes * W * H or out["checksum"] != want or out["err"]:
            raise RuntimeError(f"the C++-driven core gave wrong outputs: {out} (expected "
                               f"{nframes * W * H} outputs, checksum {want}, err 0)")
        per.append(float(np.median(out["frame_s"][1:])))
        cpu.append(float(np.median(out["frame_cpu_s"][1:])))
    return {"core_pf": min(per), "core_runs": per, "core_cpu_pf": min(cpu),
            "core_frames": nframes}


@contextlib.contextmanager
def _main_loop(which: str):
    """Verilator builds with the project's main loop ("ubibot") or cocotb's ("cocotb")."""
    old = os.environ.get("UBIBOT_VERILATOR_MAIN")
    if which == "cocotb":
        os.environ["UBIBOT_VERILATOR_MAIN"] = "cocotb"
    else:
        os.environ.pop("UBIBOT_VERILATOR_MAIN", None)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("UBIBOT_VERILATOR_MAIN", None)
        else:
            os.environ["UBIBOT_VERILATOR_MAIN"] = old


@contextlib.contextmanager
def _env(name: str, value: str):
    old = os.environ.get(name)
    os.environ[name] = value
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = old


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd: list[str], cwd: Path, env: dict | None = None, cpu: list | None = None) -> float:
    """Wall seconds of one run; its CPU seconds are appended to ``cpu`` when given."""
    c = _children_cpu()
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if cpu is not None:
        cpu.append(_children_cpu() - c)
    if r.returncode != 0 or "TIMEOUT" in r.stdout:
        raise RuntimeError(f"{' '.join(cmd[:2])} failed:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return dt


def bench(sim: str, algo: str, repeat: int, nmax: int, chain: str = "demosaic") -> dict:
    top, model, _ = chain_bench(chain, algo)
    work = runner.BUILD / "bench" / sim / (algo if chain == "demosaic" else f"{chain}-{algo}")
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    raw = render_default_scene(W, H, seed=3).bayer("GRBG")
    env = {**os.environ, **(runner.verilator_env() if sim == "verilator" else {})}
    run_cmd = build_bare(sim, algo, work / "bare", nmax, chain=chain)
    vpi_cmd = (build_bare(sim, algo, work / "bare_vpi", nmax, vpi=True, chain=chain)
               if sim == "verilator" else None)
    name = top.build_name(model, W, H, nmax)     # the name prepare() uses
    for main in (["ubibot", "cocotb"] if sim == "verilator" else ["ubibot"]):
        with _main_loop(main):
            runner.build(sim, top.toplevel, top.sources(), name, params(algo, nmax, chain),
                         waves=False)
    period = TIMING.frame_period(W, H)
    res: dict = {"sim": sim, "algo": algo, "frames": nmax, "chain": chain}
    load0 = os.getloadavg()[0]
    for n in (1, nmax):
        frames = np.repeat(raw[None], n, axis=0)
        frame = work / f"frame{n}.bin"
        write_source_file(frame, frames, TIMING)
        bare_args = ["+bare", f"+frame={frame}", f"+mon_out={work / f'bare_out{n}.bin'}",
                     f"+expect_n={n * W * H}", f"+deadline={(n + 1) * period + 100000}"] + \
            [f"+tap_{t}={work / f'bare_tap_{t}{n}.bin'}" for t in top.taps]
        cpu: list[float] = []
        res[f"bare{n}"] = min(timed(run_cmd + bare_args, work, env, cpu) for _ in range(repeat))
        res[f"bare_cpu{n}"] = min(cpu)
        if vpi_cmd:
            res[f"barevpi{n}"] = min(timed(vpi_cmd + bare_args, work, env) for _ in range(repeat))
        case = prepare(top, model, frames, work / f"case{n}", timing=TIMING,
                       max_frames=nmax, mon_in=False)
        for main in (["ubibot", "cocotb"] if sim == "verilator" else ["ubibot"]):
            key = "harness" if main == "ubibot" else "harness_cocotbmain"
            times, cpus, threads, scorer, inrun = [], [], [], [], []
            stats = work / f"stats{n}-{main}.json"
            for i in range(repeat):
                with _main_loop(main), _env("UBIBOT_MAIN_STATS", str(stats)):
                    stats.unlink(missing_ok=True)
                    c = _children_cpu()
                    t = time.perf_counter()
                    rdir = case.run(sim, f"bench{n}-{main}-{i}", waves=False)
                    times.append(time.perf_counter() - t)
                    cpus.append(_children_cpu() - c)
                    result = json.loads((rdir / "result.json").read_text())
                    scorer.append(result.get("live_score_cpu_s0"))
                    if stats.exists():     # the project's main loop: its thread's CPU seconds
                        st = json.loads(stats.read_text())
                        threads.append(st["thread_cpu_s"])
                        sof = st.get("sof", {}).get("mon_out.bin")
                        if main == "ubibot" and n > 1 and sof and len(sof["wall_s"]) == n:
                            # in-run: the median period between frames' first outputs
                            inrun.append((float(np.median(np.diff(sof["wall_s"]))),
                                          float(np.median(np.diff(sof["cpu_s"])))))
                    if main == "ubibot" and times[-1] == min(times):
                        res[f"phases{n}"] = result["timings"]
            res[f"{key}{n}"] = min(times)
            res[f"{key}_cpu{n}"] = min(cpus)
            if main == "ubibot" and threads:
                res[f"sim_thread_cpu{n}"] = min(threads)
            if inrun:
                res["harness_inrun_pf"] = min(w for w, _ in inrun)
                res["harness_inrun_cpu_pf"] = min(c for _, c in inrun)
            if main == "ubibot" and None not in scorer:
                res[f"scorer_cpu{n}"] = min(scorer)
    if sim == "verilator":
        res.update(bench_core(algo, repeat, nmax + 1, raw, chain))
        res["harness_cocotbmain_pf"] = (res[f"harness_cocotbmain{nmax}"]
                                        - res["harness_cocotbmain1"]) / (nmax - 1)
    res["ratio1"] = res["harness1"] / res["bare1"]
    res["bare_pf"] = (res[f"bare{nmax}"] - res["bare1"]) / (nmax - 1)
    res["harness_pf"] = (res[f"harness{nmax}"] - res["harness1"]) / (nmax - 1)
    res["bare_cpu_pf"] = (res[f"bare_cpu{nmax}"] - res["bare_cpu1"]) / (nmax - 1)
    res["harness_cpu_pf"] = (res[f"harness_cpu{nmax}"] - res["harness_cpu1"]) / (nmax - 1)
    res["ratio_pf"] = res["harness_pf"] / res["bare_pf"]
    if "core_pf" in res:
        res["ratio_core"] = res["harness_pf"] / res["core_pf"]
        if "harness_inrun_pf" in res:
            res["inrun_ratio_core"] = res["harness_inrun_pf"] / res["core_pf"]
        res["bare_ratio_core"] = res["bare_pf"] / res["core_pf"]
    if vpi_cmd:
        res["barevpi_pf"] = (res[f"barevpi{nmax}"] - res["barevpi1"]) / (nmax - 1)
    for k in ("sim_thread_cpu", "scorer_cpu"):
        if f"{k}{nmax}" in res and f"{k}1" in res:
            res[f"{k}_pf"] = (res[f"{k}{nmax}"] - res[f"{k}1"]) / (nmax - 1)
    res["phases_pf"] = {k: v / nmax for k, v in res[f"phases{nmax}"].items()}
    res["load"] = [round(load0, 2), round(os.getloadavg()[0], 2)]
    res["clocks"] = period
    res["bare_clocks_per_s"] = period / res["bare_pf"]
    res["harness_clocks_per_s"] = period / res["harness_pf"]
    return res


RENDER_TARGET_S = 0.2   # issue 15: 1280x1024 render per frame, median of several, same scene


def bench_render(frames: int) -> dict:
    """The renderer at 1280x1024 (scripts/bench_render.py's measurement): the first frame of
    the default scene, then ``frames`` renders of the same scene and of a moving one; medians
    and minima of wall seconds, medians of CPU seconds (all threads), the load average."""
    sys.path.insert(0, str(ROOT / "scripts"))
    import bench_render as br
    load0 = os.getloadavg()[0]
    r = br.bench_size(W, H, frames)
    r["same_min_s"] = min(r["same_s"])
    r["moving_min_s"] = min(r["moving_s"])
    r["load"] = [round(load0, 2), round(os.getloadavg()[0], 2)]
    r["date"] = time.strftime("%Y-%m-%d")
    r["frames"] = frames
    return r


RENDER_KEY = "renderer"   # docs/bench.json: the renderer's figures beside the rows


def _rows(store: dict) -> list[dict]:
    return [v for k, v in store.items() if k != RENDER_KEY]


def row_key(r: dict) -> str:
    """A row's name in docs/bench.json and docs/bench.md: the simulator, and the chain when it
    is not cam_rx + demosaic (whose rows keep the simulator's name alone)."""
    chain = r.get("chain", "demosaic")
    return r["sim"] if chain == "demosaic" else f"{r['sim']}, {chain}"


def _order(r: dict) -> tuple:
    return (r.get("chain", "demosaic") != "demosaic", r.get("chain", ""), r["sim"])


def write_doc(rows: list[dict], algo: str, render: dict | None = None) -> None:
    lines = ["# Simulation speed: cocotb harness vs bare HDL bench vs the C++-driven core", "",
             f"Made by `make bench` (`python scripts/bench_demosaic.py --write`: the Verilator "
             f"rows and the renderer, a few minutes) and `make bench-icarus` (`--icarus`: the "
             f"Icarus row, cam_rx + demosaic, runs of 1 and 2 frames, repeat 1: about 6 minutes "
             f"of Icarus full frames), machine: {describe()}. Full 1280x1024 GRBG frames (the rendered default "
             f"scene), `{algo}` demosaic, camera blanking {TIMING.hblank} clocks per line, "
             f"{TIMING.frame_period(W, H)} clocks per frame; best of `repeat` runs; builds "
             "excluded. Raw figures: `docs/bench.json`.", "",
             "| simulator | date | per frame: C++-driven core s | bare s | harness s | **harness / "
             "core** | harness, in-run median frame s (/ core) | harness / bare | frames in long run | "
             "one frame, whole process: bare s | harness s | ratio | bare M clocks/s | "
             "harness M clocks/s | CPU per frame: C++-driven core s | bare s | harness s | "
             "harness simulator thread s | harness scorer thread s | CPU: harness / core | "
             "load average (start, end) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=_order):
        core = f"{r['core_pf']:.2f}" if "core_pf" in r else "-"
        rc = f"**{r['ratio_core']:.2f}**" if "ratio_core" in r else "-"
        cpu = (f"{r['core_cpu_pf']:.2f} | " if "core_cpu_pf" in r else "- | ") + (
            f"{r['bare_cpu_pf']:.2f} | {r['harness_cpu_pf']:.2f}" if "bare_cpu_pf" in r
            else "- | -")
        cpu += "".join(f" | {r[k]:.2f}" if k in r else " | -"
                       for k in ("sim_thread_cpu_pf", "scorer_cpu_pf"))
        cpu += (f" | {r['harness_cpu_pf'] / r['core_cpu_pf']:.2f}"
                if "core_cpu_pf" in r and "harness_cpu_pf" in r else " | -")
        cpu += " | " + (", ".join(f"{v:.1f}" for v in r["load"]) if "load" in r else "-")
        inrun = (f"{r['harness_inrun_pf']:.2f} ({r['inrun_ratio_core']:.2f})"
                 if "inrun_ratio_core" in r else "-")
        lines.append(f"| {row_key(r)} | {r.get('date', '')} | {core} | {r['bare_pf']:.2f} | "
                     f"{r['harness_pf']:.2f} | {rc} | {inrun} | {r['ratio_pf']:.2f} | {r['frames']} | "
                     f"{r['bare1']:.2f} | {r['harness1']:.2f} | {r['ratio1']:.2f} | "
                     f"{r['bare_clocks_per_s'] / 1e6:.2f} | {r['harness_clocks_per_s'] / 1e6:.2f} | "
                     f"{cpu} |")
    lines += ["", "Where the harness's time per frame goes (measured inside the cocotb bench, "
              "divided by the frames of the long run):", "",
              "| simulator | write frame file (numpy) | simulate (start to capture flushed; "
              "frames scored meanwhile) | after `done`: last frame scored | bare, same HDL | "
              "bare built with --vpi | harness with cocotb's own Verilator main loop |",
              "|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=_order):
        p = r.get("phases_pf", {})
        vpi = f"{r['barevpi_pf']:.2f} s" if "barevpi_pf" in r else "-"
        cm = (f"{r['harness_cocotbmain_pf']:.2f} s (ratio "
              f"{r['harness_cocotbmain_pf'] / r['bare_pf']:.2f})"
              if "harness_cocotbmain_pf" in r else "-")
        lines.append(f"| {row_key(r)} | {p.get('write_source', 0):.2f} s | "
                     f"{p.get('simulate', 0):.2f} s | "
                     f"{p.get('read_capture', 0) + p.get('score', 0):.2f} s | "
                     f"{r['bare_pf']:.2f} s | {vpi} | {cm} |")
    lines += ["",
              "- *C++-driven core* (Verilator): cam_rx + demosaic alone "
              "(scripts/core_bench/), built without --timing and driven by a plain C++ loop "
              "that toggles the clock and plays the camera pins from memory: no file I/O in "
              "the loop, no VPI, no monitors. Its outputs are checked against the model (count "
              "and checksum). The median frame of a run (the first excluded), best of "
              "`repeat` runs. The simulator's own bound; issue 15's target is harness / core "
              "at or below 1.5.",
              "- *bare*: the bench top alone (`+bare`), with no Python and no VPI. It loads the "
              "frame file with `$fread`, plays it through cam_rx and the demosaicker, and "
              "records every output with `$fwrite`, as the harness does.",
              "- *harness*: the whole cocotb run (on Verilator built for the project's main "
              "loop: the loop toggles the clock, no --timing, the source's file is read in "
              "one piece and the monitors' records go to their files through DPI-C buffers; "
              "tb/runner.py): simulator and Python start-up, numpy writing "
              "the frame file, the frames played, and every value and every clock scored "
              "against the golden model. The scoring runs in a worker thread while the "
              "simulator plays the frames (`tb/video.py: LiveScore`): it computes each frame's "
              "expectation with the model while the frame is simulated, reads the monitor's "
              "records as bytes and compares the whole frame's records with the model's at once "
              "(`tb/scoreboard.py: records_match`); only records that differ are decoded and "
              "compared field by field, which names the first difference.",
              "- *CPU per frame*: the same difference of runs of 1 and N frames in CPU seconds: "
              "the whole process (bare, harness), the harness's simulator thread (the model, the "
              "main loop and Python's callbacks; `UBIBOT_MAIN_STATS`, Verilator's main loop "
              "only) and its scorer thread (`LiveScore`, `time.thread_time`). With the scorer's "
              "below the simulator's and a second core free, a frame costs about what the "
              "simulator thread does; on a loaded machine the two threads share what is left of "
              "it and the wall figure rises towards their sum.",
              "- *CPU: harness / core*: the harness's CPU seconds per frame (both threads) over "
              "the C++-driven core's; less disturbed by other load than the wall ratio, and an "
              "upper bound of it when the machine gives the harness one core only.",
              "- *load average*: the machine's 1-minute load average when the row's runs began "
              "and ended (the machine has 2 cores and was shared with other sessions; every "
              "figure is the best of `repeat` runs).",
              "- *in-run median frame*: the harness's N-frame run alone, the median period between "
              "the first outputs of successive frames (the project's main loop stamps each record "
              "flagged sof, `UBIBOT_MAIN_STATS`), as the C++-driven core's figure is its median "
              "frame: no start-up in it, so a loaded machine's slow start-ups (seconds, at a load "
              "of 7-9) do not reach it as they reach T_N - T_1.",
              "- *per frame*: (T_N - T_1) / (N - 1), from runs of 1 and N frames in one process. "
              "It is what each further frame costs, start-up excluded, which is what a run of "
              "hundreds of frames pays per frame. This is the figure the target applies to.",
              "- *one frame, whole process*: a 1-frame run, start-up included. The harness pays a "
              "fixed start-up, paid once per simulator process: the Python interpreter, cocotb "
              "(which imports pytest) and numpy, about 0.6 s here. It pays the last frame's "
              "scoring after `done` too. A bare binary starts at once.",
              f"- Targets (issue 2): harness / bare at or below {TARGETS['verilator']} on "
              f"Verilator and {TARGETS['icarus']} on Icarus.",
              "",
              "Reading the figures: on Icarus the harness costs no more than the run-to-run "
              "noise. Repeated runs differ by a few per cent on this machine, and ratios just "
              "below 1 are that noise. Python is idle while the HDL source, core and monitor "
              "run, and its per-frame work is small next to a minute of simulation. (Icarus's "
              "cocotb loop keeps Python's GIL while it simulates, so there the live scoreboard "
              "does its work after `done`, in the *after `done`* column.)",
              "",
              "On Verilator the harness runs under the project's "
              "main loop (`tb/hdl/verilator_main.cpp`, see `docs/harness.md`). It toggles the "
              "clock itself (the model is built without --timing, so it schedules no timed "
              "events). The stream monitors hand their records to it through DPI-C, and it "
              "writes them in large blocks (the same bytes `$fwrite` writes on Icarus; "
              "tests/test_harness_capture.py compares them). The frame source has it read "
              "its file in one piece (DPI-C, the same header words and samples as `$fread`, "
              "which reads a byte at a time). No logic of the harness hangs on the signals "
              "Python may write (`PY_DRIVE` 0; the status signals Python reads are "
              "`public_flat_rd`), so the model re-evaluates nothing extra at each evaluation. "
              "The scorer's model and comparison are vectorised per frame (the demosaic model "
              "per Bayer site; the model's records built byte for byte and compared at once). "
              "It skips cocotb's per-step "
              "callback servicing while Python cannot act (and checks the value-change "
              "callbacks only in steps in which a signal one of them watches has changed: "
              "`docs/harness.md`, watched signals), and it hands Python's GIL back "
              "while the model runs, so the live scoreboard works on the second core. The "
              "*bare* bench and the cocotb-main column keep the HDL clock under --timing and "
              "`$fwrite`, as before. The last column shows the harness built with cocotb's own "
              "`verilator.cpp`: there the scoreboard thread hardly gets to run until the "
              "simulation ends.", ""]
    if render:
        ok = "met" if render["same_median_s"] <= RENDER_TARGET_S else "NOT met"
        lines += ["## The renderer", "",
                  f"`models/render.py` (`render_default_scene` + `.bayer`), {W}x{H}, the "
                  f"bench's scene, measured by `make bench` ({render['date']}; the same "
                  "measurement as `scripts/bench_render.py`): the first frame (the per-scene "
                  f"cache empty), then {render['frames']} renders of the same scene and "
                  f"{render['frames']} of a moving one (robots moved, a new noise seed each "
                  "frame).", "",
                  "| first frame s | same scene: median s | min s | median CPU s | moving: "
                  "median s | min s | median CPU s | target (median, same scene) | load "
                  "average (start, end) |", "|---|---|---|---|---|---|---|---|---|",
                  f"| {render['first_s']:.3f} | {render['same_median_s']:.3f} | "
                  f"{render['same_min_s']:.3f} | {render['same_cpu_median_s']:.3f} | "
                  f"{render['moving_median_s']:.3f} | {render['moving_min_s']:.3f} | "
                  f"{render['moving_cpu_median_s']:.3f} | {RENDER_TARGET_S} s: {ok} | "
                  + ", ".join(f"{v:.1f}" for v in render["load"]) + " |", "",
                  "The renderer draws its noise on worker threads, so its CPU seconds may "
                  "exceed its wall seconds; on a shared machine the minimum of the renders is "
                  "the figure nearest to an idle machine's, the median the one the target "
                  "names.", ""]
    text = "\n".join(lines)
    # The stamp says the figures were measured from the current inputs: only when every row
    # (simulator) of docs/bench.json was; otherwise the doc is written unstamped, and
    # tests/test_docs.py says to re-run the bench.
    now = docstamp.digest(docstamp.doc("docs/bench.md"))
    old = sorted(r["sim"] for r in rows if r.get("inputs") != now)
    if old:
        print(f"docs/bench.md NOT stamped: the {', '.join(old)} figures were measured from other "
              "inputs; run `make bench` (every simulator) to stamp it", file=sys.stderr)
    else:
        text = docstamp.stamped("docs/bench.md", text)
    (ROOT / "docs" / "bench.md").write_text(text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", default=os.environ.get("SIM") or "verilator",
                    help="simulators, comma-separated (default: verilator, or $SIM). The "
                         "Icarus row of the doc: --icarus")
    ap.add_argument("--icarus", action="store_true",
                    help="the cheap Icarus rerun: cam_rx + demosaic only, runs of 1 and 2 "
                         "frames, --repeat 1 (about 6 minutes of Icarus full frames here); "
                         "its row replaces the Icarus row of docs/bench.json")
    ap.add_argument("--render-frames", type=int, default=7,
                    help="renders per median of the renderer's figure (0: not measured)")
    ap.add_argument("--algo", default="linear", choices=ALGOS)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--frames", type=int, default=0,
                    help="frames of the long run (default 4 on Verilator, 2 on Icarus)")
    ap.add_argument("--write", action="store_true", help="write docs/bench.md")
    ap.add_argument("--json", type=Path, help="also write the raw figures of this run here")
    ap.add_argument("--core", action="store_true",
                    help="only the C++-driven core (Verilator, no harness): per-frame seconds")
    ap.add_argument("--chain", default=",".join(CHAINS),
                    help="chains to measure, comma-separated: demosaic (cam_rx + demosaic), "
                         "detect (the longest chain); default both")
    ap.add_argument("--doc-only", action="store_true",
                    help="only regenerate docs/bench.md from docs/bench.json")
    a = ap.parse_args()
    if a.icarus:
        a.sim, a.chain, a.frames, a.repeat, a.render_frames = "icarus", "demosaic", 2, 1, 0
    if a.doc_only:
        store = json.loads((ROOT / "docs" / "bench.json").read_text())
        write_doc(_rows(store), a.algo, store.get(RENDER_KEY))
        print(f"wrote {ROOT / 'docs' / 'bench.md'} from docs/bench.json")
        return 0
    chains = [c for c in a.chain.split(",") if c]
    for c in chains:
        if c not in CHAINS:
            ap.error(f"--chain: {c!r} is not one of {', '.join(CHAINS)}")
    if a.core:
        runner.check_simulator("verilator")
        for c in chains:
            r = bench_core(a.algo, a.repeat, (a.frames or 4) + 1, chain=c)
            print(f"core      {a.algo} {c}: C++-driven cores, per frame {r['core_pf']:.3f} s "
                  f"(runs: {', '.join(f'{x:.3f}' for x in r['core_runs'])}; median frame of "
                  f"{r['core_frames'] - 1} after the first, best run; CPU "
                  f"{r['core_cpu_pf']:.3f} s)", flush=True)
        return 0
    rows = []
    for c in chains:
        for sim in [s for s in a.sim.split(",") if s]:
            runner.check_simulator(sim)
            n = a.frames or (4 if sim == "verilator" else 2)
            if n < 2:
                ap.error("--frames must be at least 2")
            r = bench(sim, a.algo, a.repeat, n, c)
            rows.append(r)
            core = (f"C++-driven core {r['core_pf']:.2f} s, harness / core {r['ratio_core']:.2f} | "
                    if "core_pf" in r else "")
            if "inrun_ratio_core" in r:
                core += (f"in-run median frame period: harness {r['harness_inrun_pf']:.2f} s "
                         f"(simulator thread CPU {r['harness_inrun_cpu_pf']:.2f} s), harness / "
                         f"core {r['inrun_ratio_core']:.2f} | ")
            print(f"{sim:9s} {a.algo} {c}: one frame: bare {r['bare1']:.2f} s, harness "
                  f"{r['harness1']:.2f} s, ratio {r['ratio1']:.2f} | per frame over {n} frames: "
                  f"bare {r['bare_pf']:.2f} s, harness {r['harness_pf']:.2f} s, ratio "
                  f"{r['ratio_pf']:.2f} | {core}CPU per frame: bare {r['bare_cpu_pf']:.2f} s, harness "
                  f"{r['harness_cpu_pf']:.2f} s (simulator thread "
                  f"{r.get('sim_thread_cpu_pf', float('nan')):.2f}, scorer "
                  f"{r.get('scorer_cpu_pf', float('nan')):.2f}), C++-driven core "
                  f"{r.get('core_cpu_pf', float('nan')):.2f} s | load {r['load'][0]:.1f}-"
                  f"{r['load'][1]:.1f} | {r['bare_clocks_per_s'] / 1e6:.2f} M clocks/s bare, "
                  f"{r['harness_clocks_per_s'] / 1e6:.2f} M clocks/s harness", flush=True)
            target = TARGETS[sim]
            print(f"{sim:9s} target (issue 2): per-frame harness/bare <= {target}: "
                  f"{'met' if r['ratio_pf'] <= target else 'NOT met'} ({r['ratio_pf']:.2f})",
                  flush=True)
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1, sort_keys=True))
    render = None
    if a.render_frames > 0:
        render = bench_render(a.render_frames)
        ok = "met" if render["same_median_s"] <= RENDER_TARGET_S else "NOT met"
        print(f"renderer  {W}x{H} same scene: median {render['same_median_s']:.3f} s (min "
              f"{render['same_min_s']:.3f}, CPU {render['same_cpu_median_s']:.3f}); moving "
              f"{render['moving_median_s']:.3f} s; target {RENDER_TARGET_S} s: {ok} (load "
              f"{render['load'][0]:.1f})", flush=True)
    if a.write:
        store = ROOT / "docs" / "bench.json"
        old = json.loads(store.read_text()) if store.exists() else {}
        for r in rows:
            r["date"] = time.strftime("%Y-%m-%d")
            r["repeat"] = a.repeat
            r["inputs"] = docstamp.digest(docstamp.doc("docs/bench.md"))
            old[row_key(r)] = r
        if render is not None:
            old[RENDER_KEY] = render
        store.write_text(json.dumps(old, indent=2, sort_keys=True))
        write_doc(_rows(old), a.algo, old.get(RENDER_KEY))
        print(f"wrote {store} and {ROOT / 'docs' / 'bench.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
