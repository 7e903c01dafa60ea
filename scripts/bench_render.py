#!/usr/bin/env python3
"""Benchmark: the scene renderer's time per frame (models/render.py), default scene.

For each size (default 320x256, 640x512 and 1280x1024) it measures, as wall seconds of
``render_default_scene(...)`` plus ``.bayer("GRBG")``:

* first   -- the first frame of a scene with the per-scene cache empty: the floor albedo of
             every sub-sample pass, the bare-floor image and its signal and noise level in DN
             are computed, then the frame;
* same    -- the median of --frames further renders of the same scene (issue 15's figure);
           (also its CPU seconds, all its threads: a figure the other jobs of a shared
           machine disturb less than the wall time);
* moving  -- the median of --frames renders of the same floor and camera with the three robots
             moved (3 cm a frame) and a new noise seed each frame: a closed-loop sequence
             (also its CPU seconds).

It also prints the machine's load average (the machine is shared: compare figures taken at a
low load) and the per-scene cache's size. Results go to a small JSON file: build/bench_render.json
by default, docs/bench_render.json with --write.

    python scripts/bench_render.py [--sizes 320x256,640x512,1280x1024] [--frames 7] [--write]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from models import render as rd  # noqa: E402
from ubibot.machine import describe  # noqa: E402

TARGET_S = 0.2          # issue 15: 1280x1024 per frame, median of several, same scene


def _time(scene, cpu: list | None = None) -> float:
    c0 = time.process_time()
    t0 = time.perf_counter()
    rd.render(scene).bayer("GRBG")
    if cpu is not None:
        cpu.append(time.process_time() - c0)
    return time.perf_counter() - t0


def bench_size(w: int, h: int, frames: int) -> dict:
    rd.clear_cache()
    scene = rd.default_scene(w, h, seed=0)
    first = _time(scene)
    cpu: list[float] = []
    same = [_time(scene, cpu) for _ in range(frames)]
    moving = []
    mcpu: list[float] = []
    for k in range(1, frames + 1):
        robots = [rd.Robot(3.0 * k, 24.0 + 3.0 * k), rd.Robot(-2.0 * k, 3.0 * k),
                  rd.Robot(1.0 * k, -24.0 + 3.0 * k)]
        moving.append(_time(rd.default_scene(w, h, seed=k, robots=robots), mcpu))
    return {"width": w, "height": h, "first_s": round(first, 4),
            "same_median_s": round(statistics.median(same), 4),
            "same_cpu_median_s": round(statistics.median(cpu), 4),
            "moving_median_s": round(statistics.median(moving), 4),
            "moving_cpu_median_s": round(statistics.median(mcpu), 4),
            "same_s": [round(t, 4) for t in same], "moving_s": [round(t, 4) for t in moving],
            "cache_mb": round(rd.cache_bytes() / 2 ** 20, 1)}


def _sizes(text: str) -> list[tuple[int, int]]:
    out = []
    for item in text.split(","):
        try:
            w, h = (int(v) for v in item.lower().split("x"))
        except ValueError:
            raise ValueError(f"bad size {item!r}; expected WxH, e.g. 640x512") from None
        if w < 4 or h < 4 or w % 2 or h % 2:
            raise ValueError(f"bad size {item!r}; sizes must be even and >= 4")
        out.append((w, h))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="320x256,640x512,1280x1024")
    p.add_argument("--frames", type=int, default=7, help="renders per median (default 7)")
    p.add_argument("--out", type=Path, default=ROOT / "build" / "bench_render.json")
    p.add_argument("--write", action="store_true", help="write docs/bench_render.json instead")
    args = p.parse_args(argv)
    try:
        sizes = _sizes(args.sizes)
    except ValueError as e:
        print(f"bench_render: {e}", file=sys.stderr)
        return 2
    if args.frames < 1:
        print("bench_render: --frames must be >= 1", file=sys.stderr)
        return 2
    out = ROOT / "docs" / "bench_render.json" if args.write else args.out
    if not out.parent.is_dir() and out.parent != ROOT / "build":
        print(f"bench_render: {out.parent}: no such folder", file=sys.stderr)
        return 2
    load0 = os.getloadavg()[0]
    rows = []
    print(f"machine: {describe()}; load average {load0:.2f}")
    print(f"{'size':>10} {'first s':>8} {'same s':>8} {'(cpu s)':>8} {'moving s':>9} "
          f"{'(cpu s)':>8} {'cache MB':>9}")
    for w, h in sizes:
        r = bench_size(w, h, args.frames)
        rows.append(r)
        print(f"{w:>5}x{h:<4} {r['first_s']:8.3f} {r['same_median_s']:8.3f} "
              f"{r['same_cpu_median_s']:8.3f} "
              f"{r['moving_median_s']:9.3f} {r['moving_cpu_median_s']:8.3f} "
              f"{r['cache_mb']:9.1f}")
    full = [r for r in rows if (r["width"], r["height"]) == (1280, 1024)]
    if full:
        ok = full[0]["same_median_s"] <= TARGET_S
        print(f"1280x1024 per frame {full[0]['same_median_s']:.3f} s: "
              f"{'meets' if ok else 'misses'} the issue-15 target of {TARGET_S} s")
    result = {"what": "render_default_scene + bayer, wall seconds per frame (*_cpu_*: CPU "
                      "seconds of the process, all its threads)",
              "machine": describe(),
              "shared": "the machine is shared with other sessions: see load_average (1-minute "
                        "load at the start and at the end)", "load_average": [round(v, 2) for v in
                                                      (load0, os.getloadavg()[0])],
              "date": time.strftime("%Y-%m-%d %H:%M"), "frames": args.frames,
              "target_1280x1024_s": TARGET_S, "sizes": rows}
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(result, indent=1) + "\n")
    tmp.replace(out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
