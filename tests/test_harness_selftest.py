"""The harness conventions hold on every simulator (HDL clock, clock numbering)."""
from tb.runner import TB, hdl, run


def test_clock_numbering(sim):
    run(sim, "tb_selftest", hdl("clk_gen") + [TB / "selftest/tb_selftest.v"],
        "tb.selftest.test_selftest", name="selftest")


def test_tests_sharing_a_build_get_their_own_run_folders(monkeypatch):
    """Two tests that share one build (same parameters) must not share a run folder: under
    pytest -n one would delete the other's files while it runs."""
    from tb.runner import run_tag
    monkeypatch.setenv("PYTEST_CURRENT_TEST", "tests/test_x.py::test_a[icarus] (call)")
    a = run_tag("source")
    monkeypatch.setenv("PYTEST_CURRENT_TEST", "tests/test_x.py::test_b[icarus] (call)")
    b = run_tag("source")
    assert a != b and "test_a" in a and "test_b" in b
