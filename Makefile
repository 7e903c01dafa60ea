# ubibot -- the front door.  `make test` is the test command; `make demo` the demonstration.
#   make test            venv + pinned deps, then the whole regression in parallel (both simulators)
#   make test SIM=icarus (or SIM=verilator) one simulator only
#   make test WAVES=1    keep a VCD per test in build/<sim>/<name>/run-*/dump.vcd
#   make test SHARD=i/N  shard i of N of everything, slow tests too (a CI matrix; docs/testing.md)
#   make test DURATIONS=0  every test's time in the summary (default: the 15 longest)
#   make demo            the closed loop: the RTL chip steers three simulated robots into a line
#                        formation -> out/demo/index.html (GIF, plots, IR log, metrics)
#   make bench           harness-vs-bare simulation speed, full 1280x1024 frames; closed-loop
#                        frames/s, RTL and models in the loop (docs/bench_loop.md)
#   make lint            verilator --lint-only -Wall on every rtl/*.v (parameter sets: tb/cores.py)
#   make slow            the long runs the default run leaves out (pytest -m slow)
#   make durations       run everything and store per-test times in .test_durations (for SHARD)
#   make synth           Yosys synthesis of every core in tb/cores.py, generic LUT4 and ECP5
#                        (synth_ecp5: MULT18X18D, DP16KD, CCU2C) -> build/synth/synth.md, ecp5.json
#   make pnr             nextpnr-ecp5 place and route of every core (LFE5U-85F, 77 / 38.5 MHz),
#                        cached by the job's inputs -> build/pnr/pnr.json, pnr.md (minutes; not in test)
#   make resources       docs/RESOURCES.md: ours per block beside Yu 2011 Tables 8.1 / 7.1
#   make claims          every SPEC 14 claim reachable now, from dumps, elaboration and synthesis
#                        -> docs/CLAIMS.md; exit 1 when a claim (or a part of one: a block,
#                        a core) that held no longer meets its bound (not in test)
#   make claims-tests    only the timing-claim pytest tests (what make claims ran before)
#   make mutate          Yosys mutate (the mcy engine) on each core's RTL, every mutant against the
#                        core's fast tests on Verilator -> build/mutate/, docs/mutation.md
#   make mutate-models   the hand-written model mutants (tb/model_mutants.py) against the
#                        models' independent checks only -> docs/mutation.md
#                        (CORE=x one core, N=20 mutants per core; minutes; not in test)
#   make docs            regenerate the generated docs in docs/ (synth.md included); each carries a
#                        stamp of its inputs, and tests/test_docs.py fails when one is stale
#   make reference       regenerate tests/reference/ (the reference frames), printing what changed
SHELL := /bin/bash
PY_SYS ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
SIM    ?=
WAVES  ?= 0
JOBS   ?= auto
DURATIONS ?= 15
SHARD  ?=
export SIM WAVES
# Python keeps its compiled modules, under build/pycache/ (the tree stays clean), even where the
# environment says not to write them: every simulator run starts a Python that imports the
# models and benches, and pytest rewrites the test modules' asserts; without the cache each of
# the ~350 runs of `make test` compiles them again (~0.35 CPU-s a run, docs/testing.md)
export PYTHONDONTWRITEBYTECODE :=
export PYTHONPYCACHEPREFIX := $(CURDIR)/build/pycache

# SHARD=i/N: pytest-split runs group i of N, balanced by the times in .test_durations, over the
# whole suite (-m '' overrides the default -m 'not slow'), so N shards run every test once
SHARD_I := $(word 1,$(subst /, ,$(SHARD)))
SHARD_N := $(word 2,$(subst /, ,$(SHARD)))
SHARD_ARGS := $(if $(SHARD),-m '' --splits $(SHARD_N) --group $(SHARD_I) \
	--splitting-algorithm least_duration --durations-path .test_durations)

# pytest with its exit code kept; exit 5 (no test collected: a wrong -k/-m/path, an empty shard)
# gets a message of its own, since a run that tests nothing must not look like a pass
pytest = rc=0; $(PY) -m pytest $(1) || rc=$$?; [ $$rc -ne 5 ] || \
	echo "error: pytest collected no test to run (exit 5): check SHARD, -k, -m or the paths" >&2; \
	exit $$rc

.PHONY: venv test demo bench bench-icarus lint slow durations docs claims claims-tests synth pnr resources clean check-tools reference mutate mutate-models

