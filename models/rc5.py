"""RC-5 infrared transmitter: the command table and the clock-exact golden model of rtl/rc5_tx.v
(docs/algorithms.md §11, Yu 2011 3.5 and appendices A, B).

The command table (:data:`COMMANDS`) is the one place that maps the chip's commands to
SP-URC-81 buttons. The RTL's default ``CODES`` parameter, the bench's parameters and the table
in docs/algorithms.md are all made from it (:func:`codes_literal`, :func:`table_markdown`);
tests/test_rc5.py checks that rtl/rc5_tx.v's default and the docs agree with it.

RC-5 word (14 bits, MSB first): start bit 1, field bit 1, toggle, 5 address bits, 6 command
bits; the SP-URC-81 hex code is this word with two leading zeros (0x3000 = command 0, toggle 0).
Manchester: a 1 is space then mark, a 0 mark then space; the mark is the carrier.

Timing, all in clocks of the transmitter (:class:`Timing`, the RTL's parameters):
``CARRIER_CLKS`` clocks per carrier period, the carrier high for the first ``MARK_CLKS`` of
them; ``HALF_BIT_CLKS`` clocks per half bit; ``REPEAT_CLKS`` clocks from one frame's start to
the next one's at the earliest (the repeat interval while a command is held, and the spacing of
new commands). :meth:`Timing.physical` derives them from a clock frequency and the physical
values (RC-5: 36 kHz, 889 us, 113.778 ms; a third duty cycle).

Schedule (what the RTL does; see rtl/rc5_tx.v): ``send_i`` sampled high on edge e with a valid
command index makes that command pending from edge e + 1 (a later press before it starts
replaces it; an index >= N_CMDS is ignored and sets the sticky ``err_o``). A frame starts on
the first edge S that is *ready* (S >= previous start + REPEAT_CLKS, or any edge after reset)
and has a pending command (toggle flipped: a new key press) or ``hold_i`` high and a command
sent before (the same word again: a held key). The frame's state is written by edge S; the
output registers ``bb_o`` / ``ir_o`` then hold the value of offset k (clocks from the start)
after edge S + 1 + k, and ``frame_o`` / ``word_o`` are written by edge S.

Clock numbering as everywhere (docs/harness.md): an input driven for edge e is sampled by the
edge at which ``cycle`` holds e; a register written by edge e is recorded by a monitor on
clock e + 1. So a change of the outputs at offset k is recorded on clock S + k + 2
(:data:`EDGE_LATENCY`) and the frame record on clock S + 1 (:data:`FRAME_LATENCY`).
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

__all__ = ["COMMANDS", "BUTTON_CODES", "N_CMDS", "CMD_W", "ADDRESS", "BITS", "HALVES",
           "Timing", "word", "codes_literal", "table_markdown", "frame_levels", "Press",
           "schedule", "edges", "EDGE_LATENCY", "FRAME_LATENCY", "command_index", "code6"]

# The SP-URC-81 buttons (Yu 2011 Table A.1) that the command table uses: button -> hex code.
BUTTON_CODES = {"Stop": 0x3036, "Up": 0x3012, "Left": 0x3015, "Right": 0x3014,
                "1": 0x3001, "2": 0x3002, "3": 0x3003, "4": 0x3004, "5": 0x3005,
                "Play": 0x3032}

# THE command table: index (the RTL's cmd_i), name, meaning, button. Indices 0..3 are
# models.sbala's CMD_STOP, CMD_STRAIGHT, CMD_LEFT, CMD_RIGHT (and models.robot.CMDS).
COMMANDS: tuple[tuple[int, str, str, str], ...] = (
    (0, "stop", "stop both wheels", "Stop"),
    (1, "straight", "drive straight", "Up"),
    (2, "left", "arc left, radius 12 cm", "Left"),
    (3, "right", "arc right, radius 12 cm", "Right"),
    (4, "speed_5", "set speed 5 cm/s", "1"),
    (5, "speed_7", "set speed 7 cm/s", "2"),
    (6, "speed_10", "set speed 10 cm/s", "3"),
    (7, "speed_12", "set speed 12 cm/s", "4"),
    (8, "speed_15", "set speed 15 cm/s", "5"),
    (9, "start", "start (leave the docking area)", "Play"),
)
N_CMDS = len(COMMANDS)
CMD_W = 4                    # bits of cmd_i
ADDRESS = 0                  # RC-5 system address 0: TV
BITS = 14
HALVES = 2 * BITS
EDGE_LATENCY = 2             # output change at offset k of a frame started on edge S: clock S+k+2
FRAME_LATENCY = 1            # frame record of a frame started on edge S: clock S+1


def command_index(name: str) -> int:
    for i, n, _, _ in COMMANDS:
        if n == name:
            return i
    raise KeyError(f"unknown command {name!r}; the commands are "
                   f"{', '.join(c[1] for c in COMMANDS)}")


def code6(index: int) -> int:
    """The 6-bit RC-5 command of command ``index``."""
    return BUTTON_CODES[COMMANDS[index][3]] & 0x3F


def word(index: int, toggle: int, address: int = ADDRESS) -> int:
    """The 14-bit RC-5 word of command ``index``."""
    return (0b11 << 12) | ((toggle & 1) << 11) | ((address & 0x1F) << 6) | code6(index)


def codes_literal() -> str:
    """The RTL's ``CODES`` parameter: entry i in bits [6i+5:6i], as a sized Verilog literal."""
    v = 0
    for i in range(N_CMDS):
        v |= code6(i) << (6 * i)
    return f"{6 * N_CMDS}'h{v:0{(6 * N_CMDS + 3) // 4}X}"


