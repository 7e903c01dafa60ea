"""The room simulator (models/room.py): scenario checks, IR commands decoded by the receiver
model and applied after the reaction delay, determinism from the seed, the camera's view of the
poses."""
from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

from models import rc5
from models.room import DEFAULT_SCENARIO, Room, ScenarioError, check_scenario, load_scenario

F = 288e3                                     # the transmitter model's (scaled) clock
T = rc5.Timing.physical(F, 36000, repeat_ms=55)


def _sc(**kw):
    s = copy.deepcopy(DEFAULT_SCENARIO)
    s.update(kw)
    return s


def ir_edges(presses: list[tuple[float, str]], toggle0: int = 0, repeat: int = 0):
    """The pin of the transmitter model: (seconds, levels) for commands sent at the given
    times (one frame each, toggle alternating from ``toggle0``; ``repeat`` extra frames of the
    last one, same toggle, one repeat interval apart)."""
    frames = []
    tog = toggle0
    for ts, name in presses:
        frames.append((int(round(ts * F)), rc5.word(rc5.command_index(name), tog)))
        tog ^= 1
    s, w = frames[-1]
    frames += [(s + (k + 1) * T.REPEAT_CLKS, w) for k in range(repeat)]
    c, v = rc5.edges(frames, T)
    return c / F, v & 1


# a frame is complete 28 half bits after its start (the first mark rises after one)
FRAME_S = (rc5.EDGE_LATENCY + T.HALF_BIT_CLKS) / F + 27 * 889e-6


# ------------------------------------------------------------------ scenario checks
@pytest.mark.parametrize("mutate,msg", [
    (lambda s: s.update(colour="red"), r"scenario\.colour: unknown field"),
    (lambda s: s["robots"][1].update(spead=10), r"robots\[1\]\.spead: unknown field"),
    (lambda s: s["room"].update(height_cm=3), r"room\.height_cm: unknown field"),
    (lambda s: s["robots"][0].update(x_cm=-20.0), r"robots\[0\]\.x_cm: -20 cm .*outside the room"),
    (lambda s: s["robots"][2].update(y_cm=297.0), r"robots\[2\]\.y_cm: 297 cm .*outside the room"),
    (lambda s: s["robots"][1].update(speed_cm_s=11), r"robots\[1\]\.speed_cm_s: 11 cm/s is not "
                                                     r"an Eyebot speed \(5, 7, 10, 12, 15\)"),
    (lambda s: s["robots"][1].update(speed_cm_s=True), r"robots\[1\]\.speed_cm_s: expected a number"),
    (lambda s: s["robots"].pop(), r"robots: expected a list of 3 robots"),
    (lambda s: s["robots"][2].pop("x_cm"), r"robots\[2\]\.x_cm: missing"),
    (lambda s: s["robots"][2].update(x_cm=152.0, y_cm=42.0), r"robots\[2\]: overlaps robots\[0\]"),
    (lambda s: s["robots"][2].update(name="leader"), r"robots: names repeat"),
    (lambda s: s["camera"].update(width_px=161), r"camera\.width_px: 161 is odd"),
    (lambda s: s.update(fps=0), r"scenario\.fps: 0 is outside"),
    (lambda s: s["robots"][0].update(heading_deg=float("nan")), r"heading_deg: nan is not finite"),
])
def test_bad_scenarios_name_the_field(mutate, msg):
    s = _sc()
    mutate(s)
    with pytest.raises(ScenarioError, match=msg):
        check_scenario(s)


def test_scenario_file(tmp_path):
    p = tmp_path / "sc.json"
    p.write_text(json.dumps(DEFAULT_SCENARIO))
    assert load_scenario(p)["robots"][0]["name"] == "leader"
    p.write_text("{\"seed\": 1,")
    with pytest.raises(ScenarioError, match=r"sc\.json: not JSON"):
        load_scenario(p)
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "none.json")
    s = _sc()
    del s["camera"], s["seed"]
    s["robots"][0].pop("speed_cm_s")
    c = check_scenario(s)                                  # defaults filled in
    assert c["seed"] == 1 and c["robots"][0]["speed_cm_s"] == 10.0
    assert c["camera"]["x_cm"] == 150.0


