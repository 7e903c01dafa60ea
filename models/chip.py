"""Golden model of rtl/chip.v, the chip top: the chained models of its cores, frame by frame,
clock-exact (docs/chip.md).

    cam_rx -> demosaic -> colour_disc -> noise_filter (rule A on blue) -> tracker -> ppir_meas -> 2 x ppir
           -> formation -> 3 x rc5_tx;   overlay branch (the RGB beside the marks)

:class:`ChipModel` ``(width, height, settings, timing)`` keeps the chip's state between
frames (the register map's live bank, the tracker's locks and windows, the transmitters'
schedule); :meth:`ChipModel.frame` ``(bayer, writes=())`` plays one frame and returns a
:class:`ChipOut`. The RTL engine (tb/chip, ``tb.chip.bench``) gives the same ``ChipOut``,
type and values, from the RTL's outputs.

Clocks. One frame lasts ``P = timing.period`` clocks (the camera's frame period,
``CameraTiming.frame_period``); frame k's clocks are ``[k P, (k + 1) P)`` of the run (clock
0 of frame 0 is the run's), and every clock in a :class:`ChipOut` is counted from its frame's
clock 0. The camera's fval rises ``GAP`` clocks after clock 0 (the first ``GAP`` clocks of a
frame are where the host writes its registers and hands the chip the frame: the RTL bench's
window), so camera pixel (r, c) is on the pins on clock ``GAP + fv_pre + r (W + hblank) + c``
of its frame, and cam_rx gives it to the chip CAM_RX_LATENCY clocks later.

Settings: register names of models/regmap.py. ``settings`` are written before frame 0,
``writes`` of :meth:`ChipModel.frame` between the previous frame and this one (they apply to
this frame: the register map's active bank loads at the frame's first pixel); the register
defaults are the table's at the frame size (``regmap.defaults(width, height)``).

The formation controller (models/formation.py) runs once per frame, started 14 clocks after
the tracker's close (FC_START_DELAY), with the fc_* registers; its sends reach the
transmitters with its outputs (FC_OUT = close + 66). The host may drive a robot instead:
while ``ir_cmd<r>`` has its host bit (4) set, robot r's transmitter gets the command (bits
3:0) on the clock after the frame's first pixel enters the chip and the controller's
commands to it are dropped (rtl/chip.v). models/rc5.py gives the pins' edges.
``ChipOut.ir[r]`` is the modulated pin ir_o (the carrier: what the robot's receiver sees),
``ChipOut.bb[r]`` the baseband line; each ``(clocks, levels)``: the clock of every change during the frame (as a
monitor records it: the clock after the edge that writes it) and the level after it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from models import formation as fm
from models import rc5, regmap
from models import tracker as tm
from models.colour_disc import ColourDisc
from models.demosaic import Demosaic
from models.noise_filter import NoiseFilter
from models.opc import Opc
from models.overlay import NO_RECT, overlay, pack_input
from models.pipeline import CamRx, Chain
from models.stream import CAM_RX_LATENCY, CameraTiming, pixel_clocks

GAP = 64                 # clocks of a frame before its fval rises (host writes, the hand-over)
MAX_WRITES = 12          # register writes the RTL bench fits in a frame's GAP
SEND_DELAY = 1           # ir_cmd taken on the frame's first pixel (clock e): send_i on e + 1
OVERLAY_LATENCY = 1      # rtl/overlay.v: the tracker's mark on clock t -> overlay output t + 1
OPC_ALIGN = 1            # security: OPC's mark on clock t meets the FIFOs' reads on t + 1
RECORD_TAIL = tm.PPIR_DONE   # the last PPIR record of a frame: tracker close + 14
FC_START_DELAY = tm.PPIR_DONE    # the formation's start_i sampled by edge close + 14
FC_OUT = FC_START_DELAY + fm.latency() + 1   # its outputs recorded (and send_i taken): close + 66
SUPPORT = ("blue",)      # the noise filter's mark support colours (rtl/chip.v SUPPORT 2'b01)

# The formation controller's record, as tb/formation/tb_formation.v concatenates its outputs
# (tests/test_chip.py checks it is tb/formation/test_formation.py's SPEC)
FC_ROB = [("motion", 2), ("speed", 3), ("send", 1), ("cmd", 4), ("phase", 2), ("stale", 1),
          ("m", 11), ("nx", 1), ("ny", 1)]
FC_FOL = [("ran", 1), ("arm", 1), ("state", 2), ("b_ok", 1), ("bx", 18, True),
          ("by", 18, True), ("ax", 18, True), ("ay", 18, True), ("level", 3), ("h_ab", 18),
          ("timer", 10)]
FC_SPEC = [(f"{f[0]}{r}",) + tuple(f[1:]) for r in range(3) for f in FC_ROB] + \
          [(f"{f[0]}_f{k}",) + tuple(f[1:]) for k in range(2) for f in FC_FOL]


def fc_in_spec(width: int, height: int) -> list:
    """The formation controller's inputs as the chip bench records them at its start_i
    (tb/chip/tb_chip.v +fc_in, most significant first): ok, per robot r {locked, lost, xmin,
    xmax, ymin, ymax, w, l}, per follower f {ppir_ok, rv, rh} (rv, rh 0 without a result)."""
    xw, yw, _ = tm.widths(width, height)
    rob = [("locked", 1), ("lost", 1), ("xmin", xw), ("xmax", xw), ("ymin", yw),
           ("ymax", yw), ("w", xw + 1), ("l", yw + 1)]
    return ([("ok", 1, False)] + [(f"{n}{r}", b, False) for r in range(3) for n, b in rob] +
            [(f"{n}_f{f}", b, False) for f in range(2)
             for n, b in (("ppir_ok", 1), ("rv", 16), ("rh", 16))])


def fc_in_row(result, ppir: list) -> dict:
    """The formation's inputs of a frame (:func:`fc_in_spec` fields) from the tracker's
    result (models.tracker.FrameResult) and the two followers' PPIR results (None: none)."""
    row = {"ok": int(result.ok)}
    for r, rb in enumerate(result.robots):
        for n in ("locked", "lost", "xmin", "xmax", "ymin", "ymax", "w", "l"):
            row[f"{n}{r}"] = int(rb[n])
    for f, p in enumerate(ppir):
        row[f"ppir_ok_f{f}"] = int(p is not None)
        row[f"rv_f{f}"] = 0 if p is None else int(p["rv"])
        row[f"rh_f{f}"] = 0 if p is None else int(p["rh"])
    return row


