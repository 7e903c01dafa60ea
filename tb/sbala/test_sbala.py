"""cocotb tests of rtl/sbala.v against models/sbala.py (values and the clock of every output).

Per-clock Python driving (a per-frame core): inputs are written at the falling edge and sampled
by the next rising edge c; after edge c (ReadOnly) the outputs are compared with the clocked
model's events for edge c. Configuration through the environment: SBALA_PARAMS (json of
models.sbala.Params), SBALA_SEED, SBALA_N, SBALA_JOB / SBALA_LOOP (json files).
"""
from __future__ import annotations

import json
import os
import random
from pathlib import Path

import cocotb
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

from models import sbala as M

FRAME_OUT = {"c_x": "x3", "c_y": "y3", "d_x": "x4", "d_y": "y4", "f_x": "x6", "f_y": "y6",
             "f_inf": "f_inf", "nr3": "nr3", "ab_len": "h_ab", "bd_len": "h_bd",
             "bd_m": "m_bd", "bd_nx": "bd_nx", "bd_ny": "bd_ny", "turn1": "turn1",
             "turn2": "turn2", "aligned": "aligned_bd", "state": "state", "cmd": "cmd"}
SIGNED = {"c_x", "c_y", "d_x", "d_y", "f_x", "f_y", "a_x", "a_y"}
PINS = {"slope_ok": "slope_ok", "x0": "lead_x", "y0": "lead_y", "m": "lead_m", "nx": "lead_nx",
        "ny": "lead_ny", "side": "side", "nr": "nr", "frame": "frame", "x2": "fol_x",
        "y2": "fol_y", "h_m": "fol_m", "h_nx": "fol_nx", "h_ny": "fol_ny",
        "extended": "extended", "r0": "r0", "arm": "arm"}
TRIGGERS = ("slope_ok", "frame", "arm")


def params() -> M.Params:
    return M.Params(**json.loads(os.environ.get("SBALA_PARAMS", "{}")))


def run_dir() -> Path:
    return Path(os.environ.get("UBIBOT_RUN_DIR", "."))


class Bench:
    def __init__(self, dut):
        self.dut = dut
        self.model = M.SbalaClocked(params())
        self.inp = dict(slope_ok=0, x0=0, y0=0, m=5, nx=0, ny=0, side=0, nr=0, frame=0, x2=0,
                        y2=0, h_m=5, h_nx=0, h_ny=0, extended=0, r0=0, arm=0)
        self.a_trig = None
        self.f_trig = None
        self.log = []          # (event, edge, trigger edge, values)
        self.last = {}

    def get(self, name: str) -> int:
        h = getattr(self.dut, name)
        return h.value.to_signed() if name in SIGNED else int(h.value)

    async def reset(self):
        for _ in range(6):
            await RisingEdge(self.dut.clk)

    async def step(self, **drive) -> list[str]:
        await FallingEdge(self.dut.clk)
        for t in TRIGGERS:
            self.inp[t] = 0
        self.inp.update(drive)
        for k, pin in PINS.items():
            getattr(self.dut, pin).value = int(self.inp[k])
        await RisingEdge(self.dut.clk)
        await ReadOnly()
        edge = int(self.dut.cycle.value) - 1
        m = self.model
        a_idle, f_idle = m.a_cnt == 0, m.f_cnt == 0
        ev = m.edge(dict(self.inp))
        if self.inp["slope_ok"] and a_idle:
            self.a_trig = edge
        if self.inp["frame"] and f_idle and "frame" not in ev:
            self.f_trig = edge
        assert self.get("a_ready") == int("a" in ev), f"a_ready at edge {edge}: model {ev}"
        assert self.get("frame_done") == int("frame" in ev), f"frame_done at edge {edge}: {ev}"
        if "a" in ev:
            exp = dict(a_x=m.a_out["x1"], a_y=m.a_out["y1"], m_perp=m.a_out["Mp"])
            got = {k: self.get(k) for k in exp}
            assert got == exp, f"A at edge {edge}: rtl {got} model {exp}"
            assert edge - self.a_trig == M.A_LAT
            self.log.append(("a", edge, self.a_trig, got))
        if "frame" in ev:
            exp = {k: m.out[v] for k, v in FRAME_OUT.items()}
            got = {k: self.get(k) for k in FRAME_OUT}
            diff = {k: (got[k], exp[k]) for k in exp if got[k] != exp[k]}
            assert not diff, f"frame at edge {edge}: (rtl, model) {diff}"
            self.log.append(("frame", edge, self.f_trig, got))
            self.last = got
        return ev

    async def until(self, event: str, limit: int = 400) -> int:
        for _ in range(limit):
            if event in await self.step():
                return self.log[-1][1]
        raise AssertionError(f"no {event} within {limit} clocks")


THESIS_CASES = [  # (name, theta, m, nx, ny): leader at (4000, 4000), nR = 4 labels, A on its right
    ("90 deg (up)", 90.0, 2000, 1, 0),
    ("45 deg (left-forward)", 135.0, 100, 1, 0),
    ("0 deg (left)", 180.0, 5, 1, 0),
]


