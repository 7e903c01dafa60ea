"""cocotb bench of rtl/rc5_tx.v against models/rc5.py: every pin change and every frame start,
with its clock.

Run it through tb.rc5_tx.bench.run_rc5_tx. The stimulus comes from the JSON file named by
``RC5_STIM``: ``{"timing": {...Timing fields}, "events": [[edge, kind, value], ...],
"end_edge": N}``. Python wakes only on the clocks of the events (a Timer to the middle of the
clock before each), never per clock: ``send`` is high for exactly the one edge of a "send"
event, ``hold`` takes the value of a "hold" event from its edge on. ``RC5_POISON`` =
``edges:K`` or ``frames:K`` flips bit 0 of one expected record (the scoreboard's own test).

Clock numbering (tb/hdl/clk_gen.v, docs/harness.md): the edge at which ``cycle`` holds e is at
6.5 ns + 13 ns * e; an input set at 13 ns * e (the falling edge before it) is sampled by it.
"""
import json
import os
from pathlib import Path

import cocotb
from cocotb.triggers import ReadOnly, RisingEdge, Timer
from cocotb.utils import get_sim_time

from models import rc5
from tb.capture import read_capture
from tb.records import Records, check_records, records_from_capture, spec_bits

EDGE_SPEC = [("bb", 1), ("ir", 1)]
FRAME_SPEC = [("word", 14)]
FIRST_EDGE = 4          # clk_gen: rst sampled low from edge RESET_CYCLES on


def run_dir() -> Path:
    return Path(os.environ.get("UBIBOT_RUN_DIR", "."))


async def _at(edge: int) -> None:
    """Wait until the middle of the clock before ``edge`` (13 ns * edge)."""
    t = 13 * edge * 1000 - int(get_sim_time("ps"))
    if t > 0:
        await Timer(t, "ps")


@cocotb.test()
async def rc5_tx_events(dut):
    stim = json.loads(Path(os.environ["RC5_STIM"]).read_text())
    t = rc5.Timing(**stim["timing"])
    events = [rc5.Press(int(e), str(k), int(v)) for e, k, v in stim["events"]]
    end = int(stim["end_edge"])
    rdir = run_dir()
    dut.send.value = 0
    dut.hold.value = 0
    for p in sorted(events, key=lambda p: (p.edge, p.kind)):
        if p.edge < FIRST_EDGE:
            raise ValueError(f"event {p} before the end of reset (edge {FIRST_EDGE})")
        await _at(p.edge)
        if p.kind == "send":
            dut.send.value = 1
            dut.cmd.value = p.value
            await _at(p.edge + 1)
            dut.send.value = 0
        else:
            dut.hold.value = p.value
    await _at(end)
    dut.mon_flush.value = 1
    await RisingEdge(dut.clk)
    await ReadOnly()
    assert int(dut.cycle.value) == end + 1, ("the bench lost count of the clocks",
                                             int(dut.cycle.value), end)
    frames, err = rc5.schedule(events, FIRST_EDGE, end - 1, t)
    clocks, vals = rc5.edges(frames, t)
    keep = clocks <= end
    exp = {"edges": Records(EDGE_SPEC, clocks[keep], {"bb": vals[keep] >> 1, "ir": vals[keep] & 1},
                            "changed"),
           "frames": Records.from_rows(FRAME_SPEC, [s + rc5.FRAME_LATENCY for s, _ in frames],
                                       [[w] for _, w in frames], "frame")}
    poison = os.environ.get("RC5_POISON")
    if poison:
        s, k = poison.split(":")
        f = exp[s].names[0]
        exp[s].fields[f][int(k)] ^= 1
    context = {"frames": [f"frame {i}: start edge {s}, word 0x{w:04X}"
                          for i, (s, w) in enumerate(frames)]}
    starts = [s for s, _ in frames]
    import bisect
    context["edges"] = []
    for c in exp["edges"].clocks:
        i = bisect.bisect_right(starts, int(c) - rc5.EDGE_LATENCY) - 1
        context["edges"].append(f"frame {i} (start edge {starts[i]}, word 0x{frames[i][1]:04X}),"
                                f" offset {int(c) - rc5.EDGE_LATENCY - starts[i]}")
    errs = []
    specs = {"edges": EDGE_SPEC, "frames": FRAME_SPEC}
    for s, spec in specs.items():
        got = records_from_capture(read_capture(rdir / f"mon_{s}.bin", spec_bits(spec)), spec)
        got.strobe = exp[s].strobe
        try:
            check_records(exp[s], got, rdir, f"rc5-{s}", context[s])
        except AssertionError as e:
            errs.append(str(e))
    assert int(dut.err.value) == int(err), f"err_o is {int(dut.err.value)}, the model says {int(err)}"
    assert not errs, " | ".join(errs)
    (rdir / "frames.json").write_text(json.dumps(frames))
    dut._log.info("%d frames, %d pin changes: RTL == model on every value and clock",
                  len(frames), len(exp["edges"]))
