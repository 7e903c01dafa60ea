"""Colour discriminator (docs/algorithms.md §3, Yu 2011 section 4.3):
rtl/colour_disc.v == models/colour_disc.py on whole frames and clocks, both simulators, and
the model against an independent reading of the rule.

The model is checked against a per-pixel loop written here from the rule's text (plain Python
integers, one pixel after another) on random frames and random settings, and on
hand-worked rows (a strong pixel arms the boundary, weak pixels consume it until dropped, the
boundary restarts at each line, the band picks g[n] and t*[n]). The RTL runs on the kit
(tb/colour_disc/tb_colour_disc.v + tb/test_video.py), fed 36-bit {R, G, B} samples straight from
the source: small frames in both modes, seeded idle clocks, a glitch, other settings, and one
full 1280x1024 frame of the demosaicked default scene on Verilator.
"""
from __future__ import annotations

import numpy as np
import pytest

from models.colour_disc import DEFAULTS, ColourDisc, colour_disc
from models.stream import Stimulus, idle_draws
from tb.kit import BenchTop, run_video
from tests.budget import icarus_sample

TOP = BenchTop("colour_disc", rtl=("colour_disc",), cam_rx=False)
ERR_DISC = 1


def pack(rgb) -> np.ndarray:
    a = np.asarray(rgb, np.int64)
    return (a[..., 0] << 24) | (a[..., 1] << 12) | a[..., 2]


# ------------------------------------------------------------ the rule, pixel by pixel
def reference(rgb, s: dict) -> np.ndarray:
    """The rule of docs/algorithms.md §3 read literally, one pixel at a time: for each colour
    (green: G against R and B, blue: B against R and G), band n = the two MSBs of the tested
    colour; strong if it is at least the competitor + g[n] (t <- t*[n]); else weak if it + t
    beats the competitor + g[n] (t <- t - deficit); else unmarked (t <- 0). t = 0 at each line
    start and in single mode. The competitor is the larger of the two other colours, or red
    alone with the skip flag."""
    rgb = np.asarray(rgb)
    h, w = rgb.shape[:2]
    out = np.zeros((h, w, 2), np.int64)
    for ci, (tested, other, tol, tstar, skip) in enumerate((
            (1, 2, s["green_tol"], s["green_tstar"], s["green_skip_b"]),
            (2, 1, s["blue_tol"], s["blue_tstar"], s["blue_skip_g"]))):
        for y in range(h):
            t = 0
            for x in range(w):
                px = [int(v) for v in rgb[y, x]]
                val, red, oth = px[tested], px[0], px[other]
                n = val // 1024
                rival = red if skip else max(red, oth)
                if s["mode"] == "single":
                    t = 0
                if val >= rival + tol[n]:
                    out[y, x, ci] = 1
                    t = tstar[n]
                elif val + t > rival + tol[n]:
                    out[y, x, ci] = 1
                    t = t - (rival + tol[n] - val)
                else:
                    t = 0
    return out


