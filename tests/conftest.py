"""Shared pytest fixtures: the simulator matrix.

Every RTL test takes the ``sim`` fixture and so runs once per simulator selected by ``SIM``
(``icarus``, ``verilator``; both when unset). A missing simulator fails the test with the
install hint rather than skipping it silently.
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tb.runner import check_simulator, selected_simulators  # noqa: E402


def pytest_generate_tests(metafunc):
    if "sim" in metafunc.fixturenames:
        metafunc.parametrize("sim", selected_simulators())


@pytest.fixture
def checked_sim(sim):
    check_simulator(sim)
    return sim


def pytest_configure(config):
    config.addinivalue_line("markers", "full: full-size 1280x1024 or long runs (select with -m full)")
    config.addinivalue_line("markers", "slow: long runs kept out of the default 'make test'")
