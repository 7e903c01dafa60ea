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

    def edge_clocks(self) -> tuple[int | None, int | None]:
        """The first and the last sample's clock (None, None without samples)."""
        if not len(self):
            return None, None
        return int(self.cycle[0]), int(self.cycle[-1])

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


def record_dtype(data_bits: int) -> np.dtype:
    """A structured dtype laid over one monitor record (views, no copy): ``lo``, the record's
    first 8 bytes (the data's low bytes, and for data of fewer than 8 bytes the bytes after it:
    mask with :func:`data_mask`), ``x``, ``y``, ``flags`` and ``cycle``."""
    nbytes = record_bytes(data_bits)
    db = nbytes - 9
    return np.dtype({"names": ["lo", "x", "y", "flags", "cycle"],
                     "formats": ["<u8", "<u2", "<u2", "u1", "<u4"],
                     "offsets": [0, db, db + 2, db + 4, db + 5], "itemsize": nbytes})


def data_mask(data_bits: int) -> int:
    """The bits of a record's ``lo`` word that belong to its data field."""
    db = record_bytes(data_bits) - 9
    return (1 << (8 * min(db, 8))) - 1


def read_capture(path: Path | str, data_bits: int, start_byte: int = 0,
                 complete_only: bool = False) -> Capture:
    """Parse a monitor file (from byte ``start_byte``; use it to read only new samples).

    ``complete_only``: the file is still being written (tb.video.LiveScore); ignore a partial
    record at its end instead of calling the file truncated."""
    nbytes = record_bytes(data_bits)
    raw = np.fromfile(path, dtype=np.uint8, offset=start_byte)
    if complete_only:
        raw = raw[:raw.size - raw.size % nbytes]
    if raw.size % nbytes:
        raise CaptureError(f"{path}: {raw.size} bytes is not a whole number of {nbytes}-byte "
                           "records (truncated, or written with another data width)")
    return decode_records(raw.reshape(-1, nbytes), data_bits, path)


def read_records(path: Path | str, data_bits: int, start_byte: int = 0) -> "RawCapture":
    """A monitor file's records as they are (:class:`RawCapture`: decoded, with every check
    of :func:`read_capture`, when a field is first used; the scoreboard compares them
    undecoded)."""
    nbytes = record_bytes(data_bits)
    raw = np.fromfile(path, dtype=np.uint8, offset=start_byte)
    if raw.size % nbytes:
        raise CaptureError(f"{path}: {raw.size} bytes is not a whole number of {nbytes}-byte "
                           "records (truncated, or written with another data width)")
    return RawCapture(raw.reshape(-1, nbytes), data_bits, path)


def decode_records(rec: np.ndarray, data_bits: int, path: Path | str = "records") -> Capture:
    """Monitor records ((N, record_bytes) uint8, as in the file) -> :class:`Capture`, with
    every check of :func:`read_capture` (``path`` names them in the errors)."""
    nbytes = record_bytes(data_bits)
    db = nbytes - 9                                  # data field bytes
    rec = np.ascontiguousarray(rec, np.uint8).reshape(-1, nbytes)
    n = rec.shape[0]
    rv = rec.reshape(-1).view(record_dtype(data_bits))
    flags = rv["flags"]
    if n and (flags & 0xF0).any():
        k = int(np.nonzero(flags & 0xF0)[0][0])
        raise CaptureError(f"{path}: record {k} has unknown flag bits (corrupt file, or written "
                           "with another data width)")
    cyc = rv["cycle"].astype(np.int64)
    if n and (flags & 8).any():
        k = int(np.nonzero(flags & 8)[0][0])
        what = " and ".join(nm for nm, b in (("sof", 1), ("eol", 2)) if flags[k] & b)
        raise CaptureError(f"{path}: clock {int(cyc[k])}: {what} high while valid is low (the "
                           "rule: sof and eol only with a valid sample; stream_monitor.v)")
    if n and (flags & 4).any():
        k = int(np.nonzero(flags & 4)[0][0])
        raise CaptureError(f"{path}: sample {k} (clock {int(cyc[k])}) has X or Z bits: an "
                           "unknown value reached the monitor")
    if n > 1 and (cyc[1:] <= cyc[:-1]).any():
        k = int(np.nonzero(cyc[1:] <= cyc[:-1])[0][0])
        raise CaptureError(f"{path}: clock numbers do not increase at record {k + 1} (corrupt "
                           "file, or written with another data width)")
    x = rv["x"].astype(np.int64)
    y = rv["y"].astype(np.int64)
    nw = max(1, (data_bits + 63) // 64)             # uint64 words per sample
    nb = min(db, 8 * nw)
    if nw == 1:                                      # the common case: one word, (N,)
        data = rv["lo"] & np.uint64(data_mask(data_bits))
        wide = db > 8 and rec[:, 8:db].any()
        top = data_bits < 64 and (data >> np.uint64(data_bits)).any()
    else:
        d8 = np.zeros((n, 8 * nw), np.uint8)
        d8[:, :nb] = rec[:, :nb]
        data = d8.view("<u8").reshape(n, nw)
        top_bits = data_bits - 64 * (nw - 1)
        wide = bool(rec[:, nb:db].any())
        top = top_bits < 64 and (data[:, -1] >> np.uint64(top_bits)).any()
    if n and (top or wide):
        raise CaptureError(f"{path}: data wider than {data_bits} bits (written with another "
                           "data width?)")
    return Capture(cyc, (flags & 1) == 1, (flags & 2) == 2, y, x, data)


class RawCapture(Capture):
    """A capture kept as its monitor records ((N, record_bytes) uint8, the file's bytes):
    decoded by :func:`decode_records`, with all of its checks, the first time a field is
    used. The live scoreboard (tb/video.py: LiveScore) keeps frames this way, and
    tb/scoreboard.py compares the records with the model's at once (``records_match``); only
    a capture that differs is decoded."""

    def __init__(self, records: np.ndarray, data_bits: int, path: Path | str = "records"):
        self.records = records
        self.data_bits = data_bits
        self.path = path
        self._dec: Capture | None = None

    def decoded(self) -> Capture:
        if self._dec is None:
            self._dec = decode_records(self.records, self.data_bits, self.path)
        return self._dec

    cycle = property(lambda self: self.decoded().cycle)
    sof = property(lambda self: self.decoded().sof)
    eol = property(lambda self: self.decoded().eol)
    y = property(lambda self: self.decoded().y)
    x = property(lambda self: self.decoded().x)
    data = property(lambda self: self.decoded().data)

    def __len__(self) -> int:
        return int(self.records.shape[0])

    def __getitem__(self, sl) -> Capture:
        if isinstance(sl, slice):
            return RawCapture(self.records[sl], self.data_bits, self.path)
        return self.decoded()[sl]

    def view(self) -> np.ndarray:
        """The records as a structured array (:func:`record_dtype`; a view, no copy)."""
        rec = np.ascontiguousarray(self.records, np.uint8)
        return rec.reshape(-1).view(record_dtype(self.data_bits))

    def edge_clocks(self) -> tuple[int | None, int | None]:
        if not len(self):
            return None, None
        c = self.view()["cycle"]
        return int(c[0]), int(c[-1])

    @staticmethod
    def concat_raw(parts: "list[RawCapture]") -> "RawCapture":
        if len(parts) == 1:
            return parts[0]
        return RawCapture(np.concatenate([p.records for p in parts]), parts[0].data_bits,
                          parts[0].path)