def label_like(seed: int, n: int, h: int, w: int) -> np.ndarray:
    """(n, h, w, 3) 12-bit RGB whose pixels sit around the thresholds: runs of greenish,
    bluish, grey and random pixels, the tested colour within about a tolerance of the
    others, every band, 0 and 4095 included."""
    rng = np.random.default_rng(seed)
    base = rng.integers(0, 3072, (n, h, w, 1))
    rgb = np.clip(base + rng.integers(-200, 200, (n, h, w, 3)), 0, 4095)
    kind = np.repeat(rng.integers(0, 4, (n, h, (w + 3) // 4)), 4, axis=2)[:, :, :w]
    lift = rng.integers(-100, 900, (n, h, w))
    rgb[..., 1] = np.where(kind == 1, np.clip(np.maximum(rgb[..., 0], rgb[..., 2]) + lift, 0, 4095),
                           rgb[..., 1])
    rgb[..., 2] = np.where(kind == 2, np.clip(np.maximum(rgb[..., 0], rgb[..., 1]) + lift, 0, 4095),
                           rgb[..., 2])
    rand = rng.integers(0, 4096, (n, h, w, 3))
    rgb = np.where((kind == 3)[..., None], rand, rgb)
    rgb[:, 0, :2] = 4095
    rgb[:, -1, -2:] = 0
    return rgb.astype(np.int64)


def random_settings(seed: int) -> dict:
    rng = np.random.default_rng(seed)
    return {"mode": "adaptive",
            "green_tol": tuple(int(v) for v in rng.integers(0, 1000, 4)),
            "green_tstar": tuple(int(v) for v in rng.integers(0, 600, 4)),
            "green_skip_b": bool(seed % 2),
            "blue_tol": tuple(int(v) for v in rng.integers(0, 1000, 4)),
            "blue_tstar": tuple(int(v) for v in rng.integers(0, 4096, 4)),
            "blue_skip_g": bool(seed % 3 == 0)}


@pytest.mark.parametrize("mode", ["single", "adaptive"])
@pytest.mark.parametrize("seed", range(3))
def test_model_is_the_rule_pixel_by_pixel(seed, mode):
    rgb = label_like(seed, 1, 9, 23)[0]
    s = {**DEFAULTS, "mode": mode}
    ref = reference(rgb, s)
    assert np.array_equal(colour_disc(pack(rgb), s), ref)
    assert ref[..., 0].any() and ref[..., 1].any() and not ref.all()


@pytest.mark.parametrize("seed", range(4))
def test_model_is_the_rule_random_settings(seed):
    rgb = label_like(50 + seed, 1, 7, 31)[0]
    s = random_settings(seed)
    assert np.array_equal(ColourDisc(**s).values(pack(rgb)[None])[0], reference(rgb, s))


def test_adaptive_marks_a_superset_of_single():
    """t >= 0, so the adaptive boundary only adds marks to the single threshold's."""
    rgb = label_like(8, 1, 20, 40)[0]
    a = colour_disc(pack(rgb), {"mode": "adaptive"})
    s = colour_disc(pack(rgb), {"mode": "single"})
    assert (a >= s).all() and a.sum() > s.sum()


# Hand-worked green row, default settings (band 0: g 160, t* 96; band 1: g 384, t* 192):
STRONG = (400, 1200, 500)     # band 1, limit max(400, 500) + 384 = 884 <= 1200: strong, t = 192
WEAK = (300, 1100, 800)       # band 1, limit 800 + 384 = 1184, deficit 84: weak while t > 84
GREY = (1000, 1000, 1000)     # band 0, limit 1160, deficit 160


def test_hand_worked_green_rows():
    """Row 0: strong arms t = 192; weak pixels spend 84 each (192 -> 108 -> 24), the third is
    dropped (24 + 1100 = 1124 is not above 1184) and t = 0 keeps the fourth out; a strong pixel
    re-arms. Row 1 starts with t = 0 although row 0 ended with t = 108: the weak pixel is out.
    Single threshold: only the strong pixels."""
    row0 = [STRONG, WEAK, WEAK, WEAK, WEAK, STRONG, WEAK]
    row1 = [WEAK, STRONG, GREY, WEAK, WEAK, WEAK, WEAK]
    rgb = np.array([row0, row1])
    a = colour_disc(pack(rgb), {"mode": "adaptive"})
    assert a[0, :, 0].tolist() == [1, 1, 1, 0, 0, 1, 1]
    # row 1: strong (t 192), grey: deficit 160 -> t 32, weak: 1100 + 32 = 1132 not > 1184
    assert a[1, :, 0].tolist() == [0, 1, 1, 0, 0, 0, 0]
    assert not a[..., 1].any(), "no pixel is blue"
    s = colour_disc(pack(rgb), {"mode": "single"})
    assert s[0, :, 0].tolist() == [1, 0, 0, 0, 0, 1, 0]
    assert s[1, :, 0].tolist() == [0, 1, 0, 0, 0, 0, 0]


def test_hand_worked_blue_row_is_the_green_row_swapped():
    row = [STRONG, WEAK, WEAK, WEAK, WEAK, STRONG, WEAK]
    rgb = np.array([row])[..., [0, 2, 1]]           # G and B swapped
    a = colour_disc(pack(rgb), {"mode": "adaptive"})
    assert a[0, :, 1].tolist() == [1, 1, 1, 0, 0, 1, 1] and not a[..., 0].any()


def test_hand_worked_bands_and_blue_check():
    """The band is the two MSBs of the tested colour: G = 1023 is band 0 (limit 800 + 160) and
    marked, G = 1024 is band 1 (limit 800 + 384) and not. t* is the band's: after a strong pixel
    in band 3 (t* 320) a pixel with deficit 200 passes, after one in band 0 (t* 96) it does not.
    With the blue check off, G is compared with R only."""
    rgb = np.array([[(800, 1023, 0), (800, 1024, 0)]])
    assert colour_disc(pack(rgb))[0, :, 0].tolist() == [1, 0]
    strong3 = (1000, 3500, 1000)          # band 3, limit 1640: strong, t = 320
    strong0 = (100, 900, 100)             # band 0, limit 260: strong, t = 96
    deficit200 = (2000, 2312, 0)          # band 2: limit 2000 + 512 = 2512, deficit 200
    rgb = np.array([[strong3, deficit200], [strong0, deficit200]])
    assert colour_disc(pack(rgb))[:, :, 0].tolist() == [[1, 1], [1, 0]]
    bluish = (100, 1200, 1100)            # G - R = 1100 but B close to G
    rgb = np.array([[bluish]])
    assert colour_disc(pack(rgb))[0, 0, 0] == 0
    assert colour_disc(pack(rgb), {"green_skip_b": True})[0, 0, 0] == 1


def test_settings_are_checked():
    with pytest.raises(ValueError, match="mode must be one of"):
        ColourDisc(mode="double")
    with pytest.raises(ValueError, match="green_tol needs 4 values"):
        ColourDisc(green_tol=(1, 2, 3))
    with pytest.raises(ValueError, match="blue_tstar needs 4 values"):
        ColourDisc(blue_tstar=(0, 0, 0, 4096))


def test_hdl_params_pack_band_0_in_the_lsbs():
    """Sized Verilog literals (Verilator's -G cuts a plain decimal to 32 bits)."""
    p = ColourDisc(green_tol=(1, 2, 3, 4096 - 1)).hdl_params()
    assert p["GREEN_TOL"] == "48'hFFF003002001"
    assert int(p["GREEN_TOL"].split("'h")[1], 16) == 1 | 2 << 12 | 3 << 24 | 4095 << 36
    assert p["MODE"] == 1 and ColourDisc(mode="single").hdl_params()["MODE"] == 0


# ------------------------------------------------------------------------------- RTL
def run_case(sim, tmp_path, rgb, model=None, **kw):
    return run_video(sim, TOP, model or ColourDisc(), pack(rgb).astype(np.uint64), tmp_path,
                     **kw)


@pytest.mark.parametrize("w, h, mode", icarus_sample(
    [(32, 24, "single"), (32, 24, "adaptive"), (7, 5, "single"), (7, 5, "adaptive")],
    [(32, 24, "adaptive"), (7, 5, "single")]))
def test_rtl_small_frames(sim, tmp_path, w, h, mode):
    rgb = label_like(200 + w + h, 2, h, w)
    r = run_case(sim, tmp_path, rgb, ColourDisc(mode=mode), timing={"hblank": 2, "fv_pre": 1})
    assert r["group0"]["samples"] == 2 * w * h and r["err"] == 0


def test_rtl_random_settings(sim, tmp_path):
    """Other tolerances and boundary values, both skip flags on (the parameters reach the RTL)."""
    s = {**random_settings(3), "green_skip_b": True, "blue_skip_g": True}
    run_case(sim, tmp_path, label_like(31, 2, 12, 20), ColourDisc(**s))


@pytest.mark.parametrize("mode", icarus_sample(["single", "adaptive"], ["adaptive"]))
def test_rtl_random_idles(sim, tmp_path, mode):
    """Seeded idle clocks anywhere (the HDL source draws them): the boundary holds over them."""
    rgb = label_like(9, 3, 10, 24)
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=5, seed=77)
    assert idle_draws(rgb[..., 0].size, stim).sum() > rgb[..., 0].size // 5
    r = run_case(sim, tmp_path, rgb, ColourDisc(mode=mode), stim=stim)
    assert r["group0"]["frames"] == 3 and r["stages"] == ["source", "colour_disc"]


def boundary_rows(h: int = 24, w: int = 32) -> np.ndarray:
    """Rows of triples (strong, weak, weak) in band 0 at the default settings (g[0] 160,
    t*[0] 96), red 100: the strong pixel arms t = 96, the first weak one (X = 174) leaves
    t = 174 + 96 - 260 = 10 (bit 3 set), the second (X = 254) is marked only with that t
    (254 + 10 > 260, but 254 + 2 <= 260: a t that lost its bit 3 drops it). Even rows test
    green (B = 0), odd rows blue (G = 0)."""
    rgb = np.zeros((1, h, w, 3), np.int64)
    rgb[..., 0] = 100
    pattern = np.resize([300, 174, 254], w)
    for y in range(h):
        rgb[0, y, :, 1 + y % 2] = pattern
    return rgb


def test_rtl_boundary_holds_over_idle_clocks(sim, tmp_path):
    """The running boundary t must hold over idle clocks with every bit (issue 13: make
    mutate's colour_disc mutant 1, t's bit 3 lost over a clock without a sample, survived
    every test; the defaults' t* are multiples of 32). boundary_rows() leaves t = 10 before
    each third pixel, whose mark needs all of it; seeded idle clocks fall before many of
    them. The rule (reference) marks every pixel of the tested colour."""
    rgb = np.concatenate([boundary_rows(), boundary_rows()])
    want = reference(rgb[0], DEFAULTS)
    assert want[0::2, :, 0].all() and want[1::2, :, 1].all()
    assert not want[0::2, :, 1].any() and not want[1::2, :, 0].any()
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=2, seed=91)
    d = idle_draws(rgb[..., 0].size, stim).reshape(2, 24, 32)
    third = np.zeros((24, 32), bool)
    third[:, 2::3] = True
    assert (d[:, third] > 0).sum() > 100       # idles before the pixels that need t = 10
    r = run_case(sim, tmp_path, rgb, stim=stim)
    assert r["group0"]["frames"] == 2 and r["err"] == 0


def test_rtl_glitch_flagged_and_recovered(sim, tmp_path):
    """Frame 0 has row 3 cut 4 pixels short: err rises, frame 1 comes out exact."""
    rgb = label_like(12, 2, 10, 16)
    r = run_case(sim, tmp_path, rgb, stim=Stimulus(glitch=(0, 3, 4)),
                 timing={"hblank": 3, "vblank": 40}, expect_err=ERR_DISC)
    assert r["group0"]["frames"] == 1 and r["err"] == ERR_DISC


def demosaicked_scene(w: int, h: int, seed: int = 3) -> np.ndarray:
    from models.demosaic import demosaic
    from models.render import render_default_scene
    raw = render_default_scene(w, h, seed=seed).bayer("GRBG")
    return demosaic(raw, "GRBG", "linear").astype(np.int64)


@pytest.mark.full
def test_full_frame_1280x1024(sim, tmp_path):
    """The demosaicked rendered default scene, adaptive mode (the default settings)."""
    rgb = demosaicked_scene(1280, 1024)
    m = colour_disc(pack(rgb))
    assert m[..., 0].sum() > 1000 and m[..., 1].sum() > 1000, "the labels are not marked"
    r = run_case(sim, tmp_path, rgb[None], mon_in=False, max_frames=1,
                 timing={"hblank": 32, "fv_pre": 8, "fv_post": 8})
    assert r["group0"]["samples"] == 1280 * 1024
