"""Icarus CPU per clock of the two longest benches at 1280x1024, without Python (+bare).

    python scripts/icarus_clock_cost.py [--bench track|chip ...] [--clocks N]
                                        [--monitors bare|all] [--record file|vpi]
                                        [--compare RUN_DIR] [--valgrind]

Builds the bench top (tb/tracker's track chain, tb/chip's chip) for 1280x1024 with iverilog
(the parameters the full-frame tests build with) into build/icarus_cost/, writes the full-frame
test's scene as a source file, runs ``vvp -n ... +bare`` for the first N clocks of the frame
(default 60,000) and prints the user CPU seconds, per clock and scaled to one frame period
(the test's camera timing). ``--monitors bare``: the output monitor only (the harness's
no-Python bound); ``all``: every file the full-frame test records (input, taps, output,
records). ``--record file``: the monitors' $fwrite "%u" path; ``vpi`` (default): the VPI
record path the runner builds with (tb/icarus_vpi.py, -DUBIBOT_ICARUS_VPI). With
``--compare DIR`` the record files are compared byte for byte with another run's folder.
Figures are user CPU of vvp alone (the frame start's $fread of the source file included);
on a shared machine they vary by tens of per cent with the load (compare variants
interleaved, several times). ``--valgrind`` counts instructions instead (valgrind's
cachegrind, about 20 times slower than a native run): vvp runs to clock N and to 2N and the difference over N clocks (the frame's steady state: take N >= 3000, past the first
two lines) is the instructions per clock, the same on a loaded machine as on an idle one.
"""
from __future__ import annotations

import argparse
import filecmp
import re
import shutil
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

W, H = 1280, 1024
OUT = ROOT / "build" / "icarus_cost"


def bench(name: str):
    """(top, parameters, build name, plusarg file stems) of a bench at W x H."""
    from models.stream import CameraTiming
    if name == "track":
        from tb.tracker.bench import TRACK, ROBOT_FILES, PPIR_FILES
        from tests.test_tracker import chain, FULL_TIMING
        model = chain(W, H)
        p = TRACK.params(model, W, H, frames=1)
        files = ["mon_out", "mon_in"] + [f"tap_{t}" for t in TRACK.taps] + ROBOT_FILES + \
            PPIR_FILES
        return TRACK, p, TRACK.build_name(model, W, H, frames=1), files, \
            CameraTiming(**FULL_TIMING)
    if name == "chip":
        from models import rc5
        from models.chip import ChipTiming
        from tb.chip.bench import TOP, PLUSARGS, params
        t = ChipTiming(CameraTiming(fv_pre=8, hblank=32, fv_post=8, vblank=0), rc5.Timing())
        p, bname = params(W, H, t)
        files = [a[1:].split("=")[0] for a in PLUSARGS]
        return TOP, p, bname, files, t.camera
    raise SystemExit(f"error: --bench must be track or chip, got {name!r}")


def frame_file(timing) -> Path:
    from models.stream import write_source_file
    from tests.test_tracker import dock_centres, scene
    f = OUT / "frame.bin"
    if not f.exists():
        OUT.mkdir(parents=True, exist_ok=True)
        raw = scene(W, H, dock_centres(W, H), seed=10).bayer("GRBG")
        write_source_file(f, raw[None], timing)
    return f


def build(name: str, record: str) -> tuple[Path, list[str], object]:
    top, p, bname, files, timing = bench(name)
    bdir = OUT / f"{name}-{record}"
    bdir.mkdir(parents=True, exist_ok=True)
    vvp = bdir / "bare.vvp"
    defs = ["-DUBIBOT_ICARUS_VPI"] if record == "vpi" else []
    cmd = ["iverilog", "-g2012", "-o", str(vvp), "-s", top.toplevel] + defs + \
        [f"-P{top.toplevel}.{k}={v}" for k, v in p.items()] + [str(s) for s in top.sources()]
    subprocess.run(cmd, check=True, cwd=bdir)
    return vvp, files, timing