# ------------------------------------------------------------------ the IR link
def test_commands_are_decoded_and_applied_after_the_delay():
    room = Room(_sc())
    x0, y0 = room.bots[1].x, room.bots[1].y
    t, lv = ir_edges([(0.10, "speed_15"), (0.20, "straight")])
    room.ir(1, t, lv)
    for _ in range(34 * 3):
        room.step(1 / 34)
    ev = [e for e in room.log if e[1] == "right"]
    assert [e[2] for e in ev] == ["command", "command"], room.log
    t_straight = ev[1][0]
    assert abs(t_straight - (0.20 + FRAME_S)) < 1e-9
    # then the right follower drove at 15 cm/s from t_straight + delay (0.3..0.5 s)
    b = room.bots[1]
    dist = math.hypot(b.x - x0, b.y - y0)
    lo, hi = 15 * (3.0 - t_straight - 0.5), 15 * (3.0 - t_straight - 0.3)
    assert lo - 0.5 < dist < hi + 0.5, (dist, lo, hi)
    assert b.speed == 15.0 and b.cmd == "straight"
    # it stood still until 0.3 s after the frame and was moving 0.5 s after it
    tr = room.trace[1]
    assert all((x, y) == (x0, y0) for ts, x, y, _ in tr if ts <= t_straight + 0.3)
    assert all((x, y) != (x0, y0) for ts, x, y, _ in tr if ts >= t_straight + 0.5)
    for i in (0, 2):                                     # the others never moved
        r = DEFAULT_SCENARIO["robots"][i]
        assert (room.bots[i].x, room.bots[i].y) == (r["x_cm"], r["y_cm"])


def test_repeats_and_rejected_frames_change_nothing():
    room = Room(_sc())
    t, lv = ir_edges([(0.05, "left")], repeat=2)        # a held key: two repeats
    room.ir(2, t, lv)
    # a corrupted frame after it: 0x3836 = 11 1 00000 110110 with the carrier of its third
    # mark (half bits 5 and 6, 4 half bits after the first mark's start) dropped: a gap
    t2, lv2 = ir_edges([(0.40, "stop")], toggle0=1)
    a = t2[0] + 3.9 * 889e-6
    keep = (t2 < a) | (t2 > a + 2.2 * 889e-6)
    room.ir(2, t2[keep], lv2[keep])
    for _ in range(34):
        room.step(1 / 34)
    kinds = [e[2] for e in room.log]
    assert kinds == ["command", "repeat", "repeat", "rejected"], room.log
    assert room.bots[2].cmd == "left"                    # 'stop' was never accepted


def test_a_frame_split_over_steps_is_decoded_once():
    room = Room(_sc())
    t, lv = ir_edges([(0.01, "straight")])
    mid = len(t) // 2
    room.ir(0, t[:mid], lv[:mid])
    room.step(0.015)                                     # frame not over: nothing decoded
    assert room.log == []
    room.ir(0, t[mid:], lv[mid:])
    room.step(0.1)
    assert [e[2] for e in room.log] == ["command"]


def _run(seed):
    room = Room(_sc(seed=seed))
    for i, name in enumerate(("straight", "left", "right")):
        room.ir(i, *ir_edges([(0.05, "speed_12"), (0.12, name)]))
    for _ in range(68):
        room.step(1 / 34)
    return room


def test_deterministic_from_the_seed():
    a, b, c = _run(3), _run(3), _run(4)
    assert a.trace == b.trace and a.log == b.log
    assert a.trace != c.trace
    assert a.outside() == []


# ------------------------------------------------------------------ the camera
def test_render_shows_the_robots_where_they_are():
    room = _run(5)
    r = room.render(frame=68, noise_sigma=0.0, shot_noise=0.0, supersample=1)
    cam = room.camera()
    assert r.rgb.shape == (128, 160, 3)
    for (x, y, _), tr in zip(room.poses(), r.truth):
        u, v = cam.project(np.array([[x, y, 12.0]]))[0]
        assert np.allclose(tr.centre_uv, (u, v))
        assert tr.in_view
        cu, cv = tr.box_centre_uv
        assert abs(cu - u) < 1.0 and abs(cv - v) < 1.0
        assert tr.disc_mask.sum() > 0
    # the same poses described by hand render the same image
    from models.render import Robot, render
    sc = room.scene(68, noise_sigma=0.0, shot_noise=0.0, supersample=1)
    hand = [Robot(x, y, th) for x, y, th in room.poses()]
    assert np.array_equal(render(type(sc)(**{**sc.__dict__, "robots": hand})).rgb, r.rgb)
