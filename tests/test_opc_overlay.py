"""White motion marks on the overlay stream in RTL (issue 10): tb/opc_overlay/tb_opc_overlay.v,
source (36-bit {R, G, B}) -> rtl/opc.v -> rtl/overlay.v, the RGB held in rtl/pixel_fifo.v until
each pixel's mark leaves opc, rtl/regmap.v driving opc's K and bands and the overlay's
enables. Scored per stage on both simulators (the tap after opc: {R, G, B, motion, 0, 0} as
the overlay takes it; the overlay's output), values and clocks, against
Chain(OpcTee(), Overlay(regs=True)) configured per frame from the register images; the
output frames saved as PNG (run_video save_png). Independently of the overlay's model: the
output is white exactly where the OPC model marks and the input colour elsewhere.
"""
from __future__ import annotations

import numpy as np

from models import regmap
from models.opc import Opc, min_vblank, pack_rgb
from models.overlay import EN_MOTION
from models.pipeline import Chain
from tb.kit import run_video
from tb.opc.bench import OVERLAY_TOP as TOP
from tb.opc.bench import overlay_chain
from tests.test_opc import blocks
W, H = 64, 12
TIMING = {"hblank": 4, "fv_pre": 1, "fv_post": 1, "vblank": min_vblank(W) + 2}
# frame 3: motion marks off in the overlay (ov_enable without bit 2), K 1 for opc
WRITES = [{"frame": 3, "name": "ov_enable", "value": 0x1FF & ~EN_MOTION},
          {"frame": 3, "name": "opc_k", "value": 1}]


def chain() -> Chain:
    return overlay_chain(Opc(slot_w=16))


def test_rtl_opc_overlay_white_marks(sim, tmp_path):
    rgb = blocks(5, 4, H, W, step=16, size=(8, 30))
    frames = pack_rgb(rgb)
    imgs = regmap.frame_images(WRITES, 4)
    marks = chain().stages[0].configure_frames(imgs).opc.marks(frames)
    assert marks[1:3].any() and marks[3].any() and not marks[0].any()
    png = tmp_path / "png"
    r = run_video(sim, TOP, chain(), frames.astype(np.uint64), tmp_path / "run", timing=TIMING,
                  reg_writes=WRITES, save_output=str(tmp_path / "out.npy"), save_png=str(png))
    assert [r[f"group{i}"]["frames"] for i in range(4)] == [1] * 4 and r["err"] == 0
    assert r["group0"]["taps"] == ["opc", "overlay", "source"]
    out = np.load(tmp_path / "out.npy").astype(np.int64)
    white = (out == 4095).all(-1)
    for f in range(3):                               # marks on: white exactly at the marks
        m = marks[f].astype(bool)
        assert (white[f] | ~m).all() and np.array_equal(out[f][~m], rgb[f][~m])
    assert np.array_equal(out[3], rgb[3]), "frame 3: motion layer off, the input picture"
    assert sorted(p.name for p in png.iterdir()) == [f"frame{i}.png" for i in range(4)]