def run(name: str, clocks: int, monitors: str, record: str,
        valgrind: bool = False) -> tuple[float, float, Path]:
    """(user CPU s, wall s, run folder); with ``valgrind`` the first is the instructions."""
    vvp, files, timing = build(name, record)
    src = frame_file(timing)
    rdir = vvp.parent / f"run-{monitors}-{clocks}"
    rdir.mkdir(exist_ok=True)
    for old in rdir.glob("*.bin"):
        old.unlink()
    chosen = files if monitors == "all" else ["mon_out"]
    plus = ["+bare", f"+frame={src}", f"+expect_n={W * H}", f"+deadline={clocks}"] + \
        [f"+{f}={f}.bin" for f in chosen]
    pre = []
    if record == "vpi":
        from tb.icarus_vpi import vpi_module
        pre = ["-m", str(vpi_module())]
    tool = ["valgrind", "--tool=cachegrind", "--cache-sim=no",
            "--cachegrind-out-file=/dev/null"] if valgrind else []
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(tool + ["vvp", "-n"] + pre + [str(vvp)] + plus, cwd=rdir,
                       capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0 or "video_harness:" not in p.stdout:
        raise SystemExit(f"vvp failed:\n{p.stdout[-2000:]}{p.stderr[-2000:]}")
    if valgrind:
        m = re.search(r"I\s+refs:\s+([\d,]+)", p.stderr)
        if not m:
            raise SystemExit(f"no instruction count in valgrind's output:\n{p.stderr[-2000:]}")
        return float(m.group(1).replace(",", "")), wall, rdir
    return r1.ru_utime - r0.ru_utime, wall, rdir


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", action="append", choices=("track", "chip"))
    ap.add_argument("--clocks", type=int, default=60000)
    ap.add_argument("--monitors", choices=("bare", "all"), default="all")
    ap.add_argument("--record", choices=("file", "vpi"), default="vpi")
    ap.add_argument("--compare", type=Path, help="a run folder of another --record to compare")
    ap.add_argument("--valgrind", action="store_true",
                    help="instructions per clock (cachegrind), runs to --clocks and twice that")
    a = ap.parse_args(argv)
    if a.clocks < 100:
        print("error: --clocks must be at least 100", file=sys.stderr)
        return 2
    for tool in ["iverilog", "vvp"] + (["valgrind"] if a.valgrind else []):
        if shutil.which(tool) is None:
            print(f"error: {tool} is not on PATH (apt-get install "
                  f"{'valgrind' if tool == 'valgrind' else 'iverilog'})", file=sys.stderr)
            return 3
    if a.valgrind:
        for name in a.bench or ["track", "chip"]:
            i1 = run(name, a.clocks, a.monitors, a.record, valgrind=True)[0]
            i2 = run(name, 2 * a.clocks, a.monitors, a.record, valgrind=True)[0]
            per = (i2 - i1) / a.clocks
            print(f"{name:5s} {a.record:4s} monitors {a.monitors}: clocks {a.clocks}..."
                  f"{2 * a.clocks}: {per:,.0f} instructions a clock (cachegrind)", flush=True)
        return 0
    for name in a.bench or ["track", "chip"]:
        user, wall, rdir = run(name, a.clocks, a.monitors, a.record)
        period = bench(name)[4].frame_period(W, H)
        print(f"{name:5s} {a.record:4s} monitors {a.monitors}: {a.clocks} clocks user "
              f"{user:.2f} s (wall {wall:.2f} s): {1e6 * user / a.clocks:.0f} us a clock, "
              f"x {period} clocks = {user * period / a.clocks:.0f} s a frame  [{rdir}]",
              flush=True)
        if a.compare:
            other = a.compare if a.compare.name.startswith("run-") else None
            other = other or a.compare
            bins = sorted(p.name for p in rdir.glob("*.bin"))
            diff = [b for b in bins if not (other / b).exists()
                    or not filecmp.cmp(rdir / b, other / b, shallow=False)]
            print(f"  compared with {other}: {len(bins) - len(diff)} of {len(bins)} files "
                  f"identical" + (f"; differ: {', '.join(diff)}" if diff else ""))
            if diff:
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
