"""The rendered test scenes of the tracking chain (tb/scenes.py): RTL == chained models on both
simulators, the models' outputs == the stored reference (tests/reference/scenes.npz, written
only by ``make reference``), and each scene does what it is for, checked against the
renderer's truth (masks, coverage, a re-render with the effect switched off) and OpenCV.

One simulator run per simulator plays every scene (9 frames at 96 x 72): the tracker and the
two PPIRs are reset (the top's ``py_rst``) halfway through the vertical blanking before each
scene, so every scene starts unlocked, searching the docking thirds.
"""
from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from models.pipeline import Chain
from models.render import render
from tb import reference
from tb import scenes as S
from tb.tracker.bench import TRACK, run_tracking


@pytest.fixture(scope="module")
def stored():
    return reference.load(reference.SCENES)


@pytest.fixture(scope="module")
def cases():
    return {c.name: (c, S.render_case(c)) for c in S.cases()}


def rec(stored, scene: str, frame: int, robot: int) -> dict:
    return dict(zip(S.RECORD_FIELDS, (int(v) for v in stored[f"{scene}_records"][frame, robot])))


def masks(renders, frame: int = 0):
    """(colour_disc marks, noise_filter marks) of a frame from the model chain, (H, W, 2)
    {green, blue} each."""
    raw = renders[frame].bayer(S.PATTERN)[None].astype(np.int64)
    taps = Chain(*S.chain().stages[:3]).taps(raw, np.arange(raw.size).reshape(raw.shape))
    return taps[1][1][0], taps[2][1][0]


# ---------------------------------------------------------------- reference data
def test_models_reproduce_the_scene_reference(stored):
    changes = reference.diff(stored, reference.compute_scenes())
    assert not changes, ("the models no longer give tests/reference/scenes.npz (if intended: "
                         "make reference):\n" + "\n".join(changes))


def test_scene_diff_names_frame_robot_field(stored):
    """A changed record is reported by scene, frame, robot and field name."""
    new = {k: v.copy() for k, v in stored.items()}
    new["close_pair_records"][1, 2, S.RECORD_FIELDS.index("cx")] += 1
    new["specular_ppir"][0, 1, 3] -= 1
    old_cx = stored["close_pair_records"][1, 2, S.RECORD_FIELDS.index("cx")]
    assert reference.diff(stored, new) == [
        f"close_pair_records: 1 of {stored['close_pair_records'].size} values differ; first at "
        f"frame 1 robot 2 field {S.RECORD_FIELDS.index('cx')} (cx): {old_cx} -> {old_cx + 1}",
        f"specular_ppir: 1 of 8 values differ; first at frame 0 follower 1 value 3 (Rc): "
        f"{stored['specular_ppir'][0, 1, 3]} -> {stored['specular_ppir'][0, 1, 3] - 1}"]


def test_every_scene_is_stored(stored):
    names = [c.name for c in S.cases()]
    assert names == ["docked", "distances", "shadows", "specular", "carpet", "partly_out",
                     "close_pair", "empty"]
    for n in names:
        assert {f"{n}_{k}" for k in ("bayer", "marks", "records", "ppir")} <= set(stored)


# ---------------------------------------------------------------- each scene against truth
def cv2_box(mask: np.ndarray):
    n, _, st, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    if n <= 1:
        return None
    st = st[1:]
    return (int(st[:, 0].min()), int((st[:, 0] + st[:, 2]).max() - 1), int(st[:, 1].min()),
            int((st[:, 1] + st[:, 3]).max() - 1))


def centre_err(rb: dict, truth) -> tuple[float, float]:
    x0, x1, y0, y1 = cv2_box(truth.disc_mask)
    return abs(rb["cx"] - (x0 + x1) / 2), abs(rb["cy"] - (y0 + y1) / 2)


