"""Helpers of the test budget (docs/testing.md) for the test files; the rule itself is in
tests/conftest.py."""
from __future__ import annotations

import pytest


def icarus_sample(values, keep):
    """``values`` as parameters, those not in ``keep`` marked ``icarus_slow``: Verilator runs
    them all by default, Icarus only ``keep`` (the rest are in ``make slow``)."""
    return [v if v in keep else pytest.param(*v if isinstance(v, tuple) else (v,),
                                             marks=pytest.mark.icarus_slow) for v in values]


def default_sample(values, keep):
    """``values`` as parameters, those not in ``keep`` marked ``slow``: the default run keeps
    ``keep`` on both simulators, ``make slow`` runs the rest."""
    return [v if v in keep else pytest.param(*v if isinstance(v, tuple) else (v,),
                                             marks=pytest.mark.slow) for v in values]
