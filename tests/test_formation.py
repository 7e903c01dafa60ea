"""Formation controller (SPEC 10, Yu 2011 ch. 7): models/formation.py against hand-worked cases
and against the room's true poses (scripts/formation_sim.py); rtl/formation.v == the model on
both simulators (tb/formation/).

Stated tolerances of the steering check (true poses, ideal measurements, 160x128 camera of the
room's default scenario): after 5 s of maintenance the line's slot error RMS stays below 8 cm
(1.33 labels) per follower on the seeds checked; docs/formation.md has the figures.
"""
from __future__ import annotations

import copy

import pytest

from models import formation as FM
from models import sbala as S


class Res:
    def __init__(self, robots, ok=True):
        self.ok, self.robots = ok, robots


def box(cx2, cy2, w=8, l=8, locked=1, lost=0):
    """A record with twice-centre (cx2, cy2) and size w x l (w, l even keep it exact)."""
    x0 = (cx2 - (w - 1)) // 2
    y0 = (cy2 - (l - 1)) // 2
    return dict(locked=locked, lost=lost, count=w * l, xmin=x0, xmax=x0 + w - 1, ymin=y0,
                ymax=y0 + l - 1, cx=0, cy=0, w=w, l=l)


# ------------------------------------------------------------------ arithmetic by hand
def test_position_beside_and_behind():
    le = box(200, 200)                     # box 96..103 x 96..103
    fo = box(200 + 64, 200)                # 32 px right: boxes 128..135, gap s' = 24
    # rows overlap (d' = 0): y from centres = 0; x from PPIR: rh + 100
    assert FM.gaps(fo, le) == (0, 24)
    assert FM.position(fo, le, rv=0, rh=300) == (400, 0)
    fo2 = box(200 - 64, 200 + 10)          # left, 5 px lower (10 half pixels)
    # y: 100 * |10| // (8 + 8) = 62, lower in the image -> negative (behind)
    assert FM.position(fo2, le, rv=0, rh=300) == (-400, -62)
    fo3 = box(200 + 4, 200 + 40)           # overlapping columns, 20 px lower: d' = 12
    assert FM.gaps(fo3, le) == (12, 0)
    assert FM.position(fo3, le, rv=150, rh=0) == (100 * 4 // 16, -250)


def test_along_the_leader():
    # straight up (m 2000, h8m = 16000): 800 ahead -> (800 * 800 + 8000) // 16000 = 40, 800
    assert FM.along(800, 2000, 0, 0) == (40, 800)
    assert FM.along(-800, 2000, 0, 0) == (-40, -800)
    # 45 deg (m 100, h8m = hyp(800, 800) = 1100): 400 -> (320000 + 550) // 1100 = 291
    assert FM.along(400, 100, 0, 0) == (291, 291)
    assert FM.along(400, 100, 1, 0) == (-291, 291)


def test_shape_table():
    assert FM.follower_offsets(0, 400, 800) == [(400, 0), (-400, 0)]
    assert FM.follower_offsets(1, 400, 800) == [(0, -400), (0, -800)]
    assert FM.follower_offsets(2, 400, 800) == [(400, -800), (-400, -800)]
    assert FM.follower_offsets(3, 400, 800) == [(400, 0), (0, -400)]
    assert FM.follower_offsets(4, 400, 800) == [(400, -400), (0, -800)]


def test_heading_from_displacement():
    f = FM.Formation(dict(head_min=50))
    le, r1, r2 = box(200, 200), box(264, 200), box(136, 200)
    f.frame(Res([le, r1, r2]), [None, None])
    assert f.heading(0) == (0, 0, 2000)                       # head0 until it moves
    # moves 3 px right (6 half pixels): 0.375 label < 0.5: no heading yet
    f.frame(Res([box(206, 200), r1, r2]), [None, None])
    assert f.rob[0].h_ok == 0
    # 5 px right and 5 px up the image: 45 deg, up-right (ny = 0: y up)
    f.frame(Res([box(210, 190), r1, r2]), [None, None])
    assert f.heading(0) == (0, 0, 100)
    # then 8 px down the image (16 half pixels): straight down, ny = 1, m = 2000
    f.frame(Res([box(210, 206), r1, r2]), [None, None])
    assert f.heading(0) == (0, 1, 2000)
    # a non-square label: 4 px right in a 4-wide label = 1 label, 2 px up in an 8-long one:
    # X = 8 * 8, Y = 4 * 4 -> m = 100 * 16 // 64 = 25
    f2 = FM.Formation()
    f2.frame(Res([box(200, 200, 4, 8), r1, r2]), [None, None])
    f2.frame(Res([box(208, 196, 4, 8), r1, r2]), [None, None])
    assert f2.heading(0) == (0, 0, 25)


def test_settings_refused():
    with pytest.raises(ValueError, match="shape"):
        FM.Formation(dict(shape=5))
    with pytest.raises(ValueError, match="spacing"):
        FM.Formation(dict(spacing=1 << 14))
    with pytest.raises(ValueError, match="unknown"):
        FM.Formation(dict(speed=3))
    f = FM.Formation()
    with pytest.raises(ValueError, match="robots"):
        f.frame(Res([box(0, 0)]), [None, None])


# ------------------------------------------------------------------ sequences
def _sim_room():
    from scripts import formation_sim as FSIM
    return FSIM


def test_phases_start_order_and_timing():
    """Initialization in turn (right, then left), ready within one label of A, then the
    starts leader, right (start_gap frames later), left (2 start_gap)."""
    FSIM = _sim_room()
    from models.room import Room
    room = Room(copy.deepcopy(FSIM.SCENARIO))
    cam = room.camera()
    ctl = FM.Formation(dict(enable=1, start_gap=10))
    hist = []
    for k in range(34 * 12):
        res, pp = FSIM.ideal_ppir(FSIM.ideal_records(cam, room.poses()))
        out = ctl.frame(res, pp)
        hist.append(out)
        for i, o in enumerate(out):
            if o["send"] and o["cmd"] < 4:
                room.bots[i].command(FM.MOTIONS[o["cmd"]])
        room.step(1 / 34)
        if out[2]["phase"] == "maintain":
            break
    ph = [[o["phase"] for o in h] for h in hist]
    first = lambda i, p: next(k for k, q in enumerate(ph) if q[i] == p)   # noqa: E731
    assert ph[0] == ["ready", "init", "docking"]
    r_ready, l_init = first(1, "ready"), first(2, "init")
    assert l_init == r_ready                      # the left one starts when the right is ready
    assert hist[r_ready][1]["h_ab"] < 100 and hist[r_ready][1]["motion"] == "stop"
    l_ready = first(2, "ready")
    assert hist[l_ready][2]["h_ab"] < 100
    go = first(0, "maintain")
    assert go == l_ready
    assert first(1, "maintain") == go + 10 and first(2, "maintain") == go + 20
    assert hist[go][0]["motion"] == "straight"
    # during the init of the right follower, the left one never moves
    assert all(h[2]["motion"] == "stop" for h in hist[:l_init + 1])


def test_send_spacing_and_priority():
    FSIM = _sim_room()
    from models.room import Room
    room = Room(copy.deepcopy(FSIM.SCENARIO))
    cam = room.camera()
    ctl = FM.Formation(dict(enable=1, cmd_gap=4))
    last = [None] * 3
    sent = [[], [], []]
    for k in range(34 * 8):
        res, pp = FSIM.ideal_ppir(FSIM.ideal_records(cam, room.poses()))
        out = ctl.frame(res, pp)
        for i, o in enumerate(out):
            if o["send"]:
                assert last[i] is None or k - last[i] >= 4
                last[i] = k
                sent[i].append(o["cmd"])
                if o["cmd"] < 4:
                    room.bots[i].command(FM.MOTIONS[o["cmd"]])
        room.step(1 / 34)
    # frame 0 sends stop, 4 frames later the speed (10 cm/s = command 6) unless a motion
    # change comes first (the right follower starts its initialization at once)
    for i in (0, 2):
        assert sent[i][:2] == [0, 6]
    assert sent[1][0] == 0 and 6 in sent[1] and sent[1][1] in (2, 3)
    assert any(c in (2, 3) for c in sent[1])      # the right follower steered


def test_enable_and_lost_leader():
    le, r1, r2 = box(200, 200), box(264, 200), box(136, 200)
    pp = [dict(rv=0, rh=300), dict(rv=0, rh=300)]
    f = FM.Formation(dict(enable=0, cmd_gap=2))
    for _ in range(6):              # disabled: no command at all, however long
        out = f.frame(Res([le, r1, r2]), pp)
        assert [o["phase"] for o in out] == ["docking"] * 3
        assert [o["send"] for o in out] == [False] * 3
    f.settings.enable = 1
    out = f.frame(Res([le, r1, r2]), pp)
    assert [o["phase"] for o in out] == ["ready", "init", "docking"]
    assert out[0]["send"] and out[0]["cmd"] == 0           # enabled: the stop first
    assert out[2]["send"] and out[2]["cmd"] == 0
    f2 = FM.Formation(dict(enable=1, lost_max=2))
    f2.frame(Res([le, r1, r2]), pp)
    out = f2.frame(Res([le, r1, r2]), pp)
    assert out[1]["ran"] == 1
    # leader lost: no B either; the follower holds its motion for lost_max frames, then stops
    lost = dict(le, lost=1)
    mo = out[1]["motion"]
    for k in range(3):
        out = f2.frame(Res([lost, r1, r2]), [None, None])
        assert out[1]["ran"] == 0
        assert out[1]["motion"] == (mo if k < 2 else "stop"), k
    f.settings.enable = 0
    out = f.frame(Res([le, r1, r2]), pp)
    assert [o["motion"] for o in out] == ["stop"] * 3
    assert [o["phase"] for o in out] == ["docking"] * 3
    assert [o["send"] for o in out] == [False] * 3
    for _ in range(3):              # and the stop is sent again once re-enabled (hold over)
        f.settings.enable = 1
        out = f.frame(Res([le, r1, r2]), pp)
        if out[0]["send"]:
            break
    assert out[0]["send"] and out[0]["cmd"] == 0


def test_replanning_timer_and_facing_d():
    """Re-arm (arm = 1) the frame after T_reset frames of arc_1/straight, and the frame after
    the robot came to face D at the end of a turn."""
    FSIM = _sim_room()
    from models.room import Room
    room = Room(copy.deepcopy(FSIM.SCENARIO))
    cam = room.camera()
    ctl = FM.Formation(dict(enable=1, t_reset=12))
    hist = []
    for k in range(34 * 6):
        res, pp = FSIM.ideal_ppir(FSIM.ideal_records(cam, room.poses()))
        out = ctl.frame(res, pp)
        hist.append(out[1])
        for i, o in enumerate(out):
            if o["send"] and o["cmd"] < 4:
                room.bots[i].command(FM.MOTIONS[o["cmd"]])
        room.step(1 / 34)
    ran = [h for h in hist if h["ran"]]
    timer_arms = facing_arms = 0
    for prev, cur in zip(ran, ran[1:]):
        if cur["arm"]:
            if prev["timer"] >= 12 and prev["sbala_state"] in (S.ST_ARC1, S.ST_STRAIGHT):
                timer_arms += 1
            elif prev["sbala_state"] == S.ST_STRAIGHT:
                facing_arms += 1
        elif prev["phase"] == cur["phase"]:
            assert not (prev["timer"] >= 12 and prev["sbala_state"] in (1, 2)), prev
    assert timer_arms >= 1 and facing_arms >= 1, (timer_arms, facing_arms)


# ------------------------------------------------------------------ against the true poses
@pytest.mark.parametrize("seed", [1, 2])
def test_line_holds_true_poses(seed):
    FSIM = _sim_room()
    r = FSIM.run(seed=seed, shape=0, duration=18.0)
    assert r["t_start_s"] is not None and r["t_start_s"] < 8.0, r
    assert max(r["slot_rms_cm"]) < 8.0, r
    assert r["outside"] == [], r


# ------------------------------------------------------------------ RTL == model
def _lose_leader(rd, pp):
    rd = {"ok": rd["ok"], "robots": [dict(rd["robots"][0], lost=1)] + rd["robots"][1:]}
    return rd, [None, None], "leader lost"


def _no_ppir_right(rd, pp):
    return rd, [None, pp[1]], "no PPIR for the right follower"


def _bad_frame(rd, pp):
    return dict(rd, ok=0), [None, None], "malformed frame (ok = 0)"


def _unlock_left(rd, pp):
    rd = {"ok": rd["ok"], "robots": rd["robots"][:2] + [dict(rd["robots"][2], locked=0)]}
    return rd, [pp[0], None], "left follower unlocked"


def scripted_steps():
    """Initialization to ready and the start order (line), maintenance lagging / leading,
    re-planning by the timer and by facing D, lost / unlocked robots, a malformed frame, a
    disable, the other shapes in maintenance, then a reset mid-run."""
    from tb.formation.bench import room_steps
    ev = {5: _bad_frame, 170: _lose_leader, 171: _lose_leader, 200: _no_ppir_right,
          201: _no_ppir_right, 230: _unlock_left, 240: "reset"}
    sched = {0: dict(enable=0), 3: dict(enable=1), 165: dict(lost_max=1),
             176: dict(lost_max=17), 180: dict(shape=1), 195: dict(shape=2),
             210: dict(shape=3), 220: dict(shape=4, t_reset=5), 235: dict(shape=0)}
    return room_steps(260, sched, events=ev)


def test_scripted_sequence_covers_the_cases():
    """The scripted sequence (the model's outputs over it) reaches every phase, both
    re-planning triggers, both lagging and leading speed levels, and the lost cases."""
    steps = scripted_steps()
    from tb.formation.test_formation import _Res
    ctl = None
    seen = set()
    prev = [None, None]
    for st in steps:
        if "reset" in st:
            ctl = None
            continue
        if ctl is None:
            ctl = FM.Formation(st["settings"])
        ctl.settings = FM.Settings(**st["settings"])
        out = ctl.frame(_Res(st["res"]), st["ppir"])
        for f, o in enumerate(out[1:]):
            seen.add(("phase", o["phase"]))
            if o["ran"] and o["phase"] == "maintain":
                seen.add(("level", o["level"]))
            if o["arm"] and prev[f] is not None and prev[f]["ran"]:
                p = prev[f]
                seen.add(("timer" if p["timer"] >= ctl.settings.t_reset else "facing", 1))
            if o["stale"]:
                seen.add(("stale", 1))
            prev[f] = o
        seen.add(("shape", ctl.settings.shape))
    for want in [("phase", p) for p in FM.PHASES] + [("timer", 1), ("facing", 1), ("stale", 1)] \
            + [("shape", s) for s in range(5)]:
        assert want in seen, want
    assert any(k == "level" and v > 2 for k, v in seen), seen      # lagging
    assert any(k == "level" and v < 2 for k, v in seen), seen      # leading


def test_rtl_scripted(sim, tmp_path):
    from tb.formation.bench import run_formation
    run_formation(sim, scripted_steps(), tmp_path, "scripted")


def test_rtl_random(sim, tmp_path):
    from tb.formation.bench import random_steps, run_formation
    run_formation(sim, random_steps(150, seed=3), tmp_path, "random")


def level_leader_steps(n: int = 60, seed: int = 21) -> list:
    """Random followers (tb.formation.bench.random_steps) beside a leader that stands still,
    so its heading stays head0, set to slopes 0..4 (below SBALA's clamp 5): the leader
    direction must use the clamped slope 5 (L' and SBALA's m). Issue 13: make mutate's
    formation mutant 4 (the clamp's 5 as 133) survived every test, whose leaders never had a
    slope under 5 (a measured heading is clamped by sbala.slope_of already)."""
    from tb.formation.bench import random_steps
    steps = random_steps(n, seed=seed)
    for k, st in enumerate(steps):
        lead = dict(locked=1, lost=0, xmin=100, xmax=111, ymin=60, ymax=67, w=12, l=8)
        st["res"]["ok"] = 1
        st["res"]["robots"][0] = lead
        st["settings"] = {**st["settings"], "enable": 1, "head0_m": k % 5,
                          "lead_speed": (k // 6) % 5}
        # robot 2 stands still beside the leader from frame 20, so after its speed command
        # (lead_speed 4: command 8) it has nothing to send for many frames: its record of
        # the sent speed must hold (issue 13: formation mutant 5, bit 1 of that record
        # flipped while bit 2 is set, survived every test, in which robot 2 always had a
        # motion command to send)
        if k >= 20:
            st["res"]["robots"][2] = dict(locked=1, lost=0, xmin=140, xmax=151, ymin=60,
                                          ymax=67, w=12, l=8)
            st["settings"]["lead_speed"] = 4
    return steps


def test_level_leader_uses_the_clamped_slope():
    """On the model: the leader's heading is head0 (slope 0..4, below the clamp) in every
    frame, and SBALA runs for the followers in many of them."""
    steps = level_leader_steps()
    from tb.formation.test_formation import _Res
    ctl = FM.Formation(steps[0]["settings"])
    ran = 0
    for k, st in enumerate(steps):
        ctl.settings = FM.Settings(**st["settings"])
        out = ctl.frame(_Res(st["res"]), st["ppir"])
        assert out[0]["heading"][2] == k % 5 < 5, (k, out[0]["heading"])
        ran += sum(o["ran"] for o in out[1:])
    assert ran > 20, ran


def test_rtl_level_leader(sim, tmp_path):
    from tb.formation.bench import run_formation
    run_formation(sim, level_leader_steps(), tmp_path, "level-leader")


HEAD_MINS = (8, 24, 2, 18)     # bit 4 clear / set, with bit 1 clear (8, 24) and set (2, 18)


def head_min_steps(values=HEAD_MINS, n: int = 60, seed: int = 23) -> list:
    """Random followers (tb.formation.bench.random_steps) behind a leader that creeps half a
    pixel a frame right and a third down, so whether it has moved far enough for a new
    heading (100 hyp >= head_min 2 w l) depends on head_min: ``values`` in turn, n / len
    frames each. Written for make mutate's formation mutant 4 at seed 1, -n 10 (the head_min
    register's bit 4 XORed with its bit 1), which survived every test, whose head_min was the
    default 8 or random with boxes that jump far every frame. That mutant survives this test
    too, and is equivalent (listed in scripts/mutate.py EQUIVALENT until cd822c8's rewrite of
    formation.v's blocks renamed its cell; not sampled since): its XOR sits on the register's Q,
    which the hold path feeds back, so bit 4 toggles each clock after a capture and the one
    reader (rhs, two edges later) sees the captured value. The test stays: it kills a true
    flip of bit 4 (the model's outputs differ in 100+ fields, the test below)."""
    from tb.formation.bench import random_steps
    steps = random_steps(n, seed=seed)
    for k, st in enumerate(steps):
        x0, y0 = 40 + k // 2, 30 + k // 3
        st["res"]["ok"] = 1
        st["res"]["robots"][0] = dict(locked=1, lost=0, xmin=x0, xmax=x0 + 11, ymin=y0,
                                      ymax=y0 + 7, w=12, l=8)
        st["settings"] = {**st["settings"], "enable": 1,
                          "head_min": values[k * len(values) // n]}
    return steps


def test_head_min_bit_4_steers_the_leader():
    """On the model: the frames of test_rtl_head_min with head_min's bit 4 flipped where its
    bit 1 is clear, or where it is set, give the leader other headings in many frames (so the
    RTL test tells each mutant apart)."""
    from tb.formation.test_formation import _Res

    def headings(steps):
        ctl = FM.Formation(steps[0]["settings"])
        out = []
        for st in steps:
            ctl.settings = FM.Settings(**st["settings"])
            out.append(ctl.frame(_Res(st["res"]), st["ppir"])[0]["heading"])
        return out
    base = headings(head_min_steps())
    for bit1 in (0, 1):
        flipped = tuple(v ^ 16 if (v >> 1) & 1 == bit1 else v for v in HEAD_MINS)
        other = headings(head_min_steps(flipped))
        assert sum(x != y for x, y in zip(base, other)) >= 10, bit1


def test_rtl_head_min(sim, tmp_path):
    from tb.formation.bench import run_formation
    run_formation(sim, head_min_steps(), tmp_path, "head-min")


LABEL_SIZES = (0, 64, 1, 63, 65, 127, 128, 2)   # empty, bit 6 alone, 128: the longest at Y_W 7


def label_size_steps(n: int = 64, seed: int = 29) -> list:
    """Random frames (tb.formation.bench.random_steps, every robot valid) whose label widths
    and lengths walk LABEL_SIZES, a different phase per robot: a width or length of 0 (an
    empty label: X or Y is 0 and its sign is positive, rtl/formation_head.v's `w_i != 0`,
    `l_i != 0`) and of 64 (bit 6 alone). Written for make mutate's formation survivors at seed
    1, -n 10 (after the a9 rewrite): head 1's `l_i != 0` with l_i's bit 6 stuck at 0 and head
    0's `w_i != 0` with w_i's bit 5 stuck at 1, which no test reached (random boxes give
    w, l >= 1, and 64 only by chance)."""
    from tb.formation.bench import random_steps
    steps = random_steps(n, seed=seed)
    for k, st in enumerate(steps):
        st["res"]["ok"] = 1
        for r, rb in enumerate(st["res"]["robots"]):
            rb.update(locked=1, lost=0,
                      w=LABEL_SIZES[(k + 3 * r) % len(LABEL_SIZES)],
                      l=LABEL_SIZES[(k + 5 * r + 1) % len(LABEL_SIZES)])
        st["settings"] = {**st["settings"], "enable": 1, "head_min": k % 3}
    return steps


def test_rtl_label_sizes(sim, tmp_path):
    from tb.formation.bench import run_formation
    run_formation(sim, label_size_steps(), tmp_path, "label-sizes")


@pytest.mark.slow
def test_rtl_random_thesis_widths(sim, tmp_path):
    """The RTL at its defaults (X_W 11, Y_W 10: 1280x1024 records), random boxes up to
    2048 x 1024 (slow: a second build per simulator)."""
    from tb.formation.bench import WIDE, random_steps, run_formation
    run_formation(sim, random_steps(300, seed=5, widths=WIDE), tmp_path, "random-wide",
                  widths=WIDE)


@pytest.mark.slow
def test_rtl_random_long(sim, tmp_path):
    from tb.formation.bench import random_steps, run_formation
    run_formation(sim, random_steps(2000, seed=11), tmp_path, "random-long")


def test_a_wrong_output_is_reported(sim, tmp_path):
    from tb.formation.bench import random_steps, run_formation
    from tb.runner import SimulationFailed
    with pytest.raises(SimulationFailed, match="formation"):
        run_formation(sim, random_steps(6, seed=4), tmp_path, "poison",
                      env={"FC_POISON": "4:bx_f0"})


def test_settings_are_the_registers():
    """Every setting is a register of models/regmap.py with the same width; defaults from it."""
    from models import regmap as RM
    st = FM.Settings()
    regs = st.registers()
    assert set(regs) == {r.name for r in RM.TABLE if r.block == "formation"}
    for name, v in regs.items():
        assert v == RM.BY_NAME[name].default, name
    w = dict(FM.Settings.WIDTHS, head0=13)
    for k, r in FM.REGISTERS.items():
        bits = w[k] if k != "head0" else 13
        assert RM.BY_NAME[r].bits == bits, (k, r)
    s2 = FM.Settings.from_registers({"fc_formation": 2, "fc_head0": 100 | (1 << 12)})
    assert (s2.shape, s2.head0_m, s2.head0_nx, s2.head0_ny) == (2, 100, 0, 1)
    assert FM.Settings.from_registers(s2.registers()) == s2


def test_ppir_result_forms():
    """A PPIR result as a dict (rv/rh or ppir_int's Rv/Rh), an object or a tuple: same outputs."""
    from types import SimpleNamespace
    le, r1, r2 = box(200, 200), box(264, 200), box(136, 202)
    forms = [dict(rv=0, rh=300), dict(Rv=0, Rh=300, Rs=300, Rc=400),
             SimpleNamespace(rv=0, rh=300), (0, 300)]
    outs = []
    for p in forms:
        f = FM.Formation(dict(enable=1))
        f.frame(Res([le, r1, r2]), [p, p])
        outs.append(f.frame(Res([le, r1, r2]), [p, p]))
    assert all(o == outs[0] for o in outs)
    assert outs[0][1]["b"] == (400, 0) and outs[0][2]["b"] == (-400, -12)
