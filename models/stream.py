"""The ubibot video stream: camera timing, the frame-source file, and which clock each sample
is on.

Clock numbers are clk_gen's ``cycle`` at the rising edge on which a block takes a sample.
The HDL frame source (tb/hdl/frame_source.v) presents pixel (r, c) of frame f on clock

    first_cycle + f * frame_period(t) + t.fv_pre + r * (width + t.hblank) + c

and cam_rx (rtl/cam_rx.v) hands it to the next core CAM_RX_LATENCY clocks later.
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAGIC = 0x55424942          # "UBIB"
HEADER_WORDS = 9
CAM_RX_LATENCY = 2          # camera pins -> cam_rx stream outputs, in clocks


@dataclass(frozen=True)
class CameraTiming:
    """Blanking of the replayed camera, in clocks (one pixel per clock while lval is high)."""

    fv_pre: int = 4         # fval high before the first line
    hblank: int = 16        # lval low between lines
    fv_post: int = 4        # fval high after the last line
    vblank: int = 0         # fval low after each frame; 0: use default_vblank(width)
    lead: int = 0           # idle clocks after start before the first frame

    def resolved(self, width: int) -> "CameraTiming":
        if self.vblank:
            return self
        return CameraTiming(self.fv_pre, self.hblank, self.fv_post, default_vblank(width),
                            self.lead)

    def frame_period(self, width: int, height: int) -> int:
        t = self.resolved(width)
        return (t.fv_pre + height * width + (height - 1) * t.hblank + t.fv_post + t.vblank)

    def check(self) -> None:
        for name in ("fv_pre", "hblank", "fv_post", "vblank", "lead"):
            v = getattr(self, name)
            if not isinstance(v, (int, np.integer)) or v < 0:
                raise ValueError(f"camera timing {name} must be a non-negative integer, got {v!r}")


def default_vblank(width: int) -> int:
    """Vertical blanking long enough for any 5x5 window core to flush (> 2 lines + margin)."""
    return 3 * width + 64


def pixel_clocks(width: int, height: int, timing: CameraTiming, n_frames: int = 1,
                 first_cycle: int = 0) -> np.ndarray:
    """(n_frames, height, width) int64: the clock each pixel is on the camera pins."""
    t = timing.resolved(width)
    r = np.arange(height, dtype=np.int64)[:, None]
    c = np.arange(width, dtype=np.int64)[None, :]
    one = t.fv_pre + r * (width + t.hblank) + c
    f = np.arange(n_frames, dtype=np.int64)[:, None, None] * t.frame_period(width, height)
    return first_cycle + f + one[None]


def atomic_write(path: Path | str, data: bytes) -> None:
    """Write a file so that a reader never sees it half-written."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)      # as open() would have made it, not mkstemp's 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def source_dtype(data_bits: int = 12) -> np.dtype:
    """Big-endian sample type of the frame-source file: $fread fills a memory of
    data_bits-wide words from ceil(data_bits / 8) bytes each (1 or 2 here)."""
    if not 1 <= data_bits <= 16:
        raise ValueError(f"the frame source takes 1..16-bit samples, got {data_bits}")
    return np.dtype(">u1" if data_bits <= 8 else ">u2")


def write_source_file(path: Path | str, frames: np.ndarray, timing: CameraTiming,
                      data_bits: int = 12) -> int:
    """Write frames (H, W) or (F, H, W) for tb/hdl/frame_source.v; returns the word count
    (header words + pixels). The file is binary and big-endian: 9 header words of 32 bits,
    then ceil(data_bits / 8) bytes per pixel."""
    frames = np.asarray(frames)
    if frames.ndim == 2:
        frames = frames[None]
    if frames.ndim != 3:
        raise ValueError(f"frames must be (H, W) or (F, H, W), got shape {frames.shape}")
    timing.check()
    n, h, w = frames.shape
    t = timing.resolved(w)
    if frames.size and (frames.min() < 0 or frames.max() >= (1 << data_bits)):
        raise ValueError(f"samples must fit in {data_bits} bits")
    header = np.array([MAGIC, w, h, n, t.fv_pre, t.hblank, t.fv_post, t.vblank, t.lead], ">u4")
    atomic_write(path, header.tobytes() + frames.astype(source_dtype(data_bits)).tobytes())
    return HEADER_WORDS + frames.size