# The venv: uv (a PyPI wheel, ~2 s to fetch) installs the pinned dependencies in ~5 s where pip
# takes ~45 s (the same versions; measured on a fresh machine, docs/testing.md); pip does it when
# uv cannot (no index for uv, e.g. wheels from a local PIP_FIND_LINKS only). A .venv that is a
# symbolic link is another tree's (a git worktree sharing it): it is not reinstalled from here.
UV_VERSION := 0.13.15
$(STAMP): pyproject.toml
	@if [ -L $(VENV) ]; then echo "note: $(VENV) is a symbolic link (a shared venv): not" \
	  "reinstalled from this tree" >&2; exit 0; fi; \
	test -x $(PY) || $(PY_SYS) -m venv $(VENV) || exit 1; \
	if $(PY) -m pip install --quiet uv==$(UV_VERSION) && \
	   $(VENV)/bin/uv pip install --quiet --python $(PY) -e .; then :; else \
	  echo "note: uv could not install the dependencies: pip installs them" >&2; \
	  $(PY) -m pip install --quiet -e . || exit 1; fi; \
	touch $@

venv: $(STAMP)

check-tools:
	@command -v iverilog >/dev/null && command -v vvp >/dev/null || { \
	  echo "error: Icarus Verilog (iverilog, vvp) >= 11 is not installed; install it with: apt-get install iverilog" >&2; exit 1; }
	@command -v make >/dev/null && command -v g++ >/dev/null || { \
	  echo "error: g++ and make are needed to build Verilator models; install them with: apt-get install g++ make" >&2; exit 1; }
	@command -v perl >/dev/null || { echo "error: perl is needed by Verilator; apt-get install perl" >&2; exit 1; }

test: $(STAMP) check-tools
	@s='$(SHARD)'; [[ -z "$$s" ]] || { [[ "$$s" =~ ^([1-9][0-9]*)/([1-9][0-9]*)$$ ]] && \
	  (( BASH_REMATCH[1] <= BASH_REMATCH[2] )); } || { \
	  echo "error: SHARD=$$s: expected i/N with 1 <= i <= N, e.g. SHARD=2/3" >&2; exit 2; }
	$(call pytest,-n $(JOBS) --durations=$(DURATIONS) $(SHARD_ARGS))

slow: $(STAMP) check-tools
	$(call pytest,-n $(JOBS) -m slow)

durations: $(STAMP) check-tools
	$(call pytest,-n $(JOBS) -m '' --store-durations --clean-durations --durations-path .test_durations)

demo: $(STAMP) check-tools
	$(VENV)/bin/ubibot demo

bench: $(STAMP) check-tools
	$(PY) scripts/bench_demosaic.py --write
	$(PY) scripts/bench_loop.py --write

# the Icarus row of docs/bench.md: 1 and 2 full frames, repeat 1 (11 min of Icarus on the idle machine, 2026-12-17)
bench-icarus: $(STAMP) check-tools
	$(PY) scripts/bench_demosaic.py --icarus --write

synth: $(STAMP)
	$(PY) scripts/synth.py

lint: $(STAMP)
	$(PY) -m tb.lint

pnr: $(STAMP)
	$(PY) scripts/pnr.py

resources: $(STAMP)
	$(PY) scripts/resources.py

claims: $(STAMP) check-tools
	$(PY) scripts/claims.py

# mutation testing (issue 13; minutes per core, not in test): CORE=x for one target, N mutants
CORE ?=
N    ?= 20
mutate: $(STAMP) check-tools
	$(PY) scripts/mutate.py $(if $(CORE),--core $(CORE)) -n $(N) --prove --doc

mutate-models: $(STAMP)
	$(PY) scripts/mutate.py --models --doc

claims-tests: $(STAMP) check-tools
	$(PY) -m pytest -n $(JOBS) -k claim

docs: $(STAMP) check-tools
	$(PY) scripts/synth.py --doc
	$(PY) scripts/psnr_table.py
	$(PY) scripts/ppir_table51.py
	$(PY) scripts/ppir_dynamic.py
	$(PY) scripts/sbala_point_a.py
	$(PY) scripts/sbala_pursuit.py
	$(PY) scripts/opc_accuracy.py
	$(PY) scripts/loc_accuracy.py --pnr
	$(PY) -m models.regmap --write-docs
	$(PY) scripts/tracker_accuracy.py
	$(PY) scripts/detect_accuracy.py
	$(PY) scripts/g13_drive.py
	$(PY) scripts/resources.py

clean:
	rm -rf build out

reference: $(STAMP)
	$(PY) -m tb.reference --write
	$(PY) -m models.render --write-digests
