"""The command-line tool: results, and clear errors with non-zero exits and no output left."""
from __future__ import annotations

import os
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
