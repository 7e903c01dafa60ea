"""The closed loop (models/loop.py), `ubibot demo` and its report (scripts/demo_report.py).

Until the chip is in the loop, the engine here is a stand-in that plays given commands through
the RC-5 transmitter's golden model (models/rc5.py, equal to rtl/rc5_tx.v in tests/test_rc5.py):
it checks the loop's timing, the IR path into the room (decoded by the independent receiver
model), determinism, the metrics' geometry, the report and the CLI's input errors. It is not
a controller.
"""
from __future__ import annotations

import copy
import json
import math
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from models import loop as L
from models import rc5
from models.room import ScenarioError

ROOT = Path(__file__).resolve().parents[1]

# a small, short scenario: 64x48 pixels (labels about 3 x 2 px: enough for the loop's own
# checks; no detection is run here)
SMALL = copy.deepcopy(L.DEMO_SCENARIO)
SMALL["camera"].update(width_px=64, height_px=48, focal_mm=8.0)
for _r, (_x, _y) in zip(SMALL["robots"], ((150.0, 55.0), (190.0, 38.0), (110.0, 38.0))):
    _r.update(x_cm=_x, y_cm=_y)
SMALL["duration_s"] = 1.5


# the chip in the loop at a small size: 64x48 through a 24 mm lens (labels about 8 x 5 px, 20
# blue marks: the tracker locks in frame 0), the robots close together; the formation
# controller in the chip decides: every robot is sent stop and its speed at the start, the
# right follower initialises first (its SBALA turns, then straight) and moves inside the run
TINY = copy.deepcopy(L.DEMO_SCENARIO)
TINY["camera"].update(width_px=64, height_px=48, focal_mm=24.0)
for _r, (_x, _y) in zip(TINY["robots"], ((150.0, 88.0), (165.0, 68.0), (135.0, 68.0))):
    _r.update(x_cm=_x, y_cm=_y)
TINY_FRAMES = 40          # the first commands act after the reaction delay (10..17 frames)


class ScriptEngine:
    """Plays ``script`` = {frame: [(robot, command name), ...]} through models.rc5: each
    press is the transmitter's ``send`` on clock 10 of its frame; the IR pin (the modulated
    output) is cut into the loop's frames."""

    def __init__(self, loop: L.ClosedLoop, script: dict):
        t = loop.timing
        self.n = t.frame_clocks
        self.f = 0
        self.sent: list[list[int]] = []
        self.ir = []
        for r in range(3):
            ev = [rc5.Press(f * self.n + 10, "send", rc5.command_index(c))
                  for f, cmds in sorted(script.items()) for rr, c in cmds if rr == r]
            frames, err = rc5.schedule(ev, 0, loop.frames * self.n, t.rc5)
            assert not err
            self.sent.append([w for _, w in frames])
            clk, val = rc5.edges(frames, t.rc5)
            ir = val & 1
            keep = ir != np.concatenate([[0], ir[:-1]])
            self.ir.append((clk[keep], ir[keep]))

    def frame(self, bayer):
        assert bayer.dtype == np.uint16 and bayer.ndim == 2
        lo, hi = self.f * self.n, (self.f + 1) * self.n
        out = []
        for clk, lv in self.ir:
            k = (clk >= lo) & (clk < hi)
            out.append((clk[k] - lo, lv[k]))
        self.f += 1
        return SimpleNamespace(ir=out, records=None, overlay=None)


def run_script(sc, script, **kw):
    lp = L.ClosedLoop(sc, **kw)
    eng = ScriptEngine(lp, script)
    lp.run(eng)
    return lp, eng


# ------------------------------------------------------------------ timing
@pytest.mark.parametrize("w, h, fps", [(64, 48, 34), (160, 128, 34), (320, 256, 17),
                                       (1280, 1024, 34)])
