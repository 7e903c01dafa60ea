"""Shared pytest set-up: the simulator matrix, the markers and the test budget.

Every RTL test takes the ``sim`` fixture and so runs once per simulator selected by ``SIM``
(``icarus``, ``verilator``; both when unset). A missing simulator fails the test with the
install hint rather than skipping it silently.

The test budget (docs/testing.md) is decided here and nowhere else. The default run
(``make test``, ``-m 'not slow'`` from pyproject.toml) is: every core on both simulators on
small frames, one full-size frame per core on Verilator, and one full-size frame of the longest
chain on Icarus; everything else is ``slow`` (``make slow``). Tests only say what they are:

* ``full``: a full-size (1280x1024) frame;
* ``icarus_full``: the one Icarus full frame of the default run (at most one test may carry it);
* ``slow``: kept out of the default run whatever the simulator;
* ``icarus_slow``: a test (or one parameter set of a matrix) the default run keeps on
  Verilator only; on Icarus it is slow (e.g. Icarus runs one Bayer phase per demosaic
  algorithm instead of all sixteen pairs).

:func:`pytest_collection_modifyitems` adds ``slow`` to every ``full`` test whose ``sim`` is
``icarus`` unless it is also ``icarus_full``, and to every ``icarus_slow`` test on
``icarus``, before ``-m`` selects; so ``-m slow`` is exactly
what ``-m 'not slow'`` leaves out. It also puts the longest tests first (the Icarus full
frame, then the full frames), so that under ``pytest -n`` the longest starts at once.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

# Verilator models of the test suite's small frames are compiled -O0, full frames -O2
# (tb/runner.py: verilator_opt "auto"): for a small frame the compile is most of the build's
# cost. Tools, benchmarks and the demo keep -O2. UBIBOT_VL_OPT=-O2 (or another) overrides.
os.environ.setdefault("UBIBOT_VL_OPT", "auto")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tb.runner import selected_simulators  # noqa: E402

# the project's markers, registered here only (pytest runs with --strict-markers)
MARKERS = {
    "full": "a full-size 1280x1024 frame; on Icarus it is slow unless also icarus_full",
    "icarus_full": "the one Icarus full frame of the default run (the longest chain's)",
    "icarus_slow": "too long for Icarus's default run (slow there), default on Verilator",
    "slow": "kept out of the default 'make test'; run by 'make slow' (-m slow) and by every "
            "shard of 'make test SHARD=i/N'",
}


def pytest_configure(config):
    for name, text in MARKERS.items():
        config.addinivalue_line("markers", f"{name}: {text}")


def pytest_generate_tests(metafunc):
    if "sim" in metafunc.fixturenames:
        metafunc.parametrize("sim", selected_simulators())


def budget_is_slow(item) -> bool:
    """Whether the budget rule moves ``item`` out of the default run: a ``full`` test on
    Icarus that is not the ``icarus_full`` one, or an ``icarus_slow`` one on Icarus."""
    callspec = getattr(item, "callspec", None)
    sim = callspec.params.get("sim") if callspec is not None else None
    return sim == "icarus" and (
        item.get_closest_marker("icarus_slow") is not None
        or (item.get_closest_marker("full") is not None
            and item.get_closest_marker("icarus_full") is None))


@pytest.hookimpl(tryfirst=True)     # before -m and -k deselect (and before pytest-split)
def pytest_collection_modifyitems(config, items):
    chosen = []
    for item in items:
        if budget_is_slow(item):
            item.add_marker(pytest.mark.slow)
        elif item.get_closest_marker("icarus_full") is not None:
            callspec = getattr(item, "callspec", None)
            if callspec is not None and callspec.params.get("sim") == "icarus":
                chosen.append(item.nodeid)
    if len(chosen) > 1:
        raise pytest.UsageError(
            f"{len(chosen)} tests are marked icarus_full, the budget allows one Icarus full frame "
            f"in the default run (mark one parameter set with pytest.param(..., "
            f"marks=pytest.mark.icarus_full)): {', '.join(chosen)}")
    # longest first: the Icarus full frame (minutes), then the full frames, then the rest in
    # collection order (a stable sort), so that under pytest -n the longest test starts at
    # once instead of holding one worker at the end of the run
    items.sort(key=_run_order)


def _run_order(item) -> int:
    callspec = getattr(item, "callspec", None)
    sim = callspec.params.get("sim") if callspec is not None else None
    if sim == "icarus" and item.get_closest_marker("icarus_full") is not None:
        return 0
    return 1 if item.get_closest_marker("full") is not None else 2
