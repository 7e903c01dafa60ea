"""The ubibot video stream: camera timing, the frame-source file, and which clock each sample
is on.

Clock numbers are clk_gen's ``cycle`` at the rising edge on which a block takes a sample.
The HDL frame source (tb/hdl/frame_source.v) presents pixel (r, c) of frame f on clock

    first_cycle + f * frame_period(t) + t.fv_pre + r * (width + t.hblank) + c

and cam_rx (rtl/cam_rx.v) hands it to the next core CAM_RX_LATENCY clocks later. In stream
mode (:class:`Stimulus`, ``stream=True``) the source drives the stream pins itself, with seeded
idle clocks and an optional glitch (a line cut short); :func:`source_schedule` replays it.
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAGIC = 0x55424942          # "UBIB"
HEADER_WORDS = 16
NO_GLITCH = 0xFFFFFFFF
XS_DEFAULT = 0x9E3779B9    # xorshift32 state used for seed 0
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


@dataclass(frozen=True)
class Stimulus:
    """How the HDL frame source plays the frames besides the blanking (header words 9..15).

    ``stream``: drive the stream pins (valid / sof / eol / data) directly instead of the camera
    pins, so that any core can be fed without cam_rx. ``idle_thr`` / ``idle_max`` / ``seed``:
    stream mode only; before every sample sent, a xorshift32 draw ``s``; if ``s & 0xFFFF <
    idle_thr`` then ``1 + (s >> 16) % idle_max`` idle clocks come first (``idle_thr`` 65536:
    always, 0: never). ``glitch``: ``(frame, row, cut)``: the last ``cut`` pixels of that line
    are not sent (their clocks stay blank)."""

    stream: bool = False
    idle_thr: int = 0
    idle_max: int = 4
    seed: int = 0
    glitch: tuple[int, int, int] | None = None

    @staticmethod
    def idle_probability(p: float) -> int:
        """idle_thr for a probability p in [0, 1] of an idle run before a sample."""
        if not 0.0 <= p <= 1.0:
            raise ValueError(f"idle probability must be in [0, 1], got {p}")
        return int(round(p * 65536))

    def check(self, width: int, height: int, n_frames: int) -> None:
        if not 0 <= self.idle_thr <= 65536:
            raise ValueError(f"idle_thr must be 0..65536, got {self.idle_thr}")
        if self.idle_thr and not self.stream:
            raise ValueError("random idle clocks need stream mode (a camera line has none)")
        if not 1 <= self.idle_max <= 65535:
            raise ValueError(f"idle_max must be 1..65535, got {self.idle_max}")
        if not 0 <= self.seed < 2**32:
            raise ValueError(f"seed must be a 32-bit unsigned value, got {self.seed}")
        if self.glitch is not None:
            f, r, cut = self.glitch
            if not (0 <= f < n_frames and 0 <= r < height and 1 <= cut < width):
                raise ValueError(f"glitch {self.glitch} is outside the frames ({n_frames} x "
                                 f"{height} x {width}; cut 1..{width - 1})")

    def header_words(self) -> list[int]:
        g = self.glitch or (NO_GLITCH, 0, 0)
        return [int(self.stream), self.idle_thr, self.idle_max, self.seed, *g]


def idle_draws(n: int, stim: Stimulus) -> np.ndarray:
    """Idle clocks before each of n samples sent, as the HDL source draws them."""
    out = np.zeros(n, np.int64)
    if not stim.idle_thr or n == 0:
        return out
    s = stim.seed or XS_DEFAULT
    thr, imax = stim.idle_thr, stim.idle_max
    m = 0xFFFFFFFF
    for i in range(n):
        s ^= (s << 13) & m
        s ^= s >> 17
        s ^= (s << 5) & m
        if (s & 0xFFFF) < thr:
            out[i] = 1 + (s >> 16) % imax
    return out


def source_schedule(width: int, height: int, timing: CameraTiming, n_frames: int,
                    first_cycle: int, stim: Stimulus | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """What the source sends: ``(clocks, sent)``, both (n_frames, height, width); ``sent`` is
    False for the pixels a glitch cuts (their ``clocks`` are the blank clocks they would have
    had). Camera mode: the clock each pixel is on the camera pins (add CAM_RX_LATENCY for the
    cam_rx output); stream mode: the clock the next core takes it."""
    stim = stim or Stimulus()
    stim.check(width, height, n_frames)
    base = pixel_clocks(width, height, timing, n_frames, first_cycle)
    sent = np.ones(base.shape, bool)
    if stim.glitch is not None:
        f, r, cut = stim.glitch
        sent[f, r, width - cut:] = False
    if stim.idle_thr:
        idle = np.zeros(base.size, np.int64)
        idle[sent.reshape(-1)] = idle_draws(int(sent.sum()), stim)
        base = base + np.cumsum(idle).reshape(base.shape)
    return base, sent


def source_dtype(data_bits: int = 12) -> np.dtype:
    """Big-endian sample type of the frame-source file for up to 16-bit samples (wider ones
    are packed by :func:`pack_samples`)."""
    if not 1 <= data_bits <= 16:
        raise ValueError(f"source_dtype is for 1..16-bit samples, got {data_bits}")
    return np.dtype(">u1" if data_bits <= 8 else ">u2")


def pack_samples(values: np.ndarray, data_bits: int) -> bytes:
    """Samples as $fread reads them into a memory of data_bits-wide words: ceil(bits / 8)
    big-endian bytes each (1..64 bits)."""
    if not 1 <= data_bits <= 64:
        raise ValueError(f"the frame source takes 1..64-bit samples, got {data_bits}")
    v = np.asarray(values).reshape(-1)
    if data_bits <= 16:
        return v.astype(source_dtype(data_bits)).tobytes()
    nb = (data_bits + 7) // 8
    b = v.astype(np.uint64).astype(">u8").view(np.uint8).reshape(-1, 8)
    return b[:, 8 - nb:].tobytes()


def write_source_file(path: Path | str, frames: np.ndarray, timing: CameraTiming,
                      data_bits: int = 12, stim: Stimulus | None = None) -> int:
    """Write frames (H, W) or (F, H, W) for tb/hdl/frame_source.v; returns the word count
    (header words + pixels). The file is binary and big-endian: 16 header words of 32 bits,
    then ceil(data_bits / 8) bytes per pixel."""
    frames = np.asarray(frames)
    if frames.ndim == 2:
        frames = frames[None]
    if frames.ndim != 3:
        raise ValueError(f"frames must be (H, W) or (F, H, W), got shape {frames.shape}")
    timing.check()
    stim = stim or Stimulus()
    n, h, w = frames.shape
    stim.check(w, h, n)
    t = timing.resolved(w)
    if frames.size and (int(frames.min()) < 0 or int(frames.max()) >= (1 << data_bits)):
        raise ValueError(f"samples must fit in {data_bits} bits")
    header = np.array([MAGIC, w, h, n, t.fv_pre, t.hblank, t.fv_post, t.vblank, t.lead,
                       *stim.header_words()], ">u4")
    atomic_write(path, header.tobytes() + pack_samples(frames, data_bits))
    return HEADER_WORDS + frames.size