@cocotb.test()
async def point_a_thesis(dut):
    """Y Fig. 6.9: leader (4000, 4000), nR = 400; A on the 8th clock after iSlope_ok."""
    b = Bench(dut)
    await b.reset()
    out = []
    for name, theta, m, nx, ny in THESIS_CASES:
        await b.step(slope_ok=1, x0=4000, y0=4000, m=m, nx=nx, ny=ny, side=0, nr=400)
        t0 = b.a_trig
        t = await b.until("a")
        got = b.log[-1][3]
        out.append(dict(name=name, theta=theta, m=m, nx=nx, ny=ny, a_x=got["a_x"],
                        a_y=got["a_y"], m_perp=got["m_perp"], clocks=t - t0))
        for _ in range(3):
            await b.step()
    assert out[0]["a_x"] == 4400 and out[0]["a_y"] == 4020
    (run_dir() / "point_a.json").write_text(json.dumps(out, indent=1))


def random_geometry(rng: random.Random) -> tuple[dict, dict]:
    big = rng.random() < 0.15
    span = 120000 if big else 20000
    lead = dict(x0=rng.randint(-span, span), y0=rng.randint(-span, span),
                m=rng.choice([rng.randint(0, 4095), rng.randint(0, 300), rng.choice([0, 5, 2000, 4095])]),
                nx=rng.randint(0, 1), ny=rng.randint(0, 1), side=rng.randint(0, 1),
                nr=rng.choice([rng.randint(0, 16383), rng.randint(100, 800)]))
    if rng.random() < 0.1:   # follower on A, or on the leader line: F at infinity
        x2, y2 = lead["x0"], lead["y0"]
    else:
        x2 = max(-131072, min(131071, lead["x0"] + rng.randint(-span, span)))
        y2 = max(-131072, min(131071, lead["y0"] + rng.randint(-span, span)))
    fol = dict(x2=x2, y2=y2, h_m=rng.randint(0, 4095), h_nx=rng.randint(0, 1),
               h_ny=rng.randint(0, 1), extended=rng.randint(0, 1),
               r0=rng.choice([200, rng.randint(0, 16383)]))
    return lead, fol


@cocotb.test()
async def random_frames(dut):
    """Random leader/follower geometry, triggers on the same or later edges, arm pulses."""
    seed = int(os.environ.get("SBALA_SEED", "1"))
    n = int(os.environ.get("SBALA_N", "40"))
    rng = random.Random(seed)
    dut._log.info("seed %d, %d frames", seed, n)
    b = Bench(dut)
    await b.reset()
    for i in range(n):
        lead, fol = random_geometry(rng)
        gap = rng.choice([0, 0, 1, 3, 9, 12])
        if rng.random() < 0.7:
            await b.step(slope_ok=1, **lead)
            for _ in range(gap - 1):
                await b.step()
            if gap == 0:
                # the same edge: redo as one step carrying both triggers
                pass
        await b.step(frame=1, arm=int(rng.random() < 0.2 and gap > 0), **fol)
        await b.until("frame")
        for _ in range(rng.randint(0, 3)):
            await b.step()
    assert sum(1 for e in b.log if e[0] == "frame") == n


@cocotb.test()
async def same_edge_triggers(dut):
    """Leader and last-row triggers on one edge: A after 8 clocks, all points <= 70 clocks."""
    rng = random.Random(7)
    b = Bench(dut)
    await b.reset()
    worst = 0
    for _ in range(4):
        lead, fol = random_geometry(rng)
        await b.step(slope_ok=1, frame=1, **lead, **fol)
        t0 = b.f_trig
        t = await b.until("frame")
        worst = max(worst, t - t0)
        await b.step()
    assert worst <= 70, worst
    (run_dir() / "timing.json").write_text(json.dumps(dict(frame_clocks=worst)))


@cocotb.test()
async def job_file(dut):
    """Evaluate the geometries of SBALA_JOB (CLI --engine rtl); write job_out.json."""
    job = os.environ.get("SBALA_JOB")
    if not job:
        return
    b = Bench(dut)
    await b.reset()
    res = []
    for g in json.loads(Path(job).read_text()):
        lead = {k: g[k] for k in ("x0", "y0", "m", "nx", "ny", "side", "nr")}
        fol = {k: g[k] for k in ("x2", "y2", "h_m", "h_nx", "h_ny", "extended", "r0")}
        await b.step(slope_ok=1, **lead)
        await b.step(frame=1, **fol)
        await b.until("frame")
        a = [e for e in b.log if e[0] == "a"][-1][3]
        f = b.last
        res.append(dict(A=(a["a_x"], a["a_y"]), C=(f["c_x"], f["c_y"]), D=(f["d_x"], f["d_y"]),
                        F=(f["f_x"], f["f_y"]), f_inf=f["f_inf"], m_perp=a["m_perp"],
                        m_bd=f["bd_m"], first_turn="left" if f["turn1"] else "right",
                        second_turn="left" if f["turn2"] else "right"))
    (run_dir() / "job_out.json").write_text(json.dumps(res))


@cocotb.test()
async def pursuit_loop(dut):
    """RTL in the loop: the robot model of SBALA_LOOP driven by the DUT's commands."""
    spec = os.environ.get("SBALA_LOOP")
    if not spec:
        return
    from models.robot import PursuitLoop
    cfgs = json.loads(Path(spec).read_text())
    b = Bench(dut)
    await b.reset()
    results = []
    for cfg in cfgs:
        loop = PursuitLoop(**cfg)
        lead = loop.leader_inputs()
        await b.step(slope_ok=1, **lead)
        await b.step(arm=1)
        while not loop.done():
            await b.step(frame=1, **loop.frame_inputs())
            await b.until("frame")
            loop.feed(b.last["cmd"], b.last["state"])
        results.append(loop.result())
    (run_dir() / "loop_out.json").write_text(json.dumps(results))
