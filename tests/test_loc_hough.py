"""The localization pipeline ending in the circle Hough (Ghorbel 2012, 2013; docs/algorithms.md
sections 13.6 to 13.8), as chains on the kit, every stage scored (values and clocks) on both
simulators, the peak records by tb.records:

* reference mode, tb/loc_hough ERODE 0: grayscale -> sobel -> threshold -> hough_circle (landmark
  radius) on a reference image without the robot;
* tracking mode, tb/loc_hough ERODE 1: ... -> threshold -> erosion -> hough_circle (robot radius) on
  a 70x70 tracking window (as the papers did) and on one full 640x480 frame (Verilator,
  ``full``).

Scenes come from models/loc_scene.py with ground truth in mm; the landmark reference and the
pixel-to-centimetre transform (models/localize.py) run on the RTL's peak records, and the
robot's position is checked against the truth (within TOL_MM = 3 mm per axis: 1.5 pixels at 2 mm
per pixel). Degenerate inputs (no landmark, coincident landmarks, wrong frame size) give the
documented errors.
"""
from __future__ import annotations

import numpy as np
import pytest

from models import hough_circle as hc
from models import localize as loc
from models.grayscale import pack_rgb
from models.loc_scene import Layout, Scene, render, window
from tb.hough_circle.bench import REF, TRACK, run_hough
LAY = Layout()
CFG = loc.Config.for_layout(LAY)
# a small layout for the reference chain on small frames: 64x48, 5 mm per pixel
SMALL = Layout(width=64, height=48, mm_per_px=5.0, dx_mm=250.0, dy_mm=170.0,
               origin_px=(7.0, 41.0), landmark_r_mm=20.0)
SMALL_CFG = loc.Config.for_layout(SMALL)
# stated tolerance of a robot fix against the truth, per axis: 1.5 pixels at 2 mm per pixel
# (the centre is found on the pixel grid, 0.5 px, and the eroded blob of the striped top is
# up to a pixel off centre; docs/loc_accuracy.md measures it over 40 scenes)
TOL_MM = 3.0


def timing(w: int, r: int, hblank: int = 4) -> dict:
    return {"hblank": hblank, "fv_pre": 4, "fv_post": 4, "vblank": hc.min_vblank(w, r) + 8}


def truth_fix(ref: loc.Reference, fix: dict, robot_mm) -> float:
    return max(abs(fix["x_cm"] * 10 - robot_mm[0]), abs(fix["y_cm"] * 10 - robot_mm[1]))


# ---------------------------------------------------------------- model level
def test_model_reference_and_tracking_against_truth():
    """640x480: the four landmarks to the pixel, Kx = Ky = 0.2 cm per pixel (-0.2: y up),
    the robot within 3 mm per axis at positions across the area, with lighting changes, a
    distractor disc of another radius and a partly hidden landmark."""
    ref = loc.reference(loc.model_peaks(loc.reference_chain(CFG),
                                        render(Scene(robot_mm=None, hide=3, seed=1))), CFG)
    want = [LAY.to_pixel(*m) for m in LAY.landmarks_mm()]
    assert np.allclose(ref.landmarks, want, atol=1.0)
    assert abs(ref.kx - 0.2) < 0.001 and abs(ref.ky + 0.2) < 0.001
    chain = loc.tracking_chain(CFG)
    for k, (pos, gain, dis) in enumerate([((250.0, 250.0), 1.0, None),
                                          ((0.0, 0.0), 0.7, None),
                                          ((812.3, 533.1), 1.1, (600.0, 300.0, 40.0)),
                                          ((1050.0, 760.0), 0.85, (400.0, 600.0, 15.0))]):
        rgb = render(Scene(robot_mm=pos, gain=gain, distractor_mm=dis, seed=k))
        fix = loc.track(loc.model_peaks(chain, rgb), ref, CFG)
        assert fix is not None and truth_fix(ref, fix, pos) <= TOL_MM, (pos, fix)


