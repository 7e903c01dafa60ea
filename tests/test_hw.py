"""Hardware figures (issue 14): the ECP5 flow of tb/synth.py on a small core, the figures read
from a netlist JSON, nextpnr's report parsed (tb/pnr.py) from a stored report, and the failures
when a netlist or a report is missing. Place and route itself is not run here (minutes per big
core: `make pnr`); the one Yosys run is noise_filter at 64x48 (seconds)."""
from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from tb import pnr, synth

DATA = Path(__file__).parent / "data"


def test_ecp5_noise_filter_small_line_buffer_is_ram():
    """noise_filter at 64x48, 2 colours: its two line buffers hold 2 x 64 x 2 = 256 bits (the
    window needs ROWS - 1 = 2 earlier rows, docs/algorithms.md section 4), mapped to memory
    (distributed RAM of 16 x 4 bits per cell at this size), not to flip-flops."""
    try:
        synth.yosys_exe()
    except synth.SynthError as e:
        pytest.fail(str(e))
    job = synth.Job("noise_filter", "noise_filter", {"WIDTH": 64, "HEIGHT": 48, "DATA_W": 2},
                    "noise_filter 64x48")
    r = synth.synth_ecp5(job, synth.BUILD / "test" / f"ecp5_nf_{os.getpid()}", use_cache=False)
    assert r.mem_bits == 2 * 64 * 2
    assert r.dpram * 16 * 4 + r.ebr_bits >= r.mem_bits
    assert r.mult18 == 0 and r.lut4 > 0 and r.ccu2c > 0
    assert r.ffs < 2 * 64 * 2, f"{r.ffs} flip-flops: the line buffer was built from registers?"
    # the figures are the netlist's cells, counted independently here
    cells = json.loads(r.netlist.read_text())["modules"]["noise_filter"]["cells"].values()
    types = [c["type"] for c in cells]
    assert r.lut4 == types.count("LUT4") and r.ffs == types.count("TRELLIS_FF")
    assert len(r.digest) == 64


def _netlist(tmp_path: Path, cells: dict, top="core") -> Path:
    n = 0
    body = {}
    for t, k in cells.items():
        for _ in range(k):
            body[f"c{n}"] = {"type": t}
            n += 1
    p = tmp_path / "netlist.json"
    p.write_text(json.dumps({"modules": {top: {"attributes": {"top": "00000001"},
                                               "cells": body},
                                         "sub": {"attributes": {}, "cells": {"x": {"type": "LUT4"}}}}}))
    return p


def test_figures_from_netlist_json(tmp_path):
    p = _netlist(tmp_path, {"LUT4": 5, "CCU2C": 2, "TRELLIS_FF": 7, "MULT18X18D": 3,
                            "DP16KD": 2, "PFUMX": 1, "L6MUX21": 1, "VHI": 1})
    job = synth.Job("x", "core", {}, "x")
    r = synth.ecp5_figures(job, synth.netlist_cells(p))
    assert (r.lut4, r.ccu2c, r.ffs, r.mult18, r.dp16kd, r.muxes) == (5, 2, 7, 3, 2, 2)
    assert r.ebr_bits == 2 * 18432
    with pytest.raises(synth.SynthError, match="do not account for"):
        synth.ecp5_figures(job, synth.netlist_cells(_netlist(tmp_path, {"LUT4": 1, "ODDRX1F": 1})))


def test_missing_or_cut_netlist_fails_loudly(tmp_path):
    with pytest.raises(synth.SynthError, match="missing or empty"):
        synth.netlist_cells(tmp_path / "nothing.json")
    cut = tmp_path / "cut.json"
    cut.write_text('{"modules": {"core": {"cells": {')
    with pytest.raises(synth.SynthError, match="not valid JSON"):
        synth.netlist_cells(cut)
    notop = tmp_path / "notop.json"
    notop.write_text(json.dumps({"modules": {"a": {"cells": {}}, "b": {"cells": {}}}}))
    with pytest.raises(synth.SynthError, match="one top module"):
        synth.netlist_cells(notop)


