"""`ubibot frame`: one frame through camera -> ... -> tracker -> 2 x PPIR, RTL or models."""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np

from models import rc5
from models.bayer import PATTERNS
from models.demosaic import ALGOS
from ubibot.validate import (EXIT_CODES_HELP, Field, HelpFormatter, UserError, add_engine_args,
                             check_value, command, load_json, require_simulator)

MAX_SIZE = 4096
MIN_W, MIN_H = 8, 8
# the camera's blanking (clocks) the frame is played with, both engines (models/loop.py's)
TIMING = {"hblank": 8, "fv_pre": 4, "fv_post": 4}

# register-map names --config takes, by what they drive in this chain
CHAIN_REGS_PREFIX = ("cd_",)
CHAIN_REGS = ("ov_enable", "trk_lock_min", "trk_lost_min", "trk_win_k", "trk_win_min",
              *(f"dock{k}_p{j}" for k in range(3) for j in range(2)))
REFUSED: dict = {}

# docking rectangles around the default 'ubibot render' scene's robots at 320x256 (the help's
# example; tests/test_frame.py runs it)
EXAMPLE_DOCKS = ('{"dock0_p0": [145, 62], "dock0_p1": [174, 90], "dock1_p0": [145, 95],\n'
                 '   "dock1_p1": [174, 125], "dock2_p0": [145, 130], "dock2_p1": [174, 168]}')
EXAMPLE_RV = (342, 759)
EXAMPLE_CONFIG = ('{"cd_mode": 1, "cd_blue_tol1": 400, "trk_lock_min": 6,\n'
                  '   "dock0_p0": [54, 20], "dock0_p1": [73, 33]}')

DESCRIPTION = f"""\
Play one frame through the chip from reset -- camera stream -> cam_rx -> demosaic ->
colour_disc (green and blue marks) -> noise_filter -> tracker (three robots) -> ppir_meas ->
2 x PPIR (the two followers' distances to the leader), and the overlay branch (the monitor
picture) -- with the chip's golden model, models/chip.py (--engine model), or with the chip's
RTL, rtl/chip.v (--engine rtl: the tb/chip bench in the cocotb harness; the --config
settings written through the chip's register port before the frame; every stage's output,
the overlay's picture and every record scored against the model, values and clocks; nothing
is written unless they agree). Both engines write the same overlay.png and result.json,
byte for byte. docs/algorithms.md sections 2-6, 8; docs/chip.md.

input (INPUT):
  a .npy frame from 'ubibot render' (its pattern is read from FRAME.json beside it), or any
      .npy 2-D uint16 array (height, width) of 12-bit Bayer samples 0..4095 (--pattern,
      default GRBG);
  or a photograph (.png .jpg .bmp .tif .ppm .pgm): its 8-bit RGB is mosaiced with the
      pattern and shifted left by 4 to 12 bits (as 'ubibot demosaic' does).
  Sizes: even, {MIN_W}..{MAX_SIZE} wide, {MIN_H}..{MAX_SIZE} high.  The tracker starts from reset:
  a robot is found only if its blue disc lies in its docking rectangle (more than
  trk_lock_min blue marks inside it). Defaults: the bottom quarter of the frame split in
  thirds (robot 0, the leader, left; 1 middle; 2 right). The default 'ubibot render' scene
  has its robots in a line in the middle column, so give docking rectangles around them.

--config FILE: a JSON object of runtime settings by register name (docs/registers.md); the
  others keep their defaults. Taken: cd_* (colour discrimination: mode, tolerances g[n] and
  boundary resets t*[n]), ov_enable (overlay layers), dock<k>_p0 / dock<k>_p1 (docking
  rectangle k's corners {{y0, x0}} / {{y1, x1}}, inclusive: the 32-bit word or an [x, y]
  pair), trk_lock_min, trk_lost_min, trk_win_k, trk_win_min. Refused (exit 2): unknown
  names, registers not in this chain (opc_*, ppir_*, fc_*). Values are integers within the
  register's bits. Defaults: the register map's at the frame's size (the docking rectangles
  are sized from the frame, models/regmap.py default_docks). With --engine rtl they are
  register writes, so a new setting needs no new build; a new frame size does (the chip on
  Verilator: about half a minute, once).

output (--out DIR, created if missing):
  overlay.png   the chip's monitor picture (its overlay output, 12-bit RGB >> 4): the
                demosaicked frame with the noise-filtered marks the tracker took painted
                green and blue and the docking rectangles outlined yellow. (The chip also
                outlines white the window of each robot locked before the frame; a single
                frame from reset has none.)
  result.json   input, pattern_source, width, height, pattern, algo, registers (the
    --config values written), settings (what they and the defaults make), and
    frame_ok    the tracker took a well-formed frame
    robots[r]   r = 0 leader, 1 and 2 followers:
      locked    the robot's label is held (locked in its docking rectangle, now or before)
      lost      locked, but fewer than trk_lost_min blue marks in its window this frame
      centre    [cx, cy], pixels: the centre of the blue marks' bounding box,
                ((xmin + xmax) >> 1, (ymin + ymax) >> 1)
      width     xmax - xmin + 1, pixels (label width x', along the columns)
      length    ymax - ymin + 1, pixels (label length y', along the rows)
      count     blue marks inside the region searched
      box       [xmin, ymin, xmax, ymax]; region: the rectangle searched this frame
                [x0, y0, x1, y1] (the docking rectangle until locked); window: the window
                of interest for the next frame, or null (all inclusive, pixels; the
                tracker's rule, models/tracker.py, applied to the record)
    followers[f]  robot f (1, 2) relative to the leader; null values when the PPIR did not
                run (the leader or the follower not tracked). Label units x 100 (400 = four
                label lengths), integers, saturating at 65535:
      Rv        longitudinal edge-to-edge distance (along the rows)
      Rh        lateral edge-to-edge distance (along the columns)
      Rs        edge-to-edge distance, shift-add root of Rv^2 + Rh^2
      Rc        centre-to-centre distance, the same root of (Rv + 100)^2 + (Rh + 100)^2
    units       the units of the fields above
  run.json      engine, simulator, wall_s; with --engine rtl what the bench scored.
  Files are written only after the whole run succeeded.

example:
  ubibot render scene.npy --width 320 --height 256
  echo '{EXAMPLE_DOCKS}' > docks.json
  ubibot frame scene.npy --out out/frame --config docks.json
      (all three lock; follower 1: Rv {EXAMPLE_RV[0]}, follower 2: Rv {EXAMPLE_RV[1]})
  ubibot frame scene.npy --out out/frame --config docks.json --engine rtl --sim icarus
  a --config file may also set the discrimination, e.g.
  {EXAMPLE_CONFIG}

{EXIT_CODES_HELP}"""


