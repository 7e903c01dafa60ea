"""Read what tb/hdl/stream_monitor.v recorded, in bulk, into numpy.

Each line is ``CCCCCCCCFFYYYYXXXXD..D``: clock, flags (bit 0 sof, bit 1 eol), row, column and
the sample's data bits, all hex, fixed width and byte-aligned, so the whole file is parsed as
one (N, line_length) byte array: digit pairs become bytes, fields are big-endian views.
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


def _bytes(rec: np.ndarray) -> np.ndarray:
    """(N, 2k) hex characters -> (N, k) bytes."""
    v = _VAL[rec]
    if (v == 255).any():
        bad = np.argwhere(v == 255)[0]
        raise CaptureError(f"non-hex character {chr(rec[bad[0], bad[1]])!r} in sample "
                           f"{bad[0]} (an X or Z value reached the monitor?)")
    return (v[:, 0::2] << 4) | v[:, 1::2]


def _be(b: np.ndarray, width: int) -> np.ndarray:
    """Big-endian unsigned ints from (N, k) bytes, k <= 8, as uint64 via a padded view."""
    n, k = b.shape
    pad = np.zeros((n, 8), np.uint8)
    pad[:, 8 - k:] = b
    return pad.view(">u8").reshape(n).astype(np.uint64)


def read_capture(path: Path | str, data_bits: int, start_byte: int = 0) -> Capture:
    """Parse a monitor file (from byte ``start_byte``; use it to read only new samples)."""
    nb = data_bytes(data_bits)
    line = record_bytes(data_bits)
    raw = np.fromfile(path, dtype=np.uint8, offset=start_byte)
    if raw.size % line:
        raise CaptureError(f"{path}: {raw.size} bytes is not a whole number of {line}-byte "
                           "records (truncated or written with another data width)")
    rec = raw.reshape(-1, line)
    if rec.size and not (rec[:, -1] == ord("\n")).all():
        raise CaptureError(f"{path}: malformed record (line ends are not where expected)")
    b = _bytes(rec[:, :-1])
    cyc = b[:, 0:4].copy().view(">u4").reshape(-1).astype(np.int64)
    flags = b[:, 4]
    y = b[:, 5:7].copy().view(">u2").reshape(-1).astype(np.int64)
    x = b[:, 7:9].copy().view(">u2").reshape(-1).astype(np.int64)
    data = _be(b[:, 9:9 + nb], nb) if nb <= 8 else None
    if data is None:
        raise CaptureError(f"data wider than 64 bits ({data_bits}) is not supported")
    return Capture(cyc, (flags & 1) == 1, (flags & 2) == 2, y, x, data)


def data_bytes(data_bits: int) -> int:
    return (data_bits + 7) // 8


def record_bytes(data_bits: int) -> int:
    """Characters per monitor line: 2 hex digits per byte of clock (4), flags (1), row (2),
    column (2) and data, plus the newline."""
    return 2 * (4 + 1 + 2 + 2 + data_bytes(data_bits)) + 1