def test_model_tracking_window_equals_full_frame():
    """A 70x70 window around the robot gives the full frame's position (offset added)."""
    pos = (433.0, 301.0)
    rgb = render(Scene(robot_mm=pos, seed=5))
    ref = loc.Reference(tuple(LAY.to_pixel(*m) for m in LAY.landmarks_mm()), 0.2, -0.2)
    cfg70 = loc.Config.for_layout(Layout(width=70, height=70))
    full = loc.track(loc.model_peaks(loc.tracking_chain(CFG), rgb), ref, CFG)
    crop, off = window(rgb, np.add(LAY.to_pixel(*pos), (9, -6)))
    win = loc.track(loc.model_peaks(loc.tracking_chain(cfg70), crop), ref, cfg70, off)
    assert (win["j"], win["i"]) == (full["j"], full["i"])


def test_degenerate_cases():
    blank = render(Scene(robot_mm=None, landmarks=False))
    with pytest.raises(loc.LocalizeError, match=r"0 landmark circles found, 4 needed"):
        loc.reference(loc.model_peaks(loc.reference_chain(CFG), blank), CFG)
    # coincident landmarks: four peaks, two on the same spot (after the merge: 3 circles)
    pts = [(45, 440, 50), (595, 440, 50), (595, 40, 50), (46, 440, 50)]
    with pytest.raises(loc.LocalizeError, match=r"3 landmark circles found"):
        loc.reference(pts, CFG)
    with pytest.raises(loc.LocalizeError, match=r"coincide"):
        loc.reference(pts, loc.Config(join=0))
    line = [(45, 440, 50), (245, 440, 50), (395, 440, 50), (595, 440, 50)]
    with pytest.raises(loc.LocalizeError, match=r"degenerate transform.*i4 - i1 = 0.0 px"):
        loc.reference(line, CFG)
    with pytest.raises(loc.LocalizeError, match=r"frame is 320x240, the pipeline is built "
                                                r"for 640x480"):
        loc.check_frame(np.zeros((240, 320, 3)), 640, 480, "IMAGE")
    ref = loc.Reference(((45, 440), (595, 440), (595, 40), (45, 40)), 0.2, -0.2)
    assert loc.track([], ref, CFG) is None


def test_merge_is_mirror_symmetric():
    pk = [(10, 5, 30), (11, 5, 30), (40, 20, 28), (3, 30, 30)]
    a = loc.merge(pk, 3)
    b = loc.merge([(63 - x, y, v) for x, y, v in pk], 3)
    assert sorted((63 - x, y, v) for x, y, v in b) == sorted(a)
    assert a[0][:2] == (10.5, 5.0)


# ---------------------------------------------------------------- RTL runs
def test_rtl_reference_small(sim, tmp_path):
    """64x48 reference image (landmarks of radius 4): every stage and the peak records
    exact; the four landmarks from the RTL's records at the truth within one pixel."""
    rgb = render(Scene(layout=SMALL, robot_mm=None, seed=2))
    r = run_hough(sim, loc.reference_chain(SMALL_CFG), pack_rgb(rgb)[None], tmp_path,
                  top=REF, timing=timing(64, SMALL_CFG.landmark_r))
    assert r["err"] == 0
    ref = loc.reference([(p["x"], p["y"], p["votes"]) for p in r["peaks"]], SMALL_CFG)
    assert np.allclose(ref.landmarks, [SMALL.to_pixel(*m) for m in SMALL.landmarks_mm()],
                       atol=1.0)


def test_rtl_tracking_window_70x70(sim, tmp_path):
    """A 70x70 tracking window of a 640x480 scene (the papers' window): every stage exact;
    the robot from the RTL's records within 3 mm of the truth."""
    pos = (512.5, 377.0)
    rgb = render(Scene(robot_mm=pos, seed=8))
    crop, off = window(rgb, np.add(LAY.to_pixel(*pos), (-7, 5)))
    cfg70 = loc.Config.for_layout(Layout(width=70, height=70))
    r = run_hough(sim, loc.tracking_chain(cfg70), pack_rgb(crop)[None], tmp_path, top=TRACK,
                  timing=timing(70, cfg70.robot_r))
    assert r["err"] == 0
    ref = loc.Reference(tuple(LAY.to_pixel(*m) for m in LAY.landmarks_mm()), 0.2, -0.2)
    fix = loc.track([(p["x"], p["y"], p["votes"]) for p in r["peaks"]], ref, cfg70, off)
    assert fix is not None and truth_fix(ref, fix, pos) <= TOL_MM, fix


