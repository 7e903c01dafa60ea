"""cocotb side of tests/test_harness_monitor_x.py: drives tb/selftest/tb_monitor_x.v's two
stream monitors one sample per clock from SAMPLES (X and Z bits included) and writes the
clock number each sample was taken on to driven.json in the run folder (the pytest side
computes the expected records from SAMPLES and those clocks)."""
from __future__ import annotations

import json
import os
from pathlib import Path

import cocotb
from cocotb.triggers import ReadOnly, RisingEdge
from cocotb.types import LogicArray

# one clock each: (valid, sof, eol, x, y, data 12 bits, data 100 bits); an int is a value, a
# str its bits most significant first (X and Z allowed); None an idle clock (all zero)
SAMPLES = [
    (1, 1, 0, 0, 0, 0x123, (1 << 99) | 5),
    (1, 0, 0, 1, 0, 0xABC, 7),
    (1, 0, 0, 2, 0, "0000X0000001", 9),                # X in the data of monitor a
    None,
    (1, 0, 0, 3, 0, 0x00F, "X" + "0" * 98 + "1"),     # X in the top bit of monitor b's
    (1, "Z", 0, 4, 0, 0x0F0, 11),                      # Z on sof with valid: both
    (1, 0, 1, 5, "000000000000000X", 0xF00, 12),       # X in y: both
    None,
    (0, 0, 1, 0, 0, 0x555, 13),                        # stray eol (flag bit 3), not an X
    (1, 0, 0, 6, 1, 0x001, (1 << 64) | 3),             # clean again
    (1, 1, 1, 7, 1, 0xFFF, (1 << 100) - 1),
]
FIELDS = ("v", "s", "e", "x", "y", "d", "dw")
WIDTHS = (1, 1, 1, 16, 16, 12, 100)


def _value(v, width):
    return LogicArray(v) if isinstance(v, str) else LogicArray.from_unsigned(v, width)


@cocotb.test()
async def drive(dut):
    while True:
        await RisingEdge(dut.clk)
        await ReadOnly()
        if int(dut.rst.value) == 0:
            break
    clocks = []
    for smp in SAMPLES + [None, None]:
        await RisingEdge(dut.clk)
        for name, w, v in zip(FIELDS, WIDTHS, smp or (0,) * 7):
            getattr(dut, name).value = _value(v, w)
        await ReadOnly()
        clocks.append(int(dut.cycle.value))       # the edge that takes what was driven
    await RisingEdge(dut.clk)
    dut.fl.value = 1
    for _ in range(3):
        await RisingEdge(dut.clk)
    Path(os.environ["UBIBOT_RUN_DIR"], "driven.json").write_text(json.dumps(clocks))
