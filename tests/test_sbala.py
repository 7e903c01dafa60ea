"""SBALA: model properties (rule tables == cross-product rule, thesis point A) and RTL == model
on both simulators, plus the 8- and 70-clock claims read from the waveform dump (tb.claims)."""
from __future__ import annotations

import itertools
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from models import sbala as M
from tb.claims import Dump, pulse_latency
from tb.runner import SimulationFailed
from tb.sbala.bench import run_sbala
from tb.waves import edge_time_ps

# ------------------------------------------------------------------ model: rule tables
SLOPES = [5, 6, 10, 37, 99, 100, 101, 173, 500, 1999, 2000]


def test_turn1_table_equals_cross_rule_exhaustive():
    n = 0
    for hx, hy, bx, by in itertools.product((0, 1), repeat=4):
        for mb, mbd in itertools.product(SLOPES, repeat=2):
            want = M.cross_turn(M.dir_vector(hx, hy, mb), M.dir_vector(bx, by, mbd))
            if want is None:
                continue
            assert M.turn1(hx, hy, mb, bx, by, mbd) == want, (hx, hy, mb, bx, by, mbd)
            n += 1
    assert n > 1500


def test_turn2_table_equals_cross_rule_exhaustive():
    for bx, by, ax, ay in itertools.product((0, 1), repeat=4):
        for mbd, mad in itertools.product(SLOPES, repeat=2):
            want = M.cross_turn(M.dir_vector(bx, by, mbd), M.dir_vector(ax, ay, mad))
            if want is not None:
                assert M.turn2(bx, by, mbd, ax, ay, mad) == want


@settings(max_examples=400, deadline=None)
@given(st.floats(0, 360, exclude_max=True), st.floats(0, 360, exclude_max=True))
def test_turn1_shorter_turn_property(th_h, th_t):
    """From real headings (away from the clamp band and from parallel), the table turns the
    shorter way: the left turn is the one by less than 180 degrees counter-clockwise."""
    d = (th_t - th_h) % 360
    if min(d, 360 - d) < 6 or abs(d - 180) < 6:
        return
    for th in (th_h, th_t):   # keep away from the slope clamp (2.86 deg of the axes)
        if min(th % 90, 90 - th % 90) < 3.5:
            return
    mh, hx, hy = M.leader_inputs(th_h)
    mt, tx, ty = M.leader_inputs(th_t)
    assert M.turn1(hx, hy, mh, tx, ty, mt) == (M.LEFT if d < 180 else M.RIGHT)
    assert M.turn2(hx, hy, mh, tx, ty, mt) == (M.LEFT if d < 180 else M.RIGHT)


def test_lut_bins():
    for deg in range(3, 88):   # the clamp covers 2.86 .. 87.13 deg
        m = M.clamp_slope(round(100 * math.tan(math.radians(min(deg, 89.9)))))
        a = M.lut_angle(m)
        assert abs(5 * a - deg) <= 3.5, (deg, m, a)


def test_hyp_and_div():
    assert M.hyp(100, 100) == 138 and M.hyp(800, 800) == 1100
    assert M.div(-7, 2, 8) == (-3, False) and M.div(5, 0, 4) == (15, True)


# ------------------------------------------------------------------ model: thesis point A
def test_point_a_thesis_figures():
    a90 = M.point_a(4000, 4000, 2000, 1, 0, 0, 400)
    assert (a90["x1"], a90["y1"]) == (4400, 4020)           # Y: (4400, 4020), 0.5 % in y
    a45 = M.point_a(4000, 4000, 100, 1, 0, 0, 400)
    assert a45["ox"] == 291 == round(400 / 1.375)          # SPEC: 400/1.375 = 291
    a0 = M.point_a(4000, 4000, 5, 1, 0, 0, 400)
    assert (a0["x1"], a0["y1"]) == (4020, 4400)            # 0.5 % in x
    assert abs(a90["y1"] - 4000) / 4000 == pytest.approx(0.005)


@settings(max_examples=300, deadline=None)
@given(st.integers(-20000, 20000), st.integers(-20000, 20000), st.floats(0, 360),
       st.integers(0, 1), st.integers(100, 2000))
def test_point_a_close_to_exact(x0, y0, theta, side, nr):
    m, nx, ny = M.leader_inputs(theta)
    a = M.point_a(x0, y0, m, nx, ny, side, nr)
    ex, ey = M.exact_point_a(x0, y0, theta, side, nr)
    # shift-add root (<= 12 % of nR) plus the 2.86-deg slope clamp (5 % of nR)
    assert math.hypot(a["x1"] - ex, a["y1"] - ey) <= 0.17 * nr + 2


