"""The harness conventions hold on every simulator (HDL clock, clock numbering), and the
project's Verilator main loop (tb/hdl/verilator_main.cpp) behaves like cocotb's."""
import json

import pytest

from tb.runner import TB, hdl, run, selected_simulators

SELFTEST = hdl("clk_gen") + [TB / "selftest/tb_selftest.v"]


def test_clock_numbering(sim):
    run(sim, "tb_selftest", SELFTEST, "tb.selftest.test_selftest", name="selftest",
        testcase="registered_increment")


def _trace(sim, monkeypatch, main=None, stats=None):
    if stats is not None:
        monkeypatch.setenv("UBIBOT_MAIN_STATS", str(stats))
    if main:
        monkeypatch.setenv("UBIBOT_VERILATOR_MAIN", main)
    else:
        monkeypatch.delenv("UBIBOT_VERILATOR_MAIN", raising=False)
    rdir = run(sim, "tb_selftest", SELFTEST, "tb.selftest.test_selftest", name="selftest",
               testcase="trigger_trace", run_name=f"trace-{main or 'ubibot'}")
    return json.loads((rdir / "trace.json").read_text())


@pytest.mark.skipif("verilator" not in selected_simulators(), reason="SIM excludes verilator")
def test_verilator_main_loop_fires_triggers_like_cocotbs(monkeypatch, tmp_path):
    """Timers, edges after long quiet stretches, ReadWrite, NextTimeStep, ClockCycles: every
    trigger fires at the same time, clock and values under the fast-path main loop as under
    cocotb's verilator.cpp; and a Python thread runs while the simulator does (cocotb's
    loop keeps the GIL, so there it hardly runs)."""
    stats = tmp_path / "main_stats.json"
    ours = _trace("verilator", monkeypatch, stats=stats)
    monkeypatch.delenv("UBIBOT_MAIN_STATS")
    theirs = _trace("verilator", monkeypatch, main="cocotb")
    assert len(ours["trace"]) == len(theirs["trace"]) == 16
    for a, b in zip(ours["trace"], theirs["trace"]):
        assert a == b, f"project main {a} != cocotb main {b}"
    print("thread iterations:", ours["thread_iterations"], theirs["thread_iterations"])
    assert ours["thread_iterations"] > 200, ours["thread_iterations"]
    # the records matched with the loop's own list of watched signals in use: every
    # value-change callback of the trace was tracked (none made every quiet step call
    # Verilator's callValueCbs), and most of the run's steps (the 500000 clocks under one
    # Timer) called it not at all
    cbs = json.loads(stats.read_text())
    print("main loop:", cbs)
    steps, cbs = cbs["steps"], cbs["value_cbs"]
    assert cbs["watch"] == 1 and cbs["untracked"] == 0 and cbs["tracked"] >= 3, cbs
    assert cbs["quiet_calls"] < steps // 100, (cbs, steps)


def test_trigger_trace_runs(sim, monkeypatch):
    """The same trigger sequence on every simulator (records are not compared across
    simulators: Icarus and Verilator differ in what a RisingEdge callback sees)."""
    t = _trace(sim, monkeypatch)
    assert t["trace"][0] == ["timer", 1234000]
    assert t["trace"][-1][0] == "end"


def test_tests_sharing_a_build_get_their_own_run_folders(monkeypatch):
    """Two tests that share one build (same parameters) must not share a run folder: under
    pytest -n one would delete the other's files while it runs."""
    from tb.runner import run_tag
    monkeypatch.setenv("PYTEST_CURRENT_TEST", "tests/test_x.py::test_a[icarus] (call)")
    a = run_tag("source")
    monkeypatch.setenv("PYTEST_CURRENT_TEST", "tests/test_x.py::test_b[icarus] (call)")
    b = run_tag("source")
    assert a != b and "test_a" in a and "test_b" in b
