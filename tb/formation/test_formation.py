"""cocotb bench of rtl/formation.v against models/formation.py: every output of every frame and
the clock it appears on. The job (JSON file named by ``FC_JOB``, written by
tb.formation.bench.run_formation) is a list of steps: a frame (tracker records, PPIR results,
settings, idle clocks after the frame's outputs) or a reset pulse. The expected records come
from models.formation.Formation stepped over the same frames; the bench's monitor records the
RTL's outputs at valid_o; tb.records.check_records scores them. ``FC_POISON`` = record:field
flips bit 0 of one expected value (the scoreboard's own test)."""
import json
import os
from pathlib import Path

import cocotb
from cocotb.triggers import ReadOnly, RisingEdge

from models import formation as FM
from tb.capture import read_capture
from tb.records import Records, check_records, records_from_capture, spec_bits

ROB = [("motion", 2), ("speed", 3), ("send", 1), ("cmd", 4), ("phase", 2), ("stale", 1),
       ("m", 11), ("nx", 1), ("ny", 1)]
FOL = [("ran", 1), ("arm", 1), ("state", 2), ("b_ok", 1), ("bx", 18, True), ("by", 18, True),
       ("ax", 18, True), ("ay", 18, True), ("level", 3), ("h_ab", 18), ("timer", 10)]
SPEC = [(f"{f[0]}{r}",) + tuple(f[1:]) for r in range(3) for f in ROB] + \
       [(f"{f[0]}_f{k}",) + tuple(f[1:]) for k in range(2) for f in FOL]
SETTING_PINS = ["enable", "shape", "spacing", "ac", "r0", "t_reset", "lead_speed", "head_min",
                "head0_m", "head0_nx", "head0_ny", "start_gap", "cmd_gap", "lost_max"]


def expected_row(out):
    row = {}
    for r, o in enumerate(out):
        nx, ny, m = o["heading"]
        row.update({f"motion{r}": o["motion_code"], f"speed{r}": o["speed"],
                    f"send{r}": int(o["send"]), f"cmd{r}": o["cmd"], f"phase{r}": o["phase_code"],
                    f"stale{r}": o["stale"], f"m{r}": m, f"nx{r}": nx, f"ny{r}": ny})
    for k, o in enumerate(out[1:]):
        row.update({f"ran_f{k}": o["ran"], f"arm_f{k}": o["arm"], f"state_f{k}": o["sbala_state"],
                    f"b_ok_f{k}": o["b_ok"], f"bx_f{k}": o["b"][0], f"by_f{k}": o["b"][1],
                    f"ax_f{k}": o["a"][0], f"ay_f{k}": o["a"][1], f"level_f{k}": o["level"],
                    f"h_ab_f{k}": o["h_ab"], f"timer_f{k}": o["timer"]})
    return row


class _Res:
    def __init__(self, d):
        self.ok = bool(d["ok"])
        self.robots = d["robots"]


def _pack(vals, w):
    return sum(int(v) << (i * w) for i, v in enumerate(vals))


def _drive_frame(dut, st, xw, yw):
    res, pp, s = st["res"], st["ppir"], st["settings"]
    rb = res["robots"]
    dut.ok.value = int(res["ok"])
    dut.locked.value = _pack([r["locked"] for r in rb], 1)
    dut.lost.value = _pack([r["lost"] for r in rb], 1)
    dut.xmin.value = _pack([r["xmin"] for r in rb], xw)
    dut.xmax.value = _pack([r["xmax"] for r in rb], xw)
    dut.ymin.value = _pack([r["ymin"] for r in rb], yw)
    dut.ymax.value = _pack([r["ymax"] for r in rb], yw)
    dut.w.value = _pack([r["w"] for r in rb], xw + 1)
    dut.l.value = _pack([r["l"] for r in rb], yw + 1)
    dut.ppir_ok.value = _pack([p is not None for p in pp], 1)
    dut.rv.value = _pack([p["rv"] if p else 0 for p in pp], 16)
    dut.rh.value = _pack([p["rh"] if p else 0 for p in pp], 16)
    for k in SETTING_PINS:
        getattr(dut, k).value = int(s[k])
    dut.start.value = 1


@cocotb.test()
async def formation_job(dut):
    job = json.loads(Path(os.environ["FC_JOB"]).read_text())
    xw, yw = job["x_w"], job["y_w"]
    rdir = Path(os.environ.get("UBIBOT_RUN_DIR", "."))
    while True:
        await RisingEdge(dut.clk)
        await ReadOnly()
        if int(dut.rst.value) == 0:
            break
    edge = int(dut.cycle.value) + 1          # the edge that samples what is driven next
    model = None
    clocks, rows, ctx = [], [], []
    nxt = edge                               # first edge a start may be sampled on
    for i, st in enumerate(job["steps"]):
        while edge < nxt:
            await RisingEdge(dut.clk)
            dut.start.value = 0
            dut.rst_py.value = 0
            edge += 1
        await RisingEdge(dut.clk)
        dut.rst_py.value = 0
        if "reset" in st:
            dut.start.value = 0
            dut.rst_py.value = 1
            model = None
            nxt = edge + 2
            edge += 1
            continue
        settings = {k: int(st["settings"][k]) for k in SETTING_PINS}
        if model is None:
            model = FM.Formation(settings)
        model.settings = FM.Settings(**settings).check()
        _drive_frame(dut, st, xw, yw)
        out = model.frame(_Res(st["res"]), st["ppir"])
        clocks.append(FM.output_clock(edge))
        rows.append(expected_row(out))
        ctx.append(f"step {i} (frame {len(rows) - 1}, start on clock {edge}): "
                   f"{st.get('note', '')}")
        nxt = edge + FM.min_period() + int(st.get("idle", 0))
        edge += 1
    while edge < nxt + 2:
        await RisingEdge(dut.clk)
        dut.start.value = 0
        dut.rst_py.value = 0
        edge += 1
    await RisingEdge(dut.clk)
    dut.mon_flush.value = 1
    edge += 1
    await RisingEdge(dut.clk)
    await ReadOnly()
    assert int(dut.cycle.value) == edge, "the bench lost count of the clocks"
    exp = Records.from_rows(SPEC, clocks, rows, "valid")
    poison = os.environ.get("FC_POISON")
    if poison:
        k, field = poison.split(":")
        exp.fields[field][int(k)] ^= 1
    got = records_from_capture(read_capture(rdir / "mon_out.bin", spec_bits(SPEC)), SPEC,
                               "valid")
    check_records(exp, got, rdir, "formation", ctx)
    dut._log.info("RTL == model: %d frames", len(rows))