def add_parser(sub):
    p = sub.add_parser("frame", help="one frame through the chain to the tracker and PPIR",
                       description=DESCRIPTION, formatter_class=HelpFormatter)
    p.add_argument("input", type=Path, help=".npy Bayer frame (e.g. from 'ubibot render') or "
                                            "an image file")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    add_engine_args(p, "the chip (rtl/chip.v) on the tb/chip bench in the cocotb harness, "
                       "scored against models/chip.py")
    p.add_argument("--config", type=Path, default=None,
                   help="JSON object of register-map settings by name")
    p.add_argument("--pattern", choices=PATTERNS, default=None,
                   help="Bayer pattern (default: the one 'ubibot render' recorded beside a "
                        ".npy frame, else GRBG)")
    p.add_argument("--algo", choices=ALGOS, default="linear", help="demosaic algorithm")
    p.set_defaults(func=main)
    return p


# --------------------------------------------------------------------------- settings
def _word_xy(name: str, v, where: str) -> int:
    """A {y, x} register: the 32-bit word or an [x, y] pair."""
    if isinstance(v, list):
        if len(v) != 2:
            raise UserError(f"{where}: field {name!r} = {json.dumps(v)}: give [x, y] or the "
                            "32-bit word {y, x}")
        x = check_value(Field(f"{name}[0]", "int", 0, 0xFFFF, "x"), v[0], where)
        y = check_value(Field(f"{name}[1]", "int", 0, 0xFFFF, "y"), v[1], where)
        return (y << 16) | x
    return check_value(Field(name, "int", 0, 0xFFFFFFFF, ""), v, where)


