"""RC-5 infrared link (algorithms §11): rtl/rc5_tx.v == models/rc5.py on every pin change and
frame start, with its clock, on both simulators; the independent receiver models/rc5_rx.py
accepts every frame the RTL sends (36 kHz and Yu's 37 kHz) and rejects corrupted waveforms.

Clock scaling (stated): running ~100 ms of IR per clock at 77 MHz is 7.7 M clocks, too slow on
Icarus, so the transmitter runs at a scaled clock of 8 clocks per carrier period: 288 kHz for
36 kHz (half bit 889 us = 256 clocks, exactly 32 carrier periods) and 296 kHz for 37 kHz (half
bit 263 clocks, not a whole number of carrier periods). Frames are spaced by Y's 55 ms
(15,840 / 16,280 clocks). Time for the receiver = clock / f_clk. The 77 MHz default
parameters (2139 / 713 / 68453 / 8760906 clocks) run one frame on Verilator under
``-m slow``.
"""
from __future__ import annotations

import random
import re
from pathlib import Path

import numpy as np
import pytest

from models import rc5
from models.rc5_rx import Receiver, decode
from tb.rc5_tx.bench import frame_words, pin_edges, run_rc5_tx
from tb.runner import ROOT, SimulationFailed

F36 = 288e3
F37 = 296e3
T36 = rc5.Timing.physical(F36, 36000, repeat_ms=55)
T37 = rc5.Timing.physical(F37, 37000, repeat_ms=55)
UNIT = 889e-6


# ------------------------------------------------------------------ the one command table
def test_rtl_default_codes_are_the_table():
    src = (ROOT / "rtl/rc5_tx.v").read_text()
    m = re.search(r"parameter \[6\*N_CMDS-1:0\] CODES\s*=\s*(\d+'h[0-9A-Fa-f]+)", src)
    assert m, "rtl/rc5_tx.v: no CODES default"
    assert m.group(1).upper() == rc5.codes_literal().upper()
    m = re.search(r"parameter integer N_CMDS\s*=\s*(\d+)", src)
    assert int(m.group(1)) == rc5.N_CMDS
    # the defaults of the RTL are the 77 MHz RC-5 values of the model
    for k, v in rc5.Timing().params().items():
        assert re.search(rf"parameter integer {k}\s*=\s*{v}\b", src), k
    assert rc5.Timing() == rc5.Timing.physical(77e6)


def test_table_is_the_robot_and_sbala_commands():
    from models import robot, sbala
    assert [rc5.COMMANDS[i][1] for i in range(4)] == list(robot.CMDS)
    assert (sbala.CMD_STOP, sbala.CMD_STRAIGHT, sbala.CMD_LEFT, sbala.CMD_RIGHT) == (0, 1, 2, 3)
    speeds = [int(rc5.COMMANDS[i][1].split("_")[1]) for i in range(4, 9)]
    assert speeds == [int(s) for s in robot.SPEEDS]
    codes = [rc5.word(i, 0) for i in range(rc5.N_CMDS)]
    assert len(set(codes)) == rc5.N_CMDS                      # one button per command
    # every code is a button of Yu 2011 Table A.1 (hand-copied here from SPEC §11)
    table_a1 = {0x3000 + d for d in range(10)} | {
        0x3010, 0x3011, 0x3012, 0x3013, 0x3014, 0x3015, 0x3020, 0x3021, 0x3023, 0x3024, 0x3029,
        0x300A, 0x300B, 0x300E, 0x300F, 0x302E, 0x3032, 0x3034, 0x3036, 0x3037, 0x3038, 0x303C,
        0x303D, 0x303F}
    assert set(codes) <= table_a1
    assert rc5.word(rc5.command_index("stop"), 0) == 0x3036
    assert rc5.word(rc5.command_index("start"), 1) == 0x3832


def test_docs_hold_the_table():
    doc = (ROOT / "docs/algorithms.md").read_text()
    assert rc5.table_markdown() in doc, "docs/algorithms.md §11: paste models.rc5.table_markdown()"


