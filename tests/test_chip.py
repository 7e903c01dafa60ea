"""The chip top (rtl/chip.v) on both simulators, fed frame by frame (tb/chip): every stage
(cam_rx, demosaic, colour_disc, noise_filter, the tracker's marks, the overlay's picture) and
every record (tracker, two PPIRs, three IR pins) scored against models/chip.py per frame,
values and clocks, and the RTL's ChipOut equal to the model's (the bench asserts all of it);
here, besides: the closed loop with a scripted stand-in loop (frame k + 1 rendered from frame
k's outputs) gives the same ChipOut sequence with the RTL and with the model, the IR pins
decode with the independent receiver (models/rc5_rx.py), and a tracker register written in
mid-frame counts from the next frame (docs/registers.md).

Scenes: 64x48 renders of the three robots seen through a longer lens (20 mm: labels of
about 16 blue marks at this size), the robots in their docking areas (the register map's
defaults sized from the frame), then moved. The transmitters run on a scaled clock (carrier
4 clocks, half bit 16 clocks).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from models import rc5, regmap
from models import tracker as tm
from models.chip import GAP, ChipModel, ChipOut, ChipTiming
from models.render import Camera
from models.stream import CameraTiming
from tb.chip.bench import run_chip, run_loop

W, H = 64, 48
RC5_SCALED = rc5.Timing(CARRIER_CLKS=4, MARK_CLKS=1, HALF_BIT_CLKS=16, REPEAT_CLKS=1000)
TIMING = ChipTiming(CameraTiming(fv_pre=4, hblank=8, fv_post=4, vblank=3 * W + 64),
                    RC5_SCALED, clock_hz=16 / rc5.Timing().HALF_BIT_CLKS * 77e6)
STRAIGHT, LEFT = rc5.command_index("straight"), rc5.command_index("left")


def zoom(w: int, h: int) -> Camera:
    return Camera(height_cm=150.0, tilt_deg=45.0, focal_mm=20.0,
                  pixel_pitch_um=4.4 * 1280.0 / w, width_px=w, height_px=h, x_cm=0.0,
                  y_cm=-150.0)


def docks_px(w: int, h: int):
    return [((x0 + x1) / 2, (y0 + y1) / 2) for x0, x1, y0, y1 in tm.default_docks(w, h)]


def bayer(w: int, h: int, targets, seed: int) -> np.ndarray:
    """A rendered frame: robots whose labels project near the pixel targets (None: absent)."""
    from models.render import Robot, default_scene, render
    sc = default_scene(w, h, seed=seed, camera=zoom(w, h))
    robots = []
    for t in targets:
        if t is None:
            continue
        p = sc.camera.ray(np.array([float(t[0])]), np.array([float(t[1])]), plane_z=12.0)
        robots.append(Robot(float(p[0][0]), float(p[0][1]), 90.0))
    return render(dataclasses.replace(sc, robots=robots)).bayer("GRBG")


class ScriptedLoop:
    """A stand-in for models.loop.ClosedLoop (LOOP_API.md section 3): the robots start in
    their docking areas; after each frame each robot moves to where the chip's tracker saw
    its label, one pixel up the field, and one more if its IR pin carried anything; robot
    ``k % 3`` is driven by the host in frame k (ir_cmd registers), the other two by the
    formation controller (enabled)."""

    def __init__(self, scenario: dict):
        self.width, self.height = int(scenario["width"]), int(scenario["height"])
        self.n = int(scenario["frames"])
        self.chip_timing = TIMING
        self.settings = {"trk_lock_min": 6, "fc_start": 1, "fc_cmd_gap": 1}
        self.pos = docks_px(self.width, self.height)
        self.k = 0
        self.log: list = []
        self.written: list = []

    @property
    def done(self) -> bool:
        return self.k >= self.n

    def next_frame(self) -> np.ndarray:
        return bayer(self.width, self.height, self.pos, seed=20 + self.k)

    def writes(self) -> dict:
        r = self.k % 3
        w = {f"ir_cmd{i}": 0 for i in range(3)}
        w[f"ir_cmd{r}"] = 0x10 | (STRAIGHT if self.k % 2 == 0 else LEFT)
        self.written.append(w)
        return w

    def apply(self, out: ChipOut) -> None:
        rb = out.records["tracker"]["robots"]
        new = []
        for r, (u, v) in enumerate(self.pos):
            if rb[r]["locked"] and rb[r]["count"]:
                u, v = float(rb[r]["cx"]), float(rb[r]["cy"])
            new.append((u, v - 1 - (len(out.ir[r][0]) > 0)))
        self.log.append({"pos": self.pos, "ir": [len(p[0]) for p in out.ir]})
        self.pos = new
        self.k += 1


def model_loop(scenario: dict) -> tuple[list, ScriptedLoop]:
    """The same loop with the golden model in place of the RTL."""
    lp = ScriptedLoop(scenario)
    m = ChipModel(lp.width, lp.height, lp.settings, lp.chip_timing)
    outs = []
    while not lp.done:
        f = lp.next_frame()
        o = m.frame(f, lp.writes())
        outs.append(o)
        lp.apply(o)
    return outs, lp


def decode_pin(out_list, r: int, t: ChipTiming, period: int):
    """Robot r's modulated pin over the run, decoded by the independent receiver on the
    scaled clock (a half bit of HALF_BIT_CLKS clocks stands for 889 us)."""
    from models import rc5_rx
    ck = np.concatenate([o.ir[r][0] + k * period for k, o in enumerate(out_list)])
    lv = np.concatenate([o.ir[r][1] for k, o in enumerate(out_list)])
    s = rc5_rx.UNIT_S / t.rc5.HALF_BIT_CLKS          # seconds per clock
    f = 1.0 / (t.rc5.CARRIER_CLKS * s)
    return rc5_rx.decode(ck * s, lv, carrier_hz=(0.8 * f, 1.2 * f))


# ---------------------------------------------------------------- the model alone
def test_tracker_defaults_are_the_register_maps():
    """One place: the tracker's settings are models/regmap.py's, the docks sized from the
    frame; the window rule's default comes from the label speed and frame rate."""
    assert regmap.TRK_WIN_K == tm.win_k(tm.SPEED_LABELS_PER_S, tm.FPS)
    d = tm.defaults(W, H)
    img = regmap.defaults(W, H)
    assert d["lock_thr"] == img["trk_lock_min"] == tm.BASE["lock_thr"] == 8
    assert d["docks"] == tm.default_docks(W, H)
    assert regmap.docks(img)[0] == (0, 36, 20, 47)
    assert regmap.docks(regmap.defaults()) == regmap.docks(regmap.defaults(1280, 1024))
    assert tm.from_image(img, W, H) == d


