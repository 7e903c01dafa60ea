"""Label tracker (docs/algorithms.md section 5, Yu 2011 4.5, 4.8) and the PPIR measurements
fed from it (section 8): rtl/tracker.v + rtl/ppir_meas.v + 2 x rtl/ppir.v == models/tracker.py,
records (values and clocks) and pass-through marks, both simulators; the model against
OpenCV's connected components on the mark mask.

Benches (tb/tracker/bench.py): the tracker alone fed marks from the source's stream pins
(``TRACKER``: any timing, malformed frames), and the chain camera -> cam_rx -> demosaic ->
colour_disc -> noise_filter -> tracker -> 2 x PPIR (``TRACK``) on rendered scenes of three
robots, every tap scored by the kit and the records by tb/records.py.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import cv2
import numpy as np
import pytest

from models import tracker as tm
from models.colour_disc import ColourDisc
from models.demosaic import Demosaic
from models.noise_filter import NoiseFilter
from models.pipeline import Chain
from models.stream import Stimulus
from tb.tracker.bench import TRACK, TRACKER, expected_results, run_tracking
from tests.budget import icarus_sample

ERR_TRACKER = 1                  # err bit of the tracker on the tracker-only top
SMALL = (32, 12)
# the leader's dock at the top middle, the followers' below it left and right: d' and s' > 0
SMALL_SET = {"lock_thr": 6, "lost_min": 3,
             "docks": ((12, 19, 0, 5), (0, 10, 6, 11), (21, 31, 6, 11))}
CHAIN_TIMING = {"hblank": 8, "fv_pre": 4, "fv_post": 4}
FULL_TIMING = {"hblank": 32, "fv_pre": 8, "fv_post": 8}


# ---------------------------------------------------------------- inputs
def blobs(boxes, w: int = SMALL[0], h: int = SMALL[1], seed: int = 0) -> np.ndarray:
    """(H, W) packed {green, blue} marks: random green marks, blue rectangles (x0, x1, y0, y1)
    inclusive, and a few random blue marks."""
    rng = np.random.default_rng(seed)
    f = (rng.random((h, w)) < 0.2).astype(np.int64) << 1
    f |= (rng.random((h, w)) < 0.01).astype(np.int64)
    for x0, x1, y0, y1 in boxes:
        f[y0:y1 + 1, x0:x1 + 1] |= 1
    return f


def blob_frames() -> np.ndarray:
    """Four frames (SMALL_SET's docks): three labels in their docks, moved a little, the
    leader and one follower left, none."""
    return np.stack([blobs([(14, 17, 1, 3), (2, 5, 8, 11), (24, 28, 8, 11)], seed=1),
                     blobs([(15, 18, 2, 4), (3, 6, 7, 10), (25, 29, 6, 9)], seed=2),
                     blobs([(15, 18, 2, 4), (4, 7, 6, 9), (20, 21, 0, 0)], seed=3),
                     blobs([], seed=4)])


def scene(w: int, h: int, targets, seed: int = 3, **kw):
    """The default scene's camera and carpet with robots whose label centres project near
    the pixel targets (u, v) (None: no robot); returns the Render."""
    from models.render import Robot, default_scene, render
    sc = default_scene(w, h, seed=seed, **kw)
    robots = []
    for t in targets:
        if t is None:
            continue
        p = sc.camera.ray(np.array([float(t[0])]), np.array([float(t[1])]), plane_z=12.0)
        robots.append(Robot(float(p[0][0]), float(p[0][1]), 90.0))
    return render(dataclasses.replace(sc, robots=robots))


def dock_centres(w: int, h: int):
    return [((x0 + x1) / 2, (y0 + y1) / 2) for x0, x1, y0, y1 in tm.default_docks(w, h)]


def scene_frames(w: int, h: int) -> tuple[np.ndarray, list]:
    """Four Bayer frames of a sequence: (0) the three robots in their docking rectangles,
    (1) moved a few pixels up the field, (2) further up, the right-hand one partly out of
    the frame, (3) no robot at all. Returns (frames, renders)."""
    d = dock_centres(w, h)
    seq = [d,
           [(u - 1, v - 3) for u, v in d],
           [(d[0][0], d[0][1] - 6), (d[1][0] + 2, d[1][1] - 5), (w - 2, d[2][1] - 4)],
           [None, None, None]]
    rs = [scene(w, h, t, seed=10 + i) for i, t in enumerate(seq)]
    return np.stack([r.bayer("GRBG") for r in rs]), rs


def chain(w: int, h: int, settings=None) -> Chain:
    return Chain(Demosaic("GRBG", "linear"), ColourDisc(), NoiseFilter(("green", "blue")),
                 tm.Tracker(w, h, settings))


def model_marks(model: Chain, raw: np.ndarray) -> np.ndarray:
    """(F, H, W) packed marks the tracker takes (the model chain up to the noise filter)."""
    up = Chain(*model.stages[:-1])
    s, v, _ = up.taps(raw, np.zeros(raw.shape, np.int64) + np.arange(raw[0].size).reshape(
        raw.shape[1:]) + np.arange(len(raw))[:, None, None] * 10 * raw[0].size)[-1]
    return s.pack(v).astype(np.int64)


def records_of(model_t: tm.Tracker, marks: np.ndarray) -> list:
    f, h, w = marks.shape
    clk = np.arange(marks.size).reshape(f, h, w) + np.arange(f)[:, None, None] * 4 * w
    return model_t.records(marks, clk)


# ---------------------------------------------------------------- the model alone
def cv2_box(mask: np.ndarray, region) -> tuple[int, int, int, int, int]:
    """(count, xmin, xmax, ymin, ymax) of the marks inside region (x0, x1, y0, y1) from
    cv2.connectedComponentsWithStats: the union of the components' boxes, the sum of their
    areas (zeros when there is none)."""
    x0, x1, y0, y1 = region
    m = np.zeros(mask.shape, np.uint8)
    m[y0:y1 + 1, x0:x1 + 1] = mask[y0:y1 + 1, x0:x1 + 1]
    n, _, stats, _ = cv2.connectedComponentsWithStats(m, connectivity=8)
    if n <= 1:
        return 0, 0, 0, 0, 0
    st = stats[1:]
    return (int(st[:, cv2.CC_STAT_AREA].sum()), int(st[:, cv2.CC_STAT_LEFT].min()),
            int((st[:, cv2.CC_STAT_LEFT] + st[:, cv2.CC_STAT_WIDTH] - 1).max()),
            int(st[:, cv2.CC_STAT_TOP].min()),
            int((st[:, cv2.CC_STAT_TOP] + st[:, cv2.CC_STAT_HEIGHT] - 1).max()))


def window_rule(prev: dict, s: dict, w: int, h: int):
    """The window a robot searches after a good frame whose record is ``prev``, written out
    from the rule in the RTL's header, in plain Python."""
    def half(n):
        return max(s["win_min"], n * s["win_k"] // 16 + 1)
    hx, hy = half(prev["w"] + 1), half(prev["l"] + 2)    # the edges given back: w + 1, l + 2
    return (max(0, prev["cx"] - hx), min(w - 1, prev["cx"] + hx),
            max(0, prev["cy"] - hy), min(h - 1, prev["cy"] + hy))


def check_against_cv2(marks: np.ndarray, res: list, s: dict, w: int, h: int) -> int:
    """Every record's box, count, centre and size against cv2 on the blue mask inside the
    region the record names; the region against the docking rectangle / window rule.
    Returns the number of robot-frames with marks checked."""
    checked = 0
    prev = [None] * tm.ROBOTS
    for k, r in enumerate(res):
        blue = (marks[k] & 1).astype(np.uint8)
        for i, rb in enumerate(r.robots):
            region = (rb["rx0"], rb["rx1"], rb["ry0"], rb["ry1"])
            p = prev[i]
            if p is None or not p["locked"]:
                assert region == s["docks"][i], (k, i, region)
            elif p["lost"] or (p["count"] < s["lost_min"]):
                pass                                   # kept: checked by equality below
            else:
                assert region == window_rule(p, s, w, h), (k, i, region, p)
            if p is not None and p["locked"] and p["lost"]:
                assert region == (p["rx0"], p["rx1"], p["ry0"], p["ry1"]), "a lost window moved"
            cnt, x0, x1, y0, y1 = cv2_box(blue, region)
            assert (rb["count"], rb["xmin"], rb["xmax"], rb["ymin"], rb["ymax"]) == \
                (cnt, x0, x1, y0, y1), (k, i)
            if cnt:
                assert rb["cx"] == (x0 + x1) // 2 and rb["cy"] == (y0 + y1) // 2
                assert rb["w"] == x1 - x0 + 1 and rb["l"] == y1 - y0 + 1
                checked += 1
            want_lock = (p is not None and p["locked"]) or cnt > s["lock_thr"]
            assert rb["locked"] == int(want_lock), (k, i)
            assert rb["lost"] == int(bool(p is not None and p["locked"]) and cnt < s["lost_min"])
            prev[i] = rb
    return checked


def test_model_against_cv2_blobs():
    res = records_of(tm.Tracker(*SMALL, SMALL_SET), blob_frames())
    s = tm.Tracker(*SMALL, SMALL_SET).settings
    assert check_against_cv2(blob_frames(), res, s, *SMALL) >= 6
    assert [r.robots[0]["locked"] for r in res] == [1, 1, 1, 1]
    assert [r.robots[2]["lost"] for r in res][:2] == [0, 0] and res[3].robots[2]["lost"] == 1
    assert res[2].robots[2]["count"] < res[1].robots[2]["count"]


@pytest.mark.parametrize("w, h", [(128, 96), (320, 256)])
def test_model_against_cv2_rendered(w, h):
    """The rendered sequence through the model chain: boxes, counts, centres and regions
    against cv2 and the window rule; all three lock in their docks, none is lost while in
    view, and the empty frame loses all three."""
    raw, _ = scene_frames(w, h)
    model = chain(w, h)
    marks = model_marks(model, raw)
    res = records_of(model.stages[-1], marks)
    assert check_against_cv2(marks, res, model.stages[-1].settings, w, h) >= 8
    assert [rb["locked"] for rb in res[0].robots] == [1, 1, 1]
    assert [rb["lost"] for rb in res[1].robots] == [0, 0, 0]
    assert [rb["lost"] for rb in res[3].robots] == [1, 1, 1]


def test_model_hand_worked():
    """16x8, robot 1's dock (5..9, 6..7 by default) holds a 3 x 2 blue block at columns 6..8,
    rows 6..7: count 6 > lock_thr 5 -> locked; cx = 7, cy = 6, w = 3, l = 2; window half
    sides from w + 1 and l + 2 (the edges given back): max(4, 4*16//16 + 1 = 5) = 5 and
    max(4, 4 + 1) = 5: columns 2..12, rows 1..7."""
    w, h = 16, 8
    f = np.zeros((1, h, w), np.int64)
    f[0, 6:8, 6:9] = 1
    t = tm.Tracker(w, h, {"lock_thr": 5, "win_k": 16})
    assert t.settings["docks"][1] == (5, 9, 6, 7)
    st: dict = {}
    res = t.records(f, np.arange(f.size).reshape(f.shape) + 100, st)
    rb = res[0].robots[1]
    assert (rb["count"], rb["cx"], rb["cy"], rb["w"], rb["l"], rb["locked"]) == (6, 7, 6, 3, 2, 1)
    assert res[0].clock == 100 + w * h - 1 + tm.RECORD_DELAY
    assert st["win"][1] == (2, 12, 1, 7)
    assert res[0].robots[0]["locked"] == 0 and res[0].robots[0]["count"] == 0


def test_model_malformed_rules():
    """The frame rules on hand-made streams (16x4): a short line, an orphan, an abort."""
    w, h = 16, 4
    n = w * h
    sof = np.zeros(n, bool)
    sof[0] = True
    eol = (np.arange(n) % w) == w - 1
    blue = np.zeros(n, bool)
    clk = np.arange(n)
    # a good frame
    r = tm.track(clk, sof, eol, blue, w, h)
    assert [x.ok for x in r] == [True]
    # a line ends early (column 9 of row 1): malformed
    e2 = eol.copy()
    e2[w + 9] = True
    px, py, *_ = tm.stream_positions(sof, e2, w, h)
    assert (px[w + 10], py[w + 10]) == (0, 2)
    r = tm.track(clk, sof, e2, blue, w, h)
    assert [x.ok for x in r] == [False]          # closes 6 samples early, flagged
    # two frames, the second cut after 2 lines by a third s_sof: aborted
    s3 = np.concatenate([sof, sof[:n - 2 * w], sof])   # the second frame 2 lines short
    e3 = np.concatenate([eol, eol[:n - 2 * w], eol])
    c3 = np.arange(s3.size) + np.repeat([0, 10, 20], [n, n - 2 * w, n])[: s3.size]
    r = tm.track(c3, s3, e3, np.zeros(s3.size, bool), w, h)
    assert [x.ok for x in r] == [True, False, True]
    assert r[1].close_clock == c3[2 * n - 2 * w]     # closed by the third frame's s_sof
    # samples after the last line (no s_sof): an orphan frame, closed at its row h-1
    s4 = np.concatenate([sof, np.zeros(n, bool)])
    e4 = np.concatenate([eol, eol])
    r = tm.track(np.arange(2 * n) + np.repeat([0, 5], n), s4, e4, np.zeros(2 * n, bool), w, h)
    assert [x.ok for x in r] == [True, False]


def test_settings_checked():
    with pytest.raises(ValueError, match="docks"):
        tm.Tracker(16, 8, {"docks": ((0, 16, 0, 7),) * 3})
    with pytest.raises(ValueError, match="win_k"):
        tm.Tracker(16, 8, {"win_k": 256})
    assert tm.win_k(8.0, 34.0) == 16 and tm.win_k(0.0, 34.0) == 9


# ---------------------------------------------------------------- RTL: the tracker alone
def test_rtl_blobs(sim, tmp_path):
    """32x12, four frames: lock in the docks, follow, lost; records exact (values, clocks),
    the PPIR's too (followers behind and beside the leader: d' and s' both used)."""
    model = tm.Tracker(*SMALL, SMALL_SET)
    r = run_tracking(sim, TRACKER, model, blob_frames(), tmp_path,
                     timing={"hblank": 4, "vblank": 40})
    assert r["err"] == 0 and r["group0"]["frames"] == 4
    ppir = [p for res in r["results"] for p in tm.ppir_inputs(res, model.settings)]
    assert r["records"]["ppir-f1-ratio"]["records"] >= 2
    assert any(p.d > 0 for _, p in ppir) and any(p.s > 0 for _, p in ppir), ppir
    rows = r["records"]["tracker-r2"]["rows"]
    assert [x["locked"] for x in rows] == [1, 1, 1, 1] and [x["lost"] for x in rows] == \
        [x.robots[2]["lost"] for x in r["results"]] and rows[3]["lost"] == 1


def test_rtl_a_frame_after_the_loss(sim, tmp_path):
    """Frames 0, 1, 3, 3 of the blobs: robot 2 is lost in the third frame and the fourth one
    searches the window it kept (a lost robot's window is not re-centred on its remains: the
    search rectangle of the frame after the loss shows it; make mutate: tracker)."""
    model = tm.Tracker(*SMALL, SMALL_SET)
    r = run_tracking(sim, TRACKER, model, blob_frames()[[0, 1, 3, 3]], tmp_path,
                     timing={"hblank": 4, "vblank": 40})
    rows = r["records"]["tracker-r2"]["rows"]
    assert r["err"] == 0 and rows[2]["lost"] == 1 and rows[3]["locked"] == 1


def test_rtl_wide_and_high_blobs(sim, tmp_path):
    """Three 32x12 frames: robot 1 locks with an 11-pixel box and then spreads to 17 pixels in
    its window (a window half side >= 16: the top bits of the window arithmetic), robot 2's
    label stays in rows 6..7 (a box whose bottom row is below 8); make mutate: tracker."""
    fr = np.stack([blobs([(14, 17, 1, 3), (0, 10, 6, 11), (24, 28, 6, 7)], seed=5),
                   blobs([(15, 18, 2, 4), (0, 16, 6, 11), (24, 28, 6, 7)], seed=6),
                   blobs([(15, 18, 2, 4), (0, 16, 6, 11), (25, 29, 6, 7)], seed=7)])
    r = run_tracking(sim, TRACKER, tm.Tracker(*SMALL, SMALL_SET), fr, tmp_path,
                     timing={"hblank": 4, "vblank": 40})
    rows = r["records"]["tracker-r1"]["rows"]
    assert r["err"] == 0 and [x["locked"] for x in rows] == [1, 1, 1]


def test_rtl_lock_threshold_and_a_window_far_right(sim, tmp_path):
    """32x12, no stray marks: the leader's dock holds exactly lock_thr (6) marks in frame 0,
    so it does not lock (count > lock_thr is needed), and 7 in frame 1, so it locks then;
    robot 1's dock stays empty (never locked); robot 2 locks at columns 29..31, so its window
    for frame 1 starts at column 30 - 5 = 25 (a left bound with bit 4 set: the window's
    subtraction in full). Records exact; make mutate: tracker (lock on any count, a bit of
    the left bound lost)."""
    def frame(boxes):
        f = np.zeros(SMALL[::-1], np.int64)
        for x0, x1, y0, y1 in boxes:
            f[y0:y1 + 1, x0:x1 + 1] = 1
        return f
    fr = np.stack([frame([(14, 16, 1, 2), (29, 31, 6, 8)]),
                   frame([(14, 16, 1, 2), (14, 14, 3, 3), (29, 31, 6, 8)]),
                   frame([(14, 16, 1, 3), (29, 31, 7, 9)])])
    r = run_tracking(sim, TRACKER, tm.Tracker(*SMALL, SMALL_SET), fr, tmp_path,
                     timing={"hblank": 4, "vblank": 40})
    rec = r["records"]
    r0, r1, r2 = (rec[f"tracker-r{i}"]["rows"] for i in range(3))
    assert r["err"] == 0 and [x["count"] for x in r0] == [6, 7, 9]
    assert [x["locked"] for x in r0] == [0, 1, 1] and [x["locked"] for x in r1] == [0, 0, 0]
    assert [x["rx0"] for x in r2] == [21, 25, 25]


@pytest.mark.slow
def test_rtl_a_follower_walks_right(sim, tmp_path):
    """32x12, six frames, robot 1 alone: it locks in its dock (columns 6..8, rows 9..11) and
    walks 4 columns a frame, its window following, until the window of frame 5 starts at
    column 23 - 5 = 18 (its left bound with bit 4 set; robot 2's dock takes it too from
    frame 4). Records exact; make mutate: tracker (a bit of robot 1's left bound lost; the
    window test above has it for robot 2: no four frames get robot 1's window that far).
    Six frames: a build of their own (max_frames 6), so make slow only."""
    def frame(x0):
        f = np.zeros(SMALL[::-1], np.int64)
        f[9:12, x0:x0 + 3] = 1
        return f
    fr = np.stack([frame(6 + 4 * k) for k in range(5)] + [frame(22)])
    r = run_tracking(sim, TRACKER, tm.Tracker(*SMALL, SMALL_SET), fr, tmp_path,
                     timing={"hblank": 4, "vblank": 40}, max_frames=6)
    rows = r["records"]["tracker-r1"]["rows"]
    assert r["err"] == 0 and [x["locked"] for x in rows] == [1] * 6
    assert [x["rx0"] for x in rows] == [0, 2, 6, 10, 14, 18]


def test_rtl_random_idles(sim, tmp_path):
    """Seeded idle clocks anywhere in the stream (the HDL source draws them)."""
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=4, seed=9)
    r = run_tracking(sim, TRACKER, tm.Tracker(*SMALL, SMALL_SET), blob_frames()[:3], tmp_path,
                     stim=stim, timing={"vblank": 40})
    assert r["records"]["tracker-r0"]["records"] == 3


@pytest.mark.parametrize("case", icarus_sample(["short", "long", "double", "lval", "reset"],
                                             ["short", "lval", "reset"]))
def test_rtl_malformed(sim, tmp_path, case):
    """Malformed input on the tracker-only top (mode flags: the model takes the stream the
    tracker took): records exact, malformed frames flagged ok = 0, err_o raised.

    short: frames of 11 lines into a 12-line build: each is aborted by the next s_sof (ok 0),
      nothing locks, the last stays open. long: 15 lines: a good frame of 12 lines, then 3
      orphan lines aborted by the next s_sof (ok 0), state as the good frames left it (3
      frames: 4 do not fit the build).
      double: 24 lines: a good frame, then an orphan frame of 12 lines (ok 0) that changes
      nothing. lval: a line of frame 1 cut short (the source drops the last 5 pixels): frame
      1 is flagged, frames 0, 2, 3 are good and the robots locked in frame 0 stay locked.
      reset: rst high for one clock in the middle of frame 1: no record for it, the rest of
      it is an orphan frame (ok 0) aborted by frame 2's s_sof, and frame 2 starts unlocked,
      searching the docking rectangles again."""
    w, h = SMALL
    fr = blob_frames()
    kw: dict = {"mode": "flags", "expect_err": ERR_TRACKER, "timing": {"hblank": 4,
                                                                        "vblank": 40}}
    if case == "short":
        fr = fr[:, 1:]
        kw["hdl_size"] = (w, h)
    elif case == "long":
        fr = np.concatenate([fr, fr[:, -3:]], axis=1)[:3]      # 3 frames fit the build
        kw["hdl_size"] = (w, h)
    elif case == "double":
        fr = np.concatenate([fr[:2], fr[2:]], axis=1)
        kw["hdl_size"] = (w, h)
    elif case == "reset":
        from models.stream import CameraTiming
        period = CameraTiming(**kw["timing"]).frame_period(w, h)
        kw = {"mode": "flags", "expect_err": ERR_TRACKER, "timing": kw["timing"],
              "reset_at": [12 + period + period // 2]}
    else:                               # scored in mode source: the kit scores frames 2, 3
        kw = {"stim": Stimulus(glitch=(1, 4, 5)), "expect_err": ERR_TRACKER,
              "timing": kw["timing"]}
    r = run_tracking(sim, TRACKER, tm.Tracker(w, h, SMALL_SET), fr, tmp_path, **kw)
    oks = [x["ok"] for x in r["records"]["tracker-r0"]["rows"]]
    locked = [x["locked"] for x in r["records"]["tracker-r0"]["rows"]]
    if case == "short":
        assert oks == [0, 0, 0] and locked == [0, 0, 0]
    elif case == "long":
        assert oks == [1, 0, 1, 0, 1] and locked == [1] * 5     # the last fragment stays open
    elif case == "double":
        assert oks == [1, 0, 1, 0] and locked == [1] * 4
    elif case == "reset":
        assert oks == [1, 0, 1, 1] and locked == [1, 0, 1, 1]
        # frame 2 searched the docking rectangle again (it locks there anew), not the window
        assert r["records"]["tracker-r0"]["rows"][2]["rx0"] == SMALL_SET["docks"][0][0]
        assert r["records"]["tracker-r0"]["rows"][0]["rx0"] == SMALL_SET["docks"][0][0]
        assert r["records"]["tracker-r0"]["rows"][3]["rx0"] != SMALL_SET["docks"][0][0]
    else:
        assert oks == [1, 0, 1, 1] and locked == [1] * 4
    assert r["err"] == ERR_TRACKER


# ---------------------------------------------------------------- RTL: the chain
def test_chain_docked(sim, tmp_path):
    """128x96, the three robots in their docking rectangles, one frame through camera ->
    ... -> tracker -> 2 x PPIR: every tap, the marks, the tracker's and both PPIRs' records
    exact; all three lock, so both followers get a PPIR result."""
    w, h = 128, 96
    raw, _ = scene_frames(w, h)
    r = run_tracking(sim, TRACK, chain(w, h), raw[:1], tmp_path, timing=CHAIN_TIMING)
    assert r["err"] == 0
    rows = [r["records"][f"tracker-r{i}"]["rows"][0] for i in range(3)]
    assert [x["locked"] for x in rows] == [1, 1, 1]
    assert r["records"]["ppir-f1-ratio"]["records"] == 1
    assert r["records"]["ppir-f2-dist"]["records"] == 1


@pytest.mark.icarus_slow
def test_chain_rendered_sequence(sim, tmp_path):
    """128x96 rendered sequence (docked, moved, partly out of frame, no robot) through
    camera -> ... -> tracker -> 2 x PPIR: every tap, the marks, the tracker's and the PPIR's
    records exact (Verilator in the default run, 2.5 CPU-s; Icarus 13 CPU-s, under make
    slow); all three lock, PPIR results for both followers while they are tracked."""
    w, h = 128, 96
    raw, _ = scene_frames(w, h)
    r = run_tracking(sim, TRACK, chain(w, h), raw, tmp_path, timing=CHAIN_TIMING)
    assert r["err"] == 0
    assert r["group0"]["taps"] == ["cam_rx", "colour_disc", "demosaic", "noise_filter",
                                   "tracker"]
    rec = r["records"]
    assert [x["locked"] for x in rec["tracker-r1"]["rows"]] == [1, 1, 1, 1]
    assert rec["ppir-f1-ratio"]["records"] >= 2 and rec["ppir-f2-dist"]["records"] >= 2
    assert all(x["rh"] > 0 for x in rec["ppir-f1-ratio"]["rows"])   # beside the leader


@pytest.mark.icarus_slow
def test_chain_random_raw(sim, tmp_path):
    """128x96, two frames of random raw Bayer data (every band and colour difference at the
    colour discrimination: marks everywhere) with a blue rectangle in each dock, through
    camera -> ... -> tracker -> 2 x PPIR: every tap, the marks, the tracker's and both
    PPIRs' records exact. All three lock in frame 0 and their windows take in the marks
    around them, so in frame 1 the labels are 37 and 38 rows long (a length's bit 5 set, as
    no rendered scene at this size has it). Verilator in the default run, Icarus in make
    slow; make mutate: track (a settings bit of colour_disc's top band, a bit of one robot's
    length crossed into another's on the way to ppir_meas)."""
    w, h = 128, 96
    yy, xx = np.mgrid[0:h, 0:w]
    blue_site = (yy % 2 == 1) & (xx % 2 == 0)                  # GRBG: B on odd rows

    def raw_frame(seed):
        f = np.random.default_rng(seed).integers(0, 4096, (h, w)).astype(np.int64)
        for x0, x1, y0, y1 in ((15, 25, 78, 88), (55, 65, 78, 88), (100, 110, 56, 95)):
            box = (xx >= x0) & (xx <= x1) & (yy >= y0) & (yy <= y1)
            f[box] = np.where(blue_site[box], 3500, 300)
        return f
    raw = np.stack([raw_frame(1), raw_frame(2)])
    r = run_tracking(sim, TRACK, chain(w, h), raw, tmp_path, timing=CHAIN_TIMING)
    assert r["err"] == 0
    rec = r["records"]
    assert [x["locked"] for x in rec["tracker-r2"]["rows"]] == [1, 1]
    assert [x["l"] for x in rec["tracker-r2"]["rows"]][1] >= 32
    assert rec["ppir-f1-ratio"]["records"] == 2 and rec["ppir-f2-ratio"]["records"] == 2


@pytest.mark.icarus_slow
def test_chain_follower_ahead_and_a_tall_label(sim, tmp_path):
    """128x96, two clean frames of blue rectangles on a dark ground: all three lock in their
    docks; in frame 1 robot 1 (20 columns wide: a width's bit 4) has moved up out of line
    with the leader (its marks rows apart from the leader's: d' = 5 rows, so Rv > 0) and
    robot 2's label has grown to 34 rows (a length's bit 5). Every tap and record exact. Verilator in the default run,
    Icarus in make slow; make mutate: track (robot 2's length crossed into robot 1's on the
    way to ppir_meas shows only through Rv, which needs d' > 0) and track_core (robot 1's
    width on its way to ppir_meas, read as the follower's x0' when not in the triangle case)."""
    w, h = 128, 96
    yy, xx = np.mgrid[0:h, 0:w]
    blue_site = (yy % 2 == 1) & (xx % 2 == 0)                  # GRBG: B on odd rows

    def raw_frame(boxes):
        f = np.full((h, w), 300, np.int64)
        for x0, x1, y0, y1 in boxes:
            box = (xx >= x0) & (xx <= x1) & (yy >= y0) & (yy <= y1)
            f[box] = np.where(blue_site[box], 3500, 300)
        return f
    raw = np.stack([raw_frame([(15, 25, 78, 88), (50, 69, 78, 88), (100, 110, 72, 95)]),
                    raw_frame([(15, 25, 78, 88), (50, 69, 62, 72), (100, 110, 60, 95)])])
    model = chain(w, h)
    r = run_tracking(sim, TRACK, model, raw, tmp_path, timing=CHAIN_TIMING)
    assert r["err"] == 0
    pins = dict(tm.ppir_inputs(r["results"][1], model.stages[-1].settings))
    assert pins[0].d > 0 and r["results"][1].robots[2]["l"] >= 32
    assert r["results"][1].robots[1]["w"] & 16 and pins[0].s > 0 and not pins[0].triangle
    assert r["records"]["ppir-f1-ratio"]["records"] == 2


# the chain's settings ports away from their defaults (test_chain_settings_and_a_restart):
# colour_disc's blue band 1 tolerance 256 (bit 7 clear, set in the default 384), green's
# skip-blue rule on; both followers' triangle flags; the leader's docking area in the middle,
# robot 1's on its left, robot 2's from column 88 (bit 3 set, clear in the default 85) and
# row 80 (bit 4 set, clear in the default 72); the lock threshold 104 (bits 6 set, 2 clear:
# 106 marks lock, one bit off it would not)
SETTINGS_CD = {"green_skip_b": True, "blue_tol": (160, 256, 512, 640)}
SETTINGS_TRK = {"ppir_tri": (1, 1), "lock_thr": 104,
                "docks": ((42, 84, 72, 95), (0, 41, 72, 95), (88, 127, 80, 95))}


@pytest.mark.icarus_slow
def test_chain_settings_and_a_restart(sim, tmp_path):
    """128x96, the chain's settings ports driven with values other than their defaults
    (SETTINGS_CD, SETTINGS_TRK) through four frames, every tap and record exact: rows 0..29
    random raw data (every colour band: the colour settings change marks there), the robots
    blue rectangles on a dark ground below, robot 1 left of the leader (its lateral gap from
    the leader's xmin, whose bit 2 is clear). Frame 0 docked (robot 1 a few marks above the
    lock threshold) (robot 2's marks straddle its
    area's first rows); frame 1 the leader a few rows down, both followers up, out of line
    with it (d' > 0, robot 2's label 8..15 rows long: a length's bit 3); frame 2 robot 1 gone (lost) while the
    leader and robot 2 are tracked (robot 2's PPIR alone runs); a tracking restart
    (trk_rst_i) in the blanking before frame 3, docked again. Verilator in the default run,
    Icarus in make slow; make mutate: track (settings bits stuck, a dock row's and a dock
    column's bits crossed, the restart cut off) and track_core (robot 2's length crossed into robot 1's, a triangle
    flag stuck, the lost flags crossed, follower 2's lengths off on the way to its PPIR, the
    leader's xmin on its way to ppir_meas, the lock threshold's bits crossed)."""
    from tb import scenes as S
    w, h = 128, 96
    yy, xx = np.mgrid[0:h, 0:w]
    blue_site = (yy % 2 == 1) & (xx % 2 == 0)                  # GRBG: B on odd rows

    def raw_frame(boxes, seed):
        f = np.full((h, w), 300, np.int64)
        f[:30] = np.random.default_rng(seed).integers(0, 4096, (30, w))
        for x0, x1, y0, y1 in boxes:
            box = (xx >= x0) & (xx <= x1) & (yy >= y0) & (yy <= y1)
            f[box] = np.where(blue_site[box], 3500, 300)
        return f
    # (a window reaches 8 rows beyond the last box: the moves stay inside it)
    docked = [(49, 59, 78, 88), (15, 25, 78, 88), (100, 110, 80, 90)]
    lead, up1, up2 = (49, 59, 84, 94), (15, 25, 72, 82), (100, 110, 73, 82)
    raw = np.stack([raw_frame(docked, 1), raw_frame([lead, up1, up2], 2),
                    raw_frame([lead, up2], 3), raw_frame(docked, 4)])
    timing = {**CHAIN_TIMING, "vblank": 6 * w}
    resets = S.reset_clocks([0, 0, 0, 1], timing, w, h)
    settings = {**tm.defaults(w, h), **SETTINGS_TRK}
    model = Chain(Demosaic("GRBG", "linear"), ColourDisc(**SETTINGS_CD),
                  NoiseFilter(("green", "blue")), tm.Tracker(w, h, settings))
    # the settings matter on these frames: each changes the model's colour marks
    dm = Demosaic("GRBG", "linear")
    rgb = dm.pack(dm.values(raw[:1])).astype(np.int64)
    for kw in ({"green_skip_b": False}, {"blue_tol": (160, 384, 512, 640)}):
        a = ColourDisc(**SETTINGS_CD).values(rgb)
        b = ColourDisc(**{**SETTINGS_CD, **kw}).values(rgb)
        assert (a != b).any(), kw
    r = run_tracking(sim, TRACK, model, raw, tmp_path, timing=timing, reset_at=resets)
    assert r["err"] == 0
    res = r["results"]
    assert [x["locked"] for x in res[0].robots] == [1, 1, 1]
    counts = [x["count"] for x in res[0].robots]
    assert settings["lock_thr"] < min(counts) <= settings["lock_thr"] + 4, counts
    lead_r, fol1 = res[1].robots[0], res[1].robots[1]
    assert fol1["xmax"] < lead_r["xmin"] and not lead_r["xmin"] & 4, (lead_r, fol1)
    pins = [dict(tm.ppir_inputs(x, settings)) for x in res]
    assert pins[1][0].d > 0 and pins[1][1].d > 0 and pins[1][1].s > 0, pins[1]
    assert res[1].robots[2]["l"] & 8, res[1].robots[2]
    assert res[2].robots[1]["lost"] == 1 and list(pins[2]) == [1], (res[2].robots, pins[2])
    # the restart: frame 3 locks from the docks; without it the model's frame 3 differs
    assert [x["locked"] for x in res[3].robots] == [1, 1, 1] and not res[3].robots[1]["lost"]
    no_restart = expected_results(TRACK, model, raw, Path(r["run_dir"]), False)
    assert no_restart[:3] == res[:3] and no_restart[3].robots != res[3].robots
    rec = r["records"]
    assert rec["ppir-f1-ratio"]["records"] == 3 and rec["ppir-f2-ratio"]["records"] == 4


@pytest.mark.full
@pytest.mark.timeout(3600)
def test_chain_full_frame_1280x1024(sim, tmp_path):
    """One full frame of three docked robots through the whole tracking chain, every tap and
    record scored. On Icarus it is in make slow: the default run's one Icarus full frame is
    the longest chain's, the chip's (tests/test_chip.py::test_rtl_chip_full_frame), which holds
    this chain; the detection chain's and the demosaicker's are in make slow too."""
    w, h = 1280, 1024
    rd = scene(w, h, dock_centres(w, h))
    r = run_tracking(sim, TRACK, chain(w, h), rd.bayer("GRBG")[None], tmp_path, mon_in=True,
                     max_frames=1, timing=FULL_TIMING)
    rows = [r["records"][f"tracker-r{i}"]["rows"][0] for i in range(3)]
    assert [x["locked"] for x in rows] == [1, 1, 1]
    assert r["records"]["ppir-f1-ratio"]["records"] == 1
