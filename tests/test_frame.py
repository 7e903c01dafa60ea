"""`ubibot frame`: one frame through the chip (camera -> ... -> tracker -> 2 x PPIR and the
overlay branch). The model engine in-process against the renderer's truth (tolerances stated)
and an independent drawing of the overlay; the RTL engine (the chip's RTL on tb/chip, both
simulators, 64x48 on the chip tests' build) writing the same overlay.png and result.json as
the model engine, byte for byte; bad input (exit 2, one line naming the field, nothing
written), --help."""
from __future__ import annotations

import contextlib
import io
import json

import cv2
import numpy as np
import pytest
from PIL import Image

from models import tracker as tm
from tests.test_cli import FAKE_IVERILOG, path_without, ubibot
from tests.test_tracker import dock_centres, scene

W, H = 128, 96
YELLOW, WHITE = (255, 255, 0), (255, 255, 255)


def frame(argv):
    """``ubibot frame ARGV`` in this process: (exit code, stdout, stderr)."""
    from ubibot.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(["frame", *map(str, argv)])
        except SystemExit as e:   # argparse
            rc = e.code
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def docked(tmp_path_factory):
    """A 128x96 rendered frame of three robots in the tracker's default docking rectangles,
    saved as 'ubibot render' does (FRAME.npy + FRAME.json), and the Render."""
    d = tmp_path_factory.mktemp("docked")
    r = scene(W, H, dock_centres(W, H), seed=10)
    np.save(d / "scene.npy", r.bayer("GRBG"))
    (d / "scene.json").write_text(json.dumps({"width": W, "height": H, "pattern": "GRBG"}))
    return d / "scene.npy", r


def test_model_engine_against_truth(docked, tmp_path):
    """All three lock; every box equals the bounding box of the renderer's true disc mask
    (cv2.connectedComponentsWithStats) within 1 px, its centre within 1.5 px and its sizes
    within 2 px (robot 2 has a stray blue mark 5 px left of its disc in this frame: the chip's
    noise filter drops it, its mark support rule A keeps a blue mark only beside another,
    docs/chip.md); both followers get a PPIR result."""
    src, r = docked
    rc, out, err = frame([src, "--out", tmp_path / "o"])
    assert rc == 0, err
    doc = json.loads((tmp_path / "o" / "result.json").read_text())
    assert doc["frame_ok"]
    run = json.loads((tmp_path / "o" / "run.json").read_text())
    assert run["engine"] == "model" and run["simulator"] is None
    for i, (rb, t) in enumerate(zip(doc["robots"], r.truth)):
        assert rb["locked"] and not rb["lost"], rb
        n, _, st, _ = cv2.connectedComponentsWithStats(t.disc_mask.astype(np.uint8), 8)
        mx0, my0 = st[1:, 0].min(), st[1:, 1].min()
        mx1, my1 = (st[1:, 0] + st[1:, 2]).max() - 1, (st[1:, 1] + st[1:, 3]).max() - 1
        x0, y0, x1, y1 = rb["box"]
        assert x0 <= mx0 + 1 and x1 >= mx1 - 1 and y0 <= my0 + 1 and y1 >= my1 - 1, (rb, st)
        assert np.abs(np.array(rb["box"]) - [mx0, my0, mx1, my1]).max() <= 1, (i, rb, st)
        assert np.allclose(rb["centre"], t.box_centre_uv, atol=1.5), (i, rb, t.box_centre_uv)
        assert abs(rb["width"] - t.width_px) <= 2 and abs(rb["length"] - t.length_px) <= 2, \
            (i, rb, t.width_px, t.length_px)
        assert rb["count"] > tm.BASE["lock_thr"]
    for fo in doc["followers"]:
        assert None not in (fo["Rv"], fo["Rh"], fo["Rs"], fo["Rc"]), fo
        assert fo["Rs"] >= max(fo["Rv"], fo["Rh"]) and fo["Rc"] >= fo["Rs"]
    assert doc["units"]["Rv"] == "label units x 100"
    assert "robot 0 (leader): locked" in out