def test_frame_c_on_leader_line():
    a = M.point_a(4000, 4000, 100, 0, 0, 1, 400)            # 45 deg, A on the left
    fr = M.frame(a, 1000, 2000, 0, 0, 100, 0, 200)
    ref = M.exact_points(4000, 4000, 45, 1, 400, 1000, 2000, 0, 200)
    assert abs(fr["x3"] - (a["x1"] + (ref["x3"] - ref["x1"]))) < 3


# ------------------------------------------------------------------ RTL == model
def test_rtl_point_a_thesis(sim):
    rdir = run_sbala(sim, "sbala-default", "point_a_thesis")
    out = json.loads((rdir / "point_a.json").read_text())
    assert [(o["a_x"], o["a_y"], o["clocks"]) for o in out] == [
        (4400, 4020, 8), (4291, 4291, 8), (4020, 4400, 8)]


def test_rtl_random(sim):
    run_sbala(sim, "sbala-default", "random_frames", env={"SBALA_SEED": "11", "SBALA_N": "40"})


# followers more than 46,341 to the right of A (|dx|^2 >= 2^31: bit 31 of the 34-bit square
# set), each with its foot point F one short of a rounding edge of qe * 50 / |dot| or
# qe * Mp / (2 |dot|), so |BD|^2 off by 2 moves F by one (found by a seeded search of the
# model's F formula; issue 13: make mutate's sbala mutant 6 survived every other test)
FAR_X = [
    (dict(x0=-67460, y0=1954, m=901, nx=0, ny=1, side=0, nr=373),
     dict(x2=-19533, y2=3183, h_m=100, h_nx=0, h_ny=0, extended=0, r0=200)),
    (dict(x0=-61373, y0=-1355, m=540, nx=0, ny=1, side=0, nr=33),
     dict(x2=-10503, y2=-2966, h_m=100, h_nx=0, h_ny=0, extended=0, r0=200)),
    (dict(x0=-65936, y0=-826, m=1703, nx=1, ny=0, side=1, nr=235),
     dict(x2=-4114, y2=-276, h_m=100, h_nx=0, h_ny=0, extended=0, r0=200)),
]


def far_x_foot(lead: dict, fol: dict, extra: int = 0) -> tuple[int, int]:
    """F's offsets (fx, fy) from A by the formula written out (exact integers), with |BD|^2
    ``extra`` too large: floor(50 qe / |dot|), floor(Mp qe / (2 |dot|))."""
    a = M.point_a(**lead)
    ex, ey = fol["x2"] - a["x1"], fol["y2"] - a["y1"]
    s = -1 if a["nx"] != a["ny"] else 1
    dot = abs(100 * ex - s * a["Mp"] * ey)
    qe = ex * ex + ey * ey + extra
    return 50 * qe // dot, a["Mp"] * qe // (2 * dot)


def test_far_followers_sit_at_a_rounding_edge():
    for lead, fol in FAR_X:
        a = M.point_a(**lead)
        assert 46341 <= fol["x2"] - a["x1"] <= 65535
        f = M.frame(a, **fol)
        fx, fy = far_x_foot(lead, fol)
        assert f["f_inf"] == 0 and (f["x6"], f["y6"]) != (a["x1"], a["y1"])
        assert abs(f["x6"] - a["x1"]) == fx and abs(f["y6"] - a["y1"]) == fy
        assert far_x_foot(lead, fol, 2) != (fx, fy)


def test_rtl_far_followers_on_x(sim, tmp_path):
    from tb.sbala.bench import run_sbala_json
    job = [{**lead, **fol} for lead, fol in FAR_X]
    got = run_sbala_json(sim, "job_file", "SBALA_JOB", job, "job_out.json")
    for (lead, fol), g in zip(FAR_X, got):
        f = M.frame(M.point_a(**lead), **fol)
        assert tuple(g["F"]) == (f["x6"], f["y6"]), (lead, fol, g)


