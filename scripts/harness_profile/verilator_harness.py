"""The cocotb harness of cam_rx + demosaic on Verilator: CPU seconds per full frame of the
simulator thread (UBIBOT_MAIN_STATS), of the whole process (Python's scoring thread included)
and wall, from runs of 1 and N frames.

    python scripts/harness_profile/verilator_harness.py N [TAG]
"""
import os, subprocess, sys, time, resource, json
from pathlib import Path
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
import numpy as np
from models.stream import CameraTiming
from models.render import render_default_scene
from models.demosaic import Demosaic
from tb.kit import prepare
from tb.demosaic.bench import TOP
SRC = Path(__file__).parent
HERE = ROOT / "build" / "harness_profile"
HERE.mkdir(parents=True, exist_ok=True)
W, H = 1280, 1024; sim = "verilator"; NF = int(sys.argv[1]); tag = sys.argv[2] if len(sys.argv) > 2 else ""
T = CameraTiming(fv_pre=8, hblank=32, fv_post=8)
raw = render_default_scene(W, H, seed=3).bayer("GRBG")
res = {}
for n in (1, NF):
    case = prepare(TOP, Demosaic("GRBG", "linear"), np.repeat(raw[None], n, 0), HERE / f"casev{n}", timing=T, max_frames=NF, mon_in=False)
    best = (1e9, 0, 0)
    for i in range(2):
        os.environ["UBIBOT_MAIN_STATS"] = str(HERE / f"stats{n}.json")
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN); t = time.perf_counter()
        rdir = case.run(sim, f"prof{n}-{i}")
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
        st = json.loads((HERE / f"stats{n}.json").read_text())
        best = min(best, (st["thread_cpu_s"], cpu, time.perf_counter() - t))
    res[n] = best
    print(n, best, flush=True)
pf = [(res[NF][k] - res[1][k]) / (NF - 1) for k in range(3)]
print(f"{tag} harness demosaic verilator per frame: sim thread cpu {pf[0]:.3f}, process cpu {pf[1]:.3f}, wall {pf[2]:.3f}")
