"""The command-line tool: results; one-line refusals of bad input (exit 2); missing tools (3);
RTL failures (1); --help contents; the render -> demosaic pattern record; saturation reports."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from models.demosaic import demosaic

ROOT = Path(__file__).resolve().parents[1]


def ubibot(*args, env=None):
    e = {**os.environ, **(env or {})}
    return subprocess.run([sys.executable, "-m", "ubibot", *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, env=e, timeout=600)


def bayer(tmp_path, h=24, w=32, seed=0, dtype=np.uint16, name="in.npy"):
    raw = np.random.default_rng(seed).integers(0, 4096, (h, w)).astype(dtype)
    p = tmp_path / name
    np.save(p, raw)
    return p, raw


def test_model_engine_npy(tmp_path):
    src, raw = bayer(tmp_path)
    out = tmp_path / "out.npy"
    r = ubibot("demosaic", src, out, "--algo", "malvar", "--pattern", "RGGB", "--engine", "model")
    assert r.returncode == 0, r.stderr
    got = np.load(out)
    assert got.dtype == np.uint16 and got.shape == (24, 32, 3)
    assert np.array_equal(got, demosaic(raw, "RGGB", "malvar"))


def test_rtl_engine_png_input(sim, tmp_path):
    """An 8-bit PNG is mosaiced (<< 4), demosaiced by the RTL and equals the model."""
    rgb = np.random.default_rng(3).integers(0, 256, (16, 20, 3)).astype(np.uint8)
    Image.fromarray(rgb).save(tmp_path / "photo.png")
    out_rtl, out_model = tmp_path / "rtl.npy", tmp_path / "model.npy"
    r = ubibot("demosaic", tmp_path / "photo.png", out_rtl, "--algo", "bilinear", "--pattern",
               "BGGR", "--engine", "rtl", "--sim", sim)
    assert r.returncode == 0, r.stderr + r.stdout
    r = ubibot("demosaic", tmp_path / "photo.png", out_model, "--algo", "bilinear", "--pattern",
               "BGGR", "--engine", "model")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(np.load(out_rtl), np.load(out_model))


def test_png_output(tmp_path):
    src, raw = bayer(tmp_path)
    out = tmp_path / "out.png"
    assert ubibot("demosaic", src, out).returncode == 0
    img = np.asarray(Image.open(out))
    assert img.shape == (24, 32, 3) and img.dtype == np.uint8
    assert np.array_equal(img, (demosaic(raw, "GRBG", "linear") >> 4).astype(np.uint8))


@pytest.mark.parametrize("case,needle", [
    ("odd", "odd size"),
    ("dtype", "uint16"),
    ("range", "0..4095"),
    ("ndim", "2-D"),
    ("corrupt", "not a readable .npy"),
    ("missing", "no such file"),
    ("badext", "unknown input type"),
    ("outext", "output must be"),
])
def test_bad_input_is_refused(tmp_path, case, needle):
    out = tmp_path / "out.npy"
    if case == "odd":
        src, _ = bayer(tmp_path, h=24, w=31)
    elif case == "dtype":
        src, _ = bayer(tmp_path, dtype=np.float32)
    elif case == "range":
        src = tmp_path / "in.npy"
        np.save(src, np.full((8, 8), 5000, np.uint16))
    elif case == "ndim":
        src = tmp_path / "in.npy"
        np.save(src, np.zeros((8, 8, 3), np.uint16))
    elif case == "corrupt":
        src = tmp_path / "in.npy"
        src.write_bytes(b"\x93NUMPY garbage")
    elif case == "missing":
        src = tmp_path / "nope.npy"
    elif case == "badext":
        src = tmp_path / "in.txt"
        src.write_text("1 2 3")
    else:
        src, _ = bayer(tmp_path)
        out = tmp_path / "out.jpg"
    r = ubibot("demosaic", src, out, "--engine", "model")
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert needle in r.stderr
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out")], "temp file left"


def test_missing_simulator_is_reported(tmp_path):
    """With no Icarus on PATH the rtl engine says what to install and writes nothing."""
    src, _ = bayer(tmp_path)
    out = tmp_path / "out.npy"
    r = ubibot("demosaic", src, out, "--engine", "rtl", "--sim", "icarus",
               env={"PATH": str(Path(sys.executable).parent)})
    assert r.returncode == 3, r.stderr
    assert "apt-get install iverilog" in r.stderr
    assert not out.exists()


def test_render_command(tmp_path):
    out = tmp_path / "scene.npy"
    r = ubibot("render", out, "--width", "160", "--height", "128", "--seed", "4")
    assert r.returncode == 0, r.stderr
    raw = np.load(out)
    assert raw.shape == (128, 160) and raw.dtype == np.uint16 and raw.max() <= 4095
    assert out.with_suffix(".json").exists() and out.with_suffix(".png").exists()


# ------------------------------------------------------------------ shared helpers
# An independent statement of the PPIR ratio (docs/algorithms.md section 8; Yu 2011 section 5.2):
# Rv = floor(100 * 1/2 (d/y0 + d/y1) * ((2^n - 1) y0 + y1) / (2^n y0)), exact rationals.
def ppir_rv(d, y0, y1, n=3):
    from fractions import Fraction as F
    r = F(1, 2) * (F(d, y0) + F(d, y1)) * F((2 ** n - 1) * y0 + y1, 2 ** n * y0) * 100
    return min(r.numerator // r.denominator, 65535)


PPIR_OK = {"x0": 40, "y0": 38, "x1": 36, "y1": 33, "d": 120, "s": 4}
SBALA_OK = {"x0": 4000, "y0": 4000, "m": 2000, "nx": 1, "ny": 0, "side": 0, "nr": 400,
            "x2": 4400, "y2": 2000, "h_m": 2000, "h_nx": 0, "h_ny": 0, "extended": 1, "r0": 200}


def run_json(tmp_path, cmd, obj, *extra, env=None):
    f = tmp_path / "in.json"
    f.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return ubibot(cmd, "--json", f, *extra, env=env)


def inproc_json(tmp_path, cmd, obj, *extra):
    """The same as run_json in this process (no interpreter start-up; for the many
    model-engine cases): a CompletedProcess-like result."""
    import contextlib
    import io
    import types

    from ubibot.cli import main
    f = tmp_path / "in.json"
    f.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([cmd, "--json", str(f), *map(str, extra)])
        except SystemExit as e:   # argparse
            rc = e.code
    return types.SimpleNamespace(returncode=rc, stdout=out.getvalue(), stderr=err.getvalue())


def path_without(tmp_path, *missing, fakes=None):
    """A PATH of one folder holding symlinks to every program on today's PATH except
    ``missing``, plus ``fakes`` ({name: shell script}); for the missing-tool tests."""
    d = tmp_path / "bin"
    d.mkdir()
    for folder in os.environ.get("PATH", "").split(os.pathsep):
        p = Path(folder)
        if not p.is_dir():
            continue
        for exe in p.iterdir():
            if exe.name in missing or (d / exe.name).exists() or (d / exe.name).is_symlink():
                continue
            if exe.is_file() and os.access(exe, os.X_OK):
                (d / exe.name).symlink_to(exe)
    for name, text in (fakes or {}).items():
        (d / name).write_text(text)
        (d / name).chmod(0o755)
    for m in missing:
        assert m in (fakes or {}) or shutil.which(m, path=str(d)) is None
    return str(d)


# ------------------------------------------------------------------ --help
@pytest.mark.parametrize("cmd,needles", [
    ("ppir", ["Rv", "Rh", "Rs", "Rc", "label units x100", "saturated", "65535", "x0", "y0",
              "beta", "default 3", "example", "exit codes"]),
    ("sbala", ["f_inf", "m_perp", "m_bd", "first_turn", "second_turn", "label units x100",
               "-131072..131071", "default 200", "example", "exit codes"]),
    ("demosaic", ["uint16", "12-bit", "GRBG", "malvar", "recorded", "example", "exit codes",
                  "(default: linear)", "(default: verilator)"]),
    ("render", ["width_px", "length_px", "centre_uv", "pattern", "example", "(default: 1280)"]),
    ("still", ["bayer_grbg.npy", "demo.json", "(default: verilator)", "exit codes"]),
    ("demo", ["index.html", "metrics.json", "monitor.gif", "commands.csv", "(default: rtl)",
              "(default: verilator)", "exit codes"]),
    ("motion", ["uint16", "12-bit", "(height, width, 3)", "motion.gif", "motion.json",
                "moving_slots", "frame_000.png", "white", "(default: 4)", "example",
                "exit codes"]),
])
def test_help_documents_formats_and_units(cmd, needles):
    r = ubibot(cmd, "--help")
    assert r.returncode == 0, r.stderr
    missing = [n for n in needles if n not in r.stdout]
    assert not missing, f"'ubibot {cmd} --help' does not mention {missing}"
    assert "SPEC" not in r.stdout and "shared/" not in r.stdout


@pytest.mark.parametrize("cmd", ["ppir", "sbala"])
def test_help_example_is_what_the_command_prints(tmp_path, cmd):
    """The example in --help is runnable and prints what the help says it prints."""
    from ubibot import cmd_ppir, cmd_sbala
    mod = cmd_ppir if cmd == "ppir" else cmd_sbala
    r = inproc_json(tmp_path, cmd, mod.EXAMPLE_IN)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == json.loads(mod.EXAMPLE_OUT)


def test_ppir_example_against_the_formula(tmp_path):
    r = inproc_json(tmp_path, "ppir", PPIR_OK)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["Rv"] == ppir_rv(120, 38, 33) == 334


@pytest.mark.parametrize("cmd", ["demosaic", "ppir", "sbala", "demo", "motion"])
def test_sim_has_one_default_and_rejects_unknown_names(tmp_path, cmd):
    from ubibot.cli import build_parser
    sub = next(a for a in build_parser()._actions if a.dest == "command").choices[cmd]
    act = next(a for a in sub._actions if a.dest == "sim")
    assert act.default == "verilator" and tuple(act.choices) == ("icarus", "verilator")
    args = {"demosaic": ["in.npy", "out.npy"], "ppir": ["--json", "m.json"],
            "sbala": ["--json", "g.json"], "demo": [],
            "motion": ["a.npy", "b.npy", "--out", "o"]}[cmd]
    r = ubibot(cmd, *args, "--sim", "modelsim")
    assert r.returncode == 2 and "invalid choice: 'modelsim'" in r.stderr


# ------------------------------------------------------------------ input validation
def _with(base, **kw):
    d = dict(base)
    for k, v in kw.items():
        if v is _DROP:
            d.pop(k)
        else:
            d[k] = v
    return d


_DROP = object()
BAD = [  # (case id, command, input, the words the one-line message must hold)
    ("null", "sbala", _with(SBALA_OK, m=None), ["'m'", "null"]),
    ("null", "ppir", _with(PPIR_OK, d=None), ["'d'", "null"]),
    ("bare-number", "sbala", "7", ["a number"]),
    ("bare-number", "ppir", "3.5", ["a number"]),
    ("string", "sbala", _with(SBALA_OK, x2="4400"), ["'x2'", "string"]),
    ("string", "ppir", _with(PPIR_OK, s="4"), ["'s'", "string"]),
    ("bool-as-int", "sbala", _with(SBALA_OK, nr=True), ["'nr'", "boolean"]),
    ("flag-7", "sbala", _with(SBALA_OK, nx=7), ["'nx'", "0 or 1"]),
    ("flag-7", "ppir", _with(PPIR_OK, triangle=7), ["'triangle'", "0 or 1"]),
    ("unknown-key", "sbala", _with(SBALA_OK, colour="blue"), ["'colour'", "unknown"]),
    ("unknown-key", "ppir", _with(PPIR_OK, colour="blue"), ["'colour'", "unknown"]),
    ("non-integer", "sbala", _with(SBALA_OK, x0=4000.7), ["'x0'", "4000.7", "not an integer"]),
    ("non-integer", "ppir", _with(PPIR_OK, x1=36.5), ["'x1'", "36.5", "not an integer"]),
    ("beta-not-x100", "ppir", _with(PPIR_OK, beta=0.955), ["'beta'", "0.955"]),
    ("out-of-range", "sbala", _with(SBALA_OK, x0=999999999), ["'x0'", "-131072..131071"]),
    ("out-of-range", "sbala", _with(SBALA_OK, y2=-131073), ["'y2'", "-131072..131071"]),
    ("out-of-range", "sbala", _with(SBALA_OK, m=4096), ["'m'", "0..4095"]),
    ("out-of-range", "sbala", _with(SBALA_OK, r0=16384), ["'r0'", "0..16383"]),
    ("out-of-range", "ppir", _with(PPIR_OK, y0=4096), ["'y0'", "0..4095"]),
    ("out-of-range", "ppir", _with(PPIR_OK, n=8), ["'n'", "0..7"]),
    ("out-of-range", "ppir", _with(PPIR_OK, d=-1), ["'d'", "0..4095"]),
    ("missing", "sbala", _with(SBALA_OK, h_m=_DROP), ["'h_m'", "missing"]),
    ("missing", "ppir", _with(PPIR_OK, x0=_DROP), ["'x0'", "missing"]),
    ("twice", "ppir", _with(PPIR_OK, follower_width=40), ["'x0'", "twice"]),
    ("both-betas", "ppir", _with(PPIR_OK, beta=0.95, beta_x100=95), ["beta", "not both"]),
    ("duplicate-key", "sbala", '{"x0": 1, "x0": 2}', ["'x0'", "twice"]),
    ("not-json", "sbala", "{x0: 1", ["not valid JSON"]),
    ("empty-list", "ppir", "[]", ["empty"]),
    ("list-item", "ppir", json.dumps([PPIR_OK, 5]), ["[1]", "a number"]),
    ("list-item-field", "sbala", json.dumps([SBALA_OK, _with(SBALA_OK, nr=-1)]), ["[1]", "'nr'"]),
]


@pytest.mark.parametrize("case,cmd,obj,words", BAD,
                         ids=[f"{i}-{b[1]}-{b[0]}" for i, b in enumerate(BAD)])
def test_bad_json_input_is_refused_in_one_line(tmp_path, case, cmd, obj, words):
    r = inproc_json(tmp_path, cmd, obj)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"ubibot {cmd}: "), r.stderr
    assert all(w in lines[0] for w in words), (words, lines[0])


def test_missing_json_file(tmp_path):
    r = ubibot("sbala", "--json", tmp_path / "nope.json")
    assert r.returncode == 2 and "no such file" in r.stderr


def test_integral_floats_and_booleans_are_taken_as_integers(tmp_path):
    a = inproc_json(tmp_path, "sbala", _with(SBALA_OK, x0=4000.0, nx=True, extended=True))
    b = inproc_json(tmp_path, "sbala", SBALA_OK)
    assert a.returncode == b.returncode == 0, a.stderr + b.stderr
    assert json.loads(a.stdout) == json.loads(b.stdout)


def test_range_ends_are_accepted(tmp_path):
    """The ends of every range (what the RTL ports hold) are valid input."""
    g = _with(SBALA_OK, x0=-131072, y0=131071, m=4095, nr=16383, x2=131071, y2=-131072,
              h_m=0, r0=16383)
    r = inproc_json(tmp_path, "sbala", g)
    assert r.returncode == 0, r.stderr
    r = inproc_json(tmp_path, "ppir", {"x0": 4095, "y0": 4095, "x1": 0, "y1": 4095, "d": 4095,
                                    "s": 0, "n": 7, "beta_x100": 255, "triangle": 1})
    assert r.returncode == 0, r.stderr


def test_lists_in_lists_out_objects_in_objects_out(tmp_path):
    one = json.loads(inproc_json(tmp_path, "ppir", PPIR_OK).stdout)
    two = json.loads(inproc_json(tmp_path, "ppir", [PPIR_OK, _with(PPIR_OK, d=0)]).stdout)
    assert isinstance(one, dict) and isinstance(two, list) and len(two) == 2
    assert two[0] == one and two[1]["Rv"] == 0
    lone = json.loads(inproc_json(tmp_path, "sbala", [SBALA_OK]).stdout)
    assert isinstance(lone, list) and len(lone) == 1 and lone[0]["A"] == [4400, 4020]


# ------------------------------------------------------------------ saturation
def test_ppir_saturation_is_reported(tmp_path):
    """y0 = 0 divides by zero: Rv and (through it) Rs, Rc read 65535, said in the output and on
    stderr; an unsaturated set has no 'saturated' field."""
    r = inproc_json(tmp_path, "ppir", [_with(PPIR_OK, y0=0), PPIR_OK])
    assert r.returncode == 0, r.stderr
    sat, ok = json.loads(r.stdout)
    assert sat["Rv"] == sat["Rs"] == sat["Rc"] == 65535
    assert sat["saturated"] == ["Rv", "Rs", "Rc"]
    assert "saturated" not in ok
    assert "saturated" in r.stderr and "y0 = 0" in r.stderr and "set 0" in r.stderr
    # a large distance saturates without a zero size: d = 4095 px over labels of 1 px
    r = inproc_json(tmp_path, "ppir", {"x0": 1, "y0": 1, "x1": 1, "y1": 1, "d": 4095, "s": 0})
    assert ppir_rv(4095, 1, 1) == 65535
    assert json.loads(r.stdout)["saturated"] == ["Rv", "Rs", "Rc"]


def test_sbala_saturation_is_reported(tmp_path):
    """A at x = 131071 + 400 cannot be held in 18 bits: it saturates, and the output says so."""
    r = inproc_json(tmp_path, "sbala", _with(SBALA_OK, x0=131071, nx=0))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["A"][0] == 131071 and "A" in out["saturated"]
    assert "saturated" in r.stderr
    assert "saturated" not in json.loads(inproc_json(tmp_path, "sbala", SBALA_OK).stdout)


# ------------------------------------------------------------------ render -> demosaic
def test_demosaic_reads_the_pattern_render_recorded(tmp_path):
    scene = tmp_path / "scene.npy"
    r = ubibot("render", scene, "--width", "32", "--height", "24", "--pattern", "BGGR")
    assert r.returncode == 0, r.stderr
    assert json.loads(scene.with_suffix(".json").read_text())["pattern"] == "BGGR"
    raw = np.load(scene)
    out = tmp_path / "rgb.npy"
    r = ubibot("demosaic", scene, out)                       # no --pattern: the record's
    assert r.returncode == 0, r.stderr
    assert np.array_equal(np.load(out), demosaic(raw, "BGGR", "linear"))
    assert not np.array_equal(np.load(out), demosaic(raw, "GRBG", "linear"))
    out.unlink()
    r = ubibot("demosaic", scene, out, "--pattern", "GRBG")  # disagrees with the record
    assert r.returncode == 2 and "GRBG" in r.stderr and "BGGR" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not out.exists()
    r = ubibot("demosaic", scene, out, "--pattern", "BGGR")  # agrees
    assert r.returncode == 0, r.stderr


def test_demosaic_refuses_a_record_of_another_frame(tmp_path):
    src, _ = bayer(tmp_path, name="f.npy")                   # 32x24
    (tmp_path / "f.json").write_text(json.dumps({"width": 64, "height": 48, "pattern": "RGGB"}))
    r = ubibot("demosaic", src, tmp_path / "o.npy")
    assert r.returncode == 2 and "64x48" in r.stderr and not (tmp_path / "o.npy").exists()


def test_render_refuses_bad_sizes(tmp_path):
    for args in (["--width", "31"], ["--height", "2"], ["--width", "4000.7"],
                 ["--seed", "-1"], ["--width", "99999"]):
        r = ubibot("render", tmp_path / "s.npy", *args)
        assert r.returncode == 2, (args, r.stderr)
        assert not (tmp_path / "s.npy").exists()


# ------------------------------------------------------------------ exit codes: tools, RTL
@pytest.mark.parametrize("cmd", ["ppir", "sbala", "demosaic", "demo", "motion"])
def test_missing_icarus_is_exit_3(tmp_path, cmd):
    env = {"PATH": path_without(tmp_path, "iverilog")}
    if cmd in ("ppir", "sbala"):
        r = run_json(tmp_path, cmd, PPIR_OK if cmd == "ppir" else SBALA_OK,
                     "--engine", "rtl", "--sim", "icarus", env=env)
    elif cmd == "demosaic":
        src, _ = bayer(tmp_path)
        r = ubibot(cmd, src, tmp_path / "o.npy", "--engine", "rtl", "--sim", "icarus", env=env)
    elif cmd == "motion":
        paths, _ = rgb_frames(tmp_path)
        r = ubibot(cmd, *paths, "--out", tmp_path / "demo", "--engine", "rtl", "--sim",
                   "icarus", env=env)
    else:
        r = ubibot(cmd, "--out", tmp_path / "demo", "--sim", "icarus", env=env)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "iverilog" in r.stderr and r.stdout == ""
    assert not (tmp_path / "o.npy").exists() and not (tmp_path / "demo").exists()


def test_icarus_without_a_c_compiler_is_exit_3_naming_it(tmp_path):
    """Icarus runs need the project's VPI record module, which iverilog-vpi builds with a C
    compiler: with none on PATH (and the module not built yet: an empty build folder) the
    rtl engine says so before any simulation, exit 3."""
    env = {"PATH": path_without(tmp_path, "cc", "gcc", "x86_64-linux-gnu-gcc"),
           "CC": "", "UBIBOT_BUILD": str(tmp_path / "build")}
    r = run_json(tmp_path, "sbala", SBALA_OK, "--engine", "rtl", "--sim", "icarus", env=env)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "no C compiler" in r.stderr and "apt-get install gcc" in r.stderr, r.stderr
    assert r.stdout == ""


@pytest.mark.parametrize("tool", ["g++", "make", "perl"])
def test_verilator_without_its_tools_is_exit_3_naming_the_tool(tmp_path, tool):
    env = {"PATH": path_without(tmp_path, tool)}
    r = run_json(tmp_path, "sbala", SBALA_OK, "--engine", "rtl", "--sim", "verilator", env=env)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert f"needs {tool}" in r.stderr and f"apt-get install {tool}" in r.stderr


FAKE_IVERILOG = """#!/bin/sh
case "$*" in *-V*) echo "Icarus Verilog version 12.0 (stable)"; exit 0;; esac
echo "fake iverilog: this build fails on purpose" >&2
exit 1
"""


def test_rtl_failure_is_exit_1(tmp_path):
    """An Icarus whose compiler fails (a stand-in script) is an RTL failure, exit 1."""
    env = {"PATH": path_without(tmp_path, "iverilog", fakes={"iverilog": FAKE_IVERILOG}),
           "UBIBOT_BUILD": str(tmp_path / "build")}
    r = run_json(tmp_path, "ppir", PPIR_OK, "--engine", "rtl", "--sim", "icarus", env=env)
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert r.stderr.startswith("ubibot ppir: the RTL run failed") and r.stdout == ""


# ------------------------------------------------------------------ both engines agree
def test_ppir_rtl_equals_model_on_a_list(sim, tmp_path):
    """Range ends and a saturating set: the RTL engine prints what the model engine prints."""
    sets = [PPIR_OK, _with(PPIR_OK, y0=0),
            {"x0": 4095, "y0": 4095, "x1": 1, "y1": 4095, "d": 4095, "s": 4095, "n": 7,
             "triangle": True, "beta_x100": 255},
            {"x0": 1, "y0": 1, "x1": 1, "y1": 1, "d": 4095, "s": 4095, "n": 0}]
    m = run_json(tmp_path, "ppir", sets)
    r = run_json(tmp_path, "ppir", sets, "--engine", "rtl", "--sim", sim)
    assert m.returncode == 0 and r.returncode == 0, m.stderr + r.stderr
    assert json.loads(r.stdout) == json.loads(m.stdout)
    assert json.loads(r.stdout)[1]["saturated"] == ["Rv", "Rs", "Rc"]


def test_sbala_rtl_equals_model_at_the_range_ends(sim, tmp_path):
    geoms = [SBALA_OK,
             _with(SBALA_OK, x0=131071, y0=-131072, nr=16383, x2=-131072, y2=131071, m=4095,
                   h_m=0, r0=16383),
             _with(SBALA_OK, x0=-131072, y0=131071, m=0, nx=0, ny=1, side=1, extended=0,
                   x2=131071, y2=-131072, h_m=4095, h_nx=1)]
    m = run_json(tmp_path, "sbala", geoms)
    r = run_json(tmp_path, "sbala", geoms, "--engine", "rtl", "--sim", sim)
    assert m.returncode == 0 and r.returncode == 0, m.stderr + r.stderr
    assert json.loads(r.stdout) == json.loads(m.stdout)


# ------------------------------------------------------------------ motion (OPC)
def rgb_frames(tmp_path, n=3, h=8, w=64, seed=0):
    """n small 12-bit RGB .npy frames: a dim background and a bright block jumping a slot to
    the right every frame (marks from the second frame on)."""
    rng = np.random.default_rng(seed)
    rgb = rng.integers(100, 1500, (n, h, w, 3)).astype(np.uint16)
    paths = []
    for i in range(n):
        rgb[i, 1:7, 32 * (i % 2):32 * (i % 2) + 32] = 3500
        paths.append(tmp_path / f"f{i}.npy")
        np.save(paths[-1], rgb[i])
    return paths, rgb


def inproc(*args):
    """``ubibot ARGS`` in this process (no interpreter start-up): a CompletedProcess-like
    result."""
    import contextlib
    import io
    import types

    from ubibot.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([str(a) for a in args])
        except SystemExit as e:   # argparse
            rc = e.code
    return types.SimpleNamespace(returncode=rc, stdout=out.getvalue(), stderr=err.getvalue())


def check_motion_outputs(out, rgb, k=4):
    from models.opc import Opc, pack_rgb
    marks = Opc(k=k).marks(pack_rgb(rgb.astype(np.int64)))
    data = json.loads((out / "motion.json").read_text())
    assert [f["count"] for f in data["frames"]] == Opc(k=k).counts(
        pack_rgb(rgb.astype(np.int64))).tolist()
    for i, f in enumerate(data["frames"]):
        want = sorted(map(list, zip(*np.nonzero(marks[i][:, ::32]))))
        assert f["moving_slots"] == [[int(a), int(b)] for a, b in want]
        img = np.asarray(Image.open(out / f"frame_{i:03d}.png"))
        ref = (rgb[i] >> 4).astype(np.uint8)
        ref[marks[i].astype(bool)] = 255
        assert np.array_equal(img, ref)
    gif = Image.open(out / "motion.gif")
    assert gif.n_frames == len(rgb)
    return data


def test_motion_model_engine(tmp_path):
    paths, rgb = rgb_frames(tmp_path)
    r = inproc("motion", *paths, "--out", tmp_path / "m")
    assert r.returncode == 0, r.stderr
    data = check_motion_outputs(tmp_path / "m", rgb)
    assert data["frames"][0]["count"] == 0 and data["frames"][1]["count"] > 0
    assert data["engine"] == "model" and "moving slots per frame 0, " in r.stdout


def test_motion_rtl_engine_equals_model(sim, tmp_path):
    """Small frames through rtl/opc.v -> rtl/overlay.v (K 2 through the register map; the
    pictures are the RTL overlay's): the same files as the model engine writes."""
    paths, rgb = rgb_frames(tmp_path, seed=1)
    r = ubibot("motion", *paths, "--out", tmp_path / "m", "--k", "2", "--engine", "rtl",
               "--sim", sim)
    assert r.returncode == 0, r.stderr
    data = check_motion_outputs(tmp_path / "m", rgb, k=2)
    assert data["engine"] == "rtl" and sum(f["count"] for f in data["frames"]) > 0


@pytest.mark.parametrize("case, needle", [
    ("one frame", "at least two frames"),
    ("sizes differ", "differs from the first frame's 64x8"),
    ("width", "not a multiple of --slot-w 32"),
    ("dtype", "expected dtype uint16"),
    ("shape", "(height, width, 3)"),
    ("over 4095", "over 4095"),
    ("missing", "no such file"),
    ("out is a file", "must be a folder"),
    ("k", "out of range 0..31"),
])
def test_motion_bad_input_is_refused(tmp_path, case, needle):
    paths, rgb = rgb_frames(tmp_path)
    out = tmp_path / "m"
    args = [*paths, "--out", out]
    if case == "one frame":
        args = [paths[0], "--out", out]
    elif case == "sizes differ":
        np.save(paths[1], rgb[1][:, :32])
    elif case == "width":
        np.save(paths[1], rgb[1][:, :48])
        np.save(paths[0], rgb[0][:, :48])
        np.save(paths[2], rgb[2][:, :48])
    elif case == "dtype":
        np.save(paths[1], rgb[1].astype(np.int32))
    elif case == "shape":
        np.save(paths[1], rgb[1][..., 0])
    elif case == "over 4095":
        bad = rgb[1].copy()
        bad[0, 0, 0] = 4096
        np.save(paths[1], bad)
    elif case == "missing":
        args = [tmp_path / "nope.npy", *args]
    elif case == "out is a file":
        out.write_text("x")
    elif case == "k":
        args += ["--k", "32"]
    r = inproc("motion", *args)
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("ubibot motion")]
    assert len(lines) == 1 and needle in lines[0], r.stderr      # (argparse adds its usage)
    assert not (out / "motion.json").exists()


def test_motion_image_inputs(tmp_path):
    """8-bit images are taken as 12-bit RGB << 4."""
    _, rgb = rgb_frames(tmp_path)
    paths = []
    for i, f in enumerate(rgb):
        paths.append(tmp_path / f"f{i}.png")
        Image.fromarray((f >> 4).astype(np.uint8)).save(paths[-1])
    r = inproc("motion", *paths, "--out", tmp_path / "m")
    assert r.returncode == 0, r.stderr
    data = check_motion_outputs(tmp_path / "m", (rgb >> 4) << 4)
    assert data["frames"][1]["count"] > 0
