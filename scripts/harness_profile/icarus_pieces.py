"""Where an Icarus bare bench spends its time (scripts/harness_profile; figures in the speed
branch report and docs/harness.md): builds bare tops (+bare, no cocotb) with iverilog and
prints the CPU seconds of one frame of WxH for each piece, and that scaled to a full frame.

    python scripts/harness_profile/icarus_pieces.py W H TOP[@PARAM=V...][:MONITORS] ...

TOP: null (harness + cam_rx, output = input; tb_null.v), win (stream_window 3x3 alone,
tb_win.v), demosaic, detect. MONITORS: none, out, in, inout, outtap (default out).
OLD_SRC=path/to/frame_source.v compares another frame source. Scaling by pixels (x W*H of
1280x1024) is a little high: a full frame has 14.8x the clocks of 320x256, 3.9x of 640x512.
"""
import os, subprocess, sys, time, resource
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
W, H = int(sys.argv[1]), int(sys.argv[2])
which = sys.argv[3:]
T = CameraTiming(fv_pre=8, hblank=32, fv_post=8)
raw = render_default_scene(W, H, seed=3).bayer("GRBG")
frame = HERE / f"frame{W}x{H}.bin"
write_source_file(frame, raw[None], T)
from models.stream import Stimulus
sframe = HERE / f"sframe{W}x{H}.bin"
write_source_file(sframe, raw[None], T, stim=Stimulus(stream=True))
period = T.frame_period(W, H)
H_ = [str(p) for p in runner.hdl("clk_gen", "frame_source", "stream_monitor", "video_harness")]
if os.environ.get("OLD_SRC"):
    H_[1] = os.environ["OLD_SRC"]     # another frame_source.v, e.g. main's, to compare
R = lambda *n: [str(p) for p in runner.rtl(*n)]
from models.colour_disc import ColourDisc
cd = ColourDisc(mode="adaptive").hdl_params()
tops = {
 "null": ("tb_null", H_ + R("cam_rx") + [str(SRC / "tb_null.v")], {}),
 "demosaic": ("tb_demosaic", H_ + R("cam_rx", "stream_window", "demosaic") + [str(ROOT / "tb/demosaic/tb_demosaic.v")], {"PATTERN": 1, "ALGO": 1}),
 "win": ("tb_win", H_ + R("cam_rx", "stream_window") + [str(SRC / "tb_win.v")], {}),
 "detect": ("tb_detect", H_ + R("cam_rx", "stream_window", "demosaic", "colour_disc", "noise_filter") + [str(ROOT / "tb/detect/detect_front.v"), str(ROOT / "tb/detect/tb_detect.v")], {"PATTERN": 1, "ALGO": 1, **cd}),
}
def cpu_run(cmd):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=HERE, capture_output=True, text=True)
    dt = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert p.returncode == 0 and "TIMEOUT" not in p.stdout, p.stdout + p.stderr
    return r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime, dt, p.stdout.strip().splitlines()[-1]
for w in which:
    name, mons = w.split(":") if ":" in w else (w, "out")
    name, *ov = name.split("@")
    top, srcs, extra = tops[name]
    extra = {**extra, **dict(o.split("=") for o in ov)}
    out = HERE / (("old_" if os.environ.get("OLD_SRC") else "") + w.replace(":","_").replace("@","_").replace("=","") + f"_{W}x{H}.vvp")
    p = {"WIDTH": W, "HEIGHT": H, "MAX_WORDS": 16 + W * H, "CAM_RX": 1, **extra}
    subprocess.run(["iverilog", "-g2012", "-o", str(out), "-s", top] + [f"-P{top}.{k}={v}" for k, v in p.items()] + srcs, check=True)
    args = ["+bare", f"+frame={sframe if str(p['CAM_RX']) == '0' else frame}", f"+expect_n={W*H}", f"+deadline={2*period+1000}"]
    if "out" in mons: args.append(f"+mon_out={HERE}/{name}_out.bin")
    if "in" in mons: args.append(f"+mon_in={HERE}/{name}_in.bin")
    if "tap" in mons: args += [f"+tap_demosaic={HERE}/{name}_td.bin", f"+tap_colour_disc={HERE}/{name}_tc.bin"]
    cpu, wall, last = cpu_run(["vvp", "-n", str(out)] + args)
    print(f"{'OLD ' if os.environ.get('OLD_SRC') else 'NEW '}{w:20s} {W}x{H} clocks {period}: cpu {cpu:.2f} s wall {wall:.2f} s  -> per full frame (x{1280*1024/(W*H):.1f}) cpu {cpu*1280*1024/(W*H):.1f} s | {last}", flush=True)
