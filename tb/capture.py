"""Read what tb/hdl/stream_monitor.v recorded, in bulk, into numpy.

Each sample is one fixed-size binary record (see the monitor's header): data (zero-extended),
column, row, flags, clock, least significant byte first. The file is read as one
(N, record_bytes) byte array and the fields are little-endian views: no parsing.

Data of up to 64 bits is one uint64 per sample (``Capture.data``, shape (N,)); wider data (a
record monitor's packed result fields, tb/records.py) is ``words`` uint64 per sample, least
significant word first (shape (N, words)). :meth:`Capture.fields` splits either into fields.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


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
    data: np.ndarray    # uint64 raw data word (N,); data wider than 64 bits: (N, words),
    #                     least significant word first

    def __len__(self) -> int:
        return int(self.cycle.size)

    def __getitem__(self, sl) -> "Capture":
        return Capture(self.cycle[sl], self.sof[sl], self.eol[sl], self.y[sl], self.x[sl],
                       self.data[sl])

    FIELDS = ("cycle", "sof", "eol", "y", "x", "data")

    @staticmethod
    def concat(parts: "list[Capture]") -> "Capture":
        """One capture of several read one after the other (an empty list: no samples)."""
        if not parts:
            z = np.zeros(0, np.int64)
            return Capture(z, z.astype(bool), z.astype(bool), z, z, z.astype(np.uint64))
        if len(parts) == 1:
            return parts[0]
        return Capture(*(np.concatenate([getattr(p, f) for p in parts])
                         for f in Capture.FIELDS))

    def fields(self, widths: list[int]) -> np.ndarray:
        """Split data into fields, most significant first: (N, len(widths)) int64 (each field
        at most 64 bits, a 64-bit one as its two's-complement int64; their sum may exceed 64
        when the data does)."""
        for w in widths:
            if not 1 <= w <= 64:
                raise ValueError(f"field widths must be 1..64 bits, not {w}")
        out = np.empty((len(self), len(widths)), np.int64)
        shift = sum(widths)
        if self.data.ndim == 1:
            if shift > 64:
                raise ValueError(f"fields of {shift} bits from data of at most 64")
            for i, w in enumerate(widths):
                shift -= w
                out[:, i] = ((self.data >> np.uint64(shift)) & np.uint64((1 << w) - 1)
                             ).view(np.int64)
            return out
        words = self.data
        nw = words.shape[1]
        if shift > 64 * nw:
            raise ValueError(f"fields of {shift} bits from data of {64 * nw}")
        for i, w in enumerate(widths):
            shift -= w
            k, off = divmod(shift, 64)
            v = words[:, k] >> np.uint64(off)
            if off + w > 64:                       # the field straddles two words
                v = v | (words[:, k + 1] << np.uint64(64 - off))
            out[:, i] = (v & np.uint64((1 << w) - 1)).view(np.int64)
        return out


def record_bytes(data_bits: int) -> int:
    """Bytes per monitor record: 72 bits of clock/flags/row/column plus the data, in whole
    32-bit words."""
    return 4 * ((72 + data_bits + 31) // 32)


def read_capture(path: Path | str, data_bits: int, start_byte: int = 0,
                 complete_only: bool = False) -> Capture:
    """Parse a monitor file (from byte ``start_byte``; use it to read only new samples).

    ``complete_only``: the file is still being written (tb.video.LiveScore); ignore a partial
    record at its end instead of calling the file truncated."""
    nbytes = record_bytes(data_bits)
    db = nbytes - 9                                  # data field bytes
    raw = np.fromfile(path, dtype=np.uint8, offset=start_byte)
    if complete_only:
        raw = raw[:raw.size - raw.size % nbytes]
    if raw.size % nbytes:
        raise CaptureError(f"{path}: {raw.size} bytes is not a whole number of {nbytes}-byte "
                           "records (truncated, or written with another data width)")
    rec = raw.reshape(-1, nbytes)
    n = rec.shape[0]
    x = rec[:, db:db + 2].copy().view("<u2").reshape(n).astype(np.int64)
    y = rec[:, db + 2:db + 4].copy().view("<u2").reshape(n).astype(np.int64)
    flags = rec[:, db + 4]
    cyc = rec[:, db + 5:db + 9].copy().view("<u4").reshape(n).astype(np.int64)
    if n and (flags & 0xF0).any():
        k = int(np.nonzero(flags & 0xF0)[0][0])
        raise CaptureError(f"{path}: record {k} has unknown flag bits (corrupt file, or written "
                           "with another data width)")
    if n and (flags & 8).any():
        k = int(np.nonzero(flags & 8)[0][0])
        what = " and ".join(nm for nm, b in (("sof", 1), ("eol", 2)) if flags[k] & b)
        raise CaptureError(f"{path}: clock {int(cyc[k])}: {what} high while valid is low (the "
                           "rule: sof and eol only with a valid sample; stream_monitor.v)")
    if n and (flags & 4).any():
        k = int(np.nonzero(flags & 4)[0][0])
        raise CaptureError(f"{path}: sample {k} (clock {int(cyc[k])}) has X or Z bits: an "
                           "unknown value reached the monitor")
    if n > 1 and (np.diff(cyc) <= 0).any():
        k = int(np.nonzero(np.diff(cyc) <= 0)[0][0])
        raise CaptureError(f"{path}: clock numbers do not increase at record {k + 1} (corrupt "
                           "file, or written with another data width)")
    nw = max(1, (data_bits + 63) // 64)             # uint64 words per sample
    nb = min(db, 8 * nw)
    d8 = np.zeros((n, 8 * nw), np.uint8)
    d8[:, :nb] = rec[:, :nb]
    data = d8.view("<u8").reshape(n, nw)
    top_bits = data_bits - 64 * (nw - 1)
    if n and ((top_bits < 64 and (data[:, -1] >> np.uint64(top_bits)).any())
              or rec[:, nb:db].any()):
        raise CaptureError(f"{path}: data wider than {data_bits} bits (written with another "
                           "data width?)")
    if nw == 1:
        data = data.reshape(n)                       # the common case: one word, (N,)
    return Capture(cyc, (flags & 1) == 1, (flags & 2) == 2, y, x, data)
