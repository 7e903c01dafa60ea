"""The arithmetic units of the record cores, each on its own bench top (tb/units/tb_<unit>.v on
the kit's video harness, tb/hdl/unit_stage.v): a whole table of input vectors streamed through
the RTL in one run, one vector a clock, every result and its clock scored against the unit's
model (tb/units/models.py, which calls the golden models' own functions).

Which vectors (issue 13): every input where the space is small --
  * sbala_lut: all 2 x 2 x 2048 inputs (every 11-bit m, also outside the 5..2000 clamp);
  * ppir_div, sbala_div, sbala_hypot, isqrt: every input at a small parameter set of the same
    RTL (4,096 to 8,192 vectors; the generate loops and widths are what the parameters change),
    plus boundary classes at the widths the cores use (saturation edge, den 0 and 1, exact and
    off-by-one quotients, perfect squares and their neighbours, x = y, the top values);
  * sbala_turn1/2 (2^26 inputs each): the model against the cross-product rule at every one of
    the 2^26 inputs (numpy, about a second a table); the RTL against the model on a slice of
    295,000 (every flag combination x every 11-bit m_a x m_b in m_a - 2 .. m_a + 2 and 0, 5,
    2000, 2047: every parallel case, where the cross product is 0 and the tables decide by
    their own rule, and every difference -2..+2 at every slope) and 32,768 random inputs (the
    slow tests); the default run's one-build test streams a smaller set (every flag
    combination x every pair of a set holding 5..52 and the values around 100, 1000 and 2000,
    the clamp's ends) and the random inputs.
Verilator runs the whole tables; Icarus a sampled subset (every 16th vector and the boundary
classes). The model's arithmetic against independent references (math, exact integers, hand-
worked values) is at the top.
"""
from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest

from models import sbala as M
from tb.kit import BenchTop, run_video
from tb.runner import SimulationFailed
from tb.units import models as U

W = 128      # vectors per line of the bench's frame


def top(unit: str, rtl: tuple[str, ...] | None = None, **kw) -> BenchTop:
    return BenchTop(unit, rtl=rtl or (unit,), cam_rx=False, folder="units",
                    tb_files=("hdl/unit_stage.v",), **kw)


TOPS = {u: top(u) for u in ("sbala_lut", "sbala_hypot", "isqrt", "ppir_div", "sbala_div")}
# the two turning tables share one top, tb/units/tb_sbala_turn.v (TABLE 1 or 2)
TOPS.update({f"sbala_turn{n}": top(f"sbala_turn{n}", ("sbala_turn1", "sbala_turn2"),
                                   module="sbala_turn", top_params=(("TABLE", n),))
             for n in (1, 2)})
TOPS["units"] = top("units", ("sbala_lut", "sbala_turn1", "sbala_turn2", "sbala_hypot", "isqrt",
                              "ppir_div"))