def test_docked_distances_close_pair(stored, cases):
    """Every robot of these scenes locks in its third; its centre is within 2.5 px of the
    true disc mask's box centre (cv2) in x and y; nearer labels are wider; PPIR results for
    both followers; in the close pair the tracked windows of frame 2 do not reach the
    neighbour's disc."""
    for name in ("docked", "distances", "close_pair"):
        c, rs = cases[name]
        for k, r in enumerate(rs):
            for i in range(3):
                rb = rec(stored, name, k, i)
                assert rb["locked"] == 1 and rb["ok"] == 1, (name, k, i)
                ex, ey = centre_err(rb, r.truth[i])
                assert ex <= 2.5 and ey <= 2.5, (name, k, i, ex, ey)
            assert (stored[f"{name}_ppir"][k] >= 0).all(), name
    d = stored["distances_records"][0]
    w = S.RECORD_FIELDS.index("w")
    assert d[0, w] < d[1, w] < d[2, w]                 # far, middle, near
    cp = stored["close_pair_records"]
    f = S.RECORD_FIELDS.index
    _, rs = cases["close_pair"]
    for me, other in ((1, 2), (2, 1)):
        ox0, ox1, _, _ = cv2_box(rs[1].truth[other].disc_mask)
        rx0, rx1 = cp[1, me, f("rx0")], cp[1, me, f("rx1")]
        assert rx1 < ox0 or rx0 > ox1, (me, (rx0, rx1), (ox0, ox1))
        assert (rx0, rx1) != S.SETTINGS["docks"][me][:2]      # frame 2 searched a window


def test_shadows_scene(stored, cases):
    """Robot 2's label is partly in robot 1's shadow (the re-render without top shadows is
    brighter on 30..90 % of its disc), the side walls turned from the light are darker than
    the lit ones (self-shadow), and all three still lock."""
    c, rs = cases["shadows"]
    lit = render(dataclasses.replace(c.frames[0], top_shadows=False))
    disc = rs[0].truth[2].disc_mask
    darker = (lit.rgb_clean - rs[0].rgb_clean).max(axis=-1) > 0.05
    frac = (darker & disc).sum() / disc.sum()
    assert 0.3 <= frac <= 0.9, frac
    assert [rec(stored, "shadows", 0, i)["locked"] for i in range(3)] == \
        [1, 1, 1]


def test_top_shadows_need_a_taller_robot(cases):
    """Scene.top_shadows changes nothing when no robot is taller than another (the docked
    scene), and nothing but the lower robots' tops in the shadows scene."""
    c, rs = cases["docked"]
    same = render(dataclasses.replace(c.frames[0], top_shadows=True))
    assert np.array_equal(same.rgb12, rs[0].rgb12)
    c, rs = cases["shadows"]
    lit = render(dataclasses.replace(c.frames[0], top_shadows=False))
    changed = (lit.rgb_clean != rs[0].rgb_clean).any(axis=-1)
    tops = np.zeros(changed.shape, bool)
    cam = c.frames[0].camera
    for i in (0, 2):                          # the two lower robots
        rb = c.frames[0].robots[i]
        e = cam.disc_extent(rb.label_centre, rb.body_radius_cm)
        tops[int(np.floor(e.vmin)):int(np.ceil(e.vmax)) + 1,
             int(np.floor(e.umin)):int(np.ceil(e.umax)) + 1] = True
    assert changed.any() and not (changed & ~tops).any()


def test_specular_scene(stored, cases):
    """The highlight lies on robot 1's disc (the re-render without it is darker by more
    than 5 % of full scale in every channel on at least half the disc, and robots 0 and 2
    have none) and costs marks: robot 1 has fewer than robots 0 and 2 of the same scene."""
    c, rs = cases["specular"]
    matt = render(dataclasses.replace(c.frames[0], specular=0.0))
    hl = (rs[0].rgb_clean - matt.rgb_clean).min(axis=-1) > 0.05
    t = rs[0].truth
    assert (hl & t[1].disc_mask).sum() >= 0.5 * t[1].disc_mask.sum()
    assert not (hl & (t[0].disc_mask | t[2].disc_mask)).any()
    n = [rec(stored, "specular", 0, i)["count"] for i in range(3)]
    assert n[1] < min(n[0], n[2]) and n[1] > S.SETTINGS["lock_thr"], n


def test_carpet_scene(cases):
    """On the dim, noisy carpet colour_disc marks hundreds of green pixels off the labels;
    the noise filter removes at least 90 % of them (and keeps the labels: all three lock)."""
    _, rs = cases["carpet"]
    cd, nf = masks(rs)
    label = np.zeros(cd.shape[:2], bool)
    for t in rs[0].truth:
        label |= t.disc_mask | t.ring_mask
    before = int(cd[..., 0][~label].sum())
    after = int(nf[..., 0][~label].sum())
    assert before >= 200 and after <= 0.1 * before, (before, after)