def load_config(path: Path | None) -> dict[str, int]:
    """The --config file's register values {name: int} (checked: known, in this chain, in
    range)."""
    from models import regmap
    if path is None:
        return {}
    data = load_json(path)
    where = str(path)
    if not isinstance(data, dict):
        raise UserError(f"{where}: expected a JSON object of register names and values")
    out = {}
    for k, v in data.items():
        if k not in regmap.BY_NAME:
            raise UserError(f"{where}: unknown register {k!r} (docs/registers.md lists them)")
        if k in REFUSED:
            raise UserError(f"{where}: register {k!r} is not taken: {REFUSED[k]}")
        if not (k.startswith(CHAIN_REGS_PREFIX) or k in CHAIN_REGS):
            raise UserError(f"{where}: register {k!r} drives {regmap.BY_NAME[k].block}, "
                            "not part of this chain")
        r = regmap.BY_NAME[k]
        if r.bits == 32 and k.startswith("dock"):
            out[k] = _word_xy(k, v, where)
        else:
            out[k] = check_value(Field(k, "int", 0, regmap.mask(r), r.doc,
                                       why=f"{r.bits}-bit register"), v, where)
    return out


def chain_settings(cfg: dict[str, int], width: int, height: int, where: str = "--config"):
    """(colour_disc settings, tracker settings, overlay enable, docks as (x0, y0, x1, y1))."""
    from models import regmap
    from models import tracker as tm
    image = {**regmap.defaults(), **{k: v for k, v in cfg.items() if k.startswith("cd_")}}
    cd = regmap.colour_disc_settings(image)
    ts = tm.defaults(width, height)
    docks = []
    for k, (x0, x1, y0, y1) in enumerate(ts["docks"]):
        p0 = cfg.get(f"dock{k}_p0", (y0 << 16) | x0)
        p1 = cfg.get(f"dock{k}_p1", (y1 << 16) | x1)
        a, b, c, d = p0 & 0xFFFF, p0 >> 16, p1 & 0xFFFF, p1 >> 16
        for nm, x, y in ((f"dock{k}_p0", a, b), (f"dock{k}_p1", c, d)):
            if not (x < width and y < height):
                raise UserError(f"{where}: field {nm!r} = [x {x}, y {y}] lies outside the "
                                f"{width}x{height} frame")
        if a > c or b > d:
            raise UserError(f"{where}: field 'dock{k}_p0' = [x {a}, y {b}] is not the top-left "
                            f"corner of dock{k} (dock{k}_p1 = [x {c}, y {d}])")
        docks.append((a, b, c, d))
    ts["docks"] = tuple((a, c, b, d) for a, b, c, d in docks)
    _, _, cw = tm.widths(width, height)
    for reg, key in (("trk_lock_min", "lock_thr"), ("trk_lost_min", "lost_min"),
                     ("trk_win_k", "win_k"), ("trk_win_min", "win_min")):
        if reg in cfg:
            if cfg[reg] >= (1 << cw):
                raise UserError(f"{where}: field {reg!r} = {cfg[reg]} is out of range "
                                f"0..{(1 << cw) - 1} (the tracker's count at {width}x{height})")
            ts[key] = cfg[reg]
    enable = cfg.get("ov_enable", regmap.defaults()["ov_enable"])
    return cd, ts, enable, tuple(docks)


def frame_timing(width: int):
    """The chip's timing for one frame: the closed loop's camera blanking (models/loop.py
    BLANKING), a vertical blanking that leaves the frame's results (the formation
    controller's outputs, FC_OUT clocks after the tracker's close) inside the frame, and
    the transmitters' timing of the chip's tests (FRAME_RC5)."""
    from models.chip import FC_OUT, ChipTiming
    from models.stream import CameraTiming, default_vblank
    return ChipTiming(CameraTiming(**TIMING, vblank=default_vblank(width) + FC_OUT + 64),
                      FRAME_RC5)


# The infrared transmitters' timing the chip is built with (a build parameter). Their pins
# are in neither overlay.png nor result.json (the bench scores them all the same), so it
# changes no output; it is the scaled timing of tests/test_chip.py (RC5_SCALED: a carrier
# period of 4 clocks, a half bit of 16), so that a 64x48 frame runs on the chip tests' build
# (tests/test_frame.py checks that the build is the same).
FRAME_RC5 = rc5.Timing(
    CARRIER_CLKS=4, MARK_CLKS=1, HALF_BIT_CLKS=16, REPEAT_CLKS=1000)


