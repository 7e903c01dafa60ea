"""The harness conventions hold on every simulator (HDL clock, clock numbering)."""
from tb.runner import TB, hdl, run


def test_clock_numbering(sim):
    run(sim, "tb_selftest", hdl("clk_gen") + [TB / "selftest/tb_selftest.v"],
        "tb.selftest.test_selftest", name="selftest")