def test_a_wrong_value_is_reported_where_it_is(sim):
    """The record scoreboard's own test: one expected frame output flipped (frame record 2,
    bd_m) fails the run with the stream, record, field, both clocks and the geometry that
    produced it (the follower's inputs, the frame number and the leader of the A it used), and
    leaves the expected waves, in which bd_m holds the flipped value at that clock."""
    with pytest.raises(SimulationFailed, match=(
            r"sbala-frame: 1 of 6 records differ in value; first: record 2 field bd_m expected "
            r"(\d+) got (\d+) on clock (\d+) \(expected clock \3\); inputs: frame 2: follower "
            r"x2=-?\d+ y2=-?\d+ h_m=\d+ h_nx=[01] h_ny=[01] extended=[01] r0=\d+ \(frame on clock "
            r"\d+\); A of (A \d+: leader x0=-?\d+ y0=-?\d+ m=\d+ nx=[01] ny=[01] side=[01] nr=\d+ "
            r"\(slope_ok on clock \d+\)|no A yet \(reset values\))\. Expected waves: "
            r"(\S+sbala-frame-expected\.vcd)")) as e:
        run_sbala(sim, "sbala-default", "random_frames", run_name="poison",
                  env={"SBALA_SEED": "11", "SBALA_N": "6", "SBALA_POISON": "frame:2:bd_m"})
    m = re.search(r"bd_m expected (\d+) got (\d+) on clock (\d+).*Expected waves: (\S+\.vcd)",
                  str(e.value))
    want, got, clock, vcd = int(m.group(1)), int(m.group(2)), int(m.group(3)), Path(m.group(4))
    assert want == got ^ 1 and "sbala-a:" not in str(e.value)
    d = Dump(vcd)
    t, v = d.changes("expected.bd_m")
    at = int(v[np.searchsorted(t, edge_time_ps(clock) - 1, side="right") - 1])
    assert at == want
    t, v = d.changes("expected.frame_done")
    assert int(v[np.searchsorted(t, edge_time_ps(clock) - 1, side="right") - 1]) == 1
    assert {"expected.c_x", "expected.cmd", "expected.state"} <= set(d.names())


def test_job_and_loop_tests_refuse_to_run_without_their_input(sim):
    for case, key in (("job_file", "SBALA_JOB"), ("pursuit_loop", "SBALA_LOOP")):
        with pytest.raises(SimulationFailed, match=f"{case} needs {key}"):
            run_sbala(sim, "sbala-default", case, run_name=f"no-{key}")


@pytest.mark.slow
def test_rtl_random_bpc2(sim):
    p = M.Params(FDIV_BPC=2, TOL_STEPS=2, TOL_LEN=40, STOP_DIST=60)
    run_sbala(sim, "sbala-bpc2", "random_frames", p, env={"SBALA_SEED": "5", "SBALA_N": "20"})


@pytest.mark.slow
def test_rtl_random_long(sim):
    run_sbala(sim, "sbala-default", "random_frames", env={"SBALA_SEED": "99", "SBALA_N": "600"},
              run_name="random-long")


# ------------------------------------------------------------------ claims from the dump
def test_claims_from_dump(sim):
    """Yu 2011 6.5: A on the 8th clock after iSlope_ok; Yu 2011 6.4: all points within 70 clocks.

    Read from the waveform dump with tb.claims (runner ``waves=True``: Verilator built with
    --trace in ``sbala-default-waves``, Icarus writes dump.fst). A sample is the value a register
    takes on a rising edge: slope_ok sampled on edge t gives A and the a_ready pulse written by
    edge t + 8, so a_ready is sampled on edge t + 9; likewise frame_done is written by edge
    t + 8 + K_DONE after the edge that samples frame (both triggers come on the same edge)."""
    rdir = run_sbala(sim, "sbala-default", "same_edge_triggers", run_name="claims", waves=True)
    d = Dump.find(rdir)
    names = ["tb_sbala.slope_ok", "tb_sbala.a_ready", "tb_sbala.frame", "tb_sbala.frame_done"]
    s = d.sample("tb_sbala.clk", names)
    slope_ok, a_ready, frame, frame_done = (s[n] for n in names)
    n_trig = int((slope_ok == 1).sum())
    assert n_trig == 4 and int((a_ready == 1).sum()) == n_trig
    assert int((frame == 1).sum()) == n_trig and int((frame_done == 1).sum()) == n_trig
    print(pulse_latency(slope_ok, a_ready, 8 + 1, claim="A written on the 8th edge after slope_ok"))
    frame_clocks = 8 + M.frame_latency(M.Params())
    assert frame_clocks <= 70, frame_clocks
    print(pulse_latency(frame, frame_done, frame_clocks + 1,
                        claim=f"all points written {frame_clocks} (<= 70) edges after frame"))
