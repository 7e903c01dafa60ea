"""make mutate's own pieces (scripts/mutate.py), without running a mutant: the runner's hooks,
the mutation list kept to the core's own files, the one netlist with its wrapper, bad
arguments. The mutation runs themselves are minutes per core (make mutate; docs/mutation.md).
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tb import runner

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import mutate  # noqa: E402


def test_rtl_override(monkeypatch, tmp_path):
    (tmp_path / "sbala_lut.v").write_text("// stand-in\n")
    monkeypatch.setenv("UBIBOT_RTL_OVERRIDE", str(tmp_path))
    assert runner.rtl("sbala_lut", "isqrt") == [tmp_path / "sbala_lut.v", runner.RTL / "isqrt.v"]
    monkeypatch.delenv("UBIBOT_RTL_OVERRIDE")
    assert runner.rtl("sbala_lut") == [runner.RTL / "sbala_lut.v"]


def test_every_target_is_a_core_with_tests():
    from tb import cores
    for name, t in mutate.TARGETS.items():
        c = cores.core(t.core or name)
        assert t.tests and all(x.split("::")[0].startswith("tests/") for x in t.tests), name
        assert all("[verilator" in x for x in t.tests), name
        assert set(t.files or (t.module or c.top,)) <= set(c.rtl), name
        assert not t.module or t.keep_hierarchy, name


def test_one_netlist_with_a_wrapper(tmp_path, monkeypatch):
    """Mutations of sbala's own files only (not of the submodules it instantiates), written
    behind mutsel into one netlist; the wrapper has the original ports and refuses other
    parameter values."""
    from tb import cores
    monkeypatch.setattr(mutate, "OUT", ROOT / "build" / "mutate-selftest")
    work = ROOT / "build" / "mutate-selftest" / "isqrt"
    work.mkdir(parents=True, exist_ok=True)
    c, t = cores.core("isqrt"), mutate.TARGETS["isqrt"]
    muts = mutate.mutation_list(c, t, 5, 1, work)
    assert len(muts) == 5 and all("rtl/isqrt.v" in m for m in muts)
    text = mutate.mutated_netlist(c, muts, work).read_text()
    assert "module isqrt #(parameter IN_W = 32'b" in text and "module isqrt__mut" in text
    assert text.count("mutsel") >= 5 and "$value$plusargs(\"mutsel=%d\", mutsel)" in text
    assert "is built for IN_W" in text


def test_keep_hierarchy_mutates_the_top_module_only(tmp_path, monkeypatch):
    """A chain top whose bench taps its stages by name (loc_front: u_loc.a_valid, ...): the
    mutations are its instances' connections (submodules as blackboxes), written into the
    module itself, which keeps its name, parameters and every tapped wire, reads mutsel from
    the plusarg (no port, no wrapper) and still drives a wire only a tap reads (a_y: no
    opt_clean after the mutations); the probe is the module's own source with the probe's
    initial block."""
    from dataclasses import replace
    from tb import cores
    monkeypatch.setattr(mutate, "OUT", ROOT / "build" / "mutate-selftest")
    work = ROOT / "build" / "mutate-selftest" / "loc_front"
    work.mkdir(parents=True, exist_ok=True)
    c = cores.core("loc_front")
    t = replace(mutate.TARGETS["loc_front"], params={"WIDTH": 32, "HEIGHT": 24})
    muts = mutate.mutation_list(c, t, 10, 1, work)
    assert len(muts) == 10 and all("-module loc_front -cell u_" in m or "g_erode" in m
                                   for m in muts)
    text = mutate.mutated_netlist(c, muts, work, t).read_text()
    assert "module loc_front #(parameter integer WIDTH = 640" in text
    assert "__mut" not in text and "input [15:0] mutsel" not in text
    assert "reg [15:0] mutsel = 16'd0;" in text and "is built for WIDTH" in text
    assert all(f"mutsel == 16'h{k:04x}" in text for k in range(1, 11))
    assert "grayscale #(" in text and "sobel #(" in text and "module grayscale" not in text
    for w in ("a_valid", "a_y", "b_mag", "c_data"):
        assert f" {w};" in text, w
    assert "assign a_y[3] = " in text           # mutant 1 (a_y, read by the bench's tap only)
    probe = mutate._probe_in_source(c, '        $fwrite(fd, "X=%0d\\n", X_W);',
                                    tmp_path / "p.txt")
    assert probe.count("endmodule") == 1 and probe.index("$fwrite(mutate_probe_fd") < \
        probe.index("endmodule") and "u_sobel" in probe


def test_regmap_port_bits_outside_the_mask_are_constants(tmp_path):
    """A chip mutant of u_regmap's bank output is equivalent only when the bit it forces (or
    XORs with) is outside its word's mask, hence its reset value for ever."""
    mask = "0" * 32 + "0" * 16 + "1" * 16            # word 1: none; word 0: bits 0..15
    dflt = "0" * 31 + "1" + "0" * 32                 # word 1 bit 0 resets to 1
    (tmp_path / "design.il").write_text(
        "module \\chip\n  cell \\regmap \\u_regmap\n    parameter signed \\DATA_W 32\n"
        f"    parameter \\MASKS 64'{mask}\n    parameter \\DEFAULTS 64'{dflt}\n  end\nend\n")
    def eq(mode, bit, ctrl=None):
        m = f"-mode {mode} -module chip -cell u_regmap -port regs_o -portbit {bit}"
        return mutate.regmap_port_noop(tmp_path, m + (f" -ctrlbit {ctrl}" if ctrl else ""))
    assert eq("const0", 20) and not eq("const0", 3) and not eq("const0", 32)
    assert eq("const1", 32) and not eq("const1", 33)
    assert eq("cnot1", 3, 40) and not eq("cnot1", 3, 32) and not eq("cnot1", 40, 3)
    assert eq("cnot0", 3, 32) and not eq("cnot0", 3, 40)
    assert not eq("inv", 20)