def table_markdown() -> str:
    """The command table of docs/algorithms.md §11."""
    rows = ["| cmd_i | command | meaning | SP-URC-81 button | code (toggle 0) | RC-5 command |",
            "|---|---|---|---|---|---|"]
    for i, name, meaning, button in COMMANDS:
        rows.append(f"| {i} | `{name}` | {meaning} | {button} | 0x{word(i, 0):04X} | "
                    f"{code6(i)} |")
    return "\n".join(rows)


@dataclass(frozen=True)
class Timing:
    """The transmitter's timing parameters, in clocks (the RTL's parameter names)."""
    CARRIER_CLKS: int = 2139        # 77 MHz / 36 kHz
    MARK_CLKS: int = 713            # a third of the carrier period high
    HALF_BIT_CLKS: int = 68453      # 889 us at 77 MHz
    REPEAT_CLKS: int = 8760906      # 113.778 ms at 77 MHz

    def __post_init__(self):
        if self.CARRIER_CLKS < 2 or not 1 <= self.MARK_CLKS <= self.CARRIER_CLKS:
            raise ValueError(f"carrier: need CARRIER_CLKS >= 2 and 1 <= MARK_CLKS <= "
                             f"CARRIER_CLKS ({self})")
        if self.HALF_BIT_CLKS < 2:
            raise ValueError(f"HALF_BIT_CLKS must be >= 2 ({self})")
        if self.REPEAT_CLKS <= HALVES * self.HALF_BIT_CLKS:
            raise ValueError(f"REPEAT_CLKS must exceed a frame ({HALVES} half bits) ({self})")

    @staticmethod
    def physical(clk_hz: float, carrier_hz: float = 36000.0, half_bit_us: float = 889.0,
                 repeat_ms: float = 113.778, duty: float = 1 / 3) -> "Timing":
        p = int(round(clk_hz / carrier_hz))
        return Timing(CARRIER_CLKS=p, MARK_CLKS=max(1, int(round(p * duty))),
                      HALF_BIT_CLKS=int(round(half_bit_us * 1e-6 * clk_hz)),
                      REPEAT_CLKS=int(round(repeat_ms * 1e-3 * clk_hz)))

    def params(self) -> dict:
        return {"CARRIER_CLKS": self.CARRIER_CLKS, "MARK_CLKS": self.MARK_CLKS,
                "HALF_BIT_CLKS": self.HALF_BIT_CLKS, "REPEAT_CLKS": self.REPEAT_CLKS}