def test_chipout_difference_is_named():
    outs, _ = model_loop({"width": W, "height": H, "frames": 2})
    a = outs[1]
    b = dataclasses.replace(a, records={**a.records, "ppir": [None, None]})
    assert a == a and a.diff(b).startswith("records['ppir']")
    c = dataclasses.replace(a, ir=[(x + 1, y) for x, y in a.ir])
    assert a.diff(c).startswith("ir[") or not any(len(x) for x, _ in a.ir)


def test_short_vblank_is_refused():
    t = ChipTiming(CameraTiming(fv_pre=4, hblank=8, fv_post=4, vblank=40), RC5_SCALED)
    with pytest.raises(ValueError, match="vblank"):
        ChipModel(W, H, None, t)


# ---------------------------------------------------------------- RTL
def test_rtl_chip_closed_loop(sim, tmp_path):
    """RTL in the loop (tb.chip.run_loop with the scripted stand-in): every frame's stages
    and records scored by the bench; the ChipOut sequence equals the model-in-loop one (so
    the loop renders the same frames from both); the three robots lock in frame 0 and the
    PPIR runs; each commanded robot's pin decodes to the commands sent, in order."""
    scen = {"width": W, "height": H, "frames": 3 if sim == "icarus" else 4}
    outs, lp = run_loop(scen, sim, tmp_path, feeder="tests.test_chip:ScriptedLoop",
                        return_feeder=True)
    want, lp_m = model_loop(scen)
    assert len(outs) == len(want) == scen["frames"]
    for k, (a, b) in enumerate(zip(outs, want)):
        assert a.diff(b) is None, f"frame {k}: {a.diff(b)}"
    assert lp.log == lp_m.log
    rb = outs[0].records["tracker"]["robots"]
    assert [r["locked"] for r in rb] == [1, 1, 1]
    assert all(p is not None for p in outs[1].records["ppir"])
    assert any(o.records["formation"][r]["send"] for o in outs for r in range(3))
    period = TIMING.period(W, H)
    half = TIMING.rc5.HALF_BIT_CLKS
    for r in range(3):
        sent = []                   # what the chip decided to send robot r, in time order
        for k, o in enumerate(outs):
            host = lp.written[k][f"ir_cmd{r}"]
            if host >> 4 & 1:
                sent.append(host & 0xF)
            elif o.records["formation"][r]["send"]:
                sent.append(o.records["formation"][r]["cmd"])
        rx = decode_pin(outs, r, TIMING, period)
        got = [f.command for f in rx.frames]
        # the last frame's command may be cut off by the end of the run
        assert got == [rc5.code6(c) for c in sent][:len(got)] and len(got) >= len(sent) - 1, \
            (r, got, sent)
        assert [f.toggle for f in rx.frames] == [i % 2 for i in range(len(got))]
        s_per_clock = 889e-6 / half
        end = len(outs) * period
        assert all(j.t_start > (end - 40 * half) * s_per_clock for j in rx.rejected), rx.rejected