# --------------------------------------------------------------------------- engines
def run_model(raw: np.ndarray, pattern: str, algo: str, cfg: dict):
    """The chip's ChipOut of the frame from models/chip.py (the chip from reset, the
    --config registers written before the frame)."""
    from models.chip import ChipModel
    h, w = raw.shape
    return ChipModel(w, h, cfg, frame_timing(w), pattern, algo).frame(raw)


def run_rtl(raw: np.ndarray, pattern: str, algo: str, cfg: dict, sim: str,
            run_name: str = "frame"):
    """The same ChipOut from the chip's RTL (tb/chip: the --config registers written through
    the chip's register port before the frame; the overlay's picture from the chip's video
    output, the results from its record ports; every stage and record scored against
    models/chip.py by the bench). Returns (ChipOut, the bench's summary)."""
    from tb.chip.bench import run_chip
    h, w = raw.shape
    with tempfile.TemporaryDirectory() as td:
        r = run_chip(sim, raw[None], Path(td), timing=frame_timing(w), settings=cfg,
                     run_name=run_name, pattern=pattern, algo=algo)
    return r["outs"][0], r


def next_windows(rows, ts: dict, width: int, height: int):
    """Each robot's window of interest for the next frame (x0, y0, x1, y1), or None: the
    tracker's rule (models/tracker.py) from the record (a locked, not lost robot)."""
    from models import tracker as tm
    out = []
    for rw in rows:
        if rw["ok"] and rw["locked"] and not rw["lost"]:
            x0, x1, y0, y1 = tm._window(rw["cx"], rw["cy"], rw["w"], rw["l"], ts, width, height)
            out.append((x0, y0, x1, y1))
        else:
            out.append(None)
    return out


UNITS = {"centre": "pixels [column, row]", "width": "pixels", "length": "pixels",
         "count": "blue marks", "box": "pixels [xmin, ymin, xmax, ymax], inclusive",
         "region": "pixels [x0, y0, x1, y1], inclusive",
         "window": "pixels [x0, y0, x1, y1], inclusive",
         "Rv": "label units x 100", "Rh": "label units x 100", "Rs": "label units x 100",
         "Rc": "label units x 100"}


def result_doc(rows, fol, windows) -> dict:
    robots = []
    for r, rw in enumerate(rows):
        robots.append({"robot": r, "role": "leader" if r == 0 else "follower",
                       "locked": bool(rw["locked"]), "lost": bool(rw["lost"]),
                       "centre": [rw["cx"], rw["cy"]], "width": rw["w"], "length": rw["l"],
                       "count": rw["count"],
                       "box": [rw["xmin"], rw["ymin"], rw["xmax"], rw["ymax"]],
                       "region": [rw["rx0"], rw["ry0"], rw["rx1"], rw["ry1"]],
                       "window": None if windows[r] is None else list(windows[r])})
    followers = []
    for f, v in enumerate(fol):
        followers.append({"robot": f + 1, **dict(zip(("Rv", "Rh", "Rs", "Rc"),
                                                     v if v is not None else (None,) * 4))})
    return {"frame_ok": bool(rows[0]["ok"]), "robots": robots, "followers": followers,
            "units": UNITS}


def chip_result(out, ts: dict, width: int, height: int) -> tuple[list, list, list]:
    """(tracker rows, [(Rv, Rh, Rs, Rc) or None] per follower, next windows) of a ChipOut."""
    rows = [dict(rb, ok=out.records["tracker"]["ok"]) for rb in out.records["tracker"]["robots"]]
    fol = [None if p is None else (p["rv"], p["rh"], p["rs"], p["rc"])
           for p in out.records["ppir"]]
    return rows, fol, next_windows(rows, ts, width, height)