def frame_levels(w: int, t: Timing) -> np.ndarray:
    """Output value ``2 * bb + ir`` at every offset 0 .. 28 H of a frame (offset 28 H: idle)."""
    H, P, M = t.HALF_BIT_CLKS, t.CARRIER_CLKS, t.MARK_CLKS
    bits = np.array([(w >> (BITS - 1 - i)) & 1 for i in range(BITS)], np.int8)
    halves = np.empty(HALVES, np.int8)
    halves[0::2] = 1 - bits              # first half: the complement (1 = space then mark)
    halves[1::2] = bits
    bb = np.append(np.repeat(halves, H), np.int8(0))
    k = np.arange(bb.size, dtype=np.int64)
    ir = bb & ((k % P) < M).astype(np.int8)
    return (2 * bb + ir).astype(np.int8)


@dataclass(frozen=True)
class Press:
    """A stimulus event: on ``edge``, ``send`` pulses with command ``cmd`` (kind "send"), or
    ``hold_i`` takes ``value`` from this edge on (kind "hold")."""
    edge: int
    kind: str
    value: int


def schedule(events: Sequence[Press], first_edge: int, end_edge: int, t: Timing
             ) -> tuple[list[tuple[int, int]], bool]:
    """The frames the RTL sends: ``[(start edge S, word)]`` for starts before ``end_edge``,
    and the final ``err_o``. ``first_edge``: the first edge with reset low."""
    ev = sorted(events, key=lambda p: p.edge)
    sends = {}
    holds = []
    for p in ev:
        if p.kind == "send":
            sends[p.edge] = p.value
        elif p.kind == "hold":
            holds.append((p.edge, p.value))
        else:
            raise ValueError(f"unknown event kind {p.kind!r}")
    change = sorted({e for e in sends} | {e + 1 for e in sends} | {e for e, _ in holds})

    def hold_at(e):
        v = 0
        for he, hv in holds:
            if he <= e:
                v = hv
        return v

    ready_at = first_edge
    pend, pcmd, have = False, 0, False
    cur = 0x0800 | (0b11 << 12)          # reset word: toggle 1, so the first press sends 0
    err = False
    frames: list[tuple[int, int]] = []
    e = first_edge
    while e < end_edge:
        acted = False
        if e >= ready_at and (pend or (hold_at(e) and have)):
            if pend:
                cur = word(pcmd, ((cur >> 11) & 1) ^ 1)
                pend = False
            frames.append((e, cur))
            have = True
            ready_at = e + t.REPEAT_CLKS
            acted = True
        if e in sends:
            if sends[e] < N_CMDS:
                pend, pcmd = True, sends[e]
            else:
                err = True
            acted = True
        if acted:
            e += 1
            continue
        i = bisect.bisect_right(change, e)
        nxt = change[i] if i < len(change) else end_edge
        if ready_at > e:
            nxt = min(nxt, ready_at)
        e = max(nxt, e + 1)
    return frames, err


def edges(frames: Iterable[tuple[int, int]], t: Timing) -> tuple[np.ndarray, np.ndarray]:
    """Every change of ``{bb_o, ir_o}`` as records: the monitor clock and the new value
    ``2 * bb + ir``, in order."""
    clocks, vals = [], []
    for s, w in frames:
        lv = frame_levels(w, t)
        prev = np.concatenate([[0], lv[:-1]]).astype(np.int8)
        k = np.nonzero(lv != prev)[0]
        clocks.append(s + EDGE_LATENCY + k)
        vals.append(lv[k])
    if not clocks:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    return (np.concatenate(clocks).astype(np.int64), np.concatenate(vals).astype(np.int64))