def test_rtl_chip_tracker_register_mid_frame(sim, tmp_path):
    """A tracker register written in mid-frame counts from the next frame, never half a
    frame: the lock threshold lowered during frame 0's last row (before the tracker decides
    at the frame's end) locks nobody in frame 0 and all three in frame 1; the lost threshold
    raised during frame 1 flags them lost in frame 2, not in frame 1."""
    d = docks_px(W, H)
    frames = np.stack([bayer(W, H, d, seed=30 + i) for i in range(3)])
    last_row = CameraTiming(fv_pre=4, hblank=8).fv_pre + (H - 1) * (W + 8)
    mids = [{"name": "trk_lock_min", "value": 6, "at": last_row},
            {"name": "trk_lost_min", "value": 60000, "at": 100}]
    r = run_chip(sim, frames, tmp_path, timing=TIMING, settings={"trk_lock_min": 60000},
                 mid_writes=mids)
    rb = [o.records["tracker"]["robots"] for o in r["outs"]]
    counts = [[x["count"] for x in f] for f in rb]
    assert min(counts[0]) > 6, counts
    assert [x["locked"] for x in rb[0]] == [0, 0, 0]
    assert [x["locked"] for x in rb[1]] == [1, 1, 1] and not any(x["lost"] for x in rb[1])
    assert [x["lost"] for x in rb[2]] == [1, 1, 1]
    assert r["frames"] == 3 and r["err"] == 0


@pytest.mark.icarus_slow
def test_rtl_chip_ppir_settings(sim, tmp_path):
    """The PPIR settings from the register map, not their defaults (n 2, triangle 1 for
    follower 1, beta 75: bit 4 clear where the default 95 has it set): the robots docked in
    two frames, every stage and record scored by the bench, both followers' PPIR results in
    frame 1 with those settings. Then frame 2 with triangle for follower 2 only (ppir_tri 2)
    and beta 100 (bit 5 set, clear in 75 and 95), and docking area 1's y1 one row up to 46
    (its bit 0 clear, set in the default 47: the overlay draws the area's bottom edge a row
    higher). Verilator in the default run, Icarus in make slow; make mutate: chip (a bit of
    the PPIR's beta register stuck, the triangle flags crossed, beta's bits crossed, a bit of
    the overlay's docking rectangle stuck)."""
    d = docks_px(W, H)
    frames = np.stack([bayer(W, H, d, seed=40 + i) for i in range(3)])
    x1, y1 = regmap.docks(regmap.defaults(W, H))[1][2:]
    assert y1 == 47
    r = run_chip(sim, frames, tmp_path, timing=TIMING,
                 settings={"ppir_n": 2, "ppir_tri": 1, "ppir_beta": 75},
                 writes=[{}, {}, {"ppir_tri": 2, "ppir_beta": 100,
                                  "dock1_p1": (46 << 16) | x1}])
    assert r["frames"] == 3 and r["err"] == 0
    assert [x["locked"] for x in r["outs"][0].records["tracker"]["robots"]] == [1, 1, 1]
    assert all(p is not None for p in r["outs"][1].records["ppir"])
    # frame 2: both followers beside the leader (Rh > 0: the triangle flag and beta count)
    assert all(p is not None and p["rh"] > 0 for p in r["outs"][2].records["ppir"]), \
        r["outs"][2].records["ppir"]