def test_a_frame_lasts_one_over_fps_and_rc5_is_at_its_physical_values(w, h, fps):
    t = L.loop_timing(w, h, fps)
    c = t.camera
    assert t.frame_clocks == (t.gap + c.fv_pre + h * w + (h - 1) * c.hblank + c.fv_post
                              + c.vblank)
    assert t.frame_clocks == t.chip.period(w, h)          # the chip's frame, GAP included
    assert t.seconds(1, 0) == pytest.approx(1 / fps, rel=1e-12)
    assert t.seconds(0, t.frame_clocks) == pytest.approx(1 / fps, rel=1e-12)
    assert t.frame_clocks / t.clk_hz == pytest.approx(1 / fps, rel=1e-12)
    r = t.rc5
    # rounding to whole clocks: the carrier within half a clock of 36 kHz's period
    assert abs(r.CARRIER_CLKS - t.clk_hz / 36e3) <= 0.5
    assert abs(r.HALF_BIT_CLKS - t.clk_hz * 889e-6) <= 0.5
    assert abs(r.REPEAT_CLKS - t.clk_hz * 113.778e-3) <= 0.5
    assert 30e3 < t.clk_hz / r.CARRIER_CLKS < 40e3


# ------------------------------------------------------------------ the IR path
def test_commands_reach_the_robots_through_the_receiver_at_the_frame_end():
    """Every frame the transmitter model sends is decoded once by the room's receiver (its
    word in the log), a new toggle is a command, and the robot moves only after it: the
    leader starts straight, then stops; the followers get nothing and stay put."""
    script = {0: [(0, "straight")], 20: [(0, "stop")]}
    lp, eng = run_script(SMALL, script)
    log = lp.command_log()
    got = [int(e["detail"].split()[0], 16) for e in log if e["robot"] == "leader"]
    assert got == eng.sent[0] and len(got) == 2
    assert [e["event"] for e in log] == ["command", "command"]
    # the first frame starts on edge 11 (send on clock 10 -> pending from 11); its first
    # mark (a 1 starts with a space) is the first carrier pulse from offset H on, seen on
    # clock S + k + EDGE_LATENCY; the receiver gives the command 27 half bits after it
    t = lp.timing
    H, P, M = t.rc5.HALF_BIT_CLKS, t.rc5.CARRIER_CLKS, t.rc5.MARK_CLKS
    k0 = next(k for k in range(H, H + P) if k % P < M)
    first_mark = 11 + rc5.EDGE_LATENCY + k0
    assert log[0]["t"] == pytest.approx(first_mark / t.clk_hz + 27 * 889e-6, abs=1e-6)
    p = lp.pose_array()
    moved = np.hypot(*(p[:, 0, :2] - p[0, 0, :2]).T)
    # the reaction delay is 0.3..0.5 s: nothing before 0.3 s after the command
    k_cmd = int(math.floor(log[0]["t"] * t.fps))
    assert np.all(moved[:k_cmd + int(0.3 * t.fps)] < 0.2)
    assert moved[-1] > 3.0
    assert np.allclose(p[:, 1:, :2], p[0, 1:, :2], atol=0.5)


def test_a_repeated_word_is_not_a_new_command():
    """The same command twice is two key presses (toggle flips): two commands. The held-key
    case (same toggle) is the room's (tests/test_room.py)."""
    lp, eng = run_script(SMALL, {0: [(1, "left")], 8: [(1, "left")]})
    ev = [e for e in lp.command_log() if e["robot"] == "right"]
    assert [e["event"] for e in ev] == ["command", "command"]
    assert (eng.sent[1][0] ^ eng.sent[1][1]) == 0x0800


def test_same_seed_same_run_other_seed_other_noise():
    script = {0: [(0, "straight"), (1, "left"), (2, "right")]}
    a, _ = run_script(SMALL, script)
    b, _ = run_script(SMALL, script)
    assert np.array_equal(a.pose_array(), b.pose_array())
    assert a.command_log() == b.command_log()
    sc = copy.deepcopy(SMALL)
    sc["seed"] = 2
    c, _ = run_script(sc, script)
    assert not np.array_equal(a.pose_array(), c.pose_array())


def test_apply_refuses_edges_outside_the_frame_and_out_of_order():
    lp = L.ClosedLoop(SMALL)
    lp.next_frame()
    n = lp.timing.frame_clocks
    bad = SimpleNamespace(ir=[(np.array([n]), np.array([1])), ([], []), ([], [])])
    with pytest.raises(ValueError, match="inside the frame"):
        lp.apply(bad)
    with pytest.raises(ValueError, match="inside the frame"):
        lp.apply(SimpleNamespace(ir=[(np.array([5, 5]), np.array([1, 0])), ([], []), ([], [])]))
    lp2 = L.ClosedLoop(SMALL)
    with pytest.raises(RuntimeError, match="before next_frame"):
        lp2.apply(SimpleNamespace(ir=[([], [])] * 3))


