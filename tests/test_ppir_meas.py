"""rtl/ppir_meas.v on its own bench (issue 13: in the tracking chain it sees one geometry a
frame, and mutation testing left 8 of 10 mutants alive): tb/units/tb_ppir_meas.v on the kit's
video harness, the core's inputs loaded one group a sample, every output scored after every
sample's clock, values and clocks, on both simulators, against tb/units/models.py
PpirMeasUnit (models.tracker.ppir_inputs, the rules of rtl/ppir_meas.v's
header).

The vectors: the follower right of, left of, below and above the leader and diagonal to it,
with every gap 0..6 (the edges given back: W_ADD = 1 column, L_ADD = 2 rows, so the gaps
around them), touching, overlapping, contained and equal boxes; every lock state (ok x
locked x lost of the three robots, the leader lost, a follower lost, nothing locked); random
boxes over the whole coordinate range (every bit); results on consecutive clocks; and loads
without a result between them, so the measurements must hold. Seeded idle clocks fall
between the samples.
"""
from __future__ import annotations

import itertools
import re

import numpy as np

from models import tracker as mt
from models.stream import Stimulus
from tb.runner import SimulationFailed
from tb.units import models as U
from tests.test_units import TOPS, play, top

TOPS.setdefault("ppir_meas", top("ppir_meas"))
UNIT = U.PpirMeasUnit()
XMAX = (1 << UNIT.x_w) - 1                      # 127: the top coordinate at X_W = Y_W = 7
GAPS = range(7)                                 # 0..6 around W_ADD = 1 and L_ADD = 2
ALL_LIVE = UNIT.ctl(1, 0b111, 0, 3, 0, 95)


def sample(v: int, sel: int, payload: int) -> int:
    return (v << 63) | (sel << 61) | payload


def box(x0: int, x1: int, y0: int, y1: int, w: int | None = None,
        l: int | None = None) -> int:
    """A box payload; w and l default to the box's own size, as the tracker reports it."""
    return UNIT.box(x0, x1, y0, y1, x1 - x0 + 1 if w is None else w,
                    y1 - y0 + 1 if l is None else l)


def result(boxes: list[int], ctl: int) -> list[int]:
    """Load the three boxes and the control group, then take a result (the result sample
    loads the control group again, unchanged)."""
    return [sample(0, r, b) for r, b in enumerate(boxes)] + [sample(0, 3, ctl),
                                                            sample(1, 3, ctl)]


def follower(lead: tuple[int, int, int, int], side: str, gx: int, gy: int,
             size: tuple[int, int] = (6, 5)) -> tuple[int, int, int, int]:
    """A follower box ``gx`` columns / ``gy`` rows clear of the leader on ``side`` (r, l, b,
    a: right, left, below, above; two letters: diagonal)."""
    x0, x1, y0, y1 = lead
    bw, bl = size
    fx0, fx1, fy0, fy1 = x0, x0 + bw - 1, y0, y0 + bl - 1         # overlapping by default
    if "r" in side:
        fx0 = x1 + 1 + gx
        fx1 = fx0 + bw - 1
    if "l" in side:
        fx1 = x0 - 1 - gx
        fx0 = fx1 - bw + 1
    if "b" in side:
        fy0 = y1 + 1 + gy
        fy1 = fy0 + bl - 1
    if "a" in side:
        fy1 = y0 - 1 - gy
        fy0 = fy1 - bl + 1
    return fx0, fx1, fy0, fy1