def test_parse_stored_nextpnr_report():
    """A report of nextpnr-ecp5 0.11.1 for cam_rx (LFE5U-85F, 77 MHz), stored in tests/data:
    nextpnr's log said 'Max frequency for clock $glbnet$clk$TRELLIS_IO_IN: 164.31 MHz (PASS at
    77.00 MHz)'; its register-to-register critical path starts at lval_d1 and ends at err_o's
    clock enable."""
    r = pnr.parse_report(DATA / "pnr_report_cam_rx.json", "cam_rx", 77.0)
    assert r.clock == "clk"
    assert r.fmax == pytest.approx(164.31, abs=0.01)
    assert r.meets(77.0) and not r.meets(200.0)
    assert r.start == "lval_d1_TRELLIS_FF_Q.Q" and r.end == "err_o_TRELLIS_FF_Q.CE"
    assert r.path_ns == pytest.approx(1000.0 / r.fmax, rel=1e-3)     # the period fmax is from
    assert 0 < r.path_logic_ns < r.path_ns
    assert r.utilization["TRELLIS_FF"] == (75, 83640)        # the LFE5U-85F's 83,640 FFs
    assert len(r.io_paths) == 2 and all("<async>" in (a + b) for a, b, _ in r.io_paths)


def test_missing_or_malformed_report_fails_loudly(tmp_path):
    with pytest.raises(pnr.PnrError, match="missing or empty"):
        pnr.parse_report(tmp_path / "report.json")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"critical_paths": []}))
    with pytest.raises(pnr.PnrError, match="malformed"):
        pnr.parse_report(bad)


def test_every_synth_job_has_a_clock():
    """The place-and-route constraint comes from the registry: Y's 77 MHz pixel clock, SBALA at
    Y's 38.5 MHz half clock."""
    clocks = {j.name: j.clock_mhz for j in synth.CORES}
    assert clocks["sbala"] == pytest.approx(77.0 / 2)
    assert all(math.isclose(v, 77.0) for k, v in clocks.items() if k != "sbala")


# ------------------------------------------------------------------ the claims report's logic
def test_claims_table_round_trip_and_regressions():
    from scripts import claims as C
    import argparse
    args = argparse.Namespace(sim="verilator")
    res = [(C.CLAIMS[0], C.Outcome("1 pixel per clock", C.HELD, "make claims")),
           (C.CLAIMS[1], C.Outcome("not built yet", C.NOT_BUILT, "-")),
           (C.CLAIMS[4], C.Outcome("SBALA 26 clocks", f"{C.PARTLY}: held for SBALA; not built "
                                   "yet: tracking", "make claims"))]
    text = C.render(res, args, "abc1234")
    states = C.previous_states(text)
    assert states == {c.key: o.state for c, o in res}
    k0, k1, k4 = C.CLAIMS[0].key, C.CLAIMS[1].key, C.CLAIMS[4].key
    assert C.regressions(states, {k0: C.HELD, k1: C.HELD, k4: states[k4]}) == []
    assert len(C.regressions(states, {k0: C.NOT_HELD})) == 1          # held -> not held
    assert len(C.regressions(states, {k0: C.NOT_BUILT})) == 1         # held -> gone
    assert len(C.regressions(states, {k4: f"{C.PARTLY}: not held for SBALA"})) == 1
    assert C.regressions(states, {}) == []                            # not measured (--only)


def test_unbuilt_claims_say_not_built_yet(capsys, monkeypatch, tmp_path):
    """A claim whose core is not in the registry is reported as not built yet, never held; the
    run with --only writes nothing. (The registry is taken without colour_disc and opc; the
    committed docs/CLAIMS.md, where they hold, is replaced by none: against it a core taken
    out of the registry is a regression, exit 1, which is not what this test is about.)"""
    import dataclasses
    from scripts import claims as C
    from tb import cores
    monkeypatch.setattr(C, "DOC", tmp_path / "CLAIMS.md")
    monkeypatch.setattr(cores, "CORES", tuple(c for c in cores.CORES
                                              if c.name not in ("colour_disc", "opc")))
    have = {c.name for c in cores.CORES}
    unbuilt = [c.key for c in C.CLAIMS if not all(n in have for n in c.needs)]
    assert "mark_one_clock" in unbuilt and "opc_memory" in unbuilt
    before = C.DOC.read_text() if C.DOC.is_file() else None
    assert C.main(["--only", ",".join(unbuilt)]) == 0
    out = capsys.readouterr().out
    rows = [l for l in out.splitlines() if l.startswith("| `")]
    assert len(rows) == len(unbuilt)
    # not built yet, and the row still names what looked (the registry) and the command
    assert all(l.rstrip().endswith(": looked up in tb/cores.py) |") and "| not built yet | make "
               "claims (scripts/claims.py " in l for l in rows), rows
    assert (C.DOC.read_text() if C.DOC.is_file() else None) == before
    assert C.main(["--only", "no_such_claim"]) == 2


def _fake_rows(names_params):
    rows = []
    for name, params, lut in names_params:
        job = synth.Job(name, name, params, f"{name} test")
        rows.append({"job": job, "synth": {"lut4": lut, "ccu2c": 1, "ffs": 3, "mem_bits": 0,
                                           "mult18": 1}})
    return rows


