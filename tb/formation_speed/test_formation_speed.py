"""cocotb bench of rtl/formation_speed.v against models/formation_speed.py: every level and the
clock it appears on. Vectors from the JSON file named by ``FS_VECTORS`` (objects with the fields
of :class:`models.formation_speed.SpeedIn`); ``FS_IDLE`` = ``random`` (0..2 idle clocks
between starts, junk on the inputs) or ``none``. Run through tb.formation_speed.bench."""
import json
import os
import random
from pathlib import Path

import cocotb
from cocotb.triggers import ReadOnly, RisingEdge

from models.formation_speed import LATENCY, SpeedIn, level
from tb.capture import read_capture
from tb.records import Records, check_records, records_from_capture, spec_bits

SPEC = [("level", 3)]
MASK18 = (1 << 18) - 1


def _drive(dut, v, rng):
    if v is None:
        dut.start.value = 0
        for k in ("ax", "ay", "bx", "by"):
            getattr(dut, k).value = rng.randrange(1 << 18)
        dut.m.value = rng.randrange(1 << 11)
        dut.nx.value = rng.randrange(2)
        dut.ny.value = rng.randrange(2)
        dut.ac.value = rng.randrange(1 << 14)
        return
    dut.start.value = 1
    for k in ("ax", "ay", "bx", "by"):
        getattr(dut, k).value = getattr(v, k) & MASK18
    dut.m.value = v.m
    dut.nx.value = v.nx
    dut.ny.value = v.ny
    dut.ac.value = v.ac


@cocotb.test()
async def formation_speed_vectors(dut):
    vectors = [SpeedIn(**d).check() for d in json.loads(Path(os.environ["FS_VECTORS"]).read_text())]
    idle_mode = os.environ.get("FS_IDLE", "random")
    rng = random.Random(int(os.environ.get("FS_SEED", "1")))
    rdir = Path(os.environ.get("UBIBOT_RUN_DIR", "."))
    dut.start.value = 0
    while True:
        await RisingEdge(dut.clk)
        await ReadOnly()
        if int(dut.rst.value) == 0:
            break
    edge = int(dut.cycle.value) + 1
    starts, pending, idle, tail = [], list(vectors), 0, 0
    while pending or tail < 6:
        await RisingEdge(dut.clk)
        v = None
        if pending and idle == 0:
            v = pending.pop(0)
            idle = rng.randrange(3) if idle_mode == "random" else 0
        elif pending:
            idle -= 1
        else:
            tail += 1
        _drive(dut, v, rng)
        if v is not None:
            starts.append(edge)
        edge += 1
    dut.mon_flush.value = 1
    await RisingEdge(dut.clk)
    await ReadOnly()
    assert int(dut.cycle.value) == edge, "the bench lost count of the clocks"
    # written by edge t + LATENCY, recorded by the monitor on the next clock
    exp = Records.from_rows(SPEC, [t + LATENCY + 1 for t in starts],
                            [[level(v)] for v in vectors], "valid")
    poison = os.environ.get("FS_POISON")
    if poison:
        exp.fields["level"][int(poison)] ^= 1
    got = records_from_capture(read_capture(rdir / "mon_level.bin", spec_bits(SPEC)), SPEC)
    check_records(exp, got, rdir, "formation_speed", [f"vector {i} {v} (start on clock {t})"
                                                      for i, (v, t) in enumerate(zip(vectors, starts))])
    dut._log.info("%d vectors: RTL == model on every level and clock", len(vectors))
