"""cocotb bench of rtl/ppir.v against models/ppir.py: every result and the clock it appears on.

Vectors come from the JSON file named by ``PPIR_VECTORS`` (a list of objects with the fields of
:class:`models.ppir.PpirIn`); without it a seeded random set is used (``PPIR_SEED``).
``PPIR_IDLE`` = ``random`` (0..3 idle clocks between starts, the default) or ``none``
(back-to-back starts, one per clock). The DUT's results, with the rising edge that wrote them,
go to ``results.json`` in the run folder (the CLI's rtl engine reads it).

Clock numbering (see tb/selftest): in the ReadOnly phase after driving, ``cycle`` is the number
of the rising edge that samples what was just driven; the outputs visible there were written by
edge ``cycle - 1``.
"""
import json
import os
import random
from pathlib import Path

import cocotb
from cocotb.triggers import ReadOnly, RisingEdge

from models.ppir import PpirIn, ppir_int, result_clocks


def _random_vectors(rng: random.Random, count: int) -> list[PpirIn]:
    out = []
    for _ in range(count):
        kind = rng.random()
        if kind < 0.3:      # anything in range
            v = [rng.randrange(4096) for _ in range(6)]
        elif kind < 0.6:    # small labels
            v = [rng.randrange(1, 64) for _ in range(4)] + [rng.randrange(512) for _ in range(2)]
        else:               # plausible scenes: leader a bit smaller or larger
            x0 = rng.randrange(4, 600)
            y0 = rng.randrange(4, 600)
            k = rng.uniform(0.3, 1.3)
            v = [x0, y0, max(1, int(x0 * k)), max(1, int(y0 * k * rng.uniform(0.7, 1.0))),
                 rng.randrange(0, 4096), rng.randrange(0, 2048)]
        out.append(PpirIn(*v, n=rng.choice([3, 4, 3, 4, 0, 1, 2, 5, 6, 7]),
                          triangle=rng.randrange(2), beta_x100=rng.choice([95, 95, 100, 80,
                                                                            rng.randrange(256)])))
    return out


def _load_vectors() -> list[PpirIn]:
    path = os.environ.get("PPIR_VECTORS")
    if path:
        return [PpirIn(**d).check() for d in json.loads(Path(path).read_text())]
    seed = int(os.environ.get("PPIR_SEED", "1"))
    return _random_vectors(random.Random(seed), 200)


def _drive(dut, v: PpirIn | None, rng: random.Random) -> None:
    if v is None:
        # between starts the inputs are don't-care: drive junk to prove it
        dut.start.value = 0
        for name in ("fol_w", "fol_l", "lead_w", "lead_l", "gap_d", "gap_s"):
            getattr(dut, name).value = rng.randrange(4096)
        dut.n.value = rng.randrange(8)
        dut.triangle.value = rng.randrange(2)
        dut.beta.value = rng.randrange(256)
        return
    dut.start.value = 1
    dut.fol_w.value = v.x0
    dut.fol_l.value = v.y0
    dut.lead_w.value = v.x1
    dut.lead_l.value = v.y1
    dut.gap_d.value = v.d
    dut.gap_s.value = v.s
    dut.n.value = v.n
    dut.triangle.value = int(v.triangle)
    dut.beta.value = v.beta_x100


@cocotb.test()
async def ppir_vectors(dut):
    """Every vector: RTL results == ppir_int, on edge t+8 (ratios) and t+9 (distances)."""
    vectors = _load_vectors()
    idle_mode = os.environ.get("PPIR_IDLE", "random")
    rng = random.Random(int(os.environ.get("PPIR_SEED", "1")) + 7)
    dut.start.value = 0
    # wait for the end of reset
    while True:
        await RisingEdge(dut.clk)
        await ReadOnly()
        if int(dut.rst.value) == 0:
            break
    exp_ratio, exp_dist = [], []   # (edge, (rv, rh)) / (edge, (rs, rc))
    got_ratio, got_dist = [], []
    pending = list(vectors)
    idle = 0
    tail = 0
    while pending or tail < 12:
        await RisingEdge(dut.clk)
        v = None
        if pending and idle == 0:
            v = pending.pop(0)
            idle = rng.randrange(4) if idle_mode == "random" else 0
        elif pending:
            idle -= 1
        else:
            tail += 1
        _drive(dut, v, rng)
        await ReadOnly()
        edge = int(dut.cycle.value)          # the edge that samples what was just driven
        if v is not None:
            r = ppir_int(v.x0, v.y0, v.x1, v.y1, v.d, v.s, v.n, v.triangle, v.beta_x100)
            clocks = result_clocks(edge)
            exp_ratio.append((clocks["ratio"], (r["Rv"], r["Rh"])))
            exp_dist.append((clocks["dist"], (r["Rs"], r["Rc"])))
        if int(dut.ratio_valid.value):
            got_ratio.append((edge - 1, (int(dut.rv.value), int(dut.rh.value))))
        if int(dut.dist_valid.value):
            got_dist.append((edge - 1, (int(dut.rs.value), int(dut.rc.value))))

    def first_diff(exp, got, what):
        for i, (e, g) in enumerate(zip(exp, got)):
            if e != g:
                return (f"{what}: first mismatch at result {i} ({vectors[i]}): expected "
                        f"edge/value {e}, got {g}; "
                        f"{sum(1 for a, b in zip(exp, got) if a != b)} of {len(exp)} differ")
        if len(exp) != len(got):
            return f"{what}: expected {len(exp)} results, got {len(got)}"
        return None

    run_dir = Path(os.environ.get("UBIBOT_RUN_DIR", "."))
    results = [{"edge_ratio": gr[0], "Rv": gr[1][0], "Rh": gr[1][1],
                "edge_dist": gd[0], "Rs": gd[1][0], "Rc": gd[1][1]}
               for gr, gd in zip(got_ratio, got_dist)]
    (run_dir / "results.json").write_text(json.dumps(results))
    errs = [m for m in (first_diff(exp_ratio, got_ratio, "ratios"),
                        first_diff(exp_dist, got_dist, "distances")) if m]
    assert not errs, "\n".join(errs)
    dut._log.info("%d vectors: RTL == model on every value and clock", len(vectors))
