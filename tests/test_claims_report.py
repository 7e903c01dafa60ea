"""The reports of issue 14 without running a tool: scripts/claims.py's regression rule (a claim
of parts regresses only when a part that held stops holding its bound), its parts comment
read back from the doc it writes, and the promise that a core added to tb/cores.py later
shows up in docs/RESOURCES.md and docs/CLAIMS.md without editing a script (a fake registry
entry goes through both renderers; Yosys and nextpnr are replaced by canned rows).
"""
from __future__ import annotations

import argparse
import dataclasses

import pytest

from scripts import claims as C
from scripts import resources as R
from tb import cores, pnr, synth


# ------------------------------------------------------------------ the regression rule
def test_a_resources_figure_that_moves_within_its_bound_is_no_regression():
    state = f"{C.PARTLY}: held for two PPIR: 8,004 vs 15,998; not held for OPC: 656 vs 373"
    old = {"resources": state}
    new = {"resources": state.replace("8,004", "9,100")}       # a figure moved
    parts_old = {"resources": {"two PPIR": True, "motion detection (OPC)": False}}
    parts_new = {"resources": {"two PPIR": True, "motion detection (OPC)": False}}
    assert C.regressions(old, new, parts_old, parts_new) == []


def test_a_new_block_that_misses_its_bound_is_no_regression():
    old = {"resources": f"{C.PARTLY}: held for two PPIR: 8,004 vs 15,998"}
    new = {"resources": f"{C.PARTLY}: held for two PPIR: 8,004 vs 15,998; not held for "
                        "green + blue discrimination: 5,000 vs 4,215"}
    parts_old = {"resources": {"two PPIR": True}}
    parts_new = {"resources": {"two PPIR": True, "green + blue discrimination": False}}
    assert C.regressions(old, new, parts_old, parts_new) == []
    # on the states alone (a doc written before the parts were kept) the rule cannot tell a
    # new part from an old one and errs on the strict side; every doc written now has parts
    assert len(C.regressions(old, new)) == 1


def test_a_part_that_crosses_its_bound_is_a_regression():
    old = {"resources": f"{C.PARTLY}: held for two PPIR: 8,004 vs 15,998",
           "clock": C.HELD}
    new = {"resources": f"{C.PARTLY}: not held for two PPIR: 16,100 vs 15,998",
           "clock": f"{C.NOT_HELD} for 1 of 2: sobel MODE 2"}
    parts_old = {"resources": {"two PPIR": True}, "clock": {"cam_rx": True, "sobel MODE 2": True}}
    parts_new = {"resources": {"two PPIR": False},
                 "clock": {"cam_rx": True, "sobel MODE 2": False}}
    regs = C.regressions(old, new, parts_old, parts_new)
    assert len(regs) == 2 and "two PPIR" in regs[0] and "sobel MODE 2" in regs[1]


def test_a_core_not_placed_and_routed_yet_is_no_regression():
    old = {"clock": C.HELD}
    new = {"clock": f"{C.PARTLY}: held for the 1 placed and routed; not placed and routed yet: 1"}
    assert C.regressions(old, new, {"clock": {"a": True, "b": True}},
                         {"clock": {"a": True}}) == []
    assert C.regressions(old, new) == []         # partly built, held for what it measured


def test_a_whole_claim_that_stops_holding_is_a_regression():
    assert C.regressions({"ppir_latency": C.HELD}, {"ppir_latency": C.NOT_HELD})
    assert not C.regressions({"ppir_latency": C.NOT_HELD}, {"ppir_latency": C.HELD})
    assert not C.regressions({"ppir_latency": C.HELD}, {})          # not measured (--only)


# ------------------------------------------------- main(): the doc it writes, read back
def _claim(key, parts, figure):
    state = C.HELD if all(parts.values()) else f"{C.PARTLY}: see parts"

    def check(args):
        return C.Outcome(f"measured {figure}", state, "fake checker", parts=dict(parts))
    return C.Claim(key, f"claim {key}", "test", "bound", ("cam_rx",), check)


def test_make_claims_exit_status_follows_the_rule(tmp_path, monkeypatch, capsys):
    doc = tmp_path / "CLAIMS.md"
    monkeypatch.setattr(C, "DOC", doc)
    monkeypatch.setattr(C.docstamp, "stamped", lambda name, text: text)   # no input hashing

    def run(parts, figure):
        monkeypatch.setattr(C, "CLAIMS", (_claim("resources", parts, figure),
                                          _claim("whole", {"x": True}, 1)))
        rc = C.main([])
        capsys.readouterr()
        return rc
    assert run({"two PPIR": True, "OPC": False}, 8004) == 0
    text = doc.read_text()
    assert C.previous_parts(text) == {"resources": {"two PPIR": True, "OPC": False},
                                      "whole": {"x": True}}
    assert C.previous_states(text)["whole"] == C.HELD
    # the figure moves within its bound, a new block misses its own: exit 0
    assert run({"two PPIR": True, "OPC": False, "colour": False}, 9100) == 0
    # a block that held stops holding: exit 1 (and the doc is still written)
    assert run({"two PPIR": False, "OPC": False, "colour": False}, 16100) == 1
    assert C.previous_parts(doc.read_text())["resources"]["two PPIR"] is False


