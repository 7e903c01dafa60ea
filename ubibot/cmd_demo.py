"""`ubibot demo` (and `make demo`): the whole chip in the closed loop.

Three simulated Eyebots leave their docking areas, the followers initialise (each drives to
its standby point beside the leader, the right one first), the leader drives straight on, and
the team holds the formation -- every command decided by the chip (its RTL in the cocotb
harness with --engine rtl, the default; its chained golden models with --engine model) from
the camera frames the room renders, sent over the RC-5 infrared link and decoded by each
robot's receiver model from the chip's IR pin (docs/algorithms.md sections 10-12).

The default scenario (models/loop.py DEMO_SCENARIO): 160x128 pixels at 34 frames/s, 13 s,
the camera 150 cm high at 45 degrees through a 10 mm lens; the line at 4 labels (24 cm).
--scenario FILE: a JSON object as models/room.py and models/loop.py describe, e.g.

  {"seed": 1, "fps": 34, "duration_s": 13,
   "room": {"width_cm": 300, "depth_cm": 300},
   "camera": {"width_px": 160, "height_px": 128, "height_cm": 150, "tilt_deg": 45,
              "focal_mm": 10, "x_cm": 150, "y_cm": -60},
   "robots": [{"name": "leader", "x_cm": 150, "y_cm": 45, "heading_deg": 90, "speed_cm_s": 10},
              {"name": "right", "x_cm": 185, "y_cm": 33},
              {"name": "left", "x_cm": 115, "y_cm": 33}],
   "formation": {"shape": "line", "spacing_labels": 4},
   "registers": {}}

(robots: leader, right follower, left follower; speeds 5, 7, 10, 12 or 15 cm/s; every label
inside the picture at the start; formation: shape line, column, wedge, square or diamond,
spacing_labels, look_ahead_labels, t_reset_s (unset: the register map's); registers: any of
docs/registers.md by name. The full 1280x1024 picture: "width_px": 1280, "height_px": 1024.) An unknown field, a robot outside the room, a speed the
Eyebot has not: a one-line message naming the field, exit 2, nothing written.

Writes into --out (a temporary folder beside it, renamed at the end: an interrupted or failed
run leaves nothing that looks finished): index.html (the page; its path is printed),
monitor.gif (the chip's monitor picture with the overlay), trajectories.png (top view),
spacing.png (each follower's spacing error over time), commands.csv (the decoded IR command
log), metrics.json (time to establish the formation s, spacing error RMS and max cm per
follower during maintenance, final heading error deg, IR commands per second, contacts,
robots that left the room or the picture), run.json (everything, per frame).
"""
from __future__ import annotations

import json
import sys
import threading
import time
from pathlib import Path

from ubibot.validate import (EXIT_CODES_HELP, HelpFormatter, UserError, add_sim_arg, command,
                             int_arg, require_simulator)


def add_parser(sub):
    p = sub.add_parser("demo", help="the closed loop: the chip steers three robots into a "
                                    "formation (make demo)",
                       description=__doc__.split("\n", 2)[2].strip() + "\n\n" + EXIT_CODES_HELP,
                       formatter_class=HelpFormatter)
    p.add_argument("--scenario", type=Path, default=None,
                   help="scenario JSON (default: the line demo, models/loop.py DEMO_SCENARIO)")
    p.add_argument("--engine", choices=("rtl", "model"), default="rtl",
                   help="the chip in the loop: its RTL or its golden models")
    add_sim_arg(p, "that runs the RTL")
    p.add_argument("--out", type=Path, default=Path("out/demo"), help="output folder")
    p.add_argument("--frames", type=int_arg(1, 10**6), default=None,
                   help="frames to run (default: the scenario's duration_s x fps)")
    p.set_defaults(func=main)
    return p