def formation_row(out: list) -> dict:
    """models.formation outputs (three dicts) -> the record's fields (FC_SPEC names)."""
    row = {}
    for r, o in enumerate(out):
        nx, ny, m = o["heading"]
        row.update({f"motion{r}": o["motion_code"], f"speed{r}": o["speed"],
                    f"send{r}": int(o["send"]), f"cmd{r}": o["cmd"],
                    f"phase{r}": o["phase_code"], f"stale{r}": o["stale"], f"m{r}": m,
                    f"nx{r}": nx, f"ny{r}": ny})
    for k, o in enumerate(out[1:]):
        row.update({f"ran_f{k}": o["ran"], f"arm_f{k}": o["arm"],
                    f"state_f{k}": o["sbala_state"], f"b_ok_f{k}": o["b_ok"],
                    f"bx_f{k}": o["b"][0], f"by_f{k}": o["b"][1], f"ax_f{k}": o["a"][0],
                    f"ay_f{k}": o["a"][1], f"level_f{k}": o["level"], f"h_ab_f{k}": o["h_ab"],
                    f"timer_f{k}": o["timer"]})
    return row


def formation_dicts(row: dict, clock: int) -> list:
    """The record's fields -> the per-robot dicts of models.formation.Formation.frame (the
    same keys and values), each with the record's ``clock``: what ChipOut carries."""
    out = []
    for r in range(3):
        d = {"motion": fm.MOTIONS[row[f"motion{r}"]], "motion_code": int(row[f"motion{r}"]),
             "speed": int(row[f"speed{r}"]), "send": bool(row[f"send{r}"]),
             "cmd": int(row[f"cmd{r}"]), "phase": fm.PHASES[row[f"phase{r}"]],
             "phase_code": int(row[f"phase{r}"]),
             "heading": (int(row[f"nx{r}"]), int(row[f"ny{r}"]), int(row[f"m{r}"])),
             "stale": int(row[f"stale{r}"])}
        if r:
            k = r - 1
            d.update(ran=int(row[f"ran_f{k}"]), arm=int(row[f"arm_f{k}"]),
                     sbala_state=int(row[f"state_f{k}"]),
                     b=(int(row[f"bx_f{k}"]), int(row[f"by_f{k}"])), b_ok=int(row[f"b_ok_f{k}"]),
                     a=(int(row[f"ax_f{k}"]), int(row[f"ay_f{k}"])),
                     level=int(row[f"level_f{k}"]), h_ab=int(row[f"h_ab_f{k}"]),
                     timer=int(row[f"timer_f{k}"]))
        d["clock"] = int(clock)
        out.append(d)
    return out