def test_resource_blocks_follow_the_registry(monkeypatch):
    """Blocks without a core say 'not built yet'; a core added to the registry later (here a
    tracker) fills its block without editing the script."""
    import dataclasses
    from scripts import resources as R
    from tb import cores
    rows = _fake_rows([("cam_rx", {}, 10), ("demosaic", {"ALGO": 1}, 20), ("ppir", {}, 100),
                       ("sbala", {}, 50), ("noise_filter", {}, 5)])
    lines, tot, others = R.block_rows(rows)
    by = dict(zip((b.label for b in R.BLOCKS), lines))
    assert by["tracking of three robots"].rstrip().endswith("| not built yet |")
    assert "| built |" in by["two PPIR"]
    assert by["two PPIR"].split("|")[4].strip().startswith("204 ")      # 2 x (100 + 2 x 1)
    assert "partly built; not built yet: VGA output" in by["capture / demosaic / VGA"]
    assert tot["mult"] == 2 * 1 + 2 * 1 + 1 + 1 + 1
    tracker = dataclasses.replace(cores.core("cam_rx"), name="tracker", top="tracker",
                                  rtl=("tracker",))
    monkeypatch.setattr(cores, "CORES", cores.CORES + (tracker,))
    lines, _, _ = R.block_rows(rows + _fake_rows([("tracker", {}, 7)]))
    by = dict(zip((b.label for b in R.BLOCKS), lines))
    assert "| built |" in by["tracking of three robots"] and "tracker" in by["tracking of three robots"]


def test_resources_doc_names_a_core_that_misses_its_clock(monkeypatch):
    """The speed section names every core below 77 MHz (or below its own thesis clock) with its
    critical path; a core above both is not named there."""
    from scripts import resources as R
    monkeypatch.setattr(R, "yosys_version", lambda: "Yosys test")
    monkeypatch.setattr(R.pnr, "nextpnr_version", lambda: "nextpnr test")
    rows = _fake_rows([("cam_rx", {}, 10), ("ppir", {}, 100)])
    for r, f in zip(rows, (164.3, 61.3)):
        r["synth"].update(dp16kd=0, seconds=1.0)
        r["pnr"] = {"fmax": f, "start": f"a{f}.Q", "end": f"b{f}.DI", "path_ns": 1000 / f,
                    "path_logic_ns": 1.0, "path_cells": 9, "seconds": 2.0}
    text = R.render(rows)
    speed = text.split("## Speed", 1)[1].split("##", 1)[0]
    assert "**ppir test** misses Y's 77 MHz pixel clock: 61.3 MHz" in speed
    assert "`a61.3.Q` -> `b61.3.DI`" in speed and "cam_rx" not in speed
    assert "not built yet" in text.split("Table 8.1 (Cyclone II", 1)[1]


def test_a_core_with_more_ports_than_io_sites_goes_out_of_context(tmp_path):
    def netlist(bits):
        p = tmp_path / f"n{bits}.json"
        p.write_text(json.dumps({"modules": {"core": {
            "attributes": {"top": "00000001"},
            "ports": {"a": {"direction": "input", "bits": list(range(2, 2 + bits))}},
            "cells": {}}}}))
        return p
    job = synth.Job("x", "core", {}, "x")
    small = synth.Ecp5Result(core=job, netlist=netlist(pnr.IO_BELS))
    big = synth.Ecp5Result(core=job, netlist=netlist(pnr.IO_BELS + 1))
    assert pnr.port_bits(big.netlist) == pnr.IO_BELS + 1
    assert pnr.OOC not in pnr.device_args(small) and pnr.OOC in pnr.device_args(big)


def test_a_core_without_synthesis_config_does_not_complete_its_block(monkeypatch):
    import dataclasses
    from scripts import resources as R
    from tb import cores
    disc = dataclasses.replace(cores.core("cam_rx"), name="colour_disc", top="colour_disc",
                               rtl=("colour_disc",), synth=())
    monkeypatch.setattr(cores, "CORES", tuple(c for c in cores.CORES if c.name != "colour_disc")
                        + (disc,))
    lines, _, _ = R.block_rows(_fake_rows([("noise_filter", {}, 5)]))
    line = dict(zip((b.label for b in R.BLOCKS), lines))["green + blue discrimination"]
    assert "partly built" in line and "no synthesis configuration" in line


