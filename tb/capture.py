"""Read what tb/hdl/stream_monitor.v recorded, in bulk, into numpy.

Each line is ``CCCCCCCCFYYYYXXXXD..D``: clock, flags (bit 0 sof, bit 1 eol), row, column and
the sample's data bits, all hex and fixed width, so the whole file is parsed as one
(N, line_length) byte array.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

_VAL = np.full(256, 255, np.uint8)
for _i, _c in enumerate(b"0123456789abcdef"):
    _VAL[_c] = _i
for _i, _c in enumerate(b"ABCDEF"):
    _VAL[_c] = 10 + _i


class CaptureError(ValueError):
    """A monitor file that cannot be parsed (corrupt, truncated, or unknown X/Z values)."""


@dataclass
class Capture:
    """Samples of one stream: one entry per valid clock, in the order they appeared."""

    cycle: np.ndarray   # int64 clock numbers
    sof: np.ndarray     # bool
    eol: np.ndarray     # bool
    y: np.ndarray       # int64
    x: np.ndarray       # int64
    data: np.ndarray    # uint64 raw data word

    def __len__(self) -> int:
        return int(self.cycle.size)

    def __getitem__(self, sl) -> "Capture":
        return Capture(self.cycle[sl], self.sof[sl], self.eol[sl], self.y[sl], self.x[sl],
                       self.data[sl])

    def fields(self, widths: list[int]) -> np.ndarray:
        """Split data into fields, most significant first: (N, len(widths)) int64."""
        out = np.empty((len(self), len(widths)), np.int64)
        shift = sum(widths)
        for i, w in enumerate(widths):
            shift -= w
            out[:, i] = (self.data >> np.uint64(shift)) & np.uint64((1 << w) - 1)
        return out


def _hexcols(block: np.ndarray) -> np.ndarray:
    v = _VAL[block]
    if (v == 255).any():
        bad = np.argwhere(v == 255)[0]
        raise CaptureError(f"non-hex character {chr(block[bad[0], bad[1]])!r} in sample "
                           f"{bad[0]} (an X or Z value reached the monitor?)")
    k = block.shape[1]
    if k <= 8:   # fits 32 bits: cheaper arithmetic
        w = (np.uint32(1) << (np.arange(k - 1, -1, -1, dtype=np.uint32) * np.uint32(4)))
        return (v.astype(np.uint32) @ w).astype(np.uint64)
    w = (np.uint64(1) << (np.arange(k - 1, -1, -1, dtype=np.uint64) * np.uint64(4)))
    return v.astype(np.uint64) @ w


def read_capture(path: Path | str, data_bits: int, start_byte: int = 0) -> Capture:
    """Parse a monitor file (from byte ``start_byte``; use it to read only new samples)."""
    nd = (data_bits + 3) // 4
    line = record_bytes(data_bits)
    raw = np.fromfile(path, dtype=np.uint8, offset=start_byte)
    if raw.size % line:
        raise CaptureError(f"{path}: {raw.size} bytes is not a whole number of {line}-byte "
                           "records (truncated or written with another data width)")
    rec = raw.reshape(-1, line)
    if rec.size and not (rec[:, -1] == ord("\n")).all():
        raise CaptureError(f"{path}: malformed record (line ends are not where expected)")
    cyc = _hexcols(rec[:, 0:8]).astype(np.int64)
    flags = _hexcols(rec[:, 8:9]).astype(np.int64)
    y = _hexcols(rec[:, 9:13]).astype(np.int64)
    x = _hexcols(rec[:, 13:17]).astype(np.int64)
    data = _hexcols(rec[:, 17:17 + nd])
    return Capture(cyc, (flags & 1) == 1, (flags & 2) == 2, y, x, data)


def record_bytes(data_bits: int) -> int:
    """Bytes per monitor line: 8 clock + 1 flags + 4 row + 4 column + data digits + newline."""
    return 8 + 1 + 4 + 4 + (data_bits + 3) // 4 + 1
