"""Where a Verilator bare bench spends its time: the bench tops built for the project main
loop's DPI-C clock and monitors (UBIBOT_VERILATOR_MAIN), driven by bare_main.cpp (the loop
without cocotb); CPU seconds for 1 and N frames and the per-frame difference.

    python scripts/harness_profile/verilator_pieces.py W H N TOP[:MONITORS] ...
"""
import os, subprocess, sys, time
from pathlib import Path
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
import numpy as np
from models.stream import CameraTiming, write_source_file
from models.render import render_default_scene
from tb import runner
SRC = Path(__file__).parent
HERE = ROOT / "build" / "harness_profile"
HERE.mkdir(parents=True, exist_ok=True)
W, H, NF = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
which = sys.argv[4:]
T = CameraTiming(fv_pre=8, hblank=32, fv_post=8)
raw = render_default_scene(W, H, seed=3).bayer("GRBG")
frames = {}
for n in (1, NF):
    frames[n] = HERE / f"vframe{W}x{H}x{n}.bin"
    write_source_file(frames[n], np.repeat(raw[None], n, 0), T)
period = T.frame_period(W, H)
H_ = [str(p) for p in runner.hdl("clk_gen", "frame_source", "stream_monitor", "video_harness")]
R = lambda *n: [str(p) for p in runner.rtl(*n)]
from models.colour_disc import ColourDisc
cd = ColourDisc(mode="adaptive").hdl_params()
tops = {
 "null": ("tb_null", H_ + R("cam_rx") + [str(SRC / "tb_null.v")], {}),
 "win": ("tb_win", H_ + R("cam_rx", "stream_window") + [str(SRC / "tb_win.v")], {}),
 "demosaic": ("tb_demosaic", H_ + R("cam_rx", "stream_window", "demosaic") + [str(ROOT / "tb/demosaic/tb_demosaic.v")], {"PATTERN": 1, "ALGO": 1}),
 "detect": ("tb_detect", H_ + R("cam_rx", "stream_window", "demosaic", "colour_disc", "noise_filter") + [str(ROOT / "tb/detect/detect_front.v"), str(ROOT / "tb/detect/tb_detect.v")], {"PATTERN": 1, "ALGO": 1, **cd}),
}
env = {**os.environ, **runner.verilator_env()}
for w in which:
    name, mons = w.split(":") if ":" in w else (w, "out")
    name, *ov = name.split("@")
    top, srcs, extra = tops[name]
    extra = {**extra, **dict(o.split("=") for o in ov)}
    bdir = HERE / ("v_" + name + "_".join(ov) + f"_{W}x{H}")
    p = {"WIDTH": W, "HEIGHT": H, "MAX_WORDS": 16 + NF * W * H, "CAM_RX": 1, **extra}
    exe = bdir / "Vtop"
    if not exe.exists():
        cmd = ["verilator", "--cc", "--exe", "--build", "-DUBIBOT_VERILATOR_MAIN", "-Wno-fatal", "-Wno-lint", "-Wno-style",
           "--top-module", top, "--prefix", "Vtop", "-Mdir", str(bdir), "-o", "Vtop",
           "-CFLAGS", "-std=c++20", "-CFLAGS", "-O2", "--x-assign", "fast", "--x-initial", "fast", "--timescale", "1ns/1ps", "-j", "2"] + \
           [f"-G{k}={v}" for k, v in p.items()] + srcs + [str(SRC / "bare_main.cpp")]
        r = subprocess.run(cmd, env=env, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-3000:]
    res = {}
    for n in (1, NF):
        args = ["+bare", f"+frame={frames[n]}", f"+expect_n={n*W*H}", f"+deadline={(n+1)*period+1000}"]
        if "out" in mons: args.append(f"+mon_out={bdir}/out.bin")
        if "in" in mons: args.append(f"+mon_in={bdir}/in.bin")
        if "tap" in mons: args += [f"+tap_demosaic={bdir}/td.bin", f"+tap_colour_disc={bdir}/tc.bin"]
        best = 1e9
        for _ in range(2):
            pr = subprocess.run([str(exe)] + args, capture_output=True, text=True, cwd=bdir)
            assert pr.returncode == 0 and "done" in pr.stdout, pr.stdout + pr.stderr
            best = min(best, float(pr.stderr.split("cpu")[-1]))
        res[n] = best
    print(f"verilator {w:20s} {W}x{H}: cpu 1 frame {res[1]:.3f}, {NF} frames {res[NF]:.3f}, per frame {(res[NF]-res[1])/(NF-1):.3f} s", flush=True)