def play(sim: str, unit: str, stage, vectors: np.ndarray, tmp_path, icarus_every: int = 16,
         **kw):
    """Stream ``vectors`` (packed, 1-D) through the unit's bench as one frame of W columns
    (the last line padded with the first vectors); on Icarus every ``icarus_every``-th vector
    and the first W (the boundary classes go first)."""
    v = np.asarray(vectors, np.uint64).reshape(-1)
    if sim == "icarus" and icarus_every > 1:
        v = np.concatenate([v[:W], v[W::icarus_every]])
    n = -(-v.size // W) * W
    v = np.concatenate([v, v[: n - v.size]]) if n > v.size else v
    frame = v.reshape(1, n // W, W)
    try:
        r = run_video(sim, TOPS[unit], stage, frame, tmp_path,
                      timing={"hblank": 2, "vblank": 2}, max_frames=1, **kw)
    except SimulationFailed as e:
        # the same class (a failed cocotb test stays one, a crash a crash), the vector first
        raise type(e)(f"{unit}{vector_of(str(e), stage, frame)}: {e}") from None
    assert r["group0"]["samples"] == frame.size
    return r


def vector_of(msg: str, stage, frame: np.ndarray) -> str:
    """The inputs of the first differing vector, decoded from the kit's "row R column C"."""
    m = re.search(r"row (\d+) column (\d+)", msg)
    if not m:
        return ""
    r, c = int(m.group(1)), int(m.group(2))
    fields = U.unpack(frame[0, r, c:c + 1], list(stage.in_widths), stage.in_signed)
    return (f" vector {r * W + c} of the table, inputs {[int(f[0]) for f in fields]} "
            f"(fields of {list(stage.in_widths)} bits)")


# ------------------------------------------------------------------------------- vectors
def lut_vectors() -> np.ndarray:
    nx, ny, m = np.meshgrid([0, 1], [0, 1], np.arange(2048), indexing="ij")
    return U.pack([nx.ravel(), ny.ravel(), m.ravel()], [1, 1, 11])


# the tables' domain is the clamp 5..2000 (sbala clamps every slope first); the model and the
# RTL agree on every 11-bit input, m = 0 included (the sign of a slope is its quadrant's,
# models.sbala.slope_positive: 0 in the (+, -) quadrant is -0; until 2026-12-17 the model took
# it as +, a disagreement this test found, unreachable in the core)
TURN_M = sorted(set(range(5, 53)) | {99, 100, 101, 999, 1000, 1001, 1998, 1999, 2000})


def turn_vectors(n_random: int = 32768, seed: int = 4) -> np.ndarray:
    """The set's pairs under every flag combination, then ``n_random`` random inputs of the
    domain (every bit of the 13-bit slope difference takes both values)."""
    rows = [(a, b, ma, c, d, mb) for a, b, c, d in itertools.product((0, 1), repeat=4)
            for ma in TURN_M for mb in TURN_M]
    cols = np.array(rows, np.int64).T
    rng = np.random.default_rng(seed)
    f = rng.integers(0, 2, (4, n_random))
    m = rng.integers(5, 2001, (2, n_random))
    rnd = np.stack([f[0], f[1], m[0], f[2], f[3], m[1]])
    return U.pack(list(np.concatenate([cols, rnd], axis=1)), [1, 1, 11, 1, 1, 11])


def turn_slice_vectors(n_random: int = 32768, seed: int = 5) -> np.ndarray:
    """The RTL slice of the turn tables: every flag combination x every 11-bit m_a x m_b in
    m_a - 2 .. m_a + 2 (clipped) and 0, 5, 2000, 2047; then random inputs of all 2^26."""
    ma = np.arange(2048)
    mb = np.clip(ma[:, None] + np.arange(-2, 3)[None, :], 0, 2047)
    mb = np.concatenate([mb, np.broadcast_to([0, 5, 2000, 2047], (2048, 4))], axis=1)
    ma = np.broadcast_to(ma[:, None], mb.shape).ravel()
    mb = mb.ravel()
    flags = np.array(list(itertools.product((0, 1), repeat=4)))
    f = np.repeat(flags, ma.size, axis=0).T
    cols = [f[0], f[1], np.tile(ma, 16), f[2], f[3], np.tile(mb, 16)]
    rng = np.random.default_rng(seed)
    rnd = [rng.integers(0, 2, n_random) if w == 1 else rng.integers(0, 2048, n_random)
           for w in (1, 1, 11, 1, 1, 11)]
    return U.pack([np.concatenate([c, r]) for c, r in zip(cols, rnd)], [1, 1, 11, 1, 1, 11])


def edges(w: int) -> list[int]:
    top_ = (1 << w) - 1
    return sorted({0, 1, 2, 3, 7, 8, 9, top_, top_ - 1, top_ >> 1, (top_ >> 1) + 1})


def hypot_vectors(w: int, seed: int = 1) -> np.ndarray:
    if 2 * w <= 13:
        x, y = np.meshgrid(np.arange(1 << w), np.arange(1 << w), indexing="ij")
        return U.pack([x.ravel(), y.ravel()], [w, w])
    e = edges(w)
    pairs = [(a, b) for a in e for b in e]
    rng = np.random.default_rng(seed)
    r = rng.integers(0, 1 << w, 4096)
    pairs += [(int(a), int(a)) for a in r[:256]] + [(int(a), int(a) ^ 1) for a in r[256:512]]
    pairs += list(zip(r[512:2048].tolist(), r[2048:3584].tolist()))
    cols = np.array(pairs, np.int64).T
    return U.pack(list(cols), [w, w])


def isqrt_vectors(w: int, seed: int = 2) -> np.ndarray:
    if w <= 13:
        return np.arange(1 << w, dtype=np.uint64)
    top_ = (1 << w) - 1
    rng = np.random.default_rng(seed)
    roots = np.concatenate([np.arange(64), rng.integers(0, math.isqrt(top_) + 1, 1000),
                            [math.isqrt(top_)]])
    x = np.concatenate([roots * roots - 1, roots * roots, (roots + 1) ** 2 - 1,
                        rng.integers(0, top_ + 1, 2000), [top_, top_ - 1]])
    return np.clip(x, 0, top_).astype(np.uint64)


def div_vectors(num_w: int, den_w: int, quot_w: int, signed: bool, seed: int = 3) -> np.ndarray:
    """Every (num, den) when num_w + den_w <= 13, else the boundary classes: den 0, 1, 2 and
    the top, num around q * den (q = 0, 1, the quotient top, 2^quot_w) +- 1, the top nums."""
    lo = -(1 << (num_w - 1)) if signed else 0
    hi = (1 << (num_w - 1)) - 1 if signed else (1 << num_w) - 1
    if num_w + den_w <= 13:
        n, d = np.meshgrid(np.arange(lo, hi + 1), np.arange(1 << den_w), indexing="ij")
        return U.pack([n.ravel(), d.ravel()], [num_w, den_w])
    rng = np.random.default_rng(seed)
    dens = sorted({0, 1, 2, 3, (1 << den_w) - 1, (1 << den_w) - 2}
                  | set(rng.integers(1, 1 << den_w, 40).tolist()))
    rows = []
    for d in dens:
        for q in (0, 1, 2, (1 << quot_w) - 2, (1 << quot_w) - 1, 1 << quot_w):
            for k in (-1, 0, 1, d - 1, d):
                for s in ((1, -1) if signed else (1,)):
                    rows.append((s * (q * d + k), d))
        rows += [(hi, d), (lo, d), (hi - 1, d)]
    rows += [(int(a), int(b)) for a, b in zip(rng.integers(lo, hi, 2000, endpoint=True),
                                              rng.integers(0, 1 << den_w, 2000))]
    rows = [(max(lo, min(hi, a)), b) for a, b in rows]
    cols = np.array(rows, np.int64).T
    return U.pack(list(cols), [num_w, den_w])


# --------------------------------------------------------------- models against references
def test_lut_thresholds_are_the_rounded_tangents():
    """T_k = round(100 tan(5k - 2.5 deg)) for k = 2..17 (math.tan, round half even never
    ties here); T_1 = 6 and T_18 = 2000 are the clamp's own (sbala_lut.v header)."""
    want = [round(100 * math.tan(math.radians(5 * k - 2.5))) for k in range(1, 19)]
    assert M.LUT_THRESH[1:17] == want[1:17]
    assert (M.LUT_THRESH[0], M.LUT_THRESH[17]) == (6, 2000) and (want[0], want[17]) == (4, 2290)


def test_lut_is_the_nearest_5_degrees():
    """For every m in the clamp 5..2000: the bin is the nearest multiple of 5 deg of
    atan(m / 100) (float), except where the rounded threshold moved the boundary by less than
    one unit of m, and the two clamp bins."""
    for m in range(5, 2001):
        deg = math.degrees(math.atan(m / 100))
        a = M.lut_angle(m)
        if 6 <= m < 2000:
            near = [k for k in range(19) if abs(5 * k - deg) <= 2.5 + 1e-9]
            if a not in near:          # only next to a threshold, by rounding
                t = 100 * math.tan(math.radians(5 * max(a, 1) - 2.5))
                t2 = 100 * math.tan(math.radians(5 * (a + 1) - 2.5))
                assert min(abs(m - t), abs(m - t2)) < 1, (m, deg, a)
    assert [M.lut_angle(m) for m in (5, 6, 12, 13, 1999, 2000)] == [0, 1, 1, 2, 17, 18]


def test_full_angle_hand_worked():
    # m = 100 (45 deg): quadrants (+,+) 9, (-,+) 27, (-,-) 45, (+,-) 63; m = 5 (+,-) is 0, not 72
    assert [M.full_angle(nx, ny, 100) for nx, ny in ((0, 0), (1, 0), (1, 1), (0, 1))] == \
        [9, 27, 45, 63]
    assert M.full_angle(0, 1, 5) == 0 and M.full_angle(1, 0, 2000) == 18


@pytest.mark.parametrize("table", ["turn1", "turn2"])
def test_turn_table_is_the_cross_product_rule_at_every_input(table):
    """Every one of the 2^26 inputs (16 flag combinations x 2048 x 2048 slopes, 0..2047, the
    clamp's 5..2000 and beyond): wherever the cross product of the two direction vectors is
    not 0, the table turns the shorter way (left iff heading x bearing > 0). Where it is 0 (the
    vectors parallel: equal slopes in quadrants whose slopes have the same sign, or both 0),
    the table decides by its own rule: 16,392 inputs, every one also in the RTL slice."""
    f = getattr(M, table)
    m = np.arange(2048, dtype=np.int64)
    a, b = m[:, None], m[None, :]
    wrong = parallel = 0
    first = None
    for hx, hy, bx, by in itertools.product((0, 1), repeat=4):
        got = f(hx, hy, a, bx, by, b)
        cross = (-100 if hx else 100) * np.where(by, -b, b) - \
            np.where(hy, -a, a) * (-100 if bx else 100)
        bad = (got != np.where(cross > 0, M.LEFT, M.RIGHT)) & (cross != 0)
        if bad.any() and first is None:
            i, j = (int(k[0]) for k in np.nonzero(bad))
            first = (hx, hy, i, bx, by, j)
        wrong += int(bad.sum())
        parallel += int((cross == 0).sum())
    assert wrong == 0, f"{table}: {wrong} inputs turn the longer way; first {first}"
    assert parallel == 16392


def test_zero_slope_takes_its_quadrant_sign():
    """m = 0 in the (+x, -y) quadrant is -0: negative, as the RTL takes it (sbala_turn1's
    pos_b from the flags). Heading (+x, -y, 0), bearing (+x, +y, 0): the signed slopes are -0
    and +0, so Table 6.2's key is (m_BD >= 0, m_B < 0): any difference, R in the
    "D above, robot up" column, flipped once by the robot moving down (h_ny): L. The cross
    product is 0 here (both vectors (100, 0)): only the table's own rule decides."""
    assert M.slope_positive(0, 1) == 0 and M.slope_positive(1, 1) == 1
    assert M.turn1(0, 1, 0, 0, 0, 0) == M.LEFT
    # the former model (sign of 0 taken as +): key (1, 1, 0) -> (R, L, L, R)[1] = L as well,
    # but bearing (+x, -y, 0) from heading (+x, +y, 0): former key (1, 1, 0) -> col 2: L;
    # now (0, 1, 0) -> col 2: R, as the RTL
    assert M.turn1(0, 0, 0, 0, 1, 0) == M.RIGHT


def test_turn_tables_hand_worked():
    # heading +x (m 5, (+,+)), bearing up-right steeper (m 100): turn left; bearing (+,-): right
    assert M.turn1(0, 0, 5, 0, 0, 100) == M.LEFT and M.turn1(0, 0, 5, 0, 1, 100) == M.RIGHT
    # equal slopes: m_BD - m_B = 0 is the "<= 0" row (R in the D above B, robot up column)
    assert M.turn1(0, 0, 100, 0, 0, 100) == M.RIGHT
    # heading along BD (+,+) m 100, leader steeper (m 200, (+,+)): left (BD x AD > 0)
    assert M.turn2(0, 0, 100, 0, 0, 200) == M.LEFT and M.turn2(0, 0, 200, 0, 0, 100) == M.RIGHT


def test_hypot_against_math():
    """Against float math: with F = max(a, 7a/8 + b/2) (a = max, b = min), F / hypot(x, y)
    lies in [0.970, 1.008] (the approximation's own error, every pair below 256), and the
    integer shifts put h within [F - 1/2, F + 7/8] (a >> 3 truncates down, b >> 1 too); hand-
    worked: (100, 100) -> 138, (800, 0) -> 800, (7, 3) -> 7 - 0 + 1 = 8."""
    lo, hi = 2.0, 0.0
    for x in range(0, 256):
        for y in range(0, 256):
            a, b = max(x, y), min(x, y)
            f = max(a, 7 * a / 8 + b / 2)
            h = M.hyp(x, y)
            assert f - 0.5 <= h <= f + 0.875, (x, y, h, f)
            if a:
                r = f / math.hypot(x, y)
                lo, hi = min(lo, r), max(hi, r)
    assert 0.970 < lo < 0.971 and 1.007 < hi < 1.008, (lo, hi)
    assert (M.hyp(100, 100), M.hyp(800, 0), M.hyp(7, 3), M.hyp(3, 7)) == (138, 800, 8, 8)


def test_dividers_against_exact_integers():
    """The saturating divides against Python's exact integer division (truncation toward zero
    for sbala_div), hand-worked: 7 / 2 = 3, -7 / 2 = -3 (not -4), 255 / 0 saturates."""
    for n in range(-300, 301):
        for d in range(0, 40):
            q, ovf = M.div(n, d, 5)
            exact = None if d == 0 else abs(n) // d
            if exact is None or exact > 31:
                assert ovf and q == (-31 if n < 0 else 31), (n, d)
            else:
                assert not ovf and q == (-exact if n < 0 else exact), (n, d)
            if n >= 0:
                want = 31 if d == 0 or n // d > 31 else n // d
                assert U.sat_div(n, d, 5) == want
    assert M.div(7, 2, 8) == (3, False) and M.div(-7, 2, 8) == (-3, False)
    assert U.sat_div(255, 0, 16) == 65535 and U.sat_div(65535 * 3, 3, 16) == 65535
    assert U.sat_div(65536 * 3 - 1, 3, 16) == 65535 and U.sat_div(65536 * 3, 3, 16) == 65535


def test_isqrt_against_math():
    x = np.arange(1 << 16)
    from models.sobel import isqrt
    assert np.array_equal(isqrt(x), [math.isqrt(int(v)) for v in x])


# ------------------------------------------------------------------------ RTL against model
def all_units_vectors() -> np.ndarray:
    """{turn-table vector, low 13 bits}: the turn tables' vectors beside 0..8191 over and over
    (every input of the LUT, isqrt at 13 bits, hypot at 6, ppir_div at 8 / 4)."""
    t = turn_vectors()
    low = np.resize(np.arange(8192, dtype=np.uint64), t.size)
    return (t << np.uint64(13)) | low


def test_rtl_all_units(sim, tmp_path):
    """The default run's unit test: one build, every table at once (tb/units/tb_units.v)."""
    play(sim, "units", U.AllUnits(), all_units_vectors(), tmp_path, icarus_every=32)


@pytest.mark.slow
def test_rtl_lut_exhaustive(sim, tmp_path):
    v = lut_vectors()
    assert v.size == 8192
    play(sim, "sbala_lut", U.LutUnit(), v, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("unit,stage", [("sbala_turn1", U.Turn1Unit()),
                                        ("sbala_turn2", U.Turn2Unit())])
def test_rtl_turn_tables(sim, tmp_path, unit, stage):
    v = turn_slice_vectors()
    assert v.size == 16 * 2048 * 9 + 32768
    play(sim, unit, stage, v, tmp_path, icarus_every=64)


@pytest.mark.slow
@pytest.mark.parametrize("w", [6, 15])
def test_rtl_hypot(sim, tmp_path, w):
    play(sim, "sbala_hypot", U.HypotUnit(w), hypot_vectors(w), tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("w", [12, 13, 21])
def test_rtl_isqrt(sim, tmp_path, w):
    play(sim, "isqrt", U.IsqrtUnit(w), isqrt_vectors(w), tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("p", [(8, 4, 5, 2), (8, 5, 4, 4), (40, 24, 16, 6)])
def test_rtl_ppir_div(sim, tmp_path, p):
    play(sim, "ppir_div", U.PpirDivUnit(*p), div_vectors(p[0], p[1], p[2], False), tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("p", [(8, 4, 5, 2), (8, 5, 4, 3), (15, 11, 12, 6), (30, 15, 14, 7)])
def test_rtl_sbala_div(sim, tmp_path, p):
    play(sim, "sbala_div", U.SbalaDivUnit(*p), div_vectors(p[0], p[1], p[2], True), tmp_path)


def test_a_wrong_value_names_the_vector(tmp_path):
    """The report of a differing result names the vector and its inputs (Verilator only: the
    scoreboard is the same on both; the default run's build)."""
    v = all_units_vectors()
    with pytest.raises(SimulationFailed, match=rf"^units vector 244 of the table, inputs "
                       rf"\[{int(v[244])}\] \(fields of \[39\] bits\): .*row 1 column 116 "):
        play("verilator", "units", U.AllUnits(), v, tmp_path,
             poison={"stage": "units", "frame": 0, "row": 1, "column": 116, "field": 4})