# ------------------------------------------------------------------ geometry and metrics
def test_leader_frame_and_targets_by_hand():
    """A leader at (100, 100) facing +x: a robot at (100, 76) is 24 cm to its right; one at
    (76, 100) 24 cm behind it."""
    ld = np.array([100.0, 100.0, 0.0])
    assert np.allclose(L.leader_frame(ld, np.array([100.0, 76.0, 0.0])), [0, 24])
    assert np.allclose(L.leader_frame(ld, np.array([76.0, 100.0, 0.0])), [-24, 0])
    ld = np.array([0.0, 0.0, math.pi / 2])                # facing +y: right is +x
    assert np.allclose(L.leader_frame(ld, np.array([24.0, 0.0, 0.0])), [0, 24])
    assert L.targets("line", 24.0, 48.0) == [(0.0, 24.0), (0.0, -24.0)]
    assert L.targets("column", 24.0, 48.0) == [(-24.0, 0.0), (-48.0, 0.0)]
    assert L.targets("wedge", 24.0, 30.0) == [(-30.0, 24.0), (-30.0, -24.0)]


def test_metrics_of_a_team_driving_straight_in_line():
    """All three robots placed in the line, all sent straight at once: the formation holds
    from the start within the reaction delays' spread (0.3..0.5 s at 10 cm/s: 2 cm) plus the
    pose noise (the heading's random walk, about 2.5 deg over the run, seen at 24 cm and
    over the path: about 1.5 cm); no contact, nobody leaves."""
    sc = copy.deepcopy(SMALL)
    sc["robots"][1].update(x_cm=174.0, y_cm=55.0)
    sc["robots"][2].update(x_cm=126.0, y_cm=55.0)
    sc["duration_s"] = 2.5
    lp, _ = run_script(sc, {0: [(0, "straight"), (1, "straight"), (2, "straight")]})
    m = L.metrics(lp)
    assert m["established_s"] == 0.0
    p = lp.pose_array()[-1]
    for k, f in ((1, "right"), (2, "left")):
        assert m["followers"][f]["max_cm"] <= 4.0
        # heading noise: 0.002 rad per 5 ms step, about 3.6 deg (1 sigma) between two robots
        dh = math.degrees(p[k, 2] - p[0, 2])
        assert m["followers"][f]["final_heading_error_deg"] == pytest.approx(dh, abs=0.01)
        assert abs(dh) < 15
    assert m["contacts"] == 0 and m["left_room"] == 0
    assert m["ir"]["leader"]["commands"] == 1
    assert m["ir_commands_per_s"] == pytest.approx(3 / lp.t, rel=1e-3)


def test_contacts_and_leaving_the_room_are_counted():
    """The left follower is turned towards the leader and driven into it; the right one
    leaves the room through its right wall."""
    sc = copy.deepcopy(SMALL)
    sc["room"]["width_cm"] = 200.0
    sc["robots"][2].update(x_cm=132.0, y_cm=55.0, heading_deg=0.0, speed_cm_s=15)
    sc["robots"][1].update(x_cm=187.0, y_cm=40.0, heading_deg=0.0, speed_cm_s=15)
    sc["duration_s"] = 2.0
    lp, _ = run_script(sc, {0: [(1, "straight"), (2, "straight")]})
    m = L.metrics(lp)
    assert m["contacts"] == 1 and lp.contacts()[0]["robots"] == ["leader", "left"]
    assert m["left_room"] == 1 and lp.outside()["right"]["left_room_s"] is not None


def test_progress_file(tmp_path, monkeypatch):
    p = tmp_path / "progress.json"
    monkeypatch.setenv(L.PROGRESS_ENV, str(p))
    lp, _ = run_script(SMALL, {})
    assert json.loads(p.read_text()) == {"frames": lp.frames, "of": lp.frames, "t": lp.t}


