"""tb.runner.run tells a failed cocotb test (a failure whose first line is the assertion) from a
simulator that died (a crash with the log's tail), on every simulator.

The bench is the harness self-test top (tb/selftest/tb_selftest.v) with cocotb tests that fail on
purpose (tb/selftest/test_failing.py): the expected texts below are written here by hand from
that module, not taken from the runner."""
import os
import subprocess
import sys
import textwrap

import pytest

from pathlib import Path

from tb.runner import ROOT, TB, CocotbTestFailed, SimulationFailed, build, hdl, run

SELFTEST = hdl("clk_gen") + [TB / "selftest/tb_selftest.v"]
ASSERTION = "AssertionError: selftest: deliberate failure, q is 1 and the bench wants 99"


def _run(sim, testcase):
    return run(sim, "tb_selftest", SELFTEST, "tb.selftest.test_failing", name="selftest",
               testcase=testcase, run_name=f"failing-{testcase}")


def test_a_failed_assertion_is_a_failure_with_the_assertion_first(sim):
    with pytest.raises(CocotbTestFailed) as info:
        _run(sim, "fails_on_purpose")
    lines = str(info.value).splitlines()
    assert lines[0] == ASSERTION
    assert lines[1].startswith("cocotb test tb.selftest.test_failing.fails_on_purpose failed "
                               f"(1 of 1 failed) in the {sim} run of tb_selftest (selftest); log ")
    assert lines[1].endswith("sim.log")
    assert "crashed" not in str(info.value)
    # the traceback cocotb recorded names the line of the assertion
    assert "test_failing.py" in str(info.value) and "assert q == 99" in str(info.value)
    # still a SimulationFailed, so existing pytest.raises(SimulationFailed, match=...) hold
    assert isinstance(info.value, SimulationFailed)


def test_a_bare_assert_shows_its_source_line(sim):
    with pytest.raises(CocotbTestFailed) as info:
        _run(sim, "bare_assert_fails")
    first = str(info.value).splitlines()[0]
    # cocotb rewrites asserts of test_*.py modules: the message is the comparison
    assert first.startswith("AssertionError: assert 0 == 5"), first


def test_a_dead_simulator_is_still_a_crash(sim):
    with pytest.raises(SimulationFailed) as info:
        _run(sim, "crashes_on_purpose")
    assert not isinstance(info.value, CocotbTestFailed)
    text = str(info.value)
    assert text.startswith(f"{sim} run of tb_selftest (selftest) crashed: no cocotb results "
                           "file"), text.splitlines()[0]
    assert "sim.log" in text.splitlines()[0]
    # the log's tail follows: cocotb's start-up lines name the test that was running
    assert "crashes_on_purpose" in text