def test_a_built_core_without_a_checker_is_not_checked_yet(capsys, monkeypatch, tmp_path):
    import dataclasses
    from scripts import claims as C
    from tb import cores
    monkeypatch.setattr(C, "DOC", tmp_path / "CLAIMS.md")    # no committed states to regress
    disc = dataclasses.replace(cores.core("cam_rx"), name="colour_disc", top="colour_disc",
                               rtl=("colour_disc",))
    monkeypatch.setattr(cores, "CORES", tuple(c for c in cores.CORES if c.name != "colour_disc")
                        + (disc,))
    # a claim whose core is built but that has no checker (mark_one_clock has one now: it is
    # taken without it here)
    monkeypatch.setattr(C, "CLAIMS", tuple(dataclasses.replace(c, check=None)
                                           if c.key == "mark_one_clock" else c for c in C.CLAIMS))
    assert C.main(["--only", "mark_one_clock"]) == 0
    row = [l for l in capsys.readouterr().out.splitlines() if l.startswith("| `mark_one")][0]
    assert f"| {C.NOT_CHECKED} |" in row and "| held |" not in row


def test_report_without_a_register_to_register_path(tmp_path):
    """A core whose only timed paths run from or to its pins (threshold: one register stage)
    has no fmax entry; it is not limited by anything inside it."""
    rep = json.loads((DATA / "pnr_report_cam_rx.json").read_text())
    rep["fmax"] = {}
    rep["critical_paths"] = [p for p in rep["critical_paths"] if "<async>" in p["from"] + p["to"]]
    f = tmp_path / "report.json"
    f.write_text(json.dumps(rep))
    r = pnr.parse_report(f)
    assert r.fmax is None and r.start == "" and r.meets(77.0)
    assert pnr.fmt_fmax(None) == "no reg-to-reg path" and pnr.fmt_fmax(61.27) == "61.3 MHz"


def test_a_held_claim_whose_core_leaves_the_registry_regresses(capsys, monkeypatch, tmp_path):
    """Against a committed doc where mark_one_clock held, the same claim with colour_disc taken
    out of the registry (not built yet) is a regression: exit 1, nothing written."""
    from scripts import claims as C
    from tb import cores
    doc = tmp_path / "CLAIMS.md"
    doc.write_text("| `mark_one_clock` | green/blue mark one clock after the pixel | Y 4.3 | "
                   "1 clock | marks on clock 1 | held | make claims |\n")
    monkeypatch.setattr(C, "DOC", doc)
    monkeypatch.setattr(cores, "CORES", tuple(c for c in cores.CORES if c.name != "colour_disc"))
    before = doc.read_text()
    assert C.main(["--only", "mark_one_clock"]) == 1
    assert doc.read_text() == before


def _keyed_rtl(tmp_path, monkeypatch, names):
    """A private rtl/ with copies of ``names`` and a fixed Yosys version (no Yosys run)."""
    rtl = tmp_path / "rtl"
    rtl.mkdir()
    for n in names:
        (rtl / n).write_text((synth.RTL / n).read_text())
    monkeypatch.setattr(synth, "RTL", rtl)
    monkeypatch.setattr(synth, "yosys_version", lambda: "Yosys (test)")
    return rtl


def test_cache_key_is_the_jobs_own_inputs(tmp_path, monkeypatch):
    """Both flows' key (tb.synth.input_key, also P&R's) changes with the job's own files and
    parameters and with nothing else: editing tracker.v leaves cam_rx's key as it was."""
    rtl = _keyed_rtl(tmp_path, monkeypatch, ("cam_rx.v", "tracker.v"))
    cam = next(j for j in synth.jobs() if j.name == "cam_rx")
    trk = next(j for j in synth.jobs() if j.name == "tracker")
    assert [f.name for f in synth.job_files(cam)] == ["cam_rx.v"]
    for flow in ("generic", "ecp5"):
        k_cam, k_trk = synth.input_key(cam, flow), synth.input_key(trk, flow)
        assert k_cam != k_trk
        assert synth.input_key(cam, flow) == k_cam                    # deterministic
        text = (rtl / "tracker.v").read_text()
        (rtl / "tracker.v").write_text(text + "// an edit\n")
        assert synth.input_key(cam, flow) == k_cam                    # another job's file
        assert synth.input_key(trk, flow) != k_trk                    # its own file
        (rtl / "tracker.v").write_text(text)
        assert synth.input_key(trk, flow) == k_trk
        other = synth.Job(cam.name, cam.top, {**cam.params, "WIDTH": 640}, "x")
        assert synth.input_key(other, flow) != k_cam                  # its parameters
    assert synth.input_key(cam, "generic") != synth.input_key(cam, "ecp5")