# ------------------------------------------------------------------ the model by hand
def test_schedule_by_hand():
    t = rc5.Timing(CARRIER_CLKS=4, MARK_CLKS=1, HALF_BIT_CLKS=4, REPEAT_CLKS=200)
    P = rc5.Press
    ev = [P(10, "send", 1), P(12, "send", 2), P(13, "send", 3),   # 2 replaced by 3
          P(300, "send", 15),                                     # bad index: err, ignored
          P(300, "hold", 1), P(700, "hold", 0), P(900, "send", 0), P(902, "hold", 1)]
    frames, err = rc5.schedule(ev, 4, 1400, t)
    # 10: sampled, pending from 11, idle and ready -> starts on 11 (toggle 0);
    # 13's press starts on 11 + 200; hold from 300 repeats it on 411 (ready), 611 (same word);
    # hold off at 700; the press on 900 starts on 901 (toggle back to 0), hold repeats at 1101..
    # (had hold risen on 900 itself, 900 would have repeated the old word: ready and held)
    assert frames == [(11, 0x3012), (211, 0x3814), (411, 0x3814), (611, 0x3814),
                      (901, 0x3036), (1101, 0x3036), (1301, 0x3036)]
    assert err
    assert rc5.schedule([P(50, "hold", 1)], 4, 1000, t) == ([], False)   # nothing to repeat


def test_frame_levels_by_hand():
    t = rc5.Timing(CARRIER_CLKS=2, MARK_CLKS=1, HALF_BIT_CLKS=2, REPEAT_CLKS=100)
    lv = rc5.frame_levels(0x3001, t)          # 11 0 00000 000001
    bits = "11000000000001"
    bb = "".join(("01" if b == "1" else "10") for b in bits)
    assert "".join(str(v >> 1) for v in lv[::2][:28]) == bb
    assert lv[-1] == 0 and lv.size == 57
    for k in range(56):                        # carrier: high on the first clock of two
        assert (lv[k] & 1) == ((lv[k] >> 1) & (k % 2 == 0))


def _seconds(clocks, f):
    return np.asarray(clocks, float) / f


def test_receiver_decodes_every_model_frame():
    for t, f in ((T36, F36), (T37, F37)):
        frames = [(1000 + i * t.REPEAT_CLKS, rc5.word(i % rc5.N_CMDS, i % 2))
                  for i in range(2 * rc5.N_CMDS)]
        c, v = rc5.edges(frames, t)
        rx = decode(_seconds(c, f), v & 1)
        assert not rx.rejected, rx.rejected[:3]
        assert [fr.word for fr in rx.frames] == [w for _, w in frames]


# ------------------------------------------------------------------ RTL == model, both sims
def _events_all(t: rc5.Timing) -> tuple[list[rc5.Press], int]:
    """Every command once, then: a press during a frame (waits), two presses before a start
    (the later one wins), a bad index (err_o), a held key (two repeats), the same command
    again (a new press: toggle flips)."""
    P, R = rc5.Press, t.REPEAT_CLKS
    ev, e = [], 10
    for i in range(rc5.N_CMDS):
        ev.append(P(e, "send", i))
        e += R + 37 * i                        # idle before the next press, various lengths
    ev += [P(e, "send", 2), P(e + 500, "send", 3), P(e + R - 100, "send", 4),
           P(e + R - 50, "send", 12), P(e + R - 20, "send", 5)]
    e += 2 * R
    ev += [P(e, "hold", 1), P(e + 2 * R + 10, "hold", 0), P(e + 3 * R, "send", 5)]
    e += 4 * R
    return ev, e + 100


def _check_rx(rdir, t, f, expect_frames):
    words = frame_words(rdir)
    assert len(words) == expect_frames
    c, v = pin_edges(rdir)
    rx = decode(_seconds(c, f), v)
    assert not rx.rejected, rx.rejected[:3]
    assert [fr.word for fr in rx.frames] == words
    return rx


def test_rtl_36khz(sim, tmp_path):
    ev, end = _events_all(T36)
    frames, _ = rc5.schedule(ev, 4, end, T36)
    rdir = run_rc5_tx(sim, T36, ev, end, tmp_path, "all36")
    rx = _check_rx(rdir, T36, F36, len(frames))
    assert {fr.command for fr in rx.frames} == {rc5.code6(i) for i in range(rc5.N_CMDS)}
    tog = [fr.toggle for fr in rx.frames]
    assert tog[:rc5.N_CMDS] == [i % 2 for i in range(rc5.N_CMDS)]