@dataclass(frozen=True)
class ChipTiming:
    """The chip's clock in the loop: the camera's blanking (CameraTiming fields) and the
    transmitters' timing in clocks (models.rc5.Timing). ``clock_hz``: the clock frequency
    these stand for (the loop's choice; the model needs only clocks)."""
    camera: CameraTiming = field(default_factory=lambda: CameraTiming(
        fv_pre=4, hblank=16, fv_post=4, vblank=0))
    rc5: rc5.Timing = field(default_factory=rc5.Timing)
    clock_hz: float = 77e6

    def period(self, width: int, height: int) -> int:
        """Clocks per frame: the camera's frame period plus the GAP before its fval."""
        return GAP + self.camera.frame_period(width, height)


@dataclass
class ChipOut:
    """One frame's outputs of the chip (model or RTL): see the module docstring for clocks.

    records:  {"tracker": {"clock", "ok", "robots": [record dict per robot]},
               "ppir": [per follower (robot 1, 2): {"ratio_clock", "rv", "rh", "dist_clock",
               "rs", "rc"} or None when PPIR did not run], "formation": per robot the dict
               of models.formation.Formation.frame (motion, speed, send, cmd, phase, ...;
               the followers' SBALA state too) with the "clock" of the outputs}
    ir, bb:   per robot (clocks int64, levels int64): the modulated pin, the baseband line
    overlay:  (H, W, 3) uint16 12-bit monitor picture, or None
    """
    records: dict
    ir: list
    bb: list
    overlay: np.ndarray | None = None

    def diff(self, other: "ChipOut") -> str | None:
        """The first difference from ``other`` (one line), or None when they are equal."""
        if not isinstance(other, ChipOut):
            return f"not a ChipOut: {type(other).__name__}"
        if self.records != other.records:
            for k in self.records:
                if self.records[k] != other.records.get(k):
                    return f"records[{k!r}]: {self.records[k]!r} != {other.records.get(k)!r}"
            return "records: other keys"
        for name in ("ir", "bb"):
            for r, (a, b) in enumerate(zip(getattr(self, name), getattr(other, name))):
                for part, x, y in (("clocks", a[0], b[0]), ("levels", a[1], b[1])):
                    if not np.array_equal(x, y):
                        return f"{name}[{r}] {part}: {x.tolist()[:8]}... != {y.tolist()[:8]}..."
        if (self.overlay is None) != (other.overlay is None):
            return "overlay: one is None"
        if self.overlay is not None and not np.array_equal(self.overlay, other.overlay):
            n = int((self.overlay != other.overlay).any(-1).sum())
            return f"overlay: {n} pixels differ"
        return None

    def __eq__(self, other) -> bool:
        return self.diff(other) is None


def ppir_dict(records) -> list:
    """tracker.ppir_records of one frame -> ChipOut's per-follower dicts."""
    out = []
    for f in range(2):
        ck_r, rat, ck_d, dist, _ = records[f]
        if not rat:
            out.append(None)
            continue
        out.append({"ratio_clock": int(ck_r[0]), "rv": int(rat[0][0]), "rh": int(rat[0][1]),
                    "dist_clock": int(ck_d[0]), "rs": int(dist[0][0]), "rc": int(dist[0][1])})
    return out


def split_pins(clocks: np.ndarray, values: np.ndarray) -> tuple[tuple, tuple]:
    """Records of {bb, ir} changes (value 2 bb + ir) -> ((ir clocks, levels), (bb ...)):
    only the records where that pin changed."""
    clocks = np.asarray(clocks, np.int64)
    values = np.asarray(values, np.int64)
    out = []
    for bit in (0, 1):
        lv = (values >> bit) & 1
        prev = np.concatenate([[0], lv[:-1]]) if lv.size else lv
        k = lv != prev
        out.append((clocks[k], lv[k]))
    return tuple(out[0]), tuple(out[1])


