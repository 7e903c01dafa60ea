"""The project's Icarus VPI module (tb/hdl/icarus_vpi.c: the stream monitors' record sink).

:func:`vpi_module` compiles it once per tree with ``iverilog-vpi`` into
``build/icarus/vpi/ubibot-<digest of the source>.vpi`` (a changed source gets a new file; a
file lock serialises concurrent builds) and returns its path, which tb/runner.py gives vvp
(``-m``) for every Icarus run; the benches are built with ``-DUBIBOT_ICARUS_VPI``, under which
tb/hdl/stream_monitor.v calls its system tasks (``$ubibot_mon_*``) instead of ``$fwrite``.
A missing ``iverilog-vpi`` or C compiler raises :class:`tb.runner.SimulatorMissing`.

    python -m tb.icarus_vpi      # builds it and prints the path
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "tb" / "hdl" / "icarus_vpi.c"
DEFINE = "UBIBOT_ICARUS_VPI"


def vpi_module(build: Path | None = None) -> Path:
    """The compiled module for the current source (built if missing)."""
    from tb.runner import BUILD, SimulatorMissing, _Lock, SimulationFailed
    text = SOURCE.read_bytes()
    digest = hashlib.sha256(text).hexdigest()[:16]
    vdir = (build or BUILD) / "icarus" / "vpi"
    out = vdir / f"ubibot-{digest}.vpi"
    if out.exists():
        return out
    tool = shutil.which("iverilog-vpi")
    if tool is None:
        raise SimulatorMissing("iverilog-vpi (Icarus Verilog's VPI module builder) is not on "
                               "PATH; install it with 'apt-get install iverilog'")
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise SimulatorMissing("no C compiler (cc or gcc) on PATH, which iverilog-vpi needs to "
                               "build tb/hdl/icarus_vpi.c; install one with "
                               "'apt-get install gcc'")
    with _Lock(vdir / ".vpi.lock"):
        if out.exists():
            return out
        tmp = vdir / f"tmp-{os.getpid()}"
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir(parents=True)
        try:
            p = subprocess.run([tool, "--name=ubibot", str(SOURCE)], cwd=tmp,
                               capture_output=True, text=True, timeout=300)
            built = tmp / "ubibot.vpi"
            if p.returncode != 0 or not built.exists():
                raise SimulationFailed(f"iverilog-vpi could not build {SOURCE}:\n"
                                       f"{(p.stdout + p.stderr)[-4000:]}")
            os.replace(built, out)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return out


if __name__ == "__main__":  # pragma: no cover - manual use
    try:
        print(vpi_module())
    except Exception as exc:  # noqa: BLE001 - one-line error, the exit code says which
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(3 if type(exc).__name__ == "SimulatorMissing" else 1)