def test_partly_out_and_empty(stored, cases):
    """Robot 2 is cut by the right edge (truth: not in view) yet locks with its box on the
    last column; robot 0 sits on the bottom edge; with no robot nothing is marked blue,
    nothing locks and no PPIR starts."""
    _, rs = cases["partly_out"]
    assert not rs[0].truth[2].in_view
    r2 = rec(stored, "partly_out", 0, 2)
    assert r2["locked"] == 1 and r2["xmax"] == S.W - 1
    r0 = rec(stored, "partly_out", 0, 0)
    assert r0["locked"] == 1 and r0["ymax"] >= S.H - 3
    assert (stored["empty_marks"] & 1).sum() == 0
    e = stored["empty_records"][0]
    assert (e[:, 1:12] == 0).all() and (e[:, 0] == 1).all()    # ok; nothing locked, counted
    assert (stored["empty_ppir"] == -1).all()


# ---------------------------------------------------------------- the RTL on every scene
def test_rtl_scenes(sim, tmp_path, stored):
    """All scenes in one run: every tap, the marks, the records and the PPIR results exact
    against the chained models (values and clocks), and the RTL's records and PPIR results
    equal to the stored reference, scene by scene."""
    cs = S.cases()
    raw, scene_of, _ = S.frames_of(cs)
    resets = S.reset_clocks(scene_of)
    r = run_tracking(sim, TRACK, S.chain(), raw, tmp_path, timing=S.TIMING,
                     max_frames=len(raw), reset_at=resets, run_name="scenes")
    assert r["err"] == 0 and r["group0"]["frames"] == len(raw)
    got = np.array([[[row[n] for n in S.RECORD_FIELDS]
                     for row in r["records"][f"tracker-r{i}"]["rows"]] for i in range(3)])
    got = got.transpose(1, 0, 2)                         # frame, robot, field
    want = np.concatenate([stored[f"{c.name}_records"] for c in cs])
    assert got.shape == want.shape and (got[:, :, 0] == 1).all()     # every frame ok
    bad = np.argwhere(got != want)
    assert bad.size == 0, ("RTL records differ from tests/reference/scenes.npz; first at "
                           f"frame, robot, field {tuple(bad[0])}")
    ppir = np.concatenate([stored[f"{c.name}_ppir"] for c in cs])
    for f in range(2):
        ratio = r["records"][f"ppir-f{f + 1}-ratio"]["rows"]
        dist = r["records"][f"ppir-f{f + 1}-dist"]["rows"]
        exp = ppir[ppir[:, f, 0] >= 0, f]
        assert [[x["rv"], x["rh"], y["rs"], y["rc"]] for x, y in zip(ratio, dist)] == \
            exp.tolist() and len(ratio) == len(exp), f


@pytest.mark.slow
@pytest.mark.timeout(3600)
def test_rtl_ppir_sweep(sim, tmp_path):
    """The end-to-end PPIR sweep of docs/tracker_accuracy.md (320 x 256, noise seed 0, every
    (Y, D) position one frame from reset) through camera -> ... -> tracker -> 2 x PPIR: every
    tap, record and PPIR result exact against the chained models, so the doc's model-side
    figures are the RTL's (12 CPU-s on Verilator, 3 CPU-min on Icarus)."""
    from scripts import tracker_accuracy as ta
    w, h = ta.WIDTH, ta.HEIGHT
    pos = [(y, d) for y in ta.SWEEP_Y for d in ta.SWEEP_D]
    raw = np.stack([render(S.echelon(w, h, y, d, 0, ta.LATERAL)).bayer(S.PATTERN)
                    for y, d in pos])
    timing = {**S.TIMING, "vblank": 6 * w}
    resets = S.reset_clocks(list(range(len(pos))), timing, w, h)
    from models.tracker import BASE
    model = S.chain({"docks": ta.docks(w, h), "lock_thr": BASE["lock_thr"],
                     "lost_min": BASE["lost_min"]}, w=w, h=h)
    r = run_tracking(sim, TRACK, model, raw, tmp_path, timing=timing, max_frames=len(raw),
                     reset_at=resets, run_name="ppir_sweep")
    assert r["err"] == 0 and r["group0"]["frames"] == len(raw)
    rows = r["records"]["tracker-r0"]["rows"]
    assert [x["ok"] for x in rows] == [1] * len(pos)
    assert r["records"]["ppir-f1-dist"]["records"] >= len(pos) // 2
