"""The core registry (tb/cores.py): every entry points at files that exist, the README status
table is the one the registry renders, and adding a core is adding one entry (lint, synthesis
and the README table pick it up with nothing else edited)."""
from __future__ import annotations

import dataclasses
import importlib.util
import re
import subprocess
import sys

import pytest

from tb import cores, lint, synth


def test_registry_is_consistent():
    assert cores.validate() == []
    assert len(set(cores.names())) == len(cores.CORES)
    assert {"cam_rx", "demosaic", "ppir", "ppir_div", "sbala", "sbala_div", "sbala_hypot",
            "sbala_lut", "sbala_turn1", "sbala_turn2", "sbala_fsm"} <= set(cores.names())


@pytest.mark.parametrize("c", cores.CORES, ids=lambda c: c.name)
def test_entry_points_at_real_things(c):
    """The top module is declared in rtl/<top>.v (read from the file, not the registry); every
    file the entry lists exists; its model and bench modules exist (found, not imported)."""
    top = cores.rtl_paths(c)[0]
    assert re.search(rf"^\s*module\s+{c.top}\b", top.read_text(), re.M), top
    for p in cores.rtl_paths(c):
        assert p.is_file(), p
    for mod in (c.model, c.bench):
        if mod:
            assert importlib.util.find_spec(mod) is not None, mod
    if c.kind == "submodule":
        parent = cores.core(c.parent)
        assert c.top in parent.rtl, f"{c.name} is not in {parent.name}'s rtl list"


def test_instantiated_submodules_are_listed():
    """Every rtl/ module a core's files instantiate is in that core's rtl list (read from the
    Verilog: `name #(` or `name u_x (`)."""
    mods = {p.stem for p in lint.rtl_files()}
    for c in cores.CORES:
        used = set()
        for p in cores.rtl_paths(c):
            text = lint.strip_comments(p.read_text())
            used |= {m for m in mods if m != p.stem and
                     re.search(rf"^\s*{m}\s*(#|\w+\s*\()", text, re.M)}
        assert used <= set(c.rtl), f"{c.name} instantiates {sorted(used - set(c.rtl))}"


def test_unknown_core_names_the_cores():
    with pytest.raises(KeyError) as e:
        cores.core("no_such_core")
    msg = str(e.value)
    assert msg.startswith("unknown core 'no_such_core'")
    assert all(n in msg for n in ("cam_rx", "demosaic", "ppir", "sbala"))