class Progress:
    """One line every couple of seconds: frames done, simulated seconds, frames/s, ETA."""

    def __init__(self, total: int, fps: float, every_s: float = 2.0):
        self.total, self.fps, self.every = total, fps, every_s
        self.t0 = time.perf_counter()
        self.t_last = -1e9
        self.first: tuple[float, int] | None = None
        self.shown = -1

    def __call__(self, frames: int, final: bool = False) -> None:
        now = time.perf_counter()
        if frames == self.shown:
            return
        if self.first is None and frames > 0:
            self.first = (now, frames)     # rate from the first frame on (builds excluded)
        if not final and now - self.t_last < self.every:
            return
        self.t_last, self.shown = now, frames
        rate = eta = None
        if self.first is not None and frames > self.first[1]:
            rate = (frames - self.first[1]) / max(now - self.first[0], 1e-9)
            eta = (self.total - frames) / rate
        print(f"  frame {frames}/{self.total}, {frames / self.fps:.1f} of "
              f"{self.total / self.fps:.1f} simulated s, wall {now - self.t0:.0f} s"
              + (f", {rate:.1f} frames/s, ETA {eta:.0f} s" if rate else ""), flush=True)


def _poll(path: Path, prog: Progress, stop: threading.Event) -> None:
    while not stop.wait(0.5):
        try:
            d = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        prog(int(d["frames"]))


@command("demo")
def main(args) -> int:
    from models import loop as L
    from models.room import ScenarioError
    from scripts import demo_report

    try:
        sc = L.load_scenario(args.scenario) if args.scenario else L.check_scenario(
            L.DEMO_SCENARIO)
    except ScenarioError as e:
        raise UserError(str(e)) from None
    out = args.out
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out}: exists and is not a folder")
    if args.engine == "rtl":
        require_simulator(args.sim)
    lp = L.ClosedLoop(sc, frames=args.frames,
                      keep_pictures=max(1, int(round(sc["fps"] / 12))))
    tm = lp.timing
    print(f"closed loop: {sc['formation']['shape']} of 3 robots, {lp.width}x{lp.height} at "
          f"{tm.fps:g} frames/s, {lp.frames} frames ({lp.frames / tm.fps:.1f} s), seed "
          f"{sc['seed']}; chip: {'RTL on ' + args.sim if args.engine == 'rtl' else 'golden models'}"
          f"; clock {tm.clk_hz / 1e3:.1f} kHz, {tm.frame_clocks} clocks a frame", flush=True)
    prog = Progress(lp.frames, tm.fps)
    t0 = time.perf_counter()
    if args.engine == "model":
        lp.progress = lambda loop: prog(loop.frame, final=loop.done)
        lp.run(L.model_engine(lp))
        info = {"engine": "model"}
    else:
        lp = run_rtl(lp, args.sim, out, prog)
        info = {"engine": "rtl", "sim": args.sim}
    info["wall_s"] = round(time.perf_counter() - t0, 1)
    info["wall_split_s"] = {k: round(v, 2) for k, v in lp.t_wall.items()}
    prog(lp.frame, final=True)
    page = demo_report.write(out, lp, info)
    m = L.metrics(lp)
    est = m["established_s"]
    print(f"formation {'established at %.2f s' % est if est is not None else 'NOT established'}"
          + "".join(f"; {n}: spacing error RMS {d['rms_cm']} cm, max {d['max_cm']} cm"
                    for n, d in m["followers"].items() if "rms_cm" in d)
          + f"; {m['ir_commands_per_s']} IR commands/s; contacts {m['contacts']}, left the "
            f"room {m['left_room']}, left the picture {m['left_picture']}")
    print(f"done in {info['wall_s']} s; the report: {page}")
    return 0


def run_rtl(lp, sim: str, out: Path, prog: Progress):
    """The loop with the chip's RTL in it (tb/chip's closed-loop bench: the loop lives in the
    simulator's Python and comes back when it is done); progress polled from the file the
    loop writes there."""
    import os
    import tempfile

    from models import loop as L
    parent = out.parent if out.parent.exists() else None
    with tempfile.TemporaryDirectory(prefix=f".{out.name}.rtl-", dir=parent) as td:
        td = Path(td).resolve()           # the simulator runs in its own folder
        pf = td / "progress.json"
        os.environ[L.PROGRESS_ENV] = str(pf)
        stop = threading.Event()
        th = threading.Thread(target=_poll, args=(pf, prog, stop), daemon=True)
        th.start()
        try:
            done, _ = L.run_rtl(lp, sim, td / "work", run_name="demo")
        finally:
            stop.set()
            th.join()
            os.environ.pop(L.PROGRESS_ENV, None)
    return done


if __name__ == "__main__":
    sys.exit(main(None))
