"""Run the RC-5 transmitter bench (tb/rc5_tx/tb_rc5_tx.v + test_rc5_tx.py) from tests.

The run folder holds the two monitors' records, ``mon_edges.bin`` (every change of
``{bb_o, ir_o}``) and ``mon_frames.bin`` (every frame start with its word), read by
:func:`pin_edges` and :func:`frame_words`, and ``frames.json`` (the model's frame starts).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Sequence

import numpy as np

from models import rc5
from tb.capture import read_capture
from tb.records import records_from_capture, spec_bits
from tb.runner import TB, hdl, rtl, run

SOURCES = hdl("clk_gen", "stream_monitor") + rtl("rc5_tx") + [TB / "rc5_tx/tb_rc5_tx.v"]
PLUSARGS = ["+mon_edges=mon_edges.bin", "+mon_frames=mon_frames.bin"]
EDGE_SPEC = [("bb", 1), ("ir", 1)]
FRAME_SPEC = [("word", 14)]


def run_rc5_tx(sim: str, timing: rc5.Timing, events: Sequence[rc5.Press], end_edge: int,
               work: Path, run_name: str, env: dict | None = None, **kw) -> Path:
    """Build (once per timing) and run the bench; returns the run folder."""
    stim = Path(work) / f"{run_name}-stim.json"
    stim.write_text(json.dumps({"timing": timing.params(),
                                "events": [[p.edge, p.kind, p.value] for p in events],
                                "end_edge": int(end_edge)}))
    name = "rc5_tx-" + "-".join(str(v) for v in timing.params().values())
    e = {"RC5_STIM": str(stim)}
    e.update(env or {})
    return run(sim, "tb_rc5_tx", SOURCES, "tb.rc5_tx.test_rc5_tx", name=name,
               parameters=timing.params(), plusargs=PLUSARGS, extra_env=e, run_name=run_name,
               **kw)


def pin_edges(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """The RTL's ir_o pin as edges: (clock of each change, new level), from the monitor."""
    r = records_from_capture(read_capture(Path(run_dir) / "mon_edges.bin",
                                          spec_bits(EDGE_SPEC)), EDGE_SPEC)
    ir = r.fields["ir"]
    prev = np.concatenate([[0], ir[:-1]])
    k = ir != prev                  # records where bb alone changed are not edges of ir
    return r.clocks[k], ir[k]


def frame_words(run_dir: Path) -> list[int]:
    r = records_from_capture(read_capture(Path(run_dir) / "mon_frames.bin",
                                          spec_bits(FRAME_SPEC)), FRAME_SPEC)
    return [int(w) for w in r.fields["word"]]
