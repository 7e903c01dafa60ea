"""Run the SBALA bench (tb/sbala/tb_sbala.v + test_sbala.py) from tests, scripts and the CLI."""
from __future__ import annotations

import json

from models import sbala as M
from tb.runner import TB, hdl, rtl, run

SOURCES = hdl("clk_gen") + rtl("sbala", "sbala_div", "sbala_hypot", "sbala_lut", "sbala_turn1",
                               "sbala_turn2", "sbala_fsm") + [TB / "sbala/tb_sbala.v"]


def run_sbala(sim, name, testcase, p: M.Params | None = None, plusargs=(), env=None, **kw):
    """Build (per parameter set) and run one cocotb test of the SBALA bench; returns the run
    folder."""
    p = p or M.Params()
    e = {"SBALA_PARAMS": json.dumps(p.as_hdl())}
    e.update(env or {})
    return run(sim, "tb_sbala", SOURCES, "tb.sbala.test_sbala", name=name, testcase=testcase,
               parameters=p.as_hdl(), plusargs=list(plusargs), extra_env=e, **kw)