def test_overlay_png_is_the_frame_with_marks_and_docks(docked, tmp_path):
    """overlay.png (the chip's picture of a frame from reset) against an independent drawing:
    the docking rectangles (cv2.rectangle, the defaults) yellow, no window (no robot was
    locked before the frame: nothing white), and every pixel off the outlines either green,
    blue or the demosaicked colour (>> 4)."""
    from models.demosaic import demosaic
    src, r = docked
    rc, _, err = frame([src, "--out", tmp_path / "o"])
    assert rc == 0, err
    img = np.asarray(Image.open(tmp_path / "o" / "overlay.png").convert("RGB"))
    doc = json.loads((tmp_path / "o" / "result.json").read_text())
    docks = np.zeros((H, W), np.uint8)
    for x0, x1, y0, y1 in tm.default_docks(W, H):
        cv2.rectangle(docks, (x0, y0), (x1, y1), 1, 1)
    assert (img[docks == 1] == YELLOW).all()
    assert not (img == WHITE).all(-1).any()
    rest = docks == 0
    rgb8 = (demosaic(np.load(src), "GRBG", "linear") >> 4).astype(np.uint8)
    green = (img == (0, 255, 0)).all(-1)
    blue = (img == (0, 0, 255)).all(-1)
    plain = (img == rgb8).all(-1)
    assert (green | blue | plain)[rest].all()
    assert blue[rest].sum() == sum(rb["count"] for rb in doc["robots"])  # all inside the docks


# the RTL engine's scene: 64x48, the chip tests' (tests/test_chip.py: a longer lens, labels of
# about 16 blue marks), the robots in the default docking rectangles; settings through the
# register map that change both files (a lower lock threshold, the green layer off, robot 1's
# docking rectangle moved, a blue tolerance)
RTL_W, RTL_H = 64, 48
RTL_CONFIG = {"trk_lock_min": 6, "ov_enable": 0x1FE, "dock1_p0": [20, 30],
              "dock1_p1": [43, 47], "cd_blue_tol1": 300}


@pytest.fixture(scope="module")
def small_docked(tmp_path_factory):
    from tests.test_chip import bayer, docks_px
    d = tmp_path_factory.mktemp("small")
    np.save(d / "scene.npy", bayer(RTL_W, RTL_H, docks_px(RTL_W, RTL_H), seed=5))
    (d / "scene.json").write_text(json.dumps({"width": RTL_W, "height": RTL_H,
                                              "pattern": "GRBG"}))
    (d / "config.json").write_text(json.dumps(RTL_CONFIG))
    return d / "scene.npy", d / "config.json"


def test_frame_runs_on_the_chip_tests_build():
    """The RTL engine's 64x48 chip is the build tests/test_chip.py makes (one build, not
    two): the same top parameters and build name."""
    from tb.chip.bench import params
    from tests.test_chip import TIMING
    from ubibot.cmd_frame import frame_timing
    assert params(RTL_W, RTL_H, frame_timing(RTL_W)) == params(RTL_W, RTL_H, TIMING)


def test_rtl_engine_equals_model_engine(sim, small_docked, tmp_path):
    """--engine rtl (the chip's RTL on tb/chip, the --config settings written through its
    register port; every stage, the overlay's picture and every record scored by the bench)
    writes overlay.png and result.json byte for byte as --engine model; the settings reached
    the chip (the files differ from the defaults' and show them), all three robots lock and
    both followers get a PPIR result."""
    src, cfg = small_docked
    r = ubibot("frame", src, "--out", tmp_path / "rtl", "--engine", "rtl", "--sim", sim,
               "--config", cfg)
    assert r.returncode == 0, r.stderr + r.stdout
    rc, _, err = frame([src, "--out", tmp_path / "model", "--config", cfg])
    assert rc == 0, err
    for name in ("result.json", "overlay.png"):
        assert (tmp_path / "rtl" / name).read_bytes() == (tmp_path / "model" / name).read_bytes()
    run = json.loads((tmp_path / "rtl" / "run.json").read_text())
    assert run["engine"] == "rtl" and run["simulator"] == sim and run["rtl"]["equal_to_model"]
    doc = json.loads((tmp_path / "rtl" / "result.json").read_text())
    assert [rb["locked"] for rb in doc["robots"]] == [True] * 3
    assert doc["robots"][1]["region"] == [20, 30, 43, 47]
    assert all(fo["Rc"] is not None for fo in doc["followers"])
    assert doc["registers"]["trk_lock_min"] == 6 and doc["settings"]["ov_enable"] == 0x1FE
    rc, _, err = frame([src, "--out", tmp_path / "default"])
    assert rc == 0, err
    assert json.loads((tmp_path / "default" / "result.json").read_text())["robots"] != \
        doc["robots"]
    img = np.asarray(Image.open(tmp_path / "rtl" / "overlay.png").convert("RGB"))
    dflt = np.asarray(Image.open(tmp_path / "default" / "overlay.png").convert("RGB"))
    assert not (img == (0, 255, 0)).all(-1).any() and (dflt == (0, 255, 0)).all(-1).any()


