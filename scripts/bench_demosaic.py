#!/usr/bin/env python3
"""Benchmark: one full 1280x1024 demosaic frame under the cocotb harness vs a bare HDL bench.

For each simulator it measures, on the same RTL, the same bench top (tb/demosaic/tb_demosaic.v)
and the same input file:

* bare     -- the bench top alone (+bare: it loads the frame file with $readmemh, plays it,
              records every output with $fwrite and finishes); no Python, no VPI. The bound.
* harness  -- the cocotb bench (tb/demosaic/test_demosaic.py): Python writes the frame file,
              pulses start, sleeps until done, reads the capture with numpy and scores it
              against the golden model clock for clock.

Figures: wall seconds of the whole simulator process (including start-up), the ratio
harness / bare, and simulated clocks per wall second. Each run is repeated (--repeat, default 2)
and the fastest kept. Build time is excluded (builds are made first). Results are printed and
written to docs/bench.md (with --write).

    python scripts/bench_demosaic.py [--sim icarus,verilator] [--algo linear] [--write]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from models.demosaic import ALGOS  # noqa: E402
from models.render import render_default_scene  # noqa: E402
from models.stream import HEADER_WORDS, CameraTiming, write_source_file  # noqa: E402
from tb import runner  # noqa: E402

W, H = 1280, 1024
TIMING = CameraTiming(fv_pre=8, hblank=32, fv_post=8)
SOURCES = runner.hdl("clk_gen", "frame_source", "stream_monitor") + \
    runner.rtl("cam_rx", "demosaic") + [runner.TB / "demosaic" / "tb_demosaic.v"]


def params(algo: str) -> dict:
    return {"WIDTH": W, "HEIGHT": H, "PATTERN": 1, "ALGO": ALGOS.index(algo),
            "MAX_WORDS": HEADER_WORDS + W * H}


def build_bare(sim: str, algo: str, bdir: Path) -> list[str]:
    """Build the bench top without cocotb; returns the command that runs it."""
    bdir.mkdir(parents=True, exist_ok=True)
    p = params(algo)
    if sim == "icarus":
        out = bdir / "bare.vvp"
        cmd = ["iverilog", "-g2012", "-o", str(out), "-s", "tb_demosaic"] + \
            [f"-Ptb_demosaic.{k}={v}" for k, v in p.items()] + [str(s) for s in SOURCES]
        subprocess.run(cmd, check=True, cwd=bdir)
        return ["vvp", "-n", str(out)]
    env = {**os.environ, **runner.verilator_env()}
    cmd = ["verilator", "--binary", "--timing", "-Wno-fatal", "-Wno-lint", "-Wno-style",
           "--top-module", "tb_demosaic", "-Mdir", str(bdir / "obj"), "-o", "Vbare",
           "-CFLAGS", "-std=c++20", "-CFLAGS", "-O1", "--x-assign", "fast",
           "--x-initial", "fast", "--timescale", "1ns/1ps", "-j", "2"] + \
        [f"-G{k}={v}" for k, v in p.items()] + [str(s) for s in SOURCES]
    subprocess.run(cmd, check=True, cwd=bdir, env=env, stdout=subprocess.DEVNULL)
    return [str(bdir / "obj" / "Vbare")]


def timed(cmd: list[str], cwd: Path, env: dict | None = None) -> float:
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if r.returncode != 0 or "TIMEOUT" in r.stdout:
        raise RuntimeError(f"{' '.join(cmd[:2])} failed:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return dt


def bench(sim: str, algo: str, repeat: int) -> dict:
    work = runner.BUILD / "bench" / sim / algo
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    raw = render_default_scene(W, H, seed=3).bayer("GRBG")
    frame = work / "frame.hex"
    write_source_file(frame, raw, TIMING)
    np.save(work / "frames.npy", raw[None])
    period = TIMING.frame_period(W, H)

    run_cmd = build_bare(sim, algo, work / "bare")
    bare_args = ["+bare", f"+frame={frame}", f"+mon_out={work / 'bare_out.txt'}",
                 f"+expect_n={W * H}", f"+deadline={2 * period + 100000}"]
    env = {**os.environ, **(runner.verilator_env() if sim == "verilator" else {})}
    bare = min(timed(run_cmd + bare_args, work, env) for _ in range(repeat))

    # harness: build once through the runner, then time the test runs
    case = {"frames": str(work / "frames.npy"), "pattern": "GRBG", "algo": algo,
            "mode": "source", "timing": TIMING.__dict__}
    cpath = work / "case.json"
    cpath.write_text(json.dumps(case))
    name = f"bench-demosaic-{algo}"
    kw = dict(parameters=params(algo), plusargs=["+mon_out=mon_out.txt"],
              extra_env={"UBIBOT_CASE": str(cpath)})
    runner.build(sim, "tb_demosaic", SOURCES, name, params(algo))
    times, inner = [], []
    for i in range(repeat):
        t = time.perf_counter()
        rdir = runner.run(sim, "tb_demosaic", SOURCES, "tb.demosaic.test_demosaic", name,
                          run_name=f"bench{i}", **kw)
        times.append(time.perf_counter() - t)
        inner.append(json.loads((rdir / "result.json").read_text())["wall_s"])
    harness = min(times)
    clocks = period + 2 * W + 8
    return {"sim": sim, "algo": algo, "bare_s": bare, "harness_s": harness,
            "harness_frame_s": min(inner), "ratio": harness / bare,
            "frame_ratio": min(inner) / bare, "clocks": clocks,
            "bare_clocks_per_s": clocks / bare, "harness_clocks_per_s": clocks / harness}


def machine() -> str:
    return f"{platform.node() and 'this machine'}: {os.cpu_count()} cores, " \
           f"{platform.processor() or platform.machine()}, Python {platform.python_version()}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", default=",".join(runner.selected_simulators()))
    ap.add_argument("--algo", default="linear", choices=ALGOS)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--write", action="store_true", help="write docs/bench.md")
    a = ap.parse_args()
    rows = []
    for sim in [s for s in a.sim.split(",") if s]:
        runner.check_simulator(sim)
        r = bench(sim, a.algo, a.repeat)
        rows.append(r)
        print(f"{sim:9s} {a.algo}: bare {r['bare_s']:.2f} s, harness {r['harness_s']:.2f} s "
              f"(frame part {r['harness_frame_s']:.2f} s), ratio {r['ratio']:.2f} "
              f"(frame part {r['frame_ratio']:.2f}); {r['clocks']} clocks, "
              f"{r['bare_clocks_per_s'] / 1e6:.2f} M clocks/s bare, "
              f"{r['harness_clocks_per_s'] / 1e6:.2f} M clocks/s harness", flush=True)
    if a.write:
        lines = ["# Simulation speed: cocotb harness vs bare HDL bench", "",
                 f"Measured by `make bench` (`python scripts/bench_demosaic.py --write`) on "
                 f"{time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, "
                 f"{platform.machine()}, Python {platform.python_version()}. One full 1280x1024 "
                 f"GRBG frame (rendered default scene), `{a.algo}` demosaic, camera blanking "
                 f"{TIMING.hblank} clocks per line; best of {a.repeat} runs; builds excluded.",
                 "",
                 "| simulator | bare s | harness s | ratio | harness frame part s | "
                 "bare M clocks/s | harness M clocks/s |",
                 "|---|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r['sim']} | {r['bare_s']:.2f} | {r['harness_s']:.2f} | "
                         f"{r['ratio']:.2f} | {r['harness_frame_s']:.2f} | "
                         f"{r['bare_clocks_per_s'] / 1e6:.2f} | "
                         f"{r['harness_clocks_per_s'] / 1e6:.2f} |")
        lines += ["", "*bare*: the bench top alone (`+bare`), no Python. *harness*: the whole "
                  "cocotb run (simulator start, Python start-up, frame file written by numpy, "
                  "the frame played, capture read and scored against the golden model, values "
                  "and clocks). *frame part*: the time Python measured from writing the frame "
                  "file to having the capture in numpy. Targets (issue 2): ratio <= 1.3 on "
                  "Verilator, <= 1.5 on Icarus.", ""]
        out = ROOT / "docs" / "bench.md"
        out.write_text("\n".join(lines))
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
