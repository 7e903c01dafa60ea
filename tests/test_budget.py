"""The test budget (tests/conftest.py) and the sharded run (make test SHARD=i/N).

* On a small generated test file whose tests carry every combination of the markers, the
  default selection, ``-m slow`` and ``-m 'not slow'`` are the sets written out by hand below
  from the rule in docs/testing.md (not computed with the hook); pytester runs pytest on it.
* The project's own suite split in 3 shards, slow tests included, runs every test exactly once.
"""
import os
import re
import shlex
import subprocess
import sys
import textwrap
from concurrent.futures import ThreadPoolExecutor

import pytest

pytest_plugins = ["pytester"]

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SAMPLE = '''
import pytest

def test_small(sim):
    pass

@pytest.mark.full
def test_frame(sim):
    pass

@pytest.mark.full
@pytest.mark.parametrize("algo", ["a", pytest.param("b", marks=pytest.mark.icarus_full)])
def test_chain(sim, algo):
    pass

@pytest.mark.slow
def test_long(sim):
    pass

@pytest.mark.slow
@pytest.mark.full
def test_long_frame(sim):
    pass

@pytest.mark.full
def test_full_model():
    pass

@pytest.mark.parametrize("phase", ["p", pytest.param("q", marks=pytest.mark.icarus_slow)])
def test_grid(sim, phase):
    pass

def test_plain():
    pass
'''

# the inner runs need no hypothesis plugin, whose end-of-run summary imports hypothesis (seconds)
QUIET = ("-p", "no:hypothesispytest")

BOTH = ("icarus", "verilator")
EVERY = ({f"test_small[{s}]" for s in BOTH} | {f"test_frame[{s}]" for s in BOTH}
         | {f"test_chain[{s}-{a}]" for s in BOTH for a in "ab"}
         | {f"test_long[{s}]" for s in BOTH} | {f"test_long_frame[{s}]" for s in BOTH}
         | {f"test_grid[{s}-{p}]" for s in BOTH for p in "pq"}
         | {"test_full_model", "test_plain"})
# by the rule: explicit slow tests, full tests on Icarus except the icarus_full one, and the
# icarus_slow tests on Icarus
SLOW = {"test_long[icarus]", "test_long[verilator]", "test_long_frame[icarus]",
        "test_long_frame[verilator]", "test_frame[icarus]", "test_chain[icarus-a]",
        "test_grid[icarus-q]"}
DEFAULT = EVERY - SLOW


def _collect(directory, *args, env_extra=None):
    """Node ids that ``pytest --collect-only -q`` in ``directory`` selects."""
    env = {**os.environ, "PYTHONPATH": ROOT, **(env_extra or {})}
    env.pop("PYTEST_ADDOPTS", None)
    env.pop("PYTEST_XDIST_WORKER", None)
    out = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q",
                          "-p", "no:cacheprovider", *args], cwd=directory, env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode in (0, 5), out.stdout + out.stderr
    return [line for line in out.stdout.splitlines()
            if "::" in line and not line.startswith("slow-test: ")], out


@pytest.fixture
def sample(pytester, monkeypatch):
    """A test folder with the project's conftest and its real pytest options (pytester runs
    pytest on it in this process)."""
    # pyproject.toml's addopts (tomllib is Python 3.11+, the project supports 3.10)
    found = re.findall(r'^addopts = "(.*)"$', open(os.path.join(ROOT, "pyproject.toml")).read(),
                       re.M)
    assert len(found) == 1 and "-m 'not slow'" in found[0], found
    addopts = found[0]
    pytester.makeini(f"[pytest]\naddopts = {addopts}\n")
    pytester.makeconftest('pytest_plugins = ["tests.conftest"]\n')
    pytester.makepyfile(test_sample=SAMPLE)
    monkeypatch.setenv("SIM", "")
    monkeypatch.delenv("PYTEST_ADDOPTS", raising=False)
    return pytester


def _selected(pytester, *args):
    """Test names (``name[params]``) that ``pytest --collect-only -q *args`` selects."""
    result = pytester.runpytest("--collect-only", "-q", "-p", "no:cacheprovider", *QUIET, *args)
    assert result.ret in (0, 5), "\n".join(result.outlines + result.errlines)
    ids = [line for line in result.outlines if "::" in line]
    assert len(ids) == len(set(ids))
    return {i.split("::", 1)[1] for i in ids}


def test_the_default_run_keeps_the_budget(sample):
    assert _selected(sample) == DEFAULT