# ------------------------------------------------------------------ scenarios
BAD_SCENARIOS = [  # (id, change, words the message must hold)
    ("unknown-field", lambda s: s.update(colour="red"), ["scenario.colour", "unknown field",
                                                        "formation"]),
    ("unknown-robot-field", lambda s: s["robots"][1].update(wheels=2),
     ["robots[1].wheels", "unknown field"]),
    ("outside-room", lambda s: s["robots"][2].update(x_cm=-20.0),
     ["robots[2].x_cm", "outside the room"]),
    ("impossible-speed", lambda s: s["robots"][0].update(speed_cm_s=11),
     ["robots[0].speed_cm_s", "not an Eyebot speed"]),
    ("outside-picture", lambda s: s["robots"][0].update(y_cm=250.0),
     ["robots[0]", "not inside the camera"]),
    ("shape", lambda s: s["formation"].update(shape="circle"), ["formation.shape", "circle"]),
    ("formation-field", lambda s: s["formation"].update(gap=3), ["formation.gap", "unknown"]),
    ("spacing", lambda s: s["formation"].update(spacing_labels=0.5),
     ["formation.spacing_labels", "outside"]),
    ("register", lambda s: s.update(registers={"fc_nope": 1}), ["registers.fc_nope",
                                                                "unknown register"]),
    ("register-value", lambda s: s.update(registers={"cd_mode": 2}),
     ["registers.cd_mode", "0..1"]),
    ("fps", lambda s: s.update(fps=0), ["scenario.fps", "outside"]),
]


@pytest.mark.parametrize("case, change, words", BAD_SCENARIOS, ids=[b[0] for b in BAD_SCENARIOS])
def test_bad_scenarios_name_the_field(case, change, words):
    sc = copy.deepcopy(L.DEMO_SCENARIO)
    change(sc)
    with pytest.raises(ScenarioError) as e:
        L.check_scenario(sc)
    msg = str(e.value)
    assert "\n" not in msg
    assert all(w in msg for w in words), msg


def test_the_demo_scenario_is_valid_and_docks_hold_the_labels():
    sc = L.check_scenario(L.DEMO_SCENARIO)
    lp = L.ClosedLoop(sc, frames=1)
    r = lp.room.render(0)
    for (x0, y0, x1, y1), t in zip(lp.docks, r.truth):
        e = t.disc_extent
        assert x0 <= e.umin and e.umax <= x1 and y0 <= e.vmin and e.vmax <= y1
    s = lp.settings                 # writes over the frame-size defaults: the docks
    for k, (x0, y0, x1, y1) in enumerate(lp.docks):
        assert s[f"dock{k}_p0"] == (y0 << 16) | x0 and s[f"dock{k}_p1"] == (y1 << 16) | x1
    w = L.chip_settings(L.check_scenario(L.scenario_for("wedge")))
    assert w["fc_formation"] == 2


# ------------------------------------------------------------------ the CLI
def ubibot(*args, **kw):
    return subprocess.run([sys.executable, "-m", "ubibot", *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120, **kw)


@pytest.mark.parametrize("case", ["unknown-field", "outside-room", "impossible-speed",
                                  "not-json"])
def test_demo_bad_scenario_is_exit_2_and_writes_nothing(tmp_path, case):
    if case == "not-json":
        text = "{robots: 3"
        words = ["not JSON"]
    else:
        sc = copy.deepcopy(L.DEMO_SCENARIO)
        change, words = {b[0]: (b[1], b[2]) for b in BAD_SCENARIOS}[case]
        change(sc)
        text = json.dumps(sc)
    f = tmp_path / "sc.json"
    f.write_text(text)
    r = ubibot("demo", "--scenario", f, "--out", tmp_path / "out", "--engine", "model")
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ubibot demo: "), r.stderr
    assert all(w in lines[0] for w in words if not w.startswith("scenario")), lines
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sc.json"]


def test_report_of_a_scripted_run(tmp_path):
    """The report writer on a stand-in run: every file, the page links each, metrics.json
    is the run's metrics; written into a temporary folder and renamed (nothing else left)."""
    from scripts import demo_report
    lp, _ = run_script(SMALL, {0: [(0, "straight")], 10: [(1, "left")]}, keep_pictures=2)
    out = tmp_path / "rep"
    page = demo_report.write(out, lp, {"engine": "script", "wall_s": 0.1})
    names = sorted(p.name for p in out.iterdir())
    assert page == out / "index.html"
    for n in demo_report.FILES:
        assert n in names, n
        if n != "index.html":
            assert n in page.read_text(), n
    assert json.loads((out / "metrics.json").read_text()) == json.loads(
        json.dumps(L.metrics(lp)))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    from PIL import Image
    with Image.open(out / "monitor.gif") as im:
        assert im.n_frames == len(lp.pictures) and im.size == (64 * 5, 48 * 5 + 16)
    log = (out / "commands.csv").read_text().splitlines()
    assert len(log) == 1 + len(lp.command_log()) and "straight" in log[1]


def test_report_folder_is_atomic(tmp_path):
    """A failure while writing leaves nothing (not even the temporary folder); an earlier
    report is replaced only when the new one is complete."""
    from scripts.demo_report import AtomicFolder
    out = tmp_path / "rep"
    with pytest.raises(KeyboardInterrupt):
        with AtomicFolder(out) as d:
            (d / "index.html").write_text("half")
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []
    with AtomicFolder(out) as d:
        (d / "index.html").write_text("one")
    with pytest.raises(RuntimeError):
        with AtomicFolder(out) as d:
            (d / "index.html").write_text("two")
            raise RuntimeError("failed")
    assert (out / "index.html").read_text() == "one"
    with AtomicFolder(out) as d:
        (d / "index.html").write_text("three")
    assert (out / "index.html").read_text() == "three"
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]