@pytest.mark.icarus_slow
def test_rtl_chip_follower_ahead(sim, tmp_path):
    """Two clean frames of blue rectangles on a dark ground: the three robots lock in their
    docks, then both followers move up out of line with the leader
    (d' > 0, so their Rv > 0, the formation controller's longitudinal input). Every stage and
    record scored by the bench. Verilator in the default run, Icarus in make slow; make
    mutate: chip (robot 1's ymax on its way to ppir_meas, each follower's Rv on its way to the
    formation controller, a bit of robot 1's window on its way to the overlay)."""
    yy, xx = np.mgrid[0:H, 0:W]
    blue_site = (yy % 2 == 1) & (xx % 2 == 0)                  # GRBG: B on odd rows

    def raw_frame(boxes):
        f = np.full((H, W), 300, np.int64)
        for x0, x1, y0, y1 in boxes:
            box = (xx >= x0) & (xx <= x1) & (yy >= y0) & (yy <= y1)
            f[box] = np.where(blue_site[box], 3500, 300)
        return f
    frames = np.stack([raw_frame([(2, 10, 39, 45), (21, 29, 39, 45), (48, 56, 39, 45)]),
                       raw_frame([(2, 10, 39, 45), (21, 29, 30, 36), (48, 56, 29, 35)])])
    r = run_chip(sim, frames, tmp_path, timing=TIMING)
    assert r["frames"] == 2 and r["err"] == 0
    assert [x["locked"] for x in r["outs"][0].records["tracker"]["robots"]] == [1, 1, 1]
    # robot 1's window in frame 1 (drawn by the overlay: locked in frame 0) ends on a column
    # whose bit 3 is clear (the docking area's 41 has it set)
    assert not r["outs"][1].records["tracker"]["robots"][1]["rx1"] & 8
    p1, p2 = r["outs"][1].records["ppir"]
    assert p1 is not None and p1["rv"] > 0, p1
    assert p2 is not None and p2["rv"] > 0, p2


@pytest.mark.full
@pytest.mark.icarus_full
@pytest.mark.timeout(3600)
def test_rtl_chip_full_frame(sim, tmp_path):
    """One 1280x1024 frame (the default scene's robots in the docking areas) through the
    whole chip at the RC-5 timing of Y's 77 MHz clock; every stage and record scored. The
    longest chain, so this is the default run's one Icarus full frame (tests/conftest.py)."""
    from tests.test_tracker import dock_centres, scene
    frames = scene(1280, 1024, dock_centres(1280, 1024), seed=10).bayer("GRBG")[None]
    t = ChipTiming(CameraTiming(fv_pre=8, hblank=32, fv_post=8, vblank=0), rc5.Timing())
    r = run_chip(sim, frames[:1], tmp_path, timing=t,
                 writes=[{"ir_cmd0": 0x10 | rc5.command_index("start")}])
    out = r["outs"][0]
    assert [x["locked"] for x in out.records["tracker"]["robots"]] == [1, 1, 1]
    assert len(out.ir[0][0]) > 0 and out.records["formation"][1]["phase"] == "docking"
    assert r["err"] == 0 and GAP > 0


def test_formation_record_is_the_formation_benchs():
    """The chip bench records the controller's outputs as tb/formation does (one format)."""
    from tb.formation.test_formation import SPEC, expected_row
    from models.chip import FC_SPEC, formation_dicts, formation_row
    assert FC_SPEC == SPEC
    outs, _ = model_loop({"width": W, "height": H, "frames": 2})
    fc = outs[1].records["formation"]
    assert formation_row(fc) == expected_row(fc)
    assert formation_dicts(formation_row(fc), fc[0]["clock"]) == fc


def test_rtl_chip_security_mode(sim, tmp_path):
    """The chip built with OPC (SECURITY = 1): OPC's motion marks (a tap, scored) painted
    white in the overlay, which then takes each pixel when its motion mark leaves OPC (the
    tracker's marks wait in a FIFO); bands at 1500..4095, K 4 (the robots' bright bodies).
    Frame 0 has no page to compare with (no marks); the robots move by 5 pixels a frame."""
    d = docks_px(W, H)
    seq = [d, [(u + 3, v - 4) for u, v in d], [(u + 6, v - 8) for u, v in d]]
    frames = np.stack([bayer(W, H, t, seed=40 + i) for i, t in enumerate(seq)])
    bands = {f"opc_lo_{c}": 1500 for c in "rgb"}
    r = run_chip(sim, frames, tmp_path, timing=TIMING, settings=bands, security=True)
    white = [(o.overlay == 4095).all(-1).sum() for o in r["outs"]]
    assert white[1] > white[0] + 100 and white[2] > white[0] + 100, white
    assert r["frames"] == 3 and r["err"] == 0