# ------------------------------- a core added later is in both reports, no script edited
FAKE = cores.Core(
    name="fake_core", title="a core added later", top="threshold", rtl=("threshold",),
    model=None, bench=None, lint_params=({},),
    synth=(cores.SynthConfig({"VALUE_W": 11}, "fake_core added later", clock_mhz=77.0),),
    cli=None, status="test only", kind="video")


def _canned(job, fmax=123.4):
    return {"name": job.name, "tag": job.tag, "label": job.label, "clock_mhz": job.clock_mhz,
            "synth": {"lut4": 10, "ccu2c": 2, "ffs": 7, "mem_bits": 0, "dp16kd": 0,
                      "mult18": 0, "seconds": 0.1},
            "pnr": {"fmax": fmax, "start": "a.Q", "end": "b.D", "path_ns": 8.1,
                    "path_logic_ns": 3.0, "path_cells": 4, "seconds": 1.0, "mode": "pins"}}


@pytest.fixture
def fake_registry(monkeypatch):
    monkeypatch.setattr(cores, "CORES", cores.CORES + (FAKE,))
    seen = {}

    def run_all(jobs, workers=1, log=print, cached_only=False):
        seen["jobs"] = [j.name for j in jobs]
        return [_canned(j, 50.0 if j.name == "fake_core" else 123.4) for j in jobs]
    import scripts.pnr
    monkeypatch.setattr(scripts.pnr, "run_all", run_all)
    monkeypatch.setattr(R, "run_all", run_all)
    monkeypatch.setattr(R, "yosys_version", lambda: "Yosys 0.0 (git sha1 test)")
    monkeypatch.setattr(pnr, "nextpnr_version", lambda: "Version nextpnr-test")
    return seen


def test_a_core_added_to_the_registry_is_a_synthesis_and_pnr_job(fake_registry):
    assert "fake_core" in [j.name for j in synth.jobs()]
    assert [j.name for j in synth.select("fake_core", {})] == ["fake_core"]


def test_a_core_added_later_is_in_resources_md(fake_registry, capsys):
    assert R.main(["--check"]) == 0
    text = capsys.readouterr().out
    assert "fake_core" in fake_registry["jobs"]
    row = next(l for l in text.splitlines() if l.startswith("| fake_core added later |"))
    assert "50.0 MHz" in row and "**no**" in row                    # per-core table
    assert "**fake_core added later** misses Y's 77 MHz pixel clock" in text    # speed list
    assert "Configurations in no block above" in text and "fake_core added later" in \
        text.split("Configurations in no block above")[1]


def test_a_core_added_later_is_in_the_clock_claim(fake_registry):
    C._SB.pop("rows", None)
    try:
        o = C.check_clock(argparse.Namespace(jobs=1, cached_pnr=True))
    finally:
        C._SB.pop("rows", None)
    assert "fake_core added later: 50.0 MHz (needs 77)" in o.measured
    assert o.parts["fake_core added later"] is False and o.state.startswith(C.NOT_HELD)
    assert all(v for k, v in o.parts.items() if k != "fake_core added later")


def test_colour_disc_is_synthesized_at_the_thesis_size():
    """Its settings are ports (rtl/regmap.v drives them), so the synthesis configuration sets
    only the size: the netlist is the runtime-settable design."""
    cfg = cores.core("colour_disc").synth[0]
    assert cfg.params == {"WIDTH": 1280, "HEIGHT": 1024, "COLOUR_W": 12}
    assert "colour_disc" in [j.name for j in synth.jobs()]


def test_every_chain_bench_has_a_synthesized_top():
    """The chains the benches build (tb/<chain>/tb_<chain>.v) each have an rtl/ top in the
    registry with a synthesis configuration, so make synth / make pnr measure them."""
    from tb.cores import ROOT
    benches = {"detect", "loc_front", "nf_chain"}
    assert all((ROOT / "tb" / b / f"tb_{b}.v").is_file() for b in benches)
    for b in benches:
        c = cores.core(b)
        assert c.kind == "chain" and c.synth and (ROOT / "rtl" / f"{b}.v").is_file()


def test_the_readme_diagram_follows_the_registry(monkeypatch):
    tracker = dataclasses.replace(FAKE, name="tracker", synth=())
    before = cores.chip_diagram()
    assert "[tracker]" in before or "tracker" in {c.name for c in cores.CORES}
    monkeypatch.setattr(cores, "CORES", tuple(c for c in cores.CORES if c.name != "tracker")
                        + (tracker,))
    after = cores.chip_diagram()
    assert "-> tracker ->" in after and "[tracker]" not in after
    monkeypatch.setattr(cores, "CORES", tuple(c for c in cores.CORES if c.name != "ppir"))
    assert "-> [ppir] ->" in cores.chip_diagram()