def test_pytest_shows_the_assertion_on_the_first_line_of_its_error(sim, tmp_path):
    """Through pytest itself: the short summary line and the first 'E' line of the failure
    report both carry the assertion."""
    (tmp_path / "test_inner.py").write_text(textwrap.dedent(f'''
        from tb.runner import TB, hdl, run
        def test_inner():
            run({sim!r}, "tb_selftest", hdl("clk_gen") + [TB / "selftest/tb_selftest.v"],
                "tb.selftest.test_failing", name="selftest", testcase="fails_on_purpose",
                run_name="failing-inner")
        '''))
    (tmp_path / "pytest.ini").write_text("[pytest]\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT), COLUMNS="300")
    env.pop("PYTEST_ADDOPTS", None)
    out = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rf", "-p", "no:cacheprovider",
                          "-p", "no:hypothesispytest", "test_inner.py"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 1, out.stdout + out.stderr
    summary = [l for l in out.stdout.splitlines() if l.startswith("FAILED ")]
    assert summary == [f"FAILED test_inner.py::test_inner - tb.runner.CocotbTestFailed: "
                       f"{ASSERTION}"], out.stdout
    errors = [l for l in out.stdout.splitlines() if l.startswith("E ")]
    assert errors, out.stdout
    assert errors[0].split(None, 1) == ["E", f"tb.runner.CocotbTestFailed: {ASSERTION}"], out.stdout


def _results(tmp_path, body):
    path = tmp_path / "results.xml"
    path.write_text('<?xml version="1.0" encoding="utf-8"?>\n<testsuites><testsuite name="all" '
                    f'package="all">{body}</testsuite></testsuites>')
    (tmp_path / "sim.log").write_text("start-up\nlast line of the log\n")
    return path, tmp_path / "sim.log"


def test_the_simulation_ending_under_a_test_is_a_crash(tmp_path):
    """An HDL $finish (or a simulator giving up) while a cocotb test runs: cocotb records the
    test as failed with SimFailure; that is the simulator, not an assertion."""
    results, log = _results(tmp_path, '<testcase classname="tb.m" name="t" time="1">'
                            '<failure message="cocotb expected it would shut down the simulation, '
                            'but the simulation ended prematurely." type="SimFailure">tb</failure>'
                            '</testcase>')
    from tb.runner import check_results
    with pytest.raises(SimulationFailed) as info:
        check_results(results, log, "icarus run of tb_x (x)", SystemExit(1))
    assert not isinstance(info.value, CocotbTestFailed)
    assert str(info.value).startswith("icarus run of tb_x (x) crashed: the simulation ended "
                                      "during cocotb test tb.m.t")
    assert str(info.value).endswith("last line of the log\n")


def test_no_cocotb_test_ran_is_an_error(tmp_path):
    from tb.runner import check_results
    results, log = _results(tmp_path, "")
    with pytest.raises(SimulationFailed, match=r"^icarus run of tb_x \(x\): no cocotb test ran"):
        check_results(results, log, "icarus run of tb_x (x)")


def test_every_failed_test_is_named(tmp_path):
    from tb.runner import check_results
    results, log = _results(tmp_path, ''.join(
        f'<testcase classname="tb.m" name="t{k}" time="1"><failure message="m{k}&#10;more" '
        f'type="ValueError">trace{k}</failure></testcase>' for k in (1, 2)))
    with pytest.raises(CocotbTestFailed) as info:
        check_results(results, log, "icarus run of tb_x (x)", SystemExit(1))
    lines = str(info.value).splitlines()
    assert lines[0] == "ValueError: m1"
    assert lines[1].startswith("cocotb test tb.m.t1 failed (2 of 2 failed)")
    assert lines[2] == "  also failed: tb.m.t2: ValueError: m2"
    assert lines[3] == "trace1"
    assert [f.test for f in info.value.failures] == ["tb.m.t1", "tb.m.t2"]


def test_verilator_builds_use_the_shared_precompiled_header():
    """A Verilator build compiles its model as one file with the runtime headers precompiled
    once for all builds (tb/hdl/vl_pch.py); gcc says in the build log when it cannot use them
    (-Winvalid-pch), and then the build would only be slower, so this test is what notices."""
    _, bdir = build("verilator", "tb_selftest", SELFTEST, name="selftest")
    log = (bdir / "build.log").read_text(errors="replace")
    line = [l for l in log.splitlines() if "-o Vtop__ALL.o" in l]
    assert len(line) == 1 and "-include " in line[0], log[-3000:]
    header = Path(line[0].split("-include ", 1)[1].split()[0])
    assert header.with_name(header.name + ".gch").is_file(), header
    assert "Winvalid-pch" in line[0]
    assert "invalid-pch" not in log.replace("-Winvalid-pch", "") and "not used because" not in log


def test_optimization_level_auto_is_o0_for_small_frames_o2_for_full(monkeypatch):
    """UBIBOT_VL_OPT: auto (the suite's) picks by the bench's source size; a level is taken as
    given; anything else is refused naming the variable. A build at another level than the
    default has a folder of its own (tools and tests do not rebuild each other's)."""
    from tb import runner
    monkeypatch.setenv("UBIBOT_VL_OPT", "auto")
    assert runner.verilator_opt({"MAX_WORDS": 16 + 64 * 48}) == "-O0"
    assert runner.verilator_opt({"MAX_WORDS": 16 + 1280 * 1024}) == "-O2"
    assert runner.verilator_opt({"MAX_WORDS": 300_000}) == "-O2"
    assert runner.verilator_opt({"MAX_WORDS": 299_999}) == "-O0"
    assert runner.verilator_opt({}) == "-O0" and runner.verilator_opt(None) == "-O0"
    monkeypatch.setenv("UBIBOT_VL_OPT", "-O1")
    assert runner.verilator_opt({"MAX_WORDS": 16 + 1280 * 1024}) == "-O1"
    monkeypatch.delenv("UBIBOT_VL_OPT")
    assert runner.verilator_opt({}) == "-O2"
    monkeypatch.setenv("UBIBOT_VL_OPT", "-O9")
    with pytest.raises(ValueError, match=r"^UBIBOT_VL_OPT='-O9': expected auto or one of"):
        runner.verilator_opt({})
    monkeypatch.setenv("UBIBOT_VL_OPT", "auto")
    _, bdir = build("verilator", "tb_selftest", SELFTEST, name="selftest")
    assert bdir.name == "selftest-O0"
    log = (bdir / "build.log").read_text(errors="replace")
    assert "-O0" in [l for l in log.splitlines() if "-o Vtop__ALL.o" in l][0]
