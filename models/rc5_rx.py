"""RC-5 receiver model: decodes an infrared pin from its edges alone (docs/algorithms.md §11).

Independent of the transmitter and its model (it imports neither, and shares no code with
rtl/rc5_tx.v or models/rc5.py): it knows only the RC-5 standard -- a half bit of 889 us,
14 bits MSB first (start bit 1, field bit, toggle, 5 address bits, 6 command bits), a 1 sent
as space then mark, a 0 as mark then space, marks made of carrier bursts.

Input: the pin's edges as times in seconds and the level after each edge (1 = IR on); the
level before the first edge is 0. What a receiver does with them:

1. **Demodulation** (what the TSOP-style receiver module does): carrier pulses closer than
   ``join_s`` (default 0.25 half bits) form one mark, from the first pulse's rising edge to the
   last one's falling edge. The carrier's frequency (median of rising-to-rising periods inside
   marks) must be inside ``carrier_hz`` (default 30..60 kHz, the band of the common 36-40 kHz
   receivers with margin); an unmodulated line is refused.
2. **Framing**: a space of ``idle_units`` half bits or more (default 6, the RC-5 trailer of
   Linux's ir-rc5-decoder) ends a frame.
3. **Timing tolerance** (as Linux's ir-rc5-decoder: every mark and space must be within half a
   unit of one or two units): a duration d is one half bit if 0.5 U <= d < 1.5 U, two if
   1.5 U <= d <= 2.5 U; anything else inside a frame rejects it ("timing"), a space longer than
   2.5 U but shorter than the idle space is a "gap".
4. **Manchester**: the half bits, preceded by the start bit's first half (a space the pin cannot
   show) and, if the frame ends in a space, closed by it, must pair up as (space, mark) = 1 or
   (mark, space) = 0; (space, space) or (mark, mark) rejects the frame ("manchester").
   28 half bits = 14 bits are needed ("length"), and the start and field bits must be 1
   ("start"; the SP-URC-81 codes are all 0x30xx, plain RC-5).

:func:`decode` returns the accepted frames and the rejected ones with their reason.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

__all__ = ["RxFrame", "Rejected", "Receiver", "decode", "UNIT_S"]

UNIT_S = 889e-6                     # RC-5 half bit


@dataclass(frozen=True)
class RxFrame:
    t_start: float                  # time of the first mark's rising edge (s)
    word: int                       # 14 bits

    @property
    def toggle(self) -> int:
        return (self.word >> 11) & 1

    @property
    def address(self) -> int:
        return (self.word >> 6) & 0x1F

    @property
    def command(self) -> int:
        return self.word & 0x3F

    @property
    def code16(self) -> int:
        """The SP-URC-81 style 16-bit hex code with toggle 0 (0x3000 + command)."""
        return self.word & ~0x0800


@dataclass(frozen=True)
class Rejected:
    t_start: float
    reason: str                     # "timing", "gap", "manchester", "length", "start", "carrier"
    detail: str


@dataclass
class Receiver:
    unit_s: float = UNIT_S
    tolerance: float = 0.5          # of a unit, on every mark and space
    join_s: float | None = None     # default 0.25 unit
    idle_units: float = 6.0
    carrier_hz: tuple = (30e3, 60e3)
    frames: list = field(default_factory=list)
    rejected: list = field(default_factory=list)

    # ---- 1. demodulation: carrier bursts -> marks (start, end)
    def marks(self, t: np.ndarray, lv: np.ndarray) -> list[tuple[float, float, list[float]]]:
        join = self.unit_s * 0.25 if self.join_s is None else self.join_s
        rises, falls = [], []
        level = 0
        for ti, li in zip(t, lv):
            li = int(li)
            if li == level:
                continue
            (rises if li else falls).append(float(ti))
            level = li
        if level:                               # ends high: no falling edge seen
            falls.append(float("inf"))
        out: list[list] = []
        for r, f in zip(rises, falls):
            if out and r - out[-1][1] < join:
                out[-1][1] = f
                out[-1][2].append(r)
            else:
                out.append([r, f, [r]])
        return [(a, b, c) for a, b, c in out]

    def _units(self, d: float) -> int:
        u = d / self.unit_s
        tol = self.tolerance
        if 1 - tol <= u < 1 + tol and u < 1.5:
            return 1
        if 2 - tol <= u <= 2 + tol and u >= 1.5:
            return 2
        return 0

    # ---- 2..4
    def decode(self, t: Sequence[float], lv: Sequence[int]) -> "Receiver":
        t = np.asarray(t, float)
        lv = np.asarray(lv, int)
        if t.size and np.any(np.diff(t) < 0):
            raise ValueError("edge times must not decrease")
        mk = self.marks(t, lv)
        idle = self.idle_units * self.unit_s
        groups: list[list] = []
        for m in mk:
            if groups and m[0] - groups[-1][-1][1] < idle:
                groups[-1].append(m)
            else:
                groups.append([m])
        for g in groups:
            self._frame(g)
        return self

    def _frame(self, g: list) -> None:
        t0 = g[0][0]

        def reject(reason, detail):
            self.rejected.append(Rejected(t0, reason, detail))

        starts = [r for m in g for r in m[2]]
        per = []
        for m in g:
            per += list(np.diff(m[2]))
        if len(per) < 2:
            return reject("carrier", f"no carrier in {len(g)} mark(s)")
        f = 1.0 / float(np.median(per))
        lo, hi = self.carrier_hz
        if not lo <= f <= hi:
            return reject("carrier", f"carrier {f / 1e3:.1f} kHz outside {lo / 1e3:.0f}.."
                                     f"{hi / 1e3:.0f} kHz")
        del starts
        halves = [0]                            # the start bit's first half: a space
        for i, (a, b, _) in enumerate(g):
            if b == float("inf"):
                return reject("length", "the pin is still on at the end of the capture")
            n = self._units(b - a)
            if not n:
                return reject("timing", f"mark {i} lasts {(b - a) / self.unit_s:.2f} half bits")
            halves += [1] * n
            if i + 1 < len(g):
                s = g[i + 1][0] - b
                n = self._units(s)
                if not n:
                    u = s / self.unit_s
                    if u > 1 + self.tolerance and u > 2.5:
                        return reject("gap", f"space after mark {i} lasts {u:.2f} half bits")
                    return reject("timing", f"space after mark {i} lasts {u:.2f} half bits")
                halves += [0] * n
        if len(halves) % 2:
            halves.append(0)                    # the last bit's second half: a space
        if len(halves) != 28:
            return reject("length", f"{len(halves) // 2} bits, not 14")
        w = 0
        for k in range(14):
            a, b = halves[2 * k], halves[2 * k + 1]
            if a == b:
                return reject("manchester", f"bit {k}: half bits {a}{b}")
            w = (w << 1) | b
        if (w >> 12) != 0b11:
            return reject("start", f"start and field bits {(w >> 13) & 1}{(w >> 12) & 1}, not 11")
        self.frames.append(RxFrame(t0, w))


def decode(t: Sequence[float], lv: Sequence[int], **kw) -> Receiver:
    """Decode the pin's edges (times in seconds, level after each edge); see the module doc."""
    return Receiver(**kw).decode(t, lv)
