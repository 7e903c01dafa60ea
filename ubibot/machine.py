"""One line describing the machine a figure was measured on (for the generated docs)."""
from __future__ import annotations

import os
import platform
from pathlib import Path


def describe() -> str:
    """'Linux 6.1 x86_64, AMD EPYC ..., 2 CPUs, Python 3.11.7'."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{platform.system()} {platform.release()} {platform.machine()}, {cpu}, "
            f"{os.cpu_count()} CPUs, Python {platform.python_version()}")