@pytest.mark.full
def test_full_frame_640x480_tracking(sim, tmp_path):
    """One 640x480 robot image through the whole tracking chain, every tap scored; the
    robot within 3 mm of the truth, and no other circle."""
    pos = (250.0, 250.0)
    rgb = render(Scene(robot_mm=pos, seed=12))
    r = run_hough(sim, loc.tracking_chain(CFG), pack_rgb(rgb)[None], tmp_path, top=TRACK,
                  mon_in=True, max_frames=1, timing=timing(640, CFG.robot_r, 16))
    assert r["err"] == 0 and r["group0"]["samples"] == 640 * 480
    ref = loc.Reference(tuple(LAY.to_pixel(*m) for m in LAY.landmarks_mm()), 0.2, -0.2)
    peaks = [(p["x"], p["y"], p["votes"]) for p in r["peaks"]]
    assert len(loc.merge(peaks, CFG.join)) == 1
    fix = loc.track(peaks, ref, CFG)
    assert truth_fix(ref, fix, pos) <= TOL_MM, fix


@pytest.mark.full
def test_full_frame_640x480_reference(sim, tmp_path):
    """One 640x480 reference image (a landmark partly hidden) through the reference chain,
    every tap and the peak records scored; the four landmarks from the RTL's records at the
    truth within a pixel, and Kx, Ky at the layout's 0.2 cm per pixel."""
    rgb = render(Scene(robot_mm=None, hide=3, seed=1))
    r = run_hough(sim, loc.reference_chain(CFG), pack_rgb(rgb)[None], tmp_path, top=REF,
                  mon_in=True, max_frames=1, timing=timing(640, CFG.landmark_r, 16))
    assert r["err"] == 0 and r["group0"]["samples"] == 640 * 480
    ref = loc.reference([(p["x"], p["y"], p["votes"]) for p in r["peaks"]], CFG)
    assert np.allclose(ref.landmarks, [LAY.to_pixel(*m) for m in LAY.landmarks_mm()], atol=1.0)
    assert abs(ref.kx - 0.2) < 0.001 and abs(ref.ky + 0.2) < 0.001


# ---------------------------------------------------------------- the CLI
def _cli(tmp_path, *names, engine="model"):
    import json
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    p = subprocess.run([sys.executable, "-m", "ubibot", "localize", *names, "--engine", engine],
                       cwd=root, capture_output=True, text=True)
    return p.returncode, (json.loads(p.stdout) if p.returncode == 0 else None), p.stderr


def _save(tmp_path, name, rgb):
    path = tmp_path / name
    np.save(path, rgb.astype(np.uint16))
    return str(path)


def test_cli_localize_model(tmp_path):
    """`ubibot localize` prints the landmarks, Kx, Ky and the robot in cm; no landmark and a
    wrong frame size exit 2 with one line naming the file."""
    ref = _save(tmp_path, "ref.npy", render(Scene(robot_mm=None, seed=1)))
    pos = (250.0, 250.0)
    img = _save(tmp_path, "robot.npy", render(Scene(robot_mm=pos, seed=2)))
    rc, out, _ = _cli(tmp_path, ref, img)
    assert rc == 0 and out["reference"]["kx_cm_per_px"] == 0.2
    fix = out["images"][0]["robot"]
    assert abs(fix["x_cm"] * 10 - pos[0]) <= TOL_MM and abs(fix["y_cm"] * 10 - pos[1]) <= TOL_MM
    blank = _save(tmp_path, "blank.npy", render(Scene(robot_mm=None, landmarks=False)))
    rc, _, err = _cli(tmp_path, blank, img)
    assert rc == 2 and "blank.npy: reference image: 0 landmark circles found" in err
    small = _save(tmp_path, "small.npy", np.zeros((240, 320, 3)))
    rc, _, err = _cli(tmp_path, ref, small)
    assert rc == 2 and "small.npy: frame is 320x240" in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_cli_localize_rtl_verilator(tmp_path):
    """The same through the RTL chains at 640x480 on Verilator (builds two full-size tops)."""
    ref = _save(tmp_path, "ref.npy", render(Scene(robot_mm=None, seed=1)))
    img = _save(tmp_path, "robot.npy", render(Scene(robot_mm=(250.0, 250.0), seed=2)))
    rc, out, err = _cli(tmp_path, ref, img, engine="rtl")
    assert rc == 0, err
    rc2, model, _ = _cli(tmp_path, ref, img)
    assert out["reference"] == model["reference"] and out["images"] == model["images"]
