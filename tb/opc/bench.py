"""The OPC bench (tb/opc/tb_opc.v on the video-pipeline kit): one place that names its top
for the tests and the CLI, and plays RGB frames through it."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from models.opc import Opc, min_vblank, pack_rgb
from tb.kit import BenchTop, run_video

TOP = BenchTop("opc", rtl=("regmap", "opc", "noise_filter", "stream_window"), cam_rx=False)


def run_marks(sim: str, model: Opc, rgb: np.ndarray, run_name: str = "cli") -> np.ndarray:
    """Play (F, H, W, 3) 12-bit RGB frames through tb_opc on ``sim`` (K and the bands from the
    model, written to the register map before frame 0); the kit scores every mark against the
    model, values and clocks, and raises on any difference. Returns the RTL's (F, H, W) marks."""
    f, h, w, _ = rgb.shape
    with tempfile.TemporaryDirectory() as td:
        td = Path(td)
        run_video(sim, TOP, model, pack_rgb(rgb), td, run_name=run_name, max_frames=f,
                  mon_in=False, reg_writes=model.reg_writes(0),
                  save_output=str(td / "marks.npy"),
                  timing={"hblank": 8, "fv_pre": 2, "fv_post": 2, "vblank": min_vblank(w) + 8})
        return np.load(td / "marks.npy")[..., 0].astype(np.uint8)
