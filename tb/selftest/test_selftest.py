"""Self-test of the harness conventions: the HDL clock, and the clock number `cycle`.

`cycle` counts rising edges. Read it in the ReadOnly phase: there both simulators agree that it
holds (number of the edge just passed) + 1, which is also the number of the edge that will
sample anything Python drives now. (At a RisingEdge callback Icarus shows the value before the
edge's update and Verilator the value after it, so benches never read `cycle` there.)
"""
import cocotb
from cocotb.triggers import RisingEdge, ReadOnly


@cocotb.test()
async def registered_increment(dut):
    """q = a + 1 one clock later; cycle counts edges."""
    await RisingEdge(dut.clk)
    await ReadOnly()
    c0 = int(dut.cycle.value)
    await RisingEdge(dut.clk)
    dut.a.value = 41                   # sampled by edge number c0 + 1
    await ReadOnly()
    assert int(dut.cycle.value) == c0 + 1
    await RisingEdge(dut.clk)
    await ReadOnly()
    assert int(dut.q.value) == 42
    assert int(dut.cycle.value) == c0 + 2