def test_rtl_37khz(sim, tmp_path):
    """Yu 2011 3.5: 37 kHz on the oscilloscope."""
    P, R = rc5.Press, T37.REPEAT_CLKS
    order = (9, 6, 1, 2, 3, 0, 4, 5, 7, 8)
    ev = [P(10 + k * R, "send", i) for k, i in enumerate(order)]
    end = 10 + len(order) * R
    rdir = run_rc5_tx(sim, T37, ev, end, tmp_path, "y37")
    rx = _check_rx(rdir, T37, F37, len(order))
    assert [fr.code16 for fr in rx.frames] == [0x3032, 0x3003, 0x3012, 0x3015, 0x3014, 0x3036,
                                               0x3001, 0x3002, 0x3004, 0x3005]
    # the RTL's pin drives a robot of the room: every frame is a new press it obeys
    from models.room import DEFAULT_SCENARIO, Room
    room = Room(DEFAULT_SCENARIO)
    c, v = pin_edges(rdir)
    room.ir(1, _seconds(c, F37), v)
    room.step(end / F37 + 0.01)
    got = [e[3].split(" ", 1)[1] for e in room.log if e[1] == "right"]
    assert [e[2] for e in room.log] == ["command"] * len(order), room.log
    assert got == ["straight", "straight 10 cm/s", "straight", "left", "right", "stop",
                   "stop 5 cm/s", "stop 7 cm/s", "stop 12 cm/s", "stop 15 cm/s"], got


def test_a_wrong_edge_is_reported(sim, tmp_path):
    ev = [rc5.Press(10, "send", 1)]
    with pytest.raises(SimulationFailed, match=r"rc5-edges: 1 of \d+ records differ in value; "
                       r"first: record 7 field bb .*inputs: frame 0 \(start edge 11, word "
                       r"0x3012\), offset \d+"):
        run_rc5_tx(sim, T36, ev, 8000, tmp_path, "poison", env={"RC5_POISON": "edges:7"})


@pytest.mark.slow
def test_rtl_77mhz_one_frame(tmp_path):
    """The RTL's default parameters: 77 MHz, 36 kHz, 889 us (2.2 M clocks), Verilator only."""
    from tb.runner import selected_simulators
    if "verilator" not in selected_simulators():
        pytest.skip("Verilator not selected (SIM)")
    t = rc5.Timing()
    rdir = run_rc5_tx("verilator", t, [rc5.Press(10, "send", 9)], 10 + 28 * t.HALF_BIT_CLKS + 50,
                      tmp_path, "real77")
    _check_rx(rdir, t, 77e6, 1)


# ------------------------------------------------------------------ the receiver against
# waveforms made here (a test-local encoder: half-bit levels -> carrier pulses)
def synth(halves, unit=UNIT, carrier=36e3, duty=1 / 3, t0=0.01, shift=None):
    """Edges of a modulated pin from half-bit levels (1 = mark). ``shift``: {boundary index:
    seconds} moves the boundary between half k-1 and k."""
    bnd = [t0 + k * unit for k in range(len(halves) + 1)]
    for k, s in (shift or {}).items():
        bnd[k] += s
    t, lv = [], []
    k = 0
    while k < len(halves):
        if halves[k]:
            j = k
            while j < len(halves) and halves[j]:
                j += 1
            a, b = bnd[k], bnd[j]
            n = 0
            while a + n / carrier < b:
                t += [a + n / carrier, min(b, a + (n + duty) / carrier)]
                lv += [1, 0]
                n += 1
            k = j
        else:
            k += 1
    return np.array(t), np.array(lv)


def halves_of(word, nbits=14):
    out = []
    for i in range(nbits):
        b = (word >> (nbits - 1 - i)) & 1
        out += [1 - b, b]
    return out


def _one(t, lv, **kw):
    rx = decode(t, lv, **kw)
    return rx.frames, [r.reason for r in rx.rejected]


def test_receiver_accepts_clean_synthetic_frames():
    for w in (0x3000, 0x303F, 0x3836, 0x3FFF & ~0x07C0):
        fr, rej = _one(*synth(halves_of(w)))
        assert rej == [] and [f.word for f in fr] == [w]
    fr, rej = _one(*synth(halves_of(0x3012), carrier=37e3))
    assert [f.word for f in fr] == [0x3012]


@pytest.mark.parametrize("case,reason", [
    ("short", "length"), ("long", "length"), ("manchester", "manchester"),
    ("start0", "start|manchester"), ("field0", "start"), ("gap", "gap"), ("cut", "length"),
    ("baseband", "carrier"), ("slow_carrier", "carrier")])