@pytest.mark.parametrize("expr, expected", [("slow", SLOW), ("not slow", DEFAULT),
                                            ("", EVERY), ("full and not slow", {
                                                "test_frame[verilator]", "test_chain[verilator-a]",
                                                "test_chain[verilator-b]", "test_chain[icarus-b]",
                                                "test_full_model"})])
def test_marker_selections(sample, expr, expected):
    assert _selected(sample, "-m", expr) == expected


def test_one_simulator_only(sample, monkeypatch):
    monkeypatch.setenv("SIM", "verilator")
    assert _selected(sample) == {n for n in DEFAULT if "icarus" not in n}
    monkeypatch.setenv("SIM", "icarus")
    assert _selected(sample) == {"test_small[icarus]", "test_chain[icarus-b]",
                                 "test_grid[icarus-p]", "test_full_model", "test_plain"}


def test_a_second_icarus_full_frame_is_refused(sample):
    sample.makepyfile(test_more=textwrap.dedent('''
        import pytest
        @pytest.mark.full
        @pytest.mark.icarus_full
        def test_other_chain(sim):
            pass
        '''))
    result = sample.runpytest("--collect-only", "-q", "-p", "no:cacheprovider", *QUIET)
    assert result.ret != 0
    text = "\n".join(result.outlines + result.errlines)
    assert "2 tests are marked icarus_full, the budget allows one Icarus full frame" in text, text


def test_a_misspelt_marker_is_an_error(sample):
    sample.makepyfile(test_typo="import pytest\n@pytest.mark.icarus_ful\n"
                                "def test_x(sim):\n    pass\n")
    result = sample.runpytest("--collect-only", "-q", "-p", "no:cacheprovider", *QUIET,
                              "test_typo.py")
    assert result.ret != 0
    assert "'icarus_ful' not found in `markers`" in "\n".join(result.outlines), result.outlines


SHARDS = 3


PROBE = '''
def pytest_collection_finish(session):
    for item in session.items:
        if item.get_closest_marker("slow") is not None:
            print("slow-test:", item.nodeid)
'''


def test_the_shards_run_every_test_exactly_once(tmp_path):
    """``make test SHARD=i/3`` for i = 1..3 (the Makefile's own pytest arguments: slow tests
    included) select disjoint sets whose union is the whole suite."""
    # -n: make prints the commands and runs none of them
    make = subprocess.run(["make", "-n", "--no-print-directory", "test", f"SHARD=1/{SHARDS}"],
                          cwd=ROOT, capture_output=True, text=True, timeout=60)
    line = [l for l in make.stdout.splitlines() if " -m pytest " in l]
    assert line, make.stdout + make.stderr
    # the recipe is "rc=0; $(PY) -m pytest <args> || rc=$?; ..." (see the Makefile)
    args = shlex.split(line[-1].split(" -m pytest ", 1)[1].split(" || ", 1)[0])
    assert args[args.index("--splits") + 1] == "3" and args[args.index("--group") + 1] == "1"
    assert args[args.index("-m") + 1] == "", args           # slow tests too
    # the same arguments, less xdist's (collection is the same in every worker)
    n = args.index("-n")
    args = [a for a in args[:n] + args[n + 2:] if not a.startswith("--durations=")]
    g = args.index("--group")
    shards = [args[:g] + ["--group", str(i)] + args[g + 2:] for i in range(1, SHARDS + 1)]
    # the unsharded collection also lists its slow tests (a probe plugin prints them)
    (tmp_path / "budget_probe.py").write_text(PROBE)
    whole = ["-m", "", "-p", "budget_probe"]
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(
            lambda a: _collect(ROOT, *a, env_extra={
                "PYTHONPATH": f"{ROOT}{os.pathsep}{tmp_path}"}), [whole] + shards))
    everything, out = results[0]
    assert len(everything) > 300 and len(set(everything)) == len(everything)
    slow = [l.split(" ", 1)[1] for l in out.stdout.splitlines() if l.startswith("slow-test: ")]
    assert slow, "no slow test in the unsharded collection"
    seen = {}
    for i, (ids, _) in enumerate(results[1:], 1):
        assert ids, f"shard {i} is empty"
        for nodeid in ids:
            assert nodeid not in seen, f"{nodeid} is in shards {seen[nodeid]} and {i}"
            seen[nodeid] = i
    assert set(seen) == set(everything)
    assert set(slow) <= set(seen)