def meas_vectors(seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    out: list[int] = []
    lead = (40, 59, 50, 61)
    # every side and gap: robot 1 on one side, robot 2 on the opposite one
    for side, other in (("r", "l"), ("l", "r"), ("b", "a"), ("a", "b"), ("rb", "la"),
                        ("ra", "lb")):
        for g in GAPS:
            g2 = (g + 3) % len(GAPS)
            out += result([box(*lead), box(*follower(lead, side, g, g)),
                           box(*follower(lead, other, g2, g2))], ALL_LIVE)
    # touching, overlapping, contained, equal, the leader inside a follower
    shapes = [(40, 59, 50, 61), (30, 45, 40, 55), (45, 50, 52, 58), (20, 80, 30, 90),
              (60, 70, 62, 70), (0, 39, 0, 49), (XMAX - 5, XMAX, XMAX - 5, XMAX), (0, 0, 0, 0)]
    for a, b in itertools.combinations(shapes, 2):
        out += result([box(*lead), box(*a), box(*b)], ALL_LIVE)
    # the leader at the frame's corners, the followers far across
    out += result([box(0, 3, 0, 2), box(XMAX - 3, XMAX, XMAX - 2, XMAX), box(0, 3, XMAX - 2,
                                                                            XMAX)], ALL_LIVE)
    out += result([box(XMAX - 3, XMAX, XMAX - 2, XMAX), box(0, 3, 0, 2), box(XMAX - 3, XMAX,
                                                                            0, 2)], ALL_LIVE)
    # every lock state (ok x locked x lost), the settings changing with it
    out += result([box(*lead), box(*follower(lead, "r", 3, 0)),
                   box(*follower(lead, "b", 0, 4))], ALL_LIVE)
    for ok, lk, ls in itertools.product((0, 1), range(8), range(8)):
        ctl = UNIT.ctl(ok, lk, ls, int(rng.integers(0, 8)), int(rng.integers(0, 4)),
                       int(rng.integers(0, 256)))
        out += [sample(0, 3, ctl), sample(1, 3, ctl)]
    # random boxes over the whole range, w and l not the boxes' own sizes, random lock
    # states; loads without a result in between (the measurements hold), results on
    # consecutive clocks (each also loading the next group)
    for _ in range(300):
        bx = []
        for _r in range(3):
            x0, x1 = sorted(rng.integers(0, XMAX + 1, 2).tolist())
            y0, y1 = sorted(rng.integers(0, XMAX + 1, 2).tolist())
            bx.append(box(x0, x1, y0, y1, int(rng.integers(0, 256)), int(rng.integers(0, 256))))
        ctl = UNIT.ctl(int(rng.random() < 0.9), int(rng.integers(0, 8)) | (
            7 if rng.random() < 0.6 else 0), int(rng.integers(0, 8)) if rng.random() < 0.3
            else 0, int(rng.integers(0, 8)), int(rng.integers(0, 4)), int(rng.integers(0, 256)))
        if rng.random() < 0.25:                      # back to back: each result loads a box
            out += [sample(0, 3, ctl)] + [sample(1, r, b) for r, b in enumerate(bx)] + \
                   [sample(1, 3, ctl)]
        else:
            out += result(bx, ctl)
        if rng.random() < 0.3:                       # loads with no result: hold
            out += [sample(0, int(rng.integers(0, 3)), box(*sorted(
                rng.integers(0, XMAX + 1, 2).tolist()), *sorted(
                rng.integers(0, XMAX + 1, 2).tolist())))]
    return np.array(out, np.uint64)


def decoded(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(inputs, outputs) on the model: the core's inputs as a result sample finds them
    (per result: the 3 boxes and the control group) and the outputs after every sample."""
    out = UNIT.values(vectors.reshape(1, 1, -1))[0, 0]
    return out, U.unpack(vectors, list(UNIT.in_widths))[0]


def test_model_hand_worked():
    """The rules on boxes worked by hand (leader x 10..19, y 20..29): a follower at x 30..39
    (10 columns clear: s' = 10 - W_ADD = 9, d' = 0); one at rows 35..44 (5 rows clear:
    d' = 5 - L_ADD = 3); one a column clear to the left (s' = max(0, 1 - 1) = 0) and 2 rows
    above (d' = max(0, 2 - 2) = 0); widths + 1, lengths + 2; a lost or unlocked robot, or a
    malformed frame, starts nothing."""
    from types import SimpleNamespace

    def rb(x0, x1, y0, y1, **kw):
        return {"xmin": x0, "xmax": x1, "ymin": y0, "ymax": y1, "w": x1 - x0 + 1,
                "l": y1 - y0 + 1, "locked": 1, "lost": 0, **kw}

    def meas(robots, ok=1):
        s = {"ppir_n": 3, "ppir_tri": (0, 0), "ppir_beta": 95}
        return [(f, (p.x0, p.y0, p.x1, p.y1, p.d, p.s)) for f, p in
                mt.ppir_inputs(SimpleNamespace(ok=ok, robots=robots), s)]
    lead = rb(10, 19, 20, 29)
    assert meas([lead, rb(30, 39, 20, 29), rb(12, 15, 35, 44)]) == [
        (0, (11, 12, 11, 12, 0, 9)), (1, (5, 12, 11, 12, 3, 0))]
    assert meas([lead, rb(0, 8, 10, 17), rb(20, 20, 30, 30)]) == [
        (0, (10, 10, 11, 12, 0, 0)), (1, (2, 3, 11, 12, 0, 0))]
    assert meas([lead, rb(0, 7, 10, 16), rb(21, 21, 33, 33)]) == [
        (0, (9, 9, 11, 12, 1, 1)), (1, (2, 3, 11, 12, 1, 0))]
    assert [f for f, _ in meas([lead, lead, rb(10, 19, 20, 29, lost=1)])] == [0]
    assert meas([rb(10, 19, 20, 29, locked=0), lead, lead]) == []
    assert meas([lead, lead, lead], ok=0) == []


def test_vectors_reach_every_case():
    """On the model: each follower's column and row gaps take every value 0..6 before the
    edges are given back, on both sides of the leader, and overlap; every lock state is
    taken with a result; both starts are seen 0 and 1 on result samples; every bit of every
    measurement is seen 0 and 1; and the measurements hold over samples without a result
    while the inputs change."""
    v = meas_vectors()
    out, valid = decoded(v)
    names = [f.name for f in UNIT.out_fields]
    col = {n: out[:, i] for i, n in enumerate(names)}
    # the gaps before the edges are given back, recomputed from the loads
    seen = {(r, q, side): set() for r in (1, 2) for q in "xy" for side in "+-0"}
    robots = [dict.fromkeys(("xmin", "xmax", "ymin", "ymax", "w", "l"), 0) for _ in range(3)]
    ctl_seen = set()
    ctl = 0
    _, sel, pay = U.unpack(v, list(UNIT.in_widths))
    for vi, si, p in zip(valid.tolist(), sel.tolist(), pay.tolist()):
        if vi:
            ld = robots[0]
            for r in (1, 2):
                fo = robots[r]
                for q, a, b in (("x", "xmin", "xmax"), ("y", "ymin", "ymax")):
                    if fo[a] > ld[b] + 1:
                        seen[(r, q, "+")].add(fo[a] - ld[b] - 1)
                    elif ld[a] > fo[b] + 1:
                        seen[(r, q, "-")].add(ld[a] - fo[b] - 1)
                    else:
                        seen[(r, q, "0")].add(0)
            ctl_seen.add(ctl >> (UNIT.beta_w + 5))            # {ok, locked, lost}
        if si == 3:
            ctl = p & ((1 << sum(UNIT.ctl_widths)) - 1)
        else:
            robots[si] = dict(zip(("xmin", "xmax", "ymin", "ymax", "w", "l"), (int(c[0]) for c in
                              U.unpack(np.array([p], np.uint64), UNIT.box_widths))))
    for (r, q, side), gaps in seen.items():
        assert gaps >= ({0} if side == "0" else set(range(1, 7))), (r, q, side, sorted(gaps))
    assert ctl_seen == set(range(128))
    for r in (1, 2):
        assert set(col[f"start{r}"][valid == 1].tolist()) == {0, 1}
    for n in names[2:14]:
        ones = np.bitwise_or.reduce(col[n])
        zeros = np.bitwise_or.reduce(~col[n] & 0xFF)
        assert ones & 0x7F == 0x7F and zeros == 0xFF, n        # 7 low bits both ways
    held = valid[1:] == 0
    assert held.sum() > 1000
    assert (out[1:][held, 2:14] == out[:-1][held, 2:14]).all()


def inputs_at(vectors: np.ndarray, k: int) -> str:
    """The core's inputs at the last result sample up to vector ``k`` (a mismatch report's
    vector): the three boxes and the control group as the loads before it left them."""
    keys = ("xmin", "xmax", "ymin", "ymax", "w", "l")
    boxes = [dict.fromkeys(keys, 0) for _ in range(3)]
    ctl = dict.fromkeys(("ok", "locked", "lost", "n", "tri", "beta"), 0)
    v, sel, pay = U.unpack(vectors, list(UNIT.in_widths))
    last = None
    for i in range(min(k + 1, vectors.size)):
        if v[i]:
            last = (i, [dict(b) for b in boxes], dict(ctl))
        fields = U.unpack(np.array([pay[i]], np.uint64), UNIT.ctl_widths if sel[i] == 3
                          else UNIT.box_widths)
        (ctl if sel[i] == 3 else boxes[sel[i]]).update(
            zip(ctl if sel[i] == 3 else keys, (int(f[0]) for f in fields)))
    if last is None:
        return "no result sample before it"
    i, bx, c = last
    who = ("leader", "follower 1", "follower 2")
    return (f"the last result sample, vector {i}, took " + "; ".join(
        f"{who[r]} x {b['xmin']}..{b['xmax']} y {b['ymin']}..{b['ymax']} w {b['w']} l {b['l']}"
        for r, b in enumerate(bx)) + f"; ok {c['ok']} locked {c['locked']:03b} lost "
        f"{c['lost']:03b} (bit r: robot r)")


def test_rtl_every_gap_and_lock_state(sim, tmp_path):
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.2), idle_max=3, seed=23)
    vec = meas_vectors()
    try:
        play(sim, "ppir_meas", UNIT, vec, tmp_path, icarus_every=1, stim=stim)
    except SimulationFailed as e:          # the same class, the inputs of that result first
        m = re.search(r"vector (\d+) of the table", str(e))
        raise type(e)(f"{inputs_at(vec, int(m.group(1))) if m else ''}: {e}") from None