def test_receiver_rejects_malformed(case, reason):
    w = 0x3012
    h = halves_of(w)
    kw = {}
    if case == "short":
        h = halves_of(0b1101000010010, 13)
    elif case == "long":
        h = halves_of(w) + [1, 0]                   # a 15th bit
    elif case == "manchester":
        k = 2 * 8
        h[k], h[k + 1] = 1, 1                       # bit 8 (a 0) sent as mark-mark: 2 units
    elif case == "start0":
        h = halves_of(0x1012)                        # start bit 0
    elif case == "field0":
        h = halves_of(0x2012)
    elif case == "gap":
        t, lv = synth(h)
        # drop the carrier of one mark in the middle (bit 4's mark): a long space
        a, b = 0.01 + 8 * UNIT, 0.01 + 10 * UNIT
        keep = (t < a) | (t >= b)
        fr, rej = _one(t[keep], lv[keep])
        assert fr == [] and rej == [reason], rej
        return
    elif case == "cut":
        t, lv = synth(h)
        keep = t < 0.01 + 20 * UNIT                 # the pin stops mid-frame (then idle)
        fr, rej = _one(t[keep], lv[keep])
        assert fr == [] and rej == [reason], rej
        return
    elif case == "baseband":
        kw = dict(carrier=1 / (3 * UNIT), duty=0.9999)   # hardly a carrier: one pulse per mark
    elif case == "slow_carrier":
        kw = dict(carrier=20e3)
    fr, rej = _one(*synth(h, **kw))
    # a start bit 0 begins with a mark where the receiver expects the invisible space, so it
    # may show as a bad pair rather than as a wrong start bit; either way it is rejected
    assert fr == [] and len(rej) == 1 and re.fullmatch(reason, rej[0]), (case, rej)


@pytest.mark.parametrize("scale,ok", [(0.8, True), (1.2, True), (0.78, True), (1.22, True),
                                      (0.7, False), (1.3, False), (0.45, False)])
def test_receiver_timing_tolerance(scale, ok):
    """Every mark and space within half a unit of 1 or 2 units: a uniform half bit of
    scale * 889 us passes for 0.75 <= scale <= 1.25 (the 2-unit segments bind)."""
    fr, rej = _one(*synth(halves_of(0x3015), unit=UNIT * scale))
    assert (len(fr) == 1) == ok, (scale, rej)
    if ok:
        assert fr[0].word == 0x3015
    else:
        assert rej and rej[0] in ("timing", "manchester", "length", "gap"), rej


def test_receiver_jitter():
    """Every half-bit boundary moved at random by up to +-0.2 unit (segments +-0.4 unit):
    accepted (200 seeded frames); one boundary moved by 0.6 unit towards a one-unit segment
    (it lasts 0.4 unit): rejected."""
    rng = random.Random(11)
    for n in range(200):
        w = 0x3000 | (rng.randrange(2) << 11) | rng.randrange(64)
        sh = {k: rng.uniform(-0.2, 0.2) * UNIT for k in range(1, 28)}
        fr, rej = _one(*synth(halves_of(w), shift=sh))
        assert rej == [] and [f.word for f in fr] == [w], (n, hex(w), rej)
    h = halves_of(0x3000)         # 11 0 00000 000000: from bit 2 on mark-space pairs of 1 unit
    for k, s in ((9, 0.6), (9, -0.6), (9, 0.45), (9, -0.45)):
        fr, rej = _one(*synth(h, shift={k: s * UNIT}))
        assert (fr != []) == (abs(s) < 0.5), (k, s, rej)


# ------------------------------------------------------------------ more edges on purpose
def test_receiver_shares_no_code_with_the_transmitter():
    import ast
    src = (ROOT / "models/rc5_rx.py").read_text()
    mods = set()
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, ast.Import):
            mods |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            mods.add(node.module or "")
    assert mods <= {"__future__", "dataclasses", "typing", "numpy"}, mods


def test_bad_timing_is_refused_at_elaboration(sim):
    from tb.rc5_tx.bench import SOURCES
    from tb.runner import build
    with pytest.raises(SimulationFailed, match="rc5_tx_repeat_must_exceed_frame"):
        build(sim, "tb_rc5_tx", SOURCES, "rc5_tx-bad-repeat",
              parameters=dict(T36.params(), REPEAT_CLKS=28 * 256))