# ------------------------------------------------------------------ the chip in the loop
def model_run(sc, frames, **kw):
    lp = L.ClosedLoop(sc, frames=frames, **kw)
    eng = L.model_engine(lp)
    outs = []
    while not lp.done:
        o = eng.frame(lp.next_frame())
        outs.append(o)
        lp.apply(o)
    return lp, outs


@pytest.mark.icarus_slow          # Icarus: about 7 s a frame of the whole chip at 64x48
def test_rtl_in_the_loop_equals_model_in_the_loop(sim, tmp_path):
    """The same scenario with the chip's RTL in the loop (tb/chip: every frame's stages and
    records scored against models/chip.py by the bench) and with its golden models: the same
    ChipOut in every frame (IR pins included), so the same decoded command sequence and the
    same trajectories; the commands reach the robots and move them inside the run."""
    lp_m, want = model_run(TINY, TINY_FRAMES)
    lp_r, got = L.run_rtl(L.ClosedLoop(TINY, frames=TINY_FRAMES), sim, tmp_path)
    assert len(got) == len(want) == TINY_FRAMES
    for k, (a, b) in enumerate(zip(got, want)):
        assert a.diff(b) is None, f"frame {k}: {a.diff(b)}"
    assert lp_r.command_log() == lp_m.command_log()
    assert np.array_equal(lp_r.pose_array(), lp_m.pose_array())
    log = lp_m.command_log()
    assert {e["robot"] for e in log if e["event"] == "command"} == {"leader", "right", "left"}
    assert not [e for e in log if e["event"] == "rejected"]
    assert [r["locked"] for r in want[0].records["tracker"]["robots"]] == [1, 1, 1]
    p = lp_m.pose_array()
    moved = np.hypot(*(p[-1, :, :2] - p[0, :, :2]).T)
    assert moved[1] > 2.0, moved                  # the right follower's initialisation
    assert want[-1].records["formation"][1]["phase"] == "init"


def test_demo_model_engine_through_the_cli(tmp_path):
    """`ubibot demo --engine model` on a small scenario: exit 0, progress lines, the page's
    path printed, every report file in --out, nothing else beside it."""
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(TINY))
    out = tmp_path / "demo"
    r = ubibot("demo", "--scenario", f, "--engine", "model", "--out", out, "--frames", 12)
    assert r.returncode == 0, r.stderr + r.stdout
    from scripts.demo_report import FILES
    assert "frame 12/12, 0.4 of 0.4 simulated s" in r.stdout, r.stdout
    assert str(out / "index.html") in r.stdout.strip().splitlines()[-1]
    for n in FILES:
        assert (out / n).exists(), n
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demo", "tiny.json"]
    m = json.loads((out / "metrics.json").read_text())
    assert m["frames"] == 12 and m["ir"]["leader"]["commands"] >= 1