def test_rtl_engine_bad_config_is_exit_2_before_any_run(small_docked, tmp_path):
    """With --engine rtl a bad setting is refused before the simulator starts: exit 2, one
    line, nothing written."""
    src, _ = small_docked
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps({"dock1_p1": [64, 47]}))
    rc, out, err = frame([src, "--out", tmp_path / "o", "--engine", "rtl", "--config", cfg])
    assert rc == 2 and "'dock1_p1' = [x 64, y 47] lies outside the 64x48" in err, err
    assert err.count("\n") == 1 and out == "" and not (tmp_path / "o").exists()


def test_config_changes_the_chain(docked, tmp_path):
    """--config by register name: a lock threshold above every count locks nobody (no PPIR
    result); docking rectangles given as [x, y] corners are the ones searched."""
    src, _ = docked
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps({"trk_lock_min": 4000}))
    rc, _, err = frame([src, "--out", tmp_path / "a", "--config", cfg])
    assert rc == 0, err
    doc = json.loads((tmp_path / "a" / "result.json").read_text())
    assert not any(rb["locked"] for rb in doc["robots"])
    assert all(fo["Rv"] is None for fo in doc["followers"])
    cfg.write_text(json.dumps({"dock1_p0": [10, 5], "dock1_p1": [20, 30], "cd_mode": 0}))
    rc, _, err = frame([src, "--out", tmp_path / "b", "--config", cfg])
    assert rc == 0, err
    doc = json.loads((tmp_path / "b" / "result.json").read_text())
    assert doc["robots"][1]["region"] == [10, 5, 20, 30]
    assert doc["settings"]["colour_disc"]["mode"] == "single"


@pytest.mark.parametrize("obj,needle", [
    ({"no_such_reg": 1}, "unknown register 'no_such_reg'"),
    ({"trk_win_half": 3}, "unknown register 'trk_win_half'"),
    ({"ppir_n": 2}, "'ppir_n' drives ppir"),
    ({"opc_k": 3}, "'opc_k' drives opc"),
    ({"cd_mode": 2}, "field 'cd_mode' = 2 is out of range 0..1"),
    ({"cd_green_tol0": 1.5}, "field 'cd_green_tol0' = 1.5 is not an integer"),
    ({"dock0_p1": [200, 10]}, "field 'dock0_p1' = [x 200, y 10] lies outside the 128x96"),
    ({"dock0_p0": [50, 90], "dock0_p1": [60, 80]}, "'dock0_p0' = [x 50, y 90] is not the top"),
    ({"dock2_p0": [1, 2, 3]}, "field 'dock2_p0' = [1, 2, 3]"),
    ({"trk_lock_min": 70000}, "field 'trk_lock_min' = 70000 is out of range 0..65535"),
    ([1, 2], "expected a JSON object"),
])
def test_bad_config_is_refused_in_one_line(docked, tmp_path, obj, needle):
    src, _ = docked
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps(obj))
    rc, out, err = frame([src, "--out", tmp_path / "o", "--config", cfg])
    assert rc == 2 and needle in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()


def test_bad_input_is_refused(tmp_path):
    np.save(tmp_path / "f.npy", np.zeros((6, 6), np.float32))
    np.save(tmp_path / "small.npy", np.zeros((6, 6), np.uint16))
    for src, needle in ((tmp_path / "missing.npy", "no such file"),
                        (tmp_path / "f.npy", "expected dtype uint16"),
                        (tmp_path / "small.npy", "the frame is 6x6")):
        rc, _, err = frame([src, "--out", tmp_path / "o"])
        assert rc == 2 and needle in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()


def test_photograph_and_raw_bayer_inputs(docked, tmp_path):
    """A PNG photograph is mosaiced with --pattern (8-bit << 4, as 'ubibot demosaic' does) and
    gives the same result as that mosaic saved as a raw .npy without a render record; the raw
    frame's pattern comes from --pattern (recorded in result.json)."""
    from models.render import mosaic_image
    _, r = docked
    rgb8 = (np.asarray(r.rgb12) >> 4).astype(np.uint8)
    Image.fromarray(rgb8).save(tmp_path / "photo.png")
    np.save(tmp_path / "raw.npy", mosaic_image(tmp_path / "photo.png", "RGGB"))
    rc, _, err = frame([tmp_path / "photo.png", "--out", tmp_path / "p", "--pattern", "RGGB"])
    assert rc == 0, err
    rc, _, err = frame([tmp_path / "raw.npy", "--out", tmp_path / "n", "--pattern", "RGGB"])
    assert rc == 0, err
    a = json.loads((tmp_path / "p" / "result.json").read_text())
    b = json.loads((tmp_path / "n" / "result.json").read_text())
    assert a["pattern"] == b["pattern"] == "RGGB" and b["pattern_source"] == "--pattern"
    assert a["robots"] == b["robots"] and a["followers"] == b["followers"]
    assert (tmp_path / "p" / "overlay.png").read_bytes() == \
        (tmp_path / "n" / "overlay.png").read_bytes()


