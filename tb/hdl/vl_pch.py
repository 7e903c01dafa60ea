"""One precompiled header of Verilator's runtime headers, shared by every Verilator build.

Run by the build (tb/runner.py: between ``verilator`` and ``make``) in a build folder:

    python tb/hdl/vl_pch.py PCH_ROOT [MAKE_VAR=VALUE ...]

Every small design's C++ is compiled as one file (``Vtop__ALL.cpp``), and about two thirds of
that compile is parsing ``verilated.h`` and its friends, the same text in every build. This
script asks the build's own makefile for the exact compiler and flags of that compile, builds
``PCH_ROOT/<digest of compiler, version and flags>/vl.h.gch`` once (under a lock; later builds
with the same flags reuse it), and writes ``ubibot.mk``: the build's ``Vtop.mk`` with that one
object compiled with ``-include vl.h`` (gcc then loads the .gch instead of parsing the headers;
``-Winvalid-pch`` says so in the build log if it ever cannot). The object code is the same
with and without it. Large designs are built the same way (``VM_PARALLEL_BUILDS=0``, one
translation unit): on the 2-core machine that costs less CPU than Verilator's split build with
a per-build header of its own (the chip: 22 s against 43 s), and ``pytest -n`` keeps both
cores busy anyway.

Anything that goes wrong here (no compiler, a flag query that fails) leaves ``ubibot.mk``
without the header and says why: the build then compiles as Verilator would, only slower.
"""
from __future__ import annotations

import fcntl
import hashlib
import os
import subprocess
import sys
from pathlib import Path

HEADERS = ("verilated.h", "verilated_dpi.h", "verilated_vpi.h")
QUERY = "ubibot-pch-flags"


def _query(make_vars: list[str]) -> tuple[str, list[str]]:
    """The compiler and flags of Vtop__ALL.o (the makefile's ``%.o: %.cpp`` rule)."""
    Path("ubibot.mk").write_text(
        f"include Vtop.mk\n{QUERY}: ; $(info UBIBOT_PCH $(CXX) $(OPT_FAST) $(CXXFLAGS) "
        f"$(CPPFLAGS))\n")
    out = subprocess.run(["make", "-s", "-f", "ubibot.mk", QUERY] + make_vars,
                         capture_output=True, text=True, check=True).stdout
    line = next(l for l in out.splitlines() if l.startswith("UBIBOT_PCH "))
    words = line.split()[1:]
    return words[0], [w for w in words[1:] if w not in ("-MMD", "-MP")]


def build_pch(root: Path, make_vars: list[str]) -> Path:
    cxx, flags = _query(make_vars)
    version = subprocess.run([cxx, "--version"], capture_output=True, text=True,
                             check=True).stdout
    key = hashlib.sha256(repr((cxx, version, flags, HEADERS)).encode()).hexdigest()[:16]
    d = root / key
    d.mkdir(parents=True, exist_ok=True)
    header, gch = d / "vl.h", d / "vl.h.gch"
    with open(d / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not gch.exists():
            header.write_text("".join(f'#include "{h}"\n' for h in HEADERS))
            tmp = d / f"vl.h.gch.{os.getpid()}"
            subprocess.run([cxx] + flags + ["-x", "c++-header", str(header), "-o", str(tmp)],
                           check=True, capture_output=True, text=True)
            tmp.rename(gch)
    return header


def main(argv: list[str]) -> int:
    root, make_vars = Path(argv[0]).resolve(), argv[1:]
    rule = ""
    try:
        header = build_pch(root, make_vars)
        rule = f"Vtop__ALL.o: OPT_FAST += -include {header} -Winvalid-pch\n"
    except (OSError, subprocess.CalledProcessError, StopIteration) as exc:
        detail = getattr(exc, "stderr", "") or ""
        print(f"vl_pch: no shared precompiled header ({exc}); compiling without it\n{detail}",
              file=sys.stderr)
    Path("ubibot.mk").write_text("include Vtop.mk\n" + rule)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
