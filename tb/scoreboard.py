"""Whole-frame, clock-for-clock comparison of a captured stream against the golden model.

The model predicts, for every output sample in raster order, its value (one or more channels)
*and* the clock it appears on. :func:`check_frames` compares the capture with that prediction;
on any difference it writes expected / actual / diff images and raises
:class:`ScoreboardMismatch` whose message names the first differing (frame, row, column,
channel, clock) and how many samples differ, and the model's expected signals as a VCD
(``<stem>-expected.vcd``, tb/waves.py) to open beside the simulator's dump.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from tb.capture import Capture, RawCapture, record_dtype


class ScoreboardMismatch(AssertionError):
    """RTL and model disagree; the message says where first and how often."""


@dataclass
class Expected:
    """Model prediction for F frames of H x W samples with C channels."""

    values: np.ndarray        # (F, H, W, C) int
    clocks: np.ndarray        # (F, H, W) int64
    channel_names: tuple[str, ...] = ("R", "G", "B")
    max_value: int = 4095
    signal_prefix: str = "m_"   # the bench's output names, for the expected VCD: m_valid, m_x,
    #                             m_r (the prefix and the channel name in lower case)

    @property
    def shape(self) -> tuple[int, int, int]:
        return self.values.shape[:3]


def _to8(img: np.ndarray, max_value: int) -> np.ndarray:
    img = np.asarray(img, np.float64)
    return np.clip(img * 255.0 / max(max_value, 1), 0, 255).astype(np.uint8)


def write_images(out_dir: Path, stem: str, expected: np.ndarray, actual: np.ndarray,
                 max_value: int) -> list[Path]:
    """expected / actual / diff PNGs of one frame ((H, W, C) or (H, W)); returns the paths."""
    from PIL import Image

    out_dir.mkdir(parents=True, exist_ok=True)
    diff = np.abs(expected.astype(np.int64) - actual.astype(np.int64))
    if diff.ndim == 3:
        diff = diff.max(axis=2)
    # any difference shows: amplified, at least mid grey
    dimg = np.where(diff > 0, np.clip(128 + diff * 127 // max(int(diff.max()), 1), 0, 255), 0)
    paths = []
    for name, img in (("expected", _to8(expected, max_value)), ("actual", _to8(actual, max_value)),
                      ("diff", dimg.astype(np.uint8))):
        if img.ndim == 3 and img.shape[2] == 1:
            img = img[:, :, 0]
        elif img.ndim == 3 and img.shape[2] > 4:
            # more than 4 fields (the unit benches' results): the fields side by side, one
            # grey image each (a PNG has at most 4 channels)
            img = np.concatenate([img[:, :, k] for k in range(img.shape[2])], axis=1)
        p = out_dir / f"{stem}-{name}.png"
        Image.fromarray(img).save(p)
        paths.append(p)
    return paths


@lru_cache(maxsize=2)
def _frame_records(h: int, w: int, data_bits: int) -> np.ndarray:
    """One frame's monitor records as the model has them, but for the data and the clocks
    (both zero): the row, the column and the flags (sof on the first sample, eol on the last
    of each line). Read-only; cached (a bench scores frames of one size)."""
    rec = np.zeros(h * w, record_dtype(data_bits))
    y, x = np.divmod(np.arange(h * w), w)
    rec["x"] = x
    rec["y"] = y
    rec["flags"] = np.where(x == w - 1, 2, 0)
    rec["flags"][0] |= 1
    rec.flags.writeable = False
    return rec


def records_match(exp: Expected, cap: RawCapture, field_widths: list[int],
                  check_clocks: bool = True) -> bool:
    """Whether a capture still in its monitor records holds exactly the records the model
    predicts: the count, and in every record the clock, the flags (sof, eol, nothing else),
    the row, the column and the data, which is the fields packed most significant first with
    every bit above them zero. Whole frames at once: the model's records are built byte for
    byte (the row, column and flags of a frame's records are cached per frame size) and
    compared with the capture's bytes (no decoding). True implies that :func:`check_frames`
    passes and that decoding the records (tb/capture.py) raises nothing; False says nothing
    (the caller runs the full comparison, which names the first difference). Without
    ``check_clocks`` the records' own clocks are taken, which must increase."""
    nf, h, w = exp.shape
    n = nf * h * w
    if len(cap) != n or cap.data_bits > 64 or sum(field_widths) > 64 or n == 0:
        return False
    vals = exp.values.reshape(n, -1)
    if vals.shape[1] != len(field_widths):
        return False
    packed = None
    for k, fw in enumerate(field_widths):
        v = vals[:, k]
        if v.dtype.kind in "iu" and fw < 63:
            if (v >> fw).any():                 # negative, or wider than the field
                return False
        elif int(v.min()) < 0 or int(v.max()) >= 1 << fw:
            return False                        # the fields cannot hold it: not a match
        field = v.astype(np.uint64)
        if packed is None:
            packed = field
        else:
            packed <<= np.uint64(fw)
            packed |= field
    if packed is None:                          # no fields: no data
        packed = np.zeros(n, np.uint64)
    if sum(field_widths) > cap.data_bits and (packed >> np.uint64(cap.data_bits)).any():
        return False                            # bits above the monitor's data width
    # the data field is data_bits <= 8 * (record bytes - 9) wide, and packed fits it: OR-ed
    # into the record's first 8 bytes (zero there in the template) it touches only the data
    tpl = _frame_records(h, w, cap.data_bits)
    rec = np.tile(tpl.view(np.uint8), nf).view(tpl.dtype)    # (a byte copy is the fast one)
    rec["lo"] |= packed
    got = np.ascontiguousarray(cap.records, np.uint8).reshape(-1)
    if check_clocks:
        clk = exp.clocks.reshape(-1)
        # the clocks the model gives, exactly (and increasing, which the reader requires)
        if int(clk.min()) < 0 or int(clk.max()) >= 1 << 32:
            return False
    else:
        clk = got.view(record_dtype(cap.data_bits))["cycle"]
    if n > 1 and not (clk[1:] > clk[:-1]).all():
        return False
    rec["cycle"] = clk
    return bool(np.array_equal(rec.view(np.uint8).reshape(-1).view(np.uint32),
                               got.view(np.uint32)))


def check_frames(exp: Expected, cap: Capture, field_widths: list[int], out_dir: Path,
                 stem: str = "mismatch", check_clocks: bool = True,
                 images: bool = True) -> dict:
    """Compare a capture with the prediction; raise :class:`ScoreboardMismatch` on difference
    (with expected / actual / diff images of the first differing frame and the expected
    signals as ``<stem>-expected.vcd``, unless ``images`` is false).

    A capture still in its monitor records (:class:`~tb.capture.RawCapture`, the live
    scoreboard's) is first compared record for record at once (:func:`records_match`); only
    if that finds a difference is it decoded and compared field by field below, which names
    the first difference.

    Returns a summary (samples, frames, first and last clock) when everything matches.
    """
    nf, h, w = exp.shape
    n = nf * h * w
    if isinstance(cap, RawCapture) and records_match(exp, cap, field_widths, check_clocks):
        first, last = cap.edge_clocks()
        return {"samples": n, "frames": nf, "first_clock": first, "last_clock": last}
    ey, ex = np.divmod(np.arange(h * w), w)
    ey = np.tile(ey, nf)
    ex = np.tile(ex, nf)
    problems: list[str] = []
    m = min(n, len(cap))

    if len(cap) != n:
        if len(cap) < n:
            k = len(cap)
            f, r, c = k // (h * w), ey[k], ex[k]
            problems.append(f"{n - len(cap)} of {n} samples missing; first missing is frame "
                            f"{f} row {r} column {c}, due on clock {int(exp.clocks.reshape(-1)[k])}")
        else:
            problems.append(f"{len(cap) - n} samples more than the {n} expected; first extra on "
                            f"clock {int(cap.cycle[n])} at row {int(cap.y[n])} column {int(cap.x[n])}")

    pos_bad = np.nonzero((cap.y[:m] != ey[:m]) | (cap.x[:m] != ex[:m]))[0]
    if pos_bad.size:
        k = int(pos_bad[0])
        problems.append(f"{pos_bad.size} samples out of raster order; first: sample {k} (frame "
                        f"{k // (h * w)}) is row {int(cap.y[k])} column {int(cap.x[k])}, expected "
                        f"row {ey[k]} column {ex[k]}, clock {int(cap.cycle[k])}")

    flat_vals = exp.values.reshape(n, -1)
    got = cap.fields(field_widths)[:m]
    val_bad = got != flat_vals[:m]
    bad_samples = np.nonzero(val_bad.any(axis=1))[0]
    if bad_samples.size:
        k = int(bad_samples[0])
        ch = int(np.nonzero(val_bad[k])[0][0])
        problems.append(
            f"{bad_samples.size} samples differ in value; first: frame {k // (h * w)} row {ey[k]} "
            f"column {ex[k]} channel {exp.channel_names[ch]} expected {int(flat_vals[k, ch])} got "
            f"{int(got[k, ch])} (clock {int(cap.cycle[k])})")

    flat_clk = exp.clocks.reshape(-1)
    clk_bad = np.zeros(0, np.int64)
    if check_clocks:
        clk_bad = np.nonzero(cap.cycle[:m] != flat_clk[:m])[0]
        if clk_bad.size:
            k = int(clk_bad[0])
            problems.append(
                f"{clk_bad.size} samples on the wrong clock; first: frame {k // (h * w)} row "
                f"{ey[k]} column {ex[k]} expected clock {int(flat_clk[k])} got {int(cap.cycle[k])} "
                f"({int(cap.cycle[k]) - int(flat_clk[k]):+d})")

    sof_exp = (ey == 0) & (ex == 0)
    eol_exp = ex == w - 1
    flag_bad = np.nonzero((cap.sof[:m] != sof_exp[:m]) | (cap.eol[:m] != eol_exp[:m]))[0]
    if flag_bad.size:
        k = int(flag_bad[0])
        problems.append(f"{flag_bad.size} samples with wrong sof/eol flags; first at row {ey[k]} "
                        f"column {ex[k]} (clock {int(cap.cycle[k])})")

    if problems and not images:
        raise ScoreboardMismatch("; ".join(problems))
    if problems:
        # images of the first frame that differs (missing samples shown as 0)
        k0 = int(bad_samples[0]) if bad_samples.size else (int(pos_bad[0]) if pos_bad.size else
                                                          min(m, n - 1))
        f0 = min(k0 // (h * w), nf - 1)
        act = np.zeros((h * w, flat_vals.shape[1]), np.int64)
        lo, hi = f0 * h * w, min((f0 + 1) * h * w, m)
        if hi > lo:
            act[: hi - lo] = got[lo:hi]
        paths = write_images(out_dir, f"{stem}-frame{f0}", exp.values[f0],
                             act.reshape(h, w, -1), exp.max_value)
        msg = "; ".join(problems) + f". Images: {', '.join(map(str, paths))}"
        first = min([int(a[0]) for a in (bad_samples, pos_bad, clk_bad, flag_bad) if a.size]
                    + [m])
        try:
            vcd = write_expected_frames_vcd(Path(out_dir) / f"{stem}-expected.vcd", exp,
                                            field_widths, min(first, n - 1))
            msg += f". Expected waves: {vcd}"
        except Exception as e:  # the report matters more than the picture
            msg += f". (expected waves not written: {e})"
        raise ScoreboardMismatch(msg)
    return {"samples": n, "frames": nf,
            "first_clock": int(cap.cycle[0]) if m else None,
            "last_clock": int(cap.cycle[m - 1]) if m else None}


VCD_MAX_SAMPLES = 20000   # samples written to the expected VCD (a window beyond that)


def write_expected_frames_vcd(path: Path, exp: Expected, field_widths: list[int], first: int = 0,
                              max_samples: int = VCD_MAX_SAMPLES) -> Path:
    """The expected valid, sof, eol, x, y and channels of a frame stream as a VCD (see
    tb/waves.py); a window of ``max_samples`` from a little before sample ``first`` when the
    frames are longer."""
    from tb.waves import Signal, window, write_expected_vcd

    nf, h, w = exp.shape
    n = nf * h * w
    lo, hi = window(n, first, max_samples)
    k = np.arange(lo, hi)
    y, x = np.divmod(k % (h * w), w)
    pre = exp.signal_prefix
    vals = exp.values.reshape(n, -1)[lo:hi]
    sigs = [Signal(pre + "sof", 1, (x == 0) & (y == 0)), Signal(pre + "eol", 1, x == w - 1),
            Signal(pre + "x", max(1, (w - 1).bit_length()), x),
            Signal(pre + "y", max(1, (h - 1).bit_length()), y)]
    sigs += [Signal(pre + name.lower(), fw, vals[:, c])
             for c, (name, fw) in enumerate(zip(exp.channel_names, field_widths))]
    return write_expected_vcd(path, exp.clocks.reshape(-1)[lo:hi], pre + "valid", sigs,
                              comment=f"expected samples {lo}..{hi - 1} of {n} "
                                      f"({nf} frames of {w}x{h})")
