"""PPIR (algorithms §8): rtl/ppir.v == models/ppir.py exactly on both simulators, the 8 + 1 clock
latency claim read from the waveform dump (tb.claims), and the integer model against the float
reference.

Float-reference tolerance (stated): the integer ratios are the exact ratio x100 truncated, so
``0 <= Rv_float - Rv_int < 1`` (likewise Rh) unless saturated at 65535; the shift-add square
roots truncate a/8 and b/2 and inherit the ratios' truncation, so
``|Rs_int - Rs_float| <= 2`` and ``|Rc_int - Rc_float| <= 2`` (float sqrt of the float ratios).
"""
from __future__ import annotations

import json
import random
import re
from pathlib import Path

import numpy as np

import pytest
from hypothesis import given, settings, strategies as st

from models.ppir import (DIST_LATENCY, RATIO_LATENCY, SAT, PpirIn, ppir_float, ppir_int,
                         result_clocks, shift_add_hypot)
from tb.claims import Dump, pulse_latency
from tb.ppir.bench import results, run_ppir
from tb.ppir import vectors as V
from tb.runner import SimulationFailed
from tb.waves import edge_time_ps


def boundary_vectors() -> list[PpirIn]:
    """Edges on purpose: equal labels, smallest labels, largest gaps and sizes, leader farther
    and nearer, zero sizes (saturate), every n, beta extremes, both formation flags."""
    v: list[PpirIn] = []
    M = 4095
    for n in range(8):
        for tri in (0, 1):
            v += [
                PpirIn(20, 20, 20, 20, 200, 100, n, tri),          # equal labels
                PpirIn(1, 1, 1, 1, 0, 0, n, tri),                   # smallest labels, no gap
                PpirIn(1, 1, 1, 1, 1, 1, n, tri),
                PpirIn(1, 1, 1, 1, M, M, n, tri),                   # largest gaps: saturate
                PpirIn(M, M, M, M, M, M, n, tri),                   # largest everything
                PpirIn(M, M, 1, 1, M, M, n, tri),                   # leader much farther
                PpirIn(1, 1, M, M, M, M, n, tri),                   # leader much nearer
                PpirIn(60, 40, 50, 30, 400, 0, n, tri),             # leader farther
                PpirIn(50, 30, 60, 40, 400, 0, n, tri),             # leader nearer
                PpirIn(0, 0, 0, 0, 0, 0, n, tri),                   # zero sizes: 65535
                PpirIn(0, 10, 10, 0, 5, 5, n, tri),
                PpirIn(M, M, M, M, 0, 0, n, tri),                   # zero gaps with big labels
                PpirIn(100, 100, 100, 100, 655, 655, n, tri),       # near the 16-bit edge
                PpirIn(100, 100, 100, 100, 656, 656, n, tri),
                PpirIn(30, 30, 29, 29, 3000, 3000, n, tri, 255),    # beta extremes
                PpirIn(30, 30, 29, 29, 300, 300, n, tri, 0),
                PpirIn(30, 30, 29, 29, 300, 300, n, tri, 1),
            ]
    return v


def random_vectors(seed: int, count: int) -> list[PpirIn]:
    return V.random_vectors(random.Random(seed), count)


def _run(sim: str, name: str, vectors: list[PpirIn] | None, tmp_path: Path, idle="random",
         seed=1, plusargs=(), run_name=None, build="ppir", waves=None, env=None) -> Path:
    return run_ppir(sim, vectors, name=build, run_name=run_name or name, idle=idle, seed=seed,
                    plusargs=plusargs, work=tmp_path, waves=waves, env=env)


# ------------------------------------------------------------------ RTL == model, both sims
def test_rtl_random(sim, tmp_path):
    seed = 20260512
    print(f"seed {seed}")
    _run(sim, "random", random_vectors(seed, 400), tmp_path, seed=seed)


