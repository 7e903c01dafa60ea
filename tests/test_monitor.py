"""The runtime register map (models/regmap.py, rtl/regmap.v, docs/registers.md) driving
colour_disc and the overlay: tb/monitor/tb_monitor.v (source -> colour_disc -> overlay, the
regmap written through the harness's write port), scored per frame against
Chain(MarkTee(regs=True), Overlay(regs=True)) configured from that frame's register image.

- writes between frames change the next frame exactly as the models say (mode, tolerances,
  boundary values, skip flags, overlay enables, a docking area), frame by frame;
- a write in mid-frame applies from the next frame, never to the rest of the current one;
- the table: one place of the defaults (colour_disc's and the overlay's models read it),
  docs/registers.md generated from it, writes refused when they do not fit.
Each RTL test first shows, on the models, that the writes change the expected frames, so a
register map that ignored them (or applied them at once) would fail.
"""
from __future__ import annotations

import numpy as np
import pytest

from models import regmap
from models.opc import pack_rgb
from models.overlay import MarkTee, Overlay
from models.pipeline import Chain
from models.stream import CameraTiming
from tb.kit import BenchTop, run_video
from tests.test_colour_disc import label_like

TOP = BenchTop("monitor", rtl=("regmap", "colour_disc", "overlay"), cam_rx=False,
               taps=("colour_disc",))
WINS = ((3, 2, 12, 9), (1, 1, 0, 0), (20, 10, 40, 30))
TIMING = {"hblank": 4, "fv_pre": 2, "fv_post": 2}
W, H = 32, 16


def chain() -> Chain:
    return Chain(MarkTee(regs=True), Overlay(windows=WINS, regs=True))


def expected(frames: np.ndarray, images: list[dict]) -> list[np.ndarray]:
    """The models' output of each frame under its register image."""
    return [chain().configure(img).values(pack_rgb(f)[None])[0] for f, img in
            zip(frames, images)]


def test_table_is_the_one_place_of_the_defaults():
    from models.colour_disc import DEFAULTS as CD
    from models.overlay import DEFAULT_DOCKS, DEFAULT_ENABLE
    d = regmap.defaults()
    assert CD == regmap.colour_disc_settings(d)
    assert CD["green_tol"] == (160, 384, 512, 640) and CD["mode"] == "adaptive"
    assert DEFAULT_ENABLE == d["ov_enable"] == 0x1FF
    assert DEFAULT_DOCKS == regmap.docks(d)
    # the reset image: word a at [a*32 +: 32]
    v = int(regmap.hdl_defaults().split("'h")[1], 16)
    for r in regmap.TABLE:
        assert (v >> (32 * r.addr)) & 0xFFFFFFFF == r.default, r.name
    assert regmap.main(["--check-docs"]) == 0, "docs/registers.md is stale"


def test_writes_are_checked_and_masked():
    with pytest.raises(ValueError, match="cd_green_tol0: 4096 does not fit its 12 bits"):
        regmap.encode("cd_green_tol0", 4096)
    with pytest.raises(ValueError, match="unknown register"):
        regmap.encode("cd_nonsense", 1)
    rf = regmap.RegFile()
    rf.write(0x04, 0xFFFFF)                  # the RTL drops the bits outside the field
    rf.write(0xEE, 5)                        # unmapped: ignored
    assert rf.live["cd_green_tol0"] == 0xFFF and rf.active["cd_green_tol0"] == 160
    assert rf.frame_start()["cd_green_tol0"] == 0xFFF


BETWEEN = [
    # frame 1: single threshold, other green tolerances, blue check off, dock 0 moved,
    # green marks off
    *[{"frame": 1, "name": n, "value": v} for n, v in (
        ("cd_mode", 0), ("cd_green_tol0", 40), ("cd_green_tol1", 90), ("cd_green_tol2", 300),
        ("cd_green_skip_b", 1), ("cd_blue_tstar1", 700), ("ov_enable", 0x1FE),
        ("dock0_p0", (2 << 16) | 4), ("dock0_p1", (13 << 16) | 27))],
    # frame 2: adaptive again, larger boundary values, only blue marks and windows
    *[{"frame": 2, "name": n, "value": v} for n, v in (
        ("cd_mode", 1), ("cd_green_tstar0", 900), ("cd_green_tstar1", 900),
        ("cd_blue_tol2", 100), ("ov_enable", 0x1C2))],
]


def test_rtl_writes_between_frames_change_the_next_frame(sim, tmp_path):
    frames = label_like(21, 3, H, W)
    imgs = regmap.frame_images(BETWEEN, 3)
    new = expected(frames, imgs)
    old = expected(frames, [regmap.defaults()] * 3)
    assert np.array_equal(new[0], old[0])
    assert (new[1] != old[1]).any(-1).sum() > 20 and (new[2] != old[2]).any(-1).sum() > 20
    assert (expected(frames[1:2], [imgs[2]])[0] != new[1]).any()
    r = run_video(sim, TOP, chain(), pack_rgb(frames).astype(np.uint64), tmp_path,
                  timing=TIMING, reg_writes=BETWEEN)
    assert [r[f"group{i}"]["frames"] for i in range(3)] == [1, 1, 1] and r["err"] == 0
    assert r["group0"]["taps"] == ["colour_disc", "overlay", "source"]


def test_rtl_mid_frame_write_applies_from_the_next_frame(sim, tmp_path):
    """ov_enable := 0 and cd_mode := single in the middle of frame 0 (the bench checks the
    write's clock is inside the frame); frame 0 keeps the defaults, frame 1 has them."""
    frames = label_like(22, 2, H, W)
    period = CameraTiming(**TIMING).frame_period(W, H)
    mid = [{"frame": 0, "name": "ov_enable", "value": 0, "at": period // 2},
           {"frame": 1, "name": "cd_mode", "value": 0, "at": period // 2}]
    imgs = regmap.frame_images(mid, 2)
    assert imgs[0] == regmap.defaults() and imgs[1]["ov_enable"] == 0
    new = expected(frames, imgs)
    at_once = expected(frames[:1], [{**regmap.defaults(), "ov_enable": 0}])[0]
    assert (at_once[H // 2:] != new[0][H // 2:]).any(), "the test could not see a mid-frame change"
    assert np.array_equal(new[1], frames[1]), "frame 1: every layer off, the input colour"
    tee = MarkTee(regs=True)
    single = tee.configure({**imgs[1], "cd_mode": 0}).values(pack_rgb(frames[1])[None])[0]
    assert (single[H // 2:] != tee.configure(imgs[1]).values(pack_rgb(frames[1])[None])[0][
        H // 2:]).any(), "frame 1's colour_disc tap could not see cd_mode applied at once"
    r = run_video(sim, TOP, chain(), pack_rgb(frames).astype(np.uint64), tmp_path,
                  timing=TIMING, reg_writes=mid)
    assert r["group1"]["frames"] == 1 and r["err"] == 0
