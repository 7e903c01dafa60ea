"""Timing claims checked from waveform dumps (VCD from Verilator, FST from Icarus).

The thesis states its timing as waveform observations ("the mark one clock after the pixel",
"ratios 8 clocks after the trigger"). This module reads a dump with pywellen and checks such
statements on the recorded signals, independently of the cocotb bench that produced it:

    d = Dump.find(run_dir)                       # dump.fst or dump.vcd
    s = d.sample("tb_demosaic.clk", ["tb_demosaic.s_valid", "tb_demosaic.m_valid"])
    stream_latency(s["tb_demosaic.s_valid"], s["tb_demosaic.m_valid"], offset=D, latency=2)

A *sample* is the value a signal holds just before a rising clock edge, i.e. what a register
clocked by that edge takes; samples are indexed by edge number (0 = first rising edge in the
dump).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


class ClaimFailed(AssertionError):
    """A timing claim does not hold on the dump; the message says where first."""


class Dump:
    """A waveform dump, signals addressed by full hierarchical name (``top.sub.sig``)."""

    def __init__(self, path: Path | str):
        import pywellen

        self.path = Path(path)
        if not self.path.exists():
            raise FileNotFoundError(f"no waveform dump at {self.path} (run with WAVES=1)")
        self._w = pywellen.Waveform(str(self.path))
        self._vars: dict = {}
        for v in self._w.all_vars():
            self._vars.setdefault(str(v.full_name), v)

    @staticmethod
    def find(run_dir: Path | str) -> "Dump":
        """The dump a bench left in its run folder (Icarus: dump.fst, Verilator: dump.vcd)."""
        run_dir = Path(run_dir)
        for name in ("dump.fst", "dump.vcd"):
            if (run_dir / name).exists() and (run_dir / name).stat().st_size:
                return Dump(run_dir / name)
        raise FileNotFoundError(f"no dump.fst or dump.vcd in {run_dir} (run with WAVES=1)")

    def names(self) -> list[str]:
        return sorted(self._vars)

    def _var(self, name: str):
        if name in self._vars:
            return self._vars[name]
        hits = [n for n in self._vars if n.endswith("." + name)]
        if len(hits) == 1:
            return self._vars[hits[0]]
        raise KeyError(f"{self.path.name}: no signal {name!r}"
                       + (f"; candidates {hits[:5]}" if hits else ""))

    def changes(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(times, values) of every change; values are ints, -1 where any bit is x or z."""
        sig = self._var(name).signal
        times, vals = [], []
        for t, v in sig:
            times.append(int(t))
            if isinstance(v, (int, np.integer)):
                vals.append(int(v))
            else:
                s = str(v)
                try:
                    vals.append(int(s, 2))
                except ValueError:
                    vals.append(-1)
        return np.array(times, np.int64), np.array(vals, np.int64)

    def rising_edges(self, clk: str) -> np.ndarray:
        t, v = self.changes(clk)
        prev = np.concatenate([[0], v[:-1]])
        return t[(v == 1) & (prev == 0)]

    def sample(self, clk: str, names: list[str]) -> dict[str, np.ndarray]:
        """Each signal's value just before every rising edge of ``clk`` (the sampled value)."""
        edges = self.rising_edges(clk)
        out = {"_edges": edges}
        for n in names:
            t, v = self.changes(n)
            idx = np.searchsorted(t, edges, side="left") - 1
            out[n] = np.where(idx >= 0, v[np.maximum(idx, 0)], -1)
        return out


@dataclass
class ClaimResult:
    claim: str
    holds: bool
    detail: str

    def __str__(self) -> str:
        return f"{'PASS' if self.holds else 'FAIL'}: {self.claim} -- {self.detail}"


def _edges_high(x: np.ndarray) -> np.ndarray:
    return np.nonzero(x == 1)[0]


def stream_latency(in_valid: np.ndarray, out_valid: np.ndarray, offset: int, latency: int,
                   claim: str = "") -> ClaimResult:
    """Output k is sampled exactly ``latency`` edges after input ``k + offset`` was sampled.

    Checks every output whose input k + offset exists (the flush tail is checked by
    :func:`one_per_clock`). Raises :class:`ClaimFailed` on the first violation.
    """
    ie, oe = _edges_high(in_valid), _edges_high(out_valid)
    n = min(len(oe), len(ie) - offset)
    if n <= 0:
        raise ClaimFailed(f"{claim}: no output/input pairs in the dump "
                          f"({len(ie)} inputs, {len(oe)} outputs, offset {offset})")
    lat = oe[:n] - ie[offset: offset + n]
    bad = np.nonzero(lat != latency)[0]
    if bad.size:
        k = int(bad[0])
        raise ClaimFailed(f"{claim}: output {k} came {int(lat[k])} clocks after input "
                          f"{k + offset}, not {latency} ({bad.size} of {n} differ)")
    return ClaimResult(claim, True, f"all {n} outputs {latency} clocks after input k+{offset}")


def one_per_clock(valid: np.ndarray, eol: np.ndarray | None = None, start: int = 0,
                  claim: str = "") -> ClaimResult:
    """From sample ``start`` on, valid samples come on consecutive clocks (no gap), or, with
    ``eol``, on consecutive clocks within every line."""
    e = _edges_high(valid)[start:]
    if e.size < 2:
        raise ClaimFailed(f"{claim}: fewer than two valid samples")
    gaps = np.diff(e)
    if eol is not None:
        line_end = eol[e[:-1]] == 1
        gaps = np.where(line_end, 1, gaps)
    bad = np.nonzero(gaps != 1)[0]
    if bad.size:
        k = int(bad[0])
        raise ClaimFailed(f"{claim}: gap of {int(gaps[k])} clocks after valid sample "
                          f"{k + start} ({bad.size} gaps)")
    return ClaimResult(claim, True, f"{e.size} samples, one per clock")


def pulse_latency(trigger: np.ndarray, result: np.ndarray, latency: int,
                  claim: str = "") -> ClaimResult:
    """Every trigger pulse (sampled high) is answered by ``result`` high exactly ``latency``
    edges later, and ``result`` is never high otherwise."""
    te, re_ = _edges_high(trigger), _edges_high(result)
    if te.size == 0:
        raise ClaimFailed(f"{claim}: no trigger in the dump")
    want = te + latency
    want = want[want < trigger.size]
    if not np.array_equal(np.sort(want), re_[: want.size]) or re_.size != want.size:
        miss = np.setdiff1d(want, re_)
        extra = np.setdiff1d(re_, want)
        raise ClaimFailed(f"{claim}: {miss.size} triggers without a result {latency} clocks "
                          f"later (first trigger edge {int(miss[0] - latency) if miss.size else '-'}), "
                          f"{extra.size} results at other clocks")
    return ClaimResult(claim, True, f"{te.size} triggers, each answered {latency} clocks later")