def _ecp5_result(tmp_path, key, digest, canon, previous=None):
    job = synth.Job("cam_rx", "cam_rx", {}, "cam_rx")
    net = tmp_path / f"netlist_{digest}.json"
    net.write_text(json.dumps({"modules": {"cam_rx": {
        "attributes": {"top": "00000001"},
        "ports": {"a": {"direction": "input", "bits": [2, 3]}}, "cells": {}}}}))
    return synth.Ecp5Result(core=job, netlist=net, digest=digest, key=key, canon=canon,
                            previous=previous)


def test_pnr_key_is_the_synthesis_key_and_adopts_the_same_netlist(tmp_path, monkeypatch):
    """The P&R entry is found by the synthesis key; the netlist digest in its meta.json must
    match (a check, not the key); an entry made before session 7 (keyed by the netlist's
    digest) is adopted for the same netlist, or for one that differs only in Yosys' name
    numbers (same canon), and for nothing else."""
    monkeypatch.setattr(pnr, "BUILD", tmp_path / "pnr")
    monkeypatch.setattr(pnr, "_VERSION", "nextpnr (test)")
    a = _ecp5_result(tmp_path, "k1", "d1", "c1")
    assert pnr.cache_dir(a, 77.0) == pnr.cache_dir(_ecp5_result(tmp_path, "k1", "dx", "c1"), 77.0)
    assert pnr.cache_dir(a, 77.0) != pnr.cache_dir(_ecp5_result(tmp_path, "k2", "d1", "c1"), 77.0)
    assert pnr.cache_dir(a, 77.0) != pnr.cache_dir(a, 38.5)
    with pytest.raises(pnr.NotCached):
        pnr.place_and_route(a, 77.0, cached_only=True)
    # an old entry of netlist d0 (the key was its digest)
    old = pnr.BUILD / "cam_rx" / pnr._legacy_key("d0", pnr.DEVICE_ARGS, 77.0, pnr.SEED)
    old.mkdir(parents=True)
    (old / "report.json").write_text((DATA / "pnr_report_cam_rx.json").read_text())
    (old / "meta.json").write_text(json.dumps({"seconds": 1.0, "netlist_digest": "d0"}))
    renamed = _ecp5_result(tmp_path, "k3", "d3", "c0", previous={"digest": "d0", "canon": "c9"})
    with pytest.raises(pnr.NotCached):           # the old netlist's canon differs: not adopted
        pnr.place_and_route(renamed, 77.0, cached_only=True)
    same = _ecp5_result(tmp_path, "k4", "d4", "c0", previous={"digest": "d0", "canon": "c0"})
    r = pnr.place_and_route(same, 77.0, cached_only=True)
    assert r.cached and r.fmax == pytest.approx(164.31, abs=0.01)
    m = json.loads((pnr.cache_dir(same, 77.0) / "meta.json").read_text())
    assert m["adopted_from"].endswith(old.name) and m["netlist_digest"] == "d4"
    # the entry is now the key's: a resynthesized netlist with another digest is a miss
    with pytest.raises(pnr.NotCached):
        pnr.place_and_route(_ecp5_result(tmp_path, "k4", "d5", "c5"), 77.0, cached_only=True)


def test_pnr_adopts_its_own_entry_after_a_change_that_leaves_the_netlist(tmp_path, monkeypatch):
    """A job whose key changed (a comment in its rtl) but whose netlist did not: the entry of
    its old key is adopted (same device, clock, seed); at another clock it is not."""
    monkeypatch.setattr(pnr, "BUILD", tmp_path / "pnr")
    monkeypatch.setattr(pnr, "_VERSION", "nextpnr (test)")
    a = _ecp5_result(tmp_path, "k1", "d1", "c1")
    old = pnr.cache_dir(a, 77.0)
    old.mkdir(parents=True)
    (old / "report.json").write_text((DATA / "pnr_report_cam_rx.json").read_text())
    (old / "meta.json").write_text(json.dumps({
        "seconds": 1.0, "netlist_digest": "d1", "netlist_canon": "c1", "synth_key": "k1",
        "command": ["nextpnr"] + list(pnr.device_args(a)) + ["--freq", "77", "--seed", "1"],
        "version": "nextpnr (test)"}))
    b = _ecp5_result(tmp_path, "k2", "d1", "c1")
    assert pnr.place_and_route(b, 77.0, cached_only=True).cached
    with pytest.raises(pnr.NotCached):
        pnr.place_and_route(_ecp5_result(tmp_path, "k3", "d1", "c1"), 38.5, cached_only=True)