class ChipModel:
    """The chip, frame by frame (see the module docstring)."""

    def __init__(self, width: int, height: int, settings: dict | None = None,
                 timing: ChipTiming | None = None, pattern: str = "GRBG",
                 algo: str = "linear", with_overlay: bool = True, security: bool = False,
                 slot_w: int = 32):
        """``security``: the chip built with OPC (rtl/chip.v SECURITY = 1): its motion marks
        in the overlay, which then takes each pixel when its motion mark leaves OPC."""
        self.width, self.height = int(width), int(height)
        self.timing = timing or ChipTiming()
        self.pattern, self.algo = pattern, algo
        self.with_overlay = with_overlay
        self.security, self.slot_w = bool(security), int(slot_w)
        self.prev_d = None                  # security: the last frame's (RGB words, clocks)
        self.opc_tap = None                 # security: the last frame's (marks, clocks)
        self.overlay_clocks = None          # the last frame's overlay output clocks
        self.period = self.timing.period(self.width, self.height)
        self.regs = regmap.RegFile(self.width, self.height)
        for name, value in (settings or {}).items():
            self.regs.write(*regmap.encode(name, value))
        self.k = 0                          # frames played
        self.trk_state: dict = {}
        self.locked = [False] * tm.ROBOTS   # the tracker's locks before the next frame
        self.presses: list = []
        self.fc = fm.Formation(fm.Settings.from_registers(self.regs.live))
        self.images: list[dict] = []
        self.taps: list = []                # the last frame's (stage, values, clocks)
        self.pin_records: list = []         # the last frame's IR records (clocks, 2 bb + ir)
        self.fc_in: tuple = ()              # the last frame's formation inputs (clock, row)
        self.chain = Chain(CamRx(12), Demosaic(pattern, algo), ColourDisc(regs=True),
                           NoiseFilter(("green", "blue"), support=SUPPORT),
                           tm.Tracker(self.width, self.height, regs=True))
        self.check_timing()

    def check_timing(self) -> None:
        """Refuse a camera timing the chip cannot take frame by frame: the frame's records
        (the PPIR's last) must be out before the next frame's clock 0."""
        h, w = self.height, self.width
        clk = pixel_clocks(w, h, self.timing.camera, 1, GAP)
        taps = self.chain.taps(np.zeros((1, h, w), np.int64), clk)   # check_timing inside
        last = int(taps[-1][2].max()) + tm.LATENCY + FC_OUT + 8
        if last >= self.period:
            raise ValueError(f"camera timing vblank: the frame's results end on clock {last} "
                             f"of the frame (the formation's outputs {FC_OUT} clocks after the "
                             f"tracker's close), after its {self.period} clocks: a longer "
                             "vblank")

    def frame_clock0(self, k: int | None = None) -> int:
        return (self.k if k is None else k) * self.period

    def frame(self, bayer: np.ndarray, writes=()) -> ChipOut:
        """Play one frame (H, W) of 12-bit Bayer samples; ``writes``: {name: value} or
        [(name, value)] register writes before it (at most MAX_WRITES)."""
        bayer = np.asarray(bayer)
        if bayer.shape != (self.height, self.width):
            raise ValueError(f"bayer: a ({self.height}, {self.width}) frame, got {bayer.shape}")
        items = list(writes.items()) if isinstance(writes, dict) else list(writes)
        if len(items) > MAX_WRITES:
            raise ValueError(f"writes: at most {MAX_WRITES} register writes between frames")
        for name, value in items:
            self.regs.write(*regmap.encode(name, value))
        image = self.regs.frame_start()
        self.images.append(image)
        c0 = self.frame_clock0()
        h, w = self.height, self.width
        cam = pixel_clocks(w, h, self.timing.camera, 1, c0 + GAP)
        chain = self.chain.configure(image)
        taps = chain.taps(bayer[None].astype(np.int64), cam)
        self.taps = taps
        nf_stage, nf_vals, nf_clk = taps[3]
        trk = chain.stages[-1]
        res = tm.track(*tm.frames_stream(nf_stage.pack(nf_vals).astype(np.int64), nf_clk),
                       w, h, [trk.settings], self.trk_state)
        if len(res) != 1:
            raise AssertionError(f"the tracker closed {len(res)} frames in one")
        r = res[0]
        ppir = ppir_dict(tm.ppir_records([r]))
        # the overlay: the RGB beside the tracker's marks (and OPC's); windows of the robots
        # locked before
        rgb = taps[1][1]
        marks = taps[4][1]
        trk_clk = taps[4][2]
        motion = 0
        self.overlay_clocks = trk_clk + OVERLAY_LATENCY
        if self.security:
            d36 = taps[1][0].pack(rgb).astype(np.int64)
            dclk = taps[1][2]
            hist = [self.prev_d] if self.prev_d is not None else []
            f36 = np.concatenate([h_[0] for h_ in hist] + [d36])
            fck = np.concatenate([h_[1] for h_ in hist] + [dclk])
            opc = Opc(self.slot_w).configure_frames(self.images[-len(f36):])
            opc.check_timing(fck)
            motion = opc.values(f36)[-1:, ..., 0]
            o_clk = opc.clocks(fck)[-1:]
            if int(o_clk.max()) + OPC_ALIGN + OVERLAY_LATENCY >= c0 + self.period:
                raise ValueError("camera timing vblank: OPC's last mark comes after the "
                                 "frame's clocks: a longer vblank")
            if not (o_clk > trk_clk).all():
                raise ValueError("OPC's mark of a pixel comes before the tracker's: the "
                                 "overlay's marks FIFO would run empty")
            self.prev_d = (d36, dclk)
            self.opc_tap = (motion[..., None], o_clk)
            self.overlay_clocks = o_clk + OPC_ALIGN + OVERLAY_LATENCY
        picture = None
        if self.with_overlay:
            wins = tuple((rb["rx0"], rb["ry0"], rb["rx1"], rb["ry1"]) if self.locked[i]
                         else NO_RECT for i, rb in enumerate(r.robots))
            words = pack_input(rgb, motion, marks[..., 0], marks[..., 1])
            picture = overlay(words, image["ov_enable"], regmap.docks(image), wins)[0]
            picture = picture.astype(np.uint16)
        self.locked = [bool(rb["locked"]) for rb in r.robots]
        # the formation controller, started 14 clocks after the tracker's close
        self.fc.settings = fm.Settings.from_registers(image)
        fc_out = self.fc.frame(r, [None if p is None else {"rv": p["rv"], "rh": p["rh"]}
                                   for p in ppir])
        fc_clock = r.close_clock + FC_OUT
        self.fc_in = (r.close_clock + FC_START_DELAY - c0, fc_in_row(r, ppir))
        # the transmitters: the host's command (ir_cmd<i> bit 4) or the controller's
        first_px = int(cam[0, 0, 0]) + CAM_RX_LATENCY
        for i in range(3):
            cmd = image[f"ir_cmd{i}"]
            if cmd >> 4 & 1:
                self.presses.append(_RobotPress(i, first_px + SEND_DELAY, cmd & 0xF))
            elif fc_out[i]["send"]:
                self.presses.append(_RobotPress(i, fc_clock, int(fc_out[i]["cmd"])))
        ir, bb = [], []
        self.pin_records = []               # per robot: the {bb, ir} change records
        end = c0 + self.period
        for i in range(3):
            ev = [rc5.Press(p.edge, "send", p.cmd) for p in self.presses if p.robot == i]
            frames, _ = rc5.schedule(ev, 0, end, self.timing.rc5)
            ck, val = rc5.edges(frames, self.timing.rc5)
            win = (ck >= c0) & (ck < end)
            self.pin_records.append((ck[win] - c0, val[win]))
            pin_ir, pin_bb = split_pins(ck, val)
            for pins, out in ((pin_ir, ir), (pin_bb, bb)):
                k = (pins[0] >= c0) & (pins[0] < end)
                out.append((pins[0][k] - c0, pins[1][k]))
        records = {"tracker": {"clock": r.clock - c0, "ok": bool(r.ok),
                               "robots": [dict(rb) for rb in r.robots]},
                   "ppir": [None if p is None else
                            {**p, "ratio_clock": p["ratio_clock"] - c0,
                             "dist_clock": p["dist_clock"] - c0} for p in ppir],
                   "formation": formation_dicts(formation_row(fc_out), fc_clock - c0)}
        self.k += 1
        return ChipOut(records, ir, bb, picture)


@dataclass(frozen=True)
class _RobotPress:
    robot: int
    edge: int
    cmd: int
