"""Self-test of the harness conventions: the HDL clock, and the clock number `cycle`.

`cycle` counts rising edges. Read it in the ReadOnly phase: there both simulators agree that it
holds (number of the edge just passed) + 1, which is also the number of the edge that will
sample anything Python drives now. (At a RisingEdge callback Icarus shows the value before the
edge's update and Verilator the value after it, so benches never read `cycle` there.)
"""
import json
import os
import threading
import time
from pathlib import Path

import cocotb
from cocotb.triggers import (ClockCycles, FallingEdge, NextTimeStep, ReadOnly, ReadWrite,
                             RisingEdge, Timer)
from cocotb.utils import get_sim_time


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


@cocotb.test()
async def trigger_trace(dut):
    """Record when each kind of trigger fires (tests/test_harness_selftest.py compares the
    record of the project's Verilator main loop with cocotb's own), and check that a Python
    thread runs while the simulator does (the live scoreboard relies on it)."""
    trace = []

    async def mark(what):
        await ReadOnly()
        trace.append([what, get_sim_time("ps"), int(dut.cycle.value), int(dut.q.value),
                      int(dut.slow.value)])

    await Timer(1234, "ns")
    trace.append(["timer", get_sim_time("ps")])
    await mark("timer-ro")
    await RisingEdge(dut.slow)                 # after ~64 quiet clocks
    await mark("slow-rise")
    await FallingEdge(dut.slow)
    await mark("slow-fall")
    await RisingEdge(dut.clk)
    dut.a.value = 7
    await ReadWrite()
    trace.append(["rw", get_sim_time("ps")])
    await NextTimeStep()
    trace.append(["next", get_sim_time("ps")])
    await RisingEdge(dut.clk)
    await mark("after-write")
    await ClockCycles(dut.clk, 100)
    await mark("cycles")
    await Timer(3, "ns")                       # between clock edges
    trace.append(["timer3", get_sim_time("ps")])
    for k in range(3):                         # timers and edges in turn
        await Timer(10 + 7 * k, "ns")
        trace.append([f"t{k}", get_sim_time("ps")])
        await RisingEdge(dut.clk)
        dut.a.value = k
        await mark(f"e{k}")

    # a Python thread makes progress while the simulator runs 500000 quiet clocks
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)

    th = threading.Thread(target=spin, daemon=True)
    th.start()
    await Timer(500000 * 13, "ns")
    stop.set()
    th.join()
    await mark("end")
    out = {"trace": trace, "thread_iterations": count[0]}
    Path(os.environ.get("UBIBOT_RUN_DIR", "."), "trace.json").write_text(json.dumps(out))