def process(raw: np.ndarray, pattern: str, algo: str, cfg: dict, engine: str, sim: str,
            run_name: str = "frame") -> tuple[np.ndarray, dict, dict]:
    """One frame through the chip: (overlay 12-bit RGB, result document, run document). The
    picture and the result document depend on the frame and the settings only (the two
    engines give the same); the run document says which engine ran and how long."""
    h, w = raw.shape
    cd, ts, enable, docks = chain_settings(cfg, w, h)
    t0 = time.perf_counter()
    if engine == "model":
        out = run_model(raw, pattern, algo, cfg)
        run = {"engine": "model", "simulator": None}
    else:
        out, r = run_rtl(raw, pattern, algo, cfg, sim, run_name)
        run = {"engine": "rtl", "simulator": sim,
               "rtl": {"equal_to_model": True, "bench": "tb/chip",
                       "scored": ["cam_rx", "demosaic", "colour_disc", "noise_filter",
                                  "tracker marks", "overlay", "tracker records",
                                  "ppir records", "formation", "ir pins"],
                       "frame_clocks": r["period"], "err": r["err"]}}
    rows, fol, wins = chip_result(out, ts, w, h)
    doc = {"width": w, "height": h, "pattern": pattern, "algo": algo,
           "registers": {k: cfg[k] for k in sorted(cfg)},
           "settings": {"colour_disc": cd, "tracker": {k: ts[k] for k in ("lock_thr", "lost_min",
                                                                          "win_k", "win_min")},
                        "docks": [list(d) for d in docks], "ov_enable": enable},
           **result_doc(rows, fol, wins)}
    run["wall_s"] = round(time.perf_counter() - t0, 2)
    return out.overlay, doc, run


def write_outputs(out: Path, img: np.ndarray, doc: dict, run: dict | None = None) -> None:
    from models.stream import atomic_write
    from ubibot.io import save_rgb
    out.mkdir(parents=True, exist_ok=True)
    save_rgb(out / "overlay.png", img)
    atomic_write(out / "result.json", (json.dumps(doc, indent=2) + "\n").encode())
    if run is not None:
        atomic_write(out / "run.json", (json.dumps(run, indent=2) + "\n").encode())


def summary_lines(doc: dict) -> list[str]:
    lines = []
    for rb in doc["robots"]:
        st = "locked" if rb["locked"] else "not locked"
        if rb["lost"]:
            st = "lost"
        lines.append(f"  robot {rb['robot']} ({rb['role']}): {st}, centre {rb['centre']}, "
                     f"{rb['width']}x{rb['length']} px, {rb['count']} marks")
    for fo in doc["followers"]:
        if fo["Rv"] is None:
            lines.append(f"  follower {fo['robot']}: no PPIR result (not tracked)")
        else:
            lines.append(f"  follower {fo['robot']}: Rv {fo['Rv']} Rh {fo['Rh']} Rs {fo['Rs']} "
                         f"Rc {fo['Rc']} (label units x 100)")
    return lines


@command("frame")
def main(args) -> int:
    from ubibot.io import check_recorded_size, choose_pattern, load_bayer

    out = args.out
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a folder")
    if not out.exists() and not out.parent.exists():
        raise UserError(f"{out.parent}: no such folder")
    pattern, source = choose_pattern(args.input, args.pattern)
    raw = load_bayer(args.input, pattern)
    check_recorded_size(args.input, raw)
    h, w = raw.shape
    if not (MIN_W <= w <= MAX_SIZE and MIN_H <= h <= MAX_SIZE):
        raise UserError(f"{args.input}: the frame is {w}x{h}; the chain takes {MIN_W}..{MAX_SIZE}"
                        f" x {MIN_H}..{MAX_SIZE}")
    cfg = load_config(args.config)
    if args.engine == "rtl":
        require_simulator(args.sim)
    chain_settings(cfg, w, h, str(args.config or "--config"))            # refuse bad docks before a run
    img, doc, run = process(raw, pattern, args.algo, cfg, args.engine, args.sim)
    doc["input"] = str(args.input)
    doc["pattern_source"] = source
    write_outputs(out, img, doc, run)
    how = ("the chip's golden model (models/chip.py)" if args.engine == "model" else
           f"the chip's RTL on {args.sim}, equal to its model in every value and clock")
    print(f"{w}x{h} frame ({pattern}, {source}) through the chip: {how}")
    print("\n".join(summary_lines(doc)))
    print(f"wrote {out / 'overlay.png'} (the chip's overlay output), {out / 'result.json'} "
          f"and {out / 'run.json'}")
    return 0