def test_constant_bits_of_a_concatenation(tmp_path):
    """constant_noop reads a port bit through an RTLIL concatenation of literals and wire
    slices (least significant part last): a masked write's ``{ 20'0 \\d [11:0] }``."""
    (tmp_path / "design.il").write_text(
        "module \\m\n  wire width 12 \\d\n  wire width 3 $0\\q[2:0]\n"
        "  cell $mux $procmux$1\n    parameter \\WIDTH 32\n"
        "    connect \\B { 2'10 \\d [11:0] 18'000000000000000001 }\n"
        "    connect \\A { 1'1 $0\\q[2:0] \\d }\n  end\nend\n")
    sig = "{ 2'10 \\d [11:0] 18'000000000000000001 }"
    assert [mutate.sig_bit(tmp_path, sig, b) for b in (0, 1, 17, 18, 29, 30, 31, 32)] == \
        ["1", "0", "0", None, None, "0", "1", None]
    other = "{ 1'1 $0\\q[2:0] \\d }"               # widths from the wire declarations
    assert [mutate.sig_bit(tmp_path, other, b) for b in (11, 12, 14, 15)] == \
        [None, None, None, "1"]

    def noop(mode, port, bit):
        return mutate.constant_noop(
            tmp_path, f"-mode {mode} -module m -cell $procmux$1 -port {port} -portbit {bit}")
    assert noop("const1", "B", 0) and noop("const0", "B", 30) and noop("const1", "A", 15)
    assert not noop("const0", "B", 0) and not noop("const0", "B", 20)
    assert not noop("const1", "A", 14)


def test_regmap_bank_wide_cells_map_bits_to_words(tmp_path):
    """With the banks as two vectors (rtl/regmap.v: one clocked block), a cell as wide as the
    bank holds word a at bits [a*DATA_W +: DATA_W]: a mutant touching only bits outside their
    words' masks and reset values is equivalent, any other is not."""
    (tmp_path / "design.il").write_text(
        "module \\regmap\n  cell $mux $procmux$7\n    parameter \\WIDTH 64\n"
        "    connect \\A \\active_q\n  end\n  cell $mux $procmux$8\n"
        "    parameter \\WIDTH 32\n    connect \\A \\live_q [31:0]\n  end\nend\n")
    # word 0: mask 0x0000ffff, reset 0; word 1: mask 0, reset 0x1
    params = {"DATA_W": 32, "N_WORDS": 2, "MASKS": "64'h000000000000ffff",
              "DEFAULTS": "64'h0000000100000000"}

    def eq(mode, bit, ctrl=None, cell="$procmux$7"):
        m = f"-mode {mode} -module regmap -cell {cell} -port A -portbit {bit}"
        return mutate.regmap_masked_noop(tmp_path, m + (f" -ctrlbit {ctrl}" if ctrl else ""),
                                         params)
    assert eq("const0", 20) and "word 0" in eq("const0", 20)
    assert eq("const0", 40) and "word 1" in eq("const0", 40)
    assert not eq("const0", 3) and not eq("const0", 32)    # inside the mask; the reset's 1
    assert eq("cnot1", 20, 40) and "word 1's bit 8" in eq("cnot1", 20, 40)
    assert not eq("cnot1", 20, 3) and not eq("cnot1", 20, 32)
    assert not eq("const1", 20) and not eq("inv", 20)
    assert not eq("const0", 20, cell="$procmux$8")          # one word's width, no g_word