def test_missing_icarus_is_exit_3(docked, tmp_path):
    src, _ = docked
    env = {"PATH": path_without(tmp_path, "iverilog")}
    r = ubibot("frame", src, "--out", tmp_path / "o", "--engine", "rtl", "--sim", "icarus",
               env=env)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "iverilog" in r.stderr and r.stdout == "" and not (tmp_path / "o").exists()


def test_rtl_failure_is_exit_1(docked, tmp_path):
    """An Icarus whose compiler fails (a stand-in script) is an RTL failure: exit 1, nothing
    written."""
    src, _ = docked
    env = {"PATH": path_without(tmp_path, "iverilog", fakes={"iverilog": FAKE_IVERILOG}),
           "UBIBOT_BUILD": str(tmp_path / "build")}
    r = ubibot("frame", src, "--out", tmp_path / "o", "--engine", "rtl", "--sim", "icarus",
               env=env)
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert r.stderr.startswith("ubibot frame: the RTL run failed") and r.stdout == ""
    assert not (tmp_path / "o").exists()


def test_help_example_is_what_the_command_prints(tmp_path):
    """The --help example (the default 'ubibot render' scene at 320x256, docking rectangles
    around its robots) runs and prints what the help says: all three lock, those Rv values."""
    from ubibot import cmd_frame
    r = ubibot("render", tmp_path / "scene.npy", "--width", 320, "--height", 256)
    assert r.returncode == 0, r.stderr
    (tmp_path / "docks.json").write_text(cmd_frame.EXAMPLE_DOCKS)
    rc, out, err = frame([tmp_path / "scene.npy", "--out", tmp_path / "o", "--config",
                          tmp_path / "docks.json"])
    assert rc == 0, err
    doc = json.loads((tmp_path / "o" / "result.json").read_text())
    assert [rb["locked"] for rb in doc["robots"]] == [True] * 3
    assert tuple(f["Rv"] for f in doc["followers"]) == cmd_frame.EXAMPLE_RV
    assert out.count(": locked") == 3


def test_help():
    rc, out, _ = frame(["--help"])
    assert rc == 0
    for needle in ("overlay.png", "result.json", "run.json", "overlay output", "tb/chip", "locked", "lost", "centre",
                   "units x 100", "Rv", "Rh", "Rs", "Rc", "--config", "example",
                   "ubibot render", "exit codes", "trk_lock_min", "docs/registers.md"):
        assert needle in out, needle
    assert "SPEC" not in out and "shared/" not in out


@pytest.mark.slow
def test_still_writes_the_chain_outputs_with_truth(sim, tmp_path):
    """`ubibot still` at 128x96 (the chain build is test_rtl_engine_equals_model_engine's):
    the demosaic outputs, overlay.png, result.json (all three locked) and truth.json beside
    it, every robot's centre near the truth's disc box centre (stray marks can widen a box:
    within half the label width plus 3 px). Verilator only (the demo's default); make slow
    (two Verilator builds of their own, ~20 CPU-s)."""
    if sim != "verilator":
        pytest.skip("the still demo runs on Verilator by default; Icarus is covered above")
    r = ubibot("still", "--out", tmp_path / "d", "--width", W, "--height", H, "--sim", sim)
    assert r.returncode == 0, r.stderr + r.stdout
    d = tmp_path / "d"
    for name in ("scene_truth.png", "rtl_linear.png", "rtl_linear_truth.png", "overlay.png",
                 "result.json", "truth.json", "bayer_grbg.npy", "bayer_grbg.json", "demo.json"):
        assert (d / name).exists(), name
    res = json.loads((d / "result.json").read_text())
    truth = json.loads((d / "truth.json").read_text())
    assert [rb["locked"] for rb in res["robots"]] == [True] * 3
    for t in truth["robots"]:
        tol = t["width_px"] / 2 + 3
        assert abs(t["rtl_centre"][0] - t["box_centre_uv"][0]) <= tol, t
        assert abs(t["rtl_centre"][1] - t["box_centre_uv"][1]) <= tol, t
    assert [f["robot"] for f in truth["followers"]] == [1, 2]
    assert "truth follower 2: centre distance" in r.stdout
