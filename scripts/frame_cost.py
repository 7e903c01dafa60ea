"""CPU cost of one full 1280x1024 frame of a chain bench: the figures docs/testing.md gives for
the default run's one Icarus full frame.

    python scripts/frame_cost.py --bench chip --sim icarus [--no-taps]
    python scripts/frame_cost.py --bench track --sim icarus [--no-taps]

``chip``: tests/test_chip.py::test_rtl_chip_full_frame's frame and timing (tb/chip: camera ->
cam_rx -> demosaic -> colour_disc -> noise_filter -> tracker -> 2 x PPIR -> formation -> 3 x
rc5_tx and the overlay branch); ``track``: tests/test_tracker.py::
test_chain_full_frame_1280x1024's (tb/track, no overlay). ``--no-taps``: the same frame with
the stage taps not recorded, only the input, the output and the records scored
(``taps=False`` of tb.kit.prepare and tb.chip.bench.run_chip). Prints one JSON line: CPU
seconds (user + system of this process and its children: the simulator, its Python, the
build if it was not built yet), wall seconds, whether the build was already there.
Run it nice'd; on a shared machine the CPU seconds are the figure to compare.

    python scripts/frame_cost.py --watch [--every 60]

samples every running Icarus full-frame simulation of this tree (vvp of a build
``*-1280x1024-*``): its CPU seconds (ps) and the size of its input monitor's file
(mon_in.bin, 12 bytes a pixel), one line each, and fits CPU = c0 + bytes / rate over the
samples past the first 2 MB: the CPU seconds at the frame's last input pixel, for a run
that cannot be waited for (the fit leaves out the scoring after the frame). Ctrl-C stops it.
"""
from __future__ import annotations

import argparse
import json
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

W, H = 1280, 1024


def cpu() -> float:
    s = resource.getrusage(resource.RUSAGE_SELF)
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime


def run_chip_frame(sim: str, taps: bool, work: Path) -> dict:
    from models import rc5
    from models.chip import ChipTiming
    from models.stream import CameraTiming
    from tb.chip.bench import run_chip
    from tests.test_tracker import dock_centres, scene
    frames = scene(W, H, dock_centres(W, H), seed=10).bayer("GRBG")[None]
    t = ChipTiming(CameraTiming(fv_pre=8, hblank=32, fv_post=8, vblank=0), rc5.Timing())
    r = run_chip(sim, frames, work, timing=t, taps=taps,
                 writes=[{"ir_cmd0": 0x10 | rc5.command_index("start")}])
    locked = [x["locked"] for x in r["outs"][0].records["tracker"]["robots"]]
    return {"locked": locked, "err": r["err"]}


def run_track_frame(sim: str, taps: bool, work: Path) -> dict:
    from tb.tracker.bench import TRACK, run_tracking
    from tests.test_tracker import FULL_TIMING, chain, dock_centres, scene
    rd = scene(W, H, dock_centres(W, H))
    r = run_tracking(sim, TRACK, chain(W, H), rd.bayer("GRBG")[None], work, mon_in=True,
                     max_frames=1, timing=FULL_TIMING, taps=taps)
    locked = [r["records"][f"tracker-r{i}"]["rows"][0]["locked"] for i in range(3)]
    return {"locked": locked, "err": r["err"], "taps": r["group0"].get("taps")}


def watch(every: float) -> None:
    import subprocess

    import numpy as np
    samples: dict[str, list] = {}
    total = W * H * 12
    try:
        while True:
            out = subprocess.run(["ps", "-eo", "pid=,times=,args="], capture_output=True,
                                 text=True).stdout
            for line in out.splitlines():
                pid, secs, args = line.split(None, 2)
                if "vvp" not in args or f"{ROOT}/build/icarus/" not in args or \
                        f"-{W}x{H}-" not in args:
                    continue
                try:
                    cwd = Path(f"/proc/{pid}/cwd").resolve()
                    size = (cwd / "mon_in.bin").stat().st_size
                except OSError:
                    continue
                key = f"{cwd.parent.name}/{cwd.name}"
                samples.setdefault(key, []).append((int(secs), size))
                a = np.array([x for x in samples[key] if x[1] > 2e6], float)
                fit = ""
                if len(a) >= 3 and np.ptp(a[:, 1]) > 0:
                    c0, inv = np.linalg.lstsq(np.vstack([np.ones(len(a)), a[:, 1]]).T,
                                              a[:, 0], rcond=None)[0]
                    fit = (f" rate {1 / inv / 12:.0f} px/CPU-s, CPU at the last pixel "
                           f"{c0 + total * inv:.0f} s")
                print(f"{time.strftime('%H:%M:%S')} {key}: CPU {secs} s, "
                      f"{size / total:.0%} of the frame in{fit}", flush=True)
            time.sleep(every)
    except KeyboardInterrupt:
        pass


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--watch", action="store_true")
    ap.add_argument("--every", type=float, default=60.0)
    ap.add_argument("--bench", choices=("chip", "track"))
    ap.add_argument("--sim", choices=("icarus", "verilator"), default="icarus")
    ap.add_argument("--no-taps", action="store_true")
    a = ap.parse_args(argv)
    if a.watch:
        watch(a.every)
        return 0
    if a.bench is None:
        ap.error("--bench is required (or --watch)")
    from tb.chip.bench import TOP as CHIP
    from tb.runner import BUILD
    built = any((BUILD / a.sim).glob(f"{a.bench}-{W}x{H}-*")) if a.bench == "track" else \
        any((BUILD / a.sim).glob(f"{CHIP.name}-{W}x{H}-*-rc5-2139-*"))
    c0, t0 = cpu(), time.perf_counter()
    with tempfile.TemporaryDirectory() as td:
        fn = run_chip_frame if a.bench == "chip" else run_track_frame
        res = fn(a.sim, not a.no_taps, Path(td))
    print(json.dumps({"bench": a.bench, "sim": a.sim, "taps": not a.no_taps,
                      "cpu_s": round(cpu() - c0, 1), "wall_s": round(time.perf_counter() - t0, 1),
                      "build_existed": built, **res}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
