"""The OPC benches on the video-pipeline kit: tb/opc/tb_opc.v (opc alone, TOP) and
tb/opc_overlay/tb_opc_overlay.v (opc -> overlay, OVERLAY_TOP), named once here for the tests
and the CLI; :func:`run_overlay` plays RGB frames through the second (ubibot motion)."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from models.opc import Opc, min_vblank, pack_rgb
from tb.kit import BenchTop, run_video

TOP = BenchTop("opc", rtl=("regmap", "opc", "noise_filter", "stream_window"), cam_rx=False)

# security mode as the chip feeds it: rtl/security.v, camera pins -> its own cam_rx ->
# demosaic -> opc (tb/security)
SECURITY_TOP = BenchTop("security", rtl=("security", "cam_rx", "demosaic", "regmap", "opc",
                                         "noise_filter", "stream_window"), cam_rx=True,
                        taps=("demosaic",), dut_cam=True)


def security_chain(model: Opc, pattern: str = "GRBG", algo: str = "linear"):
    """The model of tb/security: the demosaicker (the D5M phase, linear), then ``model``."""
    from models.demosaic import Demosaic
    from models.pipeline import Chain
    return Chain(Demosaic(pattern, algo), model)


# the security-mode monitor chain: opc -> overlay, the RGB waiting in rtl/pixel_fifo.v
OVERLAY_TOP = BenchTop("opc_overlay", rtl=("regmap", "opc", "noise_filter", "stream_window",
                                           "pixel_fifo", "overlay"), cam_rx=False,
                       taps=("opc",))


def overlay_chain(model: Opc):
    """The model of tb/opc_overlay: OpcTee (opc with the picture beside its marks), then the
    overlay with its settings from the register map."""
    from models.opc import OpcTee
    from models.overlay import Overlay
    from models.pipeline import Chain
    return Chain(OpcTee(slot_w=model.slot_w, k=model.k, bands=model.bands), Overlay(regs=True))


def run_overlay(sim: str, model: Opc, rgb: np.ndarray, run_name: str = "cli"
                ) -> tuple[np.ndarray, np.ndarray]:
    """Play (F, H, W, 3) 12-bit RGB frames through tb_opc_overlay on ``sim`` with the overlay's
    motion layer only (ov_enable = motion; K and the bands from the model, all written to the
    register map before frame 0); the kit scores the opc tap and the overlay's picture against
    the models, values and clocks, and raises on any difference. Returns the RTL's (F, H, W)
    marks (the tap) and (F, H, W, 3) 12-bit overlay pictures (the marks white)."""
    from models.overlay import EN_MOTION
    from tb.capture import read_capture
    f, h, w, _ = rgb.shape
    writes = model.reg_writes(0) + [{"frame": 0, "name": "ov_enable", "value": EN_MOTION}]
    with tempfile.TemporaryDirectory() as td:
        td = Path(td)
        r = run_video(sim, OVERLAY_TOP, overlay_chain(model), pack_rgb(rgb), td,
                      run_name=run_name, max_frames=f, mon_in=False, reg_writes=writes,
                      save_output=str(td / "picture.npy"),
                      timing={"hblank": 8, "fv_pre": 2, "fv_post": 2,
                              "vblank": min_vblank(w) + 8})
        pic = np.load(td / "picture.npy").astype(np.int64)
        tap = read_capture(Path(r["run_dir"]) / "tap_opc.bin", 39).fields([12, 12, 12, 1, 1, 1])
    return tap[:, 3].reshape(f, h, w).astype(np.uint8), pic