def test_rtl_boundary(sim, tmp_path):
    rdir = _run(sim, "boundary", boundary_vectors(), tmp_path)
    # results.json (the CLI's rtl engine reads it): the RTL's values and writing edges
    res = results(rdir)
    assert len(res) == len(boundary_vectors())
    assert all(r["edge_dist"] == r["edge_ratio"] + 1 for r in res)
    v = boundary_vectors()[0]
    want = ppir_int(v.x0, v.y0, v.x1, v.y1, v.d, v.s, v.n, v.triangle, v.beta_x100)
    assert {k: res[0][k] for k in ("Rv", "Rh", "Rs", "Rc")} == want


def test_a_wrong_value_is_reported_where_it_is(sim, tmp_path):
    """The record scoreboard's own test: one expected field flipped (ratio record 5, rh) must
    fail the run with the stream, record, field, both clocks and the vector that produced it,
    and leave the expected waves beside the simulator's dump, at the dump's times: every
    expected rv/rh equals the dump's value at the clock it is sampled on, except the one
    flipped."""
    vecs = random_vectors(5, 12)
    with pytest.raises(SimulationFailed, match=(
            r"ppir-ratio: 1 of 12 records differ in value; first: record 5 field rh expected "
            r"\d+ got \d+ on clock (\d+) \(expected clock \1\); inputs: vector 5 "
            + re.escape(str(vecs[5])) + r" \(start on clock \d+\)\. Expected waves: "
            r"(\S+ppir-ratio-expected\.vcd)")) as e:
        _run(sim, "poison", vecs, tmp_path, waves=True, env={"PPIR_POISON": "ratio:5:rh"})
    m = re.search(r"on clock (\d+) .*?Expected waves: (\S+ppir-ratio-expected\.vcd)", str(e.value))
    clock, vcd = int(m.group(1)), Path(m.group(2))
    assert "ppir-dist" not in str(e.value)          # the other stream matched
    assert vcd.exists() and vcd.parent.name.startswith("run-")
    exp, dump = Dump(vcd), Dump.find(vcd.parent)
    s_exp = {n: exp.changes(f"expected.{n}") for n in ("ratio_valid", "rv", "rh")}
    s_rtl = {n: dump.changes(f"tb_ppir.{n}") for n in ("ratio_valid", "rv", "rh")}

    def at(ch, t):
        ts, vs = ch
        i = int(np.searchsorted(ts, t, side="right")) - 1
        return int(vs[i]) if i >= 0 else -1

    ps = _ps_per_unit(dump)
    t_end = int(dump.changes("tb_ppir.clk")[0][-1]) * ps
    diff = []
    # sample both files just before every rising edge: the strobes agree on every clock
    # after reset, the fields on every clock the strobe is high, except rh of the flipped record
    for c in range(1, (t_end - 6500) // 13000):
        t = edge_time_ps(c) - 1
        e_vld, r_vld = at(s_exp["ratio_valid"], t), at(s_rtl["ratio_valid"], t // ps)
        if r_vld == -1:                                # x in the RTL before its reset
            continue
        assert e_vld == r_vld, (c, e_vld, r_vld)
        if e_vld:
            for n in ("rv", "rh"):
                e_v, r_v = at(s_exp[n], t), at(s_rtl[n], t // ps)
                if e_v != r_v:
                    assert n == "rh" and e_v == r_v ^ 1, (c, n, e_v, r_v)
                    diff.append(c)
    assert diff == [clock], (diff, clock)


def _ps_per_unit(dump: Dump) -> int:
    m = re.fullmatch(r"(\d+)\s*(ps|ns|us)", str(dump._w.timescale).strip())
    assert m, dump._w.timescale
    return int(m.group(1)) * {"ps": 1, "ns": 1000, "us": 10**6}[m.group(2)]


def test_rtl_back_to_back(sim, tmp_path):
    """One start per clock: fully pipelined, results in order, each on its own clock."""
    _run(sim, "b2b", random_vectors(7, 64) + boundary_vectors()[:40], tmp_path, idle="none")


def test_rtl_scenes(sim, tmp_path):
    """Integer measurements of rendered Table 5.1 scenes (exact projection, tracker rounding)."""
    from models.ppir_scene import table_vectors
    _run(sim, "scenes", table_vectors(), tmp_path)


# ------------------------------------------------------------------ latency claim from the dump
def test_latency_claim_from_dump(sim, tmp_path):
    """Yu 2011 5.3: ratios on the 8th clock after the trigger, the square root 1 clock later.

    Read from the waveform dump with tb.claims (runner ``waves=True``: Verilator is built with
    --trace in its own ``ppir-waves`` folder, Icarus writes dump.fst). A sample is the value a
    register takes on a rising edge: ``start`` sampled on edge t gives rv/rh and ratio_valid
    written by edge t + 8 (models.ppir.RATIO_LATENCY), so the next stage samples ratio_valid on
    edge t + 9; rs/rc and dist_valid are written by t + 9 and sampled on t + 10."""
    vectors = random_vectors(3, 12) + boundary_vectors()[:4]
    rdir = _run(sim, "claim", vectors, tmp_path, waves=True)
    d = Dump.find(rdir)
    s = d.sample("tb_ppir.clk", ["tb_ppir.start", "tb_ppir.ratio_valid", "tb_ppir.dist_valid"])
    start, rvld, dvld = s["tb_ppir.start"], s["tb_ppir.ratio_valid"], s["tb_ppir.dist_valid"]
    n = len(vectors)
    assert int((start == 1).sum()) == n, (int((start == 1).sum()), n)
    assert int((rvld == 1).sum()) == n and int((dvld == 1).sum()) == n
    assert RATIO_LATENCY == 8 and DIST_LATENCY == 9
    print(pulse_latency(start, rvld, RATIO_LATENCY + 1,
                        claim="ratios written on the 8th edge after the edge that takes start"))
    print(pulse_latency(start, dvld, DIST_LATENCY + 1,
                        claim="square roots written on the 9th edge after the edge that takes start"))
    assert result_clocks(100) == {"ratio": 108, "dist": 109}


# ------------------------------------------------------------------ model vs float reference
def _check_against_float(v: PpirIn):
    i = ppir_int(v.x0, v.y0, v.x1, v.y1, v.d, v.s, v.n, v.triangle, v.beta_x100)
    f = ppir_float(v.x0, v.y0, v.x1, v.y1, v.d, v.s, v.n, bool(v.triangle), v.beta_x100 / 100)
    for k in ("Rv", "Rh"):
        if f[k] >= SAT:
            assert i[k] == SAT, (k, v, i, f)
        else:
            # exact rational truncated; the float may sit a hair below an integer
            assert -1e-6 <= f[k] - i[k] < 1 + 1e-6, (k, v, i, f)
    for k in ("Rs", "Rc"):
        if max(f["Rv"], f["Rh"]) < SAT - 200 and f[k] < SAT - 2:
            assert abs(i[k] - f[k]) <= 2, (k, v, i, f)


meas = st.integers(1, 4095)


@settings(max_examples=400, deadline=None)
@given(x0=meas, y0=meas, x1=meas, y1=meas, d=st.integers(0, 4095), s=st.integers(0, 4095),
       n=st.integers(0, 7), tri=st.integers(0, 1), beta=st.integers(1, 255))
def test_model_vs_float(x0, y0, x1, y1, d, s, n, tri, beta):
    _check_against_float(PpirIn(x0, y0, x1, y1, d, s, n, tri, beta))


def test_model_vs_float_boundary():
    for v in boundary_vectors():
        if 0 in (v.x0, v.y0, v.x1, v.y1) or v.beta_x100 == 0:
            r = ppir_int(v.x0, v.y0, v.x1, v.y1, v.d, v.s, v.n, v.triangle, v.beta_x100)
            if v.y0 == 0 or v.y1 == 0:
                assert r["Rv"] == SAT
            continue
        _check_against_float(v)


def test_model_known_values():
    # equal labels: av = 1, Rv = d'/y'
    assert ppir_int(20, 20, 20, 20, 200, 0, 3)["Rv"] == 1000
    # n = 3, y0 = 40, y1 = 20, d = 100: (1/2)(2.5 + 5) (7*40+20)/(8*40) = 3.515625
    assert ppir_int(40, 40, 20, 20, 100, 0, 3)["Rv"] == 351
    # triangle: Rh = s (1+beta)((2^n-1)+beta) / (2^(n+1) x1) = 100*1.95*7.95/(16*50)
    r = ppir_int(999, 1, 50, 1, 0, 100, 3, 1, 95)
    assert r["Rh"] == int(100 * 100 * 1.95 * 7.95 / (16 * 50))
    # triangle ignores x0
    assert r == ppir_int(7, 1, 50, 1, 0, 100, 3, 1, 95)
    # shift-add sqrt: a = 400, b = 300 -> 400 - 50 + 150 = 500
    assert ppir_int(1, 100, 1, 100, 400, 0, 0)["Rv"] == 400
    assert ppir_int(10, 100, 10, 100, 400, 30, 0)["Rs"] == 500
    # odd b, where truncating b/2 and rounding it differ (issue 13): a = 400, b = 301 ->
    # 400 - (400 >> 3) + (301 >> 1) = 400 - 50 + 150 = 500 (rounding b/2 up would give 501)
    r = ppir_int(100, 100, 100, 100, 400, 301, 0)
    assert (r["Rv"], r["Rh"], r["Rs"]) == (400, 301, 500)
    # and a/8 truncated: a = 407, b = 0 -> max(407, 407 - 50 + 0) = 407; a = 407, b = 101 ->
    # 407 - 50 + 50 = 407 (a/8 rounded to 51 would give 406, b/2 rounded to 51: 408)
    assert shift_add_hypot(407, 101) == 407 and shift_add_hypot(101, 407) == 407
    # saturation and zero denominators
    assert ppir_int(1, 1, 1, 1, 4095, 4095, 3)["Rv"] == SAT
    assert ppir_int(0, 0, 0, 0, 0, 0, 3) == {"Rv": SAT, "Rh": SAT, "Rs": SAT, "Rc": SAT}


def test_model_rejects_bad_inputs():
    with pytest.raises(ValueError):
        ppir_int(4096, 1, 1, 1, 0, 0)
    with pytest.raises(ValueError):
        ppir_int(1, 1, 1, 1, 0, 0, n=8)
    with pytest.raises(ValueError):
        ppir_int(1, 1, 1, 1, -1, 0)


# ------------------------------------------------------------------ CLI
def _cli(tmp_path, obj, *extra):
    import argparse
    import contextlib
    import io
    from ubibot import cmd_ppir
    f = tmp_path / "m.json"
    f.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    ap = argparse.ArgumentParser()
    cmd_ppir.add_parser(ap.add_subparsers())
    args = ap.parse_args(["ppir", "--json", str(f), *extra])
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = cmd_ppir.main(args)
    return rc, out.getvalue(), err.getvalue()


def test_cli_model(tmp_path):
    m = {"follower_width": 166, "follower_length": 99, "leader_width": 117, "leader_length": 43,
         "gap_d": 652, "gap_s": 1070, "n": 4, "triangle": True, "beta": 0.95}
    rc, out, _ = _cli(tmp_path, m)
    assert rc == 0
    assert json.loads(out) == ppir_int(166, 99, 117, 43, 652, 1070, 4, 1, 95)


def test_cli_errors(tmp_path):
    for bad in ("{not json", "[1, 2]", {"x0": 1}, {"x0": 1, "y0": 1, "x1": 1, "y1": 1, "d": 1,
                                                   "s": 5000},
                {"x0": 1, "y0": 1, "x1": 1, "y1": 1, "d": 1, "s": 1, "colour": "blue"}):
        rc, out, err = _cli(tmp_path, bad)
        assert rc != 0 and out == "" and err.startswith("ubibot ppir:"), (bad, rc, out, err)


def test_cli_rtl(sim, tmp_path):
    m = {"x0": 384, "y0": 229, "x1": 254, "y1": 100, "d": 1501, "s": 7, "n": 3}
    rc, out, err = _cli(tmp_path, m, "--engine", "rtl", "--sim", sim)
    assert rc == 0, err
    assert json.loads(out.strip().splitlines()[-1]) == ppir_int(384, 229, 254, 100, 1501, 7, 3)