def test_bad_arguments_exit_2():
    for args in (["--core", "nope"], ["-n", "0", "--core", "sbala_lut"]):
        p = subprocess.run([sys.executable, "scripts/mutate.py", *args], cwd=ROOT,
                           capture_output=True, text=True)
        assert p.returncode == 2 and p.stderr.startswith("error: "), (args, p.stderr)


def test_equivalence_proof(monkeypatch):
    """The survivor of sbala_turn2's run (a bit of diff flipped when bit 8 is set, see
    EQUIVALENT) is proved equivalent by the miter; a mutation that changes the output (the
    comparison's result inverted) is not."""
    from tb import cores
    monkeypatch.setattr(mutate, "OUT", ROOT / "build" / "mutate-selftest")
    work = ROOT / "build" / "mutate-selftest" / "sbala_turn2"
    work.mkdir(parents=True, exist_ok=True)
    c, t = cores.core("sbala_turn2"), mutate.TARGETS["sbala_turn2"]
    mutate.mutation_list(c, t, 1, 1, work)            # writes design.json
    eq = next(m for (core, m) in mutate.EQUIVALENT if core == "sbala_turn2")
    assert mutate.prove_equivalent(c, t, eq, work)
    cell = eq.split("-cell ")[1].split()[0]
    assert not mutate.prove_equivalent(
        c, t, f"-mode inv -module sbala_turn2 -cell {cell} -port Y -portbit 0", work)


def test_no_proof_attempted_for_a_sequential_design(monkeypatch):
    """isqrt has flip-flops: no proof is attempted (an induction proof once passed a mutant
    the tests kill), its survivors need a written reason."""
    from tb import cores
    monkeypatch.setattr(mutate, "OUT", ROOT / "build" / "mutate-selftest")
    work = ROOT / "build" / "mutate-selftest" / "isqrt"
    work.mkdir(parents=True, exist_ok=True)
    c, t = cores.core("isqrt"), mutate.TARGETS["isqrt"]
    mutate.mutation_list(c, t, 1, 1, work)
    assert mutate.is_sequential(work, "isqrt")
    eq = next(m for (core, m) in mutate.EQUIVALENT if core == "isqrt")
    assert not mutate.prove_equivalent(c, t, eq, work)


def test_model_mutants_are_planted_where_they_say():
    """Every hand-written model mutant's text is in its model exactly once (a stale entry would
    be an error of the run, not a survivor) and the mutated model still compiles."""
    from tb import model_mutants as mm
    assert len(mm.BY_NAME) == len(mm.MUTANTS) >= 20
    for m in mm.MUTANTS:
        src = m.path.read_text()
        assert src.count(m.old) == 1, m.name
        assert m.old != m.new, m.name
        compile(src.replace(m.old, m.new), str(m.path), "exec")
        assert m.tests and all((ROOT / t).exists() for t in m.tests), m.name


def test_probe_keeps_the_default_expressions():
    """The parameter probe declares a core's parameters as its source does, so X_W follows the
    WIDTH the bench sets (a literal default would report the default elaboration's 11)."""
    hdr = mutate._param_header(ROOT / "rtl" / "noise_filter.v", "noise_filter")
    assert "parameter integer WIDTH = 1280" in hdr
    assert "X_W = (WIDTH > 1) ? $clog2(WIDTH) : 1" in hdr and "//" not in hdr
    assert mutate._chparam_value(5) == "5" and mutate._chparam_value("384'hA0") == "384'hA0"
    assert mutate._chparam_value("malvar") == '"malvar"'


@pytest.mark.slow
def test_hough_row_sums_never_reach_8():
    """The proof behind hough_circle's equivalent mutant 9 (docs/mutation.md): at the
    target's parameters bits 3 and 4 of every slot of u_acc.c_slot are 0 for every state
    and input (Yosys sat, flip-flops as free inputs); bit 1 of a slot is not (the check can
    fail)."""
    hp = {"HEIGHT": 12, "NMS_R": 1, "RADIUS": 3, "VMIN": 8, "VOTE_W": 5, "WIDTH": 32,
          "X_W": 5, "Y_W": 4}
    slots = [5 * j + b for j in range(7) for b in (3, 4)]
    assert mutate.prove_constant("hough_circle", hp, "u_acc.c_slot", slots, 0)
    assert not mutate.prove_constant("hough_circle", hp, "u_acc.c_slot", [26], 0)
