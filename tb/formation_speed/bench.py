"""Run the formation speed-controller bench (tb/formation_speed/) from tests."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Sequence

from models.formation_speed import SpeedIn
from tb.runner import TB, hdl, rtl, run

SOURCES = (hdl("clk_gen", "stream_monitor") + rtl("sbala_hypot", "formation_speed")
           + [TB / "formation_speed/tb_formation_speed.v"])


def run_formation_speed(sim: str, vectors: Sequence[SpeedIn], work: Path, run_name: str,
                        idle: str = "random", seed: int = 1, env: dict | None = None,
                        **kw) -> Path:
    vec = Path(work) / f"{run_name}-vectors.json"
    vec.write_text(json.dumps([v.__dict__ for v in vectors]))
    e = {"FS_VECTORS": str(vec), "FS_IDLE": idle, "FS_SEED": str(seed)}
    e.update(env or {})
    return run(sim, "tb_formation_speed", SOURCES, "tb.formation_speed.test_formation_speed",
               name="formation_speed", plusargs=["+mon_level=mon_level.bin"], extra_env=e,
               run_name=run_name, **kw)