def _reference(events, first, end, t):
    """A per-clock replay of the register rules of rtl/rc5_tx.v (written from its header, not
    from models/rc5.py): the pins' value after every edge."""
    sends = {p.edge: p.value for p in events if p.kind == "send"}
    hold_ev = sorted((p.edge, p.value) for p in events if p.kind == "hold")
    hold, hi = 0, 0
    gap, pend, pcmd, have, word = t.REPEAT_CLKS - 1, 0, 0, 0, 0x3800
    sending, half, hb, car = 0, 0, 0, 0
    out = np.zeros(end + 2, np.int8)
    bb_q = ir_q = 0
    frames = []
    for e in range(first, end + 1):
        while hi < len(hold_ev) and hold_ev[hi][0] <= e:
            hold = hold_ev[hi][1]
            hi += 1
        bit = (word >> (13 - half // 2)) & 1
        bb = sending & (bit ^ (1 - (half & 1)))
        ir = bb & int(car < t.MARK_CLKS)
        ready = gap == t.REPEAT_CLKS - 1
        start = ready and (pend or (hold and have))
        bb_q, ir_q = bb, ir
        if start:
            if pend:
                word = (0b11 << 12) | ((((word >> 11) & 1) ^ 1) << 11) | rc5.code6(pcmd)
            frames.append((e, word))
            gap, pend, have, sending, half, hb, car = 0, 0, 1, 1, 0, 0, 0
        else:
            if not ready:
                gap += 1
            if sending:
                car = 0 if car == t.CARRIER_CLKS - 1 else car + 1
                if hb == t.HALF_BIT_CLKS - 1:
                    hb = 0
                    if half == 27:
                        sending = 0
                    else:
                        half += 1
                else:
                    hb += 1
        if e in sends and sends[e] < rc5.N_CMDS:
            pend, pcmd = 1, sends[e]
        out[e + 1] = 2 * bb_q + ir_q            # the monitor's view: recorded on clock e + 1
    return frames, out


def _random_events(rng, t, n_clocks):
    ev, e = [], 6
    while e < n_clocks - 50:
        e += rng.choice([1, 2, 3, rng.randrange(1, t.REPEAT_CLKS), rng.randrange(1, 3 * t.REPEAT_CLKS)])
        if rng.random() < 0.75:
            ev.append(rc5.Press(e, "send", rng.choice(range(rc5.N_CMDS + 2))))
        else:
            ev.append(rc5.Press(e, "hold", rng.randrange(2)))
    # one event per edge and kind
    seen, out = set(), []
    for p in ev:
        if (p.edge, p.kind) not in seen and p.edge < n_clocks - 50:
            seen.add((p.edge, p.kind))
            out.append(p)
    return out


TINY = rc5.Timing(CARRIER_CLKS=4, MARK_CLKS=1, HALF_BIT_CLKS=4, REPEAT_CLKS=150)


def test_model_against_per_clock_reference():
    rng = random.Random(2027)
    for k in range(40):
        n = 4000
        ev = _random_events(rng, TINY, n)
        frames, _ = rc5.schedule(ev, 4, n, TINY)
        ref_frames, ref_out = _reference(ev, 4, n, TINY)
        assert frames == [f for f in ref_frames if f[0] < n], k
        clocks, vals = rc5.edges(frames, TINY)
        keep = clocks <= n
        prev = np.concatenate([[0], ref_out[:-1]])
        ch = np.nonzero(ref_out != prev)[0]
        assert np.array_equal(clocks[keep], ch[ch <= n]), k
        assert np.array_equal(vals[keep], ref_out[ch[ch <= n]]), k


def test_rtl_random_schedule(sim, tmp_path):
    """Dense random presses, holds and bad indices (send on the ready edge, presses during
    frames, holds rising and falling anywhere) at a tiny timing: 4-clock carrier and half bit,
    frames 150 clocks apart."""
    seed = 20261217
    print(f"seed {seed}")
    n = 30000
    ev = _random_events(random.Random(seed), TINY, n)
    frames, _ = rc5.schedule(ev, 4, n, TINY)
    assert len(frames) > 100
    rdir = run_rc5_tx(sim, TINY, ev, n, tmp_path, "random")
    assert frame_words(rdir) == [w for _, w in frames]
