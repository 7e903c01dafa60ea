#!/usr/bin/env python3
"""Closed-loop speed (`make bench`): frames per second of the demo's loop with the RTL in the
loop and with the golden models in the loop, and where the time goes (simulation or the
models, rendering, the room and its IR receivers, scoring).

    python scripts/bench_loop.py --write          writes docs/bench_loop.md and .json
    python scripts/bench_loop.py --frames 60      fewer frames, prints only

What is timed (the demo scenario, models/loop.py DEMO_SCENARIO, its first ``--frames``
frames; the build of the RTL excluded, reported apart):

* model in the loop: ``ClosedLoop.run(model_engine)`` in this process; the loop's own
  counters split it into rendering (``next_frame``: the room rendered, mosaiced), the chip's
  models (``ChipModel.frame``) and the room (``apply``: IR edges to the receivers, decoding,
  the robots stepped);
* RTL in the loop: ``tb.chip.run_loop`` (the cocotb bench: the simulator plays each frame,
  Python renders the next one after the IR commands are applied); the split comes from the
  bench's own counters where it gives them (simulation, rendering, scoring the RTL against
  the chained models), else only the total.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import loop as L  # noqa: E402

DOC = ROOT / "docs" / "bench_loop.md"
JSON = ROOT / "docs" / "bench_loop.json"


def bench_model(frames: int) -> dict:
    lp = L.ClosedLoop(L.DEMO_SCENARIO, frames=frames)
    eng = L.model_engine(lp)
    t0 = time.perf_counter()
    lp.run(eng)
    wall = time.perf_counter() - t0
    t = lp.t_wall
    return {"frames": frames, "wall_s": wall, "fps": frames / wall,
            "split_s": {"rendering (room -> Bayer frame)": t["render"],
                        "chip models (ChipModel.frame)": t["engine"],
                        "room (IR receivers, robots)": t["apply"]}}


def bench_rtl(frames: int, sim: str) -> dict:
    with tempfile.TemporaryDirectory() as td:
        t0 = time.perf_counter()
        L.run_rtl(L.ClosedLoop(L.DEMO_SCENARIO, frames=1), sim, Path(td) / "a")   # the build
        t1 = time.perf_counter()
        lp, _ = L.run_rtl(L.ClosedLoop(L.DEMO_SCENARIO, frames=frames), sim, Path(td) / "b",
                          run_name="bench")
        t2 = time.perf_counter()
        res = sorted(Path(L.__file__).resolve().parents[1].glob(
            f"build/{sim}/chip-*/run-bench/result.json"), key=lambda p: p.stat().st_mtime)
    t = lp.t_wall
    split = {"rendering (room -> Bayer frame)": t["render"],
             "room (IR receivers, robots)": t["apply"]}
    if res:
        r = json.loads(res[-1].read_text())
        m, sc = r.get("model_s", 0.0), r.get("score_s", 0.0)
        split.update({"simulation (the HDL, register writes)": t["engine"] - m - sc,
                      "chip models (the expected outputs)": m,
                      "scoring (captures read, RTL == model)": sc})
    else:
        split["simulation and scoring (bench)"] = t["engine"]
    return {"frames": frames, "build_and_1_frame_s": t1 - t0, "wall_s": t2 - t1,
            "fps": frames / (t2 - t1), "split_s": split, "sim": sim}


def doc(r: dict) -> str:
    sc = L.check_scenario(L.DEMO_SCENARIO)
    tm = L.loop_timing(sc["camera"]["width_px"], sc["camera"]["height_px"], sc["fps"])
    lines = ["# Closed-loop speed: RTL in the loop and models in the loop", "",
             f"Made by `make bench` (`python scripts/bench_loop.py --write`), machine: "
             f"{platform.platform()}, {os.cpu_count()} CPUs (shared with other sessions), "
             f"Python {platform.python_version()}. The demo scenario (models/loop.py "
             f"DEMO_SCENARIO): {tm.width}x{tm.height} pixels, {tm.frame_clocks} clocks a "
             f"frame, {tm.fps:g} frames/s simulated; its first {r['model']['frames']} frames. "
             "Raw figures: docs/bench_loop.json.", "",
             "| engine | frames | wall s | loop frames/s | simulated s per wall s |",
             "|---|---|---|---|---|"]
    for k in ("rtl", "model"):
        if k not in r:
            continue
        x = r[k]
        name = f"RTL ({x['sim']})" if k == "rtl" else "golden models"
        lines.append(f"| {name} | {x['frames']} | {x['wall_s']:.1f} | {x['fps']:.1f} | "
                     f"{x['fps'] / tm.fps:.2f} |")
    lines += ["", "Where the time goes (share of the wall time):", "",
              "| engine | part | s | share |", "|---|---|---|---|"]
    for k in ("rtl", "model"):
        if k not in r or not r[k]["split_s"]:
            continue
        x = r[k]
        rest = x["wall_s"] - sum(x["split_s"].values())
        for part, s in list(x["split_s"].items()) + [("the rest (start-up, hand-over)", rest)]:
            lines.append(f"| {k} | {part} | {s:.2f} | {100 * s / x['wall_s']:.0f} % |")
    if "rtl" in r:
        lines += ["", f"A first RTL run of one frame before the timed one took "
                      f"{r['rtl']['build_and_1_frame_s']:.1f} s: the simulator's start-up, and "
                      "the chip's Verilator build when it is not in build/ yet (a fresh build "
                      "takes about a minute on this machine); not in the figures above. The "
                      "RTL run scores every frame against the chip's models as it goes (the "
                      "bench's 'chip models' and 'scoring' rows)."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--sim", default="verilator", choices=("verilator", "icarus"))
    ap.add_argument("--no-rtl", action="store_true")
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--from-json", action="store_true",
                    help="remake the doc from docs/bench_loop.json (no runs)")
    a = ap.parse_args(argv)
    if a.from_json:
        r = json.loads(JSON.read_text())
    else:
        r = {"model": bench_model(a.frames)}
        if not a.no_rtl:
            r["rtl"] = bench_rtl(a.frames, a.sim)
    text = doc(r)
    print(text)
    if a.write:
        from tb.docstamp import stamped
        JSON.write_text(json.dumps(r, indent=2) + "\n")
        DOC.write_text(stamped("docs/bench_loop.md", text))
        print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