def test_commands_are_ubibot_subcommands():
    assert dict(cores.commands()) == {"demosaic": "demosaic", "ppir": "ppir", "sbala": "sbala"}
    r = subprocess.run([sys.executable, "-m", "ubibot", "--help"], capture_output=True,
                       text=True, cwd=cores.ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    for _, cli in cores.commands():
        assert re.search(rf"\b{cli}\b", r.stdout), (cli, r.stdout)


def test_import_is_light():
    """Lint, the CLI and the tests import the registry: no cocotb, numpy or simulator."""
    r = subprocess.run([sys.executable, "-c", "import sys, tb.cores; print(sorted(m for m in "
                        "('cocotb', 'numpy', 'pytest') if m in sys.modules))"],
                       capture_output=True, text=True, cwd=cores.ROOT, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


def test_readme_table_is_the_registry():
    """README.md between the cores markers is exactly what the registry renders."""
    text = cores.README.read_text()
    b, e = cores.readme_table(text)
    assert text[b:e].strip("\n") == cores.status_table(), (
        "README.md status table differs from tb/cores.py: run python -m tb.cores --write-readme")
    # and the table says what the old hand-written one said
    table = cores.status_table()
    for row in ("| `cam_rx`: D5M capture ([algorithms §1](docs/algorithms.md#1-camera-stream-"
                "and-cam_rx)) | `cam_rx.v` | `models/stream.py` |",
                "| `noise_filter`: three-row vertical noise filter ([algorithms §4](docs/"
                "algorithms.md#4-noise-filter)) | `noise_filter.v`, `stream_window.v` | "
                "`models/noise_filter.py` |",
                "| `opc`: one-page-comparison motion detection ([algorithms §7](docs/"
                "algorithms.md#7-one-page-comparison-opc-motion-detection)) | `opc.v`, "
                "`noise_filter.v`, `stream_window.v` | `models/opc.py` |",
                "| `colour_disc`: green and blue marks, adaptive multi-threshold (Yu 2011 4.3) "
                "or single threshold ([algorithms §3](docs/algorithms.md#3-colour-"
                "discrimination)) | `colour_disc.v` | `models/colour_disc.py` |"):
        assert row in table
    assert "sbala_div" not in table.split("\n")[2]      # submodules are not rows of their own
    assert table.endswith("| localisation | not yet | | later "
                          "issues |")    # OPC, colour discrimination, IR, overlay, tracker built


def test_check_readme_cli(tmp_path, monkeypatch):
    """--check-readme fails on a stale table, --write-readme fixes it and only between the
    markers."""
    readme = tmp_path / "README.md"
    readme.write_text("# x\n\nbefore\n<!-- cores:begin -->\n| old |\n<!-- cores:end -->\nafter\n")
    monkeypatch.setattr(cores, "README", readme)
    assert cores.main(["--check-readme"]) == 1
    assert cores.main(["--write-readme"]) == 0
    new = readme.read_text()
    assert new.startswith("# x\n\nbefore\n<!-- cores:begin -->\n| core | RTL |")
    assert new.endswith("\n<!-- cores:end -->\nafter\n")
    assert cores.main(["--check-readme"]) == 0
    readme.write_text("no markers\n")
    assert cores.main(["--check-readme"]) == 2


def test_adding_a_core_is_one_entry(monkeypatch):
    """One new entry reaches lint's parameter sets, lint's registry check, the synthesis jobs
    and the README table (and leaves the planned row). The new entry takes the name of a
    planned block not built yet, so the test keeps working as blocks are built."""
    built = {cores._norm(c.name) for c in cores.CORES}
    planned = [p for p in cores.PLANNED if cores._norm(p) not in built]
    assert planned, "every planned block is built: give this test a new planned name"
    name = cores._norm(planned[0]).replace(" ", "_")
    new = cores.Core(name=name, title="a planned block", top=name,
                     rtl=(name,), model=f"models.{name}", bench=None,
                     lint_params=({"WIDTH": 32}, {"WIDTH": 1280}),
                     synth=(cores.SynthConfig({"WIDTH": 1280}, f"{name} 1280"),),
                     cli=None, status="bit-exact", kind="video")
    monkeypatch.setattr(cores, "CORES", cores.CORES + (new,))
    path = cores.RTL / f"{name}.v"
    assert lint.parameter_sets(path) == [{"WIDTH": 32}, {"WIDTH": 1280}]
    assert lint.registry_check(path).passed
    assert [j.label for j in synth.jobs()][-1] == f"{name} 1280"
    table = cores.status_table()
    assert (f"| `{name}`: a planned block | `{name}.v` | "
            f"`models/{name}.py` | bit-exact |") in table
    planned_rows = [r for r in table.splitlines() if "| not yet |" in r]
    assert all(planned[0] not in r for r in planned_rows)
    if len(planned) > 1:
        assert planned[1] in planned_rows[0]


def test_entry_is_checked():
    good = cores.core("ppir")
    with pytest.raises(ValueError, match="top module"):
        dataclasses.replace(good, rtl=("ppir_div", "ppir"))
    with pytest.raises(ValueError, match="kind"):
        dataclasses.replace(good, kind="filter")
    with pytest.raises(ValueError, match="lint_params"):
        dataclasses.replace(good, lint_params=())


def test_the_cli_takes_its_core_commands_from_the_registry(monkeypatch):
    """`ubibot`'s subcommands are the registry's CLI entries plus the tools (render, demo);
    a new entry's command appears without editing ubibot/cli.py."""
    from ubibot import cli
    mods = cli.command_modules()
    assert mods[:len(cores.commands())] == [f"ubibot.cmd_{c}" for _, c in cores.commands()]
    assert {"ubibot.cmd_render", "ubibot.cmd_demo"} <= set(mods)
    monkeypatch.setattr(cores, "CORES", cores.CORES + (dataclasses.replace(
        cores.core("demosaic"), name="demosaic2", cli="render"),))
    assert cli.command_modules().count("ubibot.cmd_render") == 1   # no command twice
    choices = cli.build_parser()._subparsers._group_actions[0].choices
    assert {c for _, c in cores.commands()} <= set(choices)
