"""Independent checks of the demosaic golden model (models/demosaic.py), not of the RTL.

docs/algorithms.md §2. The model is compared against third-party implementations and against
properties that any correct implementation of docs/algorithms.md §2 must have:

* ``bilinear`` vs OpenCV's Bayer bilinear conversion (``cv2.cvtColor``, COLOR_Bayer??2RGB),
  interior only (2-pixel border excluded), |diff| <= 1 LSB on 12-bit data.
* ``malvar`` vs ``colour_demosaicing.demosaicing_CFA_Bayer_Malvar2004`` on float input
  (raw / 4095), interior only (2-pixel border excluded), |diff| <= 0.5 LSB + 1e-6 after
  clipping the reference to 0..4095.
* properties: flat frames, pass-through of sampled values, output range, Y's Table 4.1 by
  hand, ``nearest`` only copies from the aligned 2x2 cell, mirror-reflect borders.

Measured when written (OpenCV 5.1.0, colour-demosaicing 0.2.7): bilinear max |diff| = 1 LSB,
always ours = OpenCV - 1 or ours = OpenCV (we truncate, OpenCV rounds), about 1/3 of the
interior channel values differ on random frames; malvar max |diff| = 0.5 LSB + ~1e-12.
"""
from __future__ import annotations

import cv2
import numpy as np
import pytest
from colour_demosaicing import demosaicing_CFA_Bayer_Malvar2004
from hypothesis import given, settings, strategies as st
from skimage import data as skdata

from models.bayer import MAX_VALUE, PATTERNS, cfa_channels, mosaic
from models.demosaic import ALGOS, demosaic

# --------------------------------------------------------------------------------------------
# OpenCV's Bayer code names vs ours.
#
# Ours: a pattern is named by the top-left 2x2 cell read row-major, so "RGGB" means
#   (0,0)=R (0,1)=G / (1,0)=G (1,1)=B.
# OpenCV's classic two-letter codes (COLOR_BayerBG2RGB, ...) name the colours of the pixels
# at (row 1, col 1) and (row 1, col 2) -- the 2nd and 3rd pixel of the 2nd row (see the
# imgproc "Bayer -> RGB" documentation). The pattern has period 2, so (1,2) has the colour of
# (1,0). For our cell  a b / c d  OpenCV's name is therefore "d c":
#   RGGB: d=B, c=G -> BayerBG      GRBG: d=G, c=B -> BayerGB
#   GBRG: d=G, c=R -> BayerGR      BGGR: d=R, c=G -> BayerRG
# OpenCV >= 4.x also has four-letter aliases named like ours (COLOR_BayerRGGB2RGB ==
# COLOR_BayerBG2RGB, ...); test_opencv_code_mapping checks both the derivation and the aliases
# empirically on a three-colour flat image, so a future renaming would be caught.
# 16-bit: OpenCV's bilinear (and _EA) Bayer conversions accept CV_16U input (checked in
# test_opencv_code_mapping); VNG asserts depth == CV_8U.
# --------------------------------------------------------------------------------------------
CV_CODE = {"RGGB": "BG", "GRBG": "GB", "GBRG": "GR", "BGGR": "RG"}


def cv_bilinear(raw: np.ndarray, pattern: str) -> np.ndarray:
    return cv2.cvtColor(np.ascontiguousarray(raw, np.uint16),
                        getattr(cv2, f"COLOR_Bayer{CV_CODE[pattern]}2RGB"))


def photo(name: str, size: int = 128) -> np.ndarray:
    """A scikit-image photograph as 12-bit RGB, an even crop of the centre.

    8 -> 12 bits by bit replication, (v << 4) | (v >> 4), so 0..255 maps onto 0..4095 and the
    low bits are not all zero (with a plain << 4 every sum the model divides is a multiple of
    16 and neither truncation nor rounding would ever be exercised).
    """
    im = getattr(skdata, name)()[..., :3].astype(np.uint16)
    im = (im << 4) | (im >> 4)
    h, w = im.shape[:2]
    y0, x0 = (h - size) // 2 & ~1, (w - size) // 2 & ~1
    return im[y0:y0 + size, x0:x0 + size]


def frames_for_reference():
    """(label, raw) pairs: random noise (with the extremes) and mosaiced photographs."""
    rng = np.random.default_rng(20261212)
    out = [("noise", rng.integers(0, MAX_VALUE + 1, (48, 64)).astype(np.uint16)),
           ("extremes", (rng.integers(0, 2, (40, 36)) * MAX_VALUE).astype(np.uint16))]
    for name in ("astronaut", "chelsea", "coffee"):
        out.append((name, photo(name)))
    return out


REF_FRAMES = frames_for_reference()


def crop(a: np.ndarray, b: int) -> np.ndarray:
    return a[b:-b, b:-b]


# ------------------------------------------------------------------ OpenCV bilinear ---------

def test_opencv_code_mapping():
    """The CV_CODE table derived above matches OpenCV's behaviour, also on 16-bit input."""
    rgb = np.empty((8, 8, 3), np.uint16)
    rgb[...] = (3000, 2000, 1000)
    for pattern in PATTERNS:
        raw = mosaic(rgb, pattern)
        got = cv_bilinear(raw, pattern)
        assert got.dtype == np.uint16, "OpenCV bilinear Bayer conversion must keep 16-bit"
        assert (crop(got, 2) == (3000, 2000, 1000)).all(), f"{pattern} -> Bayer{CV_CODE[pattern]}"
        assert getattr(cv2, f"COLOR_Bayer{CV_CODE[pattern]}2RGB") == \
            getattr(cv2, f"COLOR_Bayer{pattern}2RGB")
        # and no other code reproduces the flat colours (the mapping is unique)
        for other in set(CV_CODE.values()) - {CV_CODE[pattern]}:
            alt = cv2.cvtColor(raw, getattr(cv2, f"COLOR_Bayer{other}2RGB"))
            assert not (crop(alt, 2) == (3000, 2000, 1000)).all()


@pytest.mark.parametrize("pattern", PATTERNS)
def test_bilinear_vs_opencv(pattern):
    """|ours - OpenCV| <= 1 LSB on the interior (2-pixel border excluded)."""
    for label, raw in REF_FRAMES:
        if raw.ndim == 3:
            raw = mosaic(raw, pattern)
        ours = crop(demosaic(raw, pattern, "bilinear").astype(np.int64), 2)
        ref = crop(cv_bilinear(raw, pattern).astype(np.int64), 2)
        d = ours - ref
        dmax = int(np.abs(d).max())
        frac = float((d != 0).mean())
        msg = (f"{pattern}/{label}: max |ours-OpenCV| = {dmax} LSB, {frac:.1%} of interior "
               f"channel values differ, range {int(d.min())}..{int(d.max())}")
        assert dmax <= 1, msg
        # truncation (ours) is never above rounding (OpenCV), and it shows (issue 13: a
        # rounding model would pass a [-1, 0] window): a -1 somewhere, and on the uniform
        # noise frame about half of the interpolated values differ (the sum's remainder is
        # >= half the divisor for 1 of 2 odd 2-sums, 2 of 4 4-sums; 5,280 values, +-4 sd)
        assert d.min() == -1 and d.max() <= 0, msg
        ch = crop(cfa_channels(*raw.shape, pattern), 2)
        interp = np.ones(d.shape, bool)
        np.put_along_axis(interp, ch[..., None].astype(np.intp), False, 2)
        share = float((d[interp] != 0).mean())
        if label == "noise":
            assert 0.47 <= share <= 0.53, f"{msg}; share of interpolated values {share:.3f}"
        else:
            assert share >= 0.1, f"{msg}; share of interpolated values {share:.3f}"
        # sampled channels are copied by both: only interpolated values may differ
        ch = crop(cfa_channels(*raw.shape, pattern), 2)
        assert (np.take_along_axis(d, ch[..., None].astype(np.intp), 2) == 0).all(), msg


@pytest.mark.parametrize("pattern", PATTERNS)
def test_bilinear_is_opencv_on_4x_input_truncated(pattern):
    """Exact, independent of our code: OpenCV's bilinear of 4 x raw has no rounding left (every
    sum it divides is a multiple of 4 there), so floor(OpenCV(4 raw) / 4) is the truncated
    bilinear, and ours must equal it on the whole interior."""
    for label, raw in REF_FRAMES:
        if raw.ndim == 3:
            raw = mosaic(raw, pattern)
        ours = crop(demosaic(raw, pattern, "bilinear").astype(np.int64), 2)
        ref4 = crop(cv_bilinear(raw.astype(np.int64) * 4, pattern).astype(np.int64), 2)
        bad = np.argwhere(ours != ref4 >> 2)
        assert bad.size == 0, f"{pattern}/{label}: {len(bad)} values differ, first {bad[0]}"


def test_bilinear_truncation_hand_worked():
    """Where truncation and rounding differ (RGGB): G at the red site (4, 4) from its four
    green neighbours 10 + 10 + 10 + 12 = 42 (2 mod 4) and 43 (3 mod 4) is 10 (rounding: 11);
    R at the green site (2, 3) from 3 + 4 = 7 is 3 (rounding: 4)."""
    raw = np.zeros((8, 8), np.int64)
    raw[3, 4], raw[5, 4], raw[4, 3], raw[4, 5] = 10, 10, 10, 12
    raw[2, 2], raw[2, 4] = 3, 4
    out = demosaic(raw, "RGGB", "bilinear")
    assert out[4, 4, 1] == 10 and out[2, 3, 0] == 3
    raw[4, 5] = 13
    assert demosaic(raw, "RGGB", "bilinear")[4, 4, 1] == 10


# ------------------------------------------------------------ colour-demosaicing Malvar -----

MALVAR_TOL = 0.5 + 1e-6


@pytest.mark.parametrize("pattern", PATTERNS)
def test_malvar_vs_colour_demosaicing(pattern):
    """|ours - clip(ref)| <= 0.5 LSB + eps on the interior (2-pixel border excluded).

    colour-demosaicing works in float and does not clip; ours rounds half up to integers and
    saturates to 0..4095, so the reference is clipped before comparing. Its borders use
    scipy's half-sample "reflect" (edge pixel repeated, Bayer phase broken), ours numpy's
    "reflect" about the edge pixel: hence the 2-pixel (5x5 radius) exclusion.
    """
    for label, raw in REF_FRAMES:
        if raw.ndim == 3:
            raw = mosaic(raw, pattern)
        ours = crop(demosaic(raw, pattern, "malvar").astype(np.float64), 2)
        ref = demosaicing_CFA_Bayer_Malvar2004(raw.astype(np.float64) / MAX_VALUE, pattern)
        ref = crop(np.clip(ref * MAX_VALUE, 0, MAX_VALUE), 2)
        d = np.abs(ours - ref)
        clipped = float((crop(demosaic(raw, pattern, "malvar"), 2) % MAX_VALUE == 0).mean())
        msg = (f"{pattern}/{label}: max |ours-ref| = {d.max():.12f} LSB "
               f"(tolerance {MALVAR_TOL}), {(d > 1e-9).mean():.1%} differ, "
               f"{clipped:.1%} at 0 or 4095")
        assert d.max() <= MALVAR_TOL, msg
        # and it is exactly the reference rounded half up ((s + 8) >> 4 in sixteenths): the
        # exact value is a multiple of 1/16, so the 1e-6 only settles float noise at halves
        rounded = np.floor(ref + 0.5 + 1e-6)
        assert (ours == rounded).all(), \
            msg + f"; {(ours != rounded).mean():.2%} are not ref rounded half up"


# ------------------------------------------------------------------------- properties --------

@pytest.mark.parametrize("algo", ALGOS)
@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("v", [0, 1, 2048, MAX_VALUE])
def test_flat_frame(v, pattern, algo):
    raw = np.full((10, 12), v, np.uint16)
    out = demosaic(raw, pattern, algo)
    assert (out == v).all(), f"{algo}/{pattern}: flat {v} -> {np.unique(out)}"


def _random_frame(rng, h=16, w=18):
    return rng.integers(0, MAX_VALUE + 1, (h, w)).astype(np.uint16)


@pytest.mark.parametrize("algo", ALGOS)
@pytest.mark.parametrize("pattern", PATTERNS)
def test_passthrough_and_range(pattern, algo):
    rng = np.random.default_rng(4 * PATTERNS.index(pattern) + ALGOS.index(algo))
    for raw in (_random_frame(rng),
                (rng.integers(0, 2, (16, 18)) * MAX_VALUE).astype(np.uint16)):
        out = demosaic(raw, pattern, algo)
        assert out.shape == raw.shape + (3,) and out.dtype == np.uint16
        ch = cfa_channels(*raw.shape, pattern)
        own = np.take_along_axis(out, ch[..., None].astype(np.intp), 2)[..., 0]
        assert (own == raw).all(), f"{algo}/{pattern}: a sampled value was changed"
        assert out.max() <= MAX_VALUE


# Y's Table 4.1 ("simplified linear") by hand on one 3x3 window:
#     P1   P2   P3        17   250  1001
#     P4   P5   P6   =     3  4000  1234
#     P7   P8   P9      2047    98   777
# The window is centred on (2,2) of a 6x6 frame; (2,2) has even row and column, so the centre
# site is the top-left site of the pattern: R for RGGB, B for BGGR, green on a red row for GRBG
# (red left/right), green on a blue row for GBRG (red above/below).
#   G at R or B          = (P4 + P6) >> 1 = (3 + 1234) >> 1    = 618
#   B at R, R at B       = (P3 + P7) >> 1 = (1001 + 2047) >> 1 = 1524
#   R/B left-right pair  = (P4 + P6) >> 1                      = 618
#   R/B above-below pair = (P2 + P8) >> 1 = (250 + 98) >> 1    = 174
# bilinear, same window:
#   G at R or B          = (P2 + P4 + P6 + P8) >> 2 = 1585 >> 2 = 396
#   B at R, R at B       = (P1 + P3 + P7 + P9) >> 2 = 3842 >> 2 = 960
WINDOW = np.array([[17, 250, 1001], [3, 4000, 1234], [2047, 98, 777]])
HAND = {
    ("linear", "RGGB"): (4000, 618, 1524),
    ("linear", "BGGR"): (1524, 618, 4000),
    ("linear", "GRBG"): (618, 4000, 174),
    ("linear", "GBRG"): (174, 4000, 618),
    ("bilinear", "RGGB"): (4000, 396, 960),
    ("bilinear", "BGGR"): (960, 396, 4000),
    # green sites: bilinear and linear agree (2 same-colour neighbours each)
    ("bilinear", "GRBG"): (618, 4000, 174),
    ("bilinear", "GBRG"): (174, 4000, 618),
}


@pytest.mark.parametrize("algo,pattern", list(HAND))
def test_table_4_1_by_hand(algo, pattern):
    rng = np.random.default_rng(7)
    raw = _random_frame(rng, 6, 6)
    raw[1:4, 1:4] = WINDOW
    got = tuple(int(x) for x in demosaic(raw, pattern, algo)[2, 2])
    assert got == HAND[(algo, pattern)], f"{algo}/{pattern}: {got} != {HAND[(algo, pattern)]}"


@pytest.mark.parametrize("pattern", PATTERNS)
def test_nearest_copies_from_aligned_cell(pattern):
    """Each output of ``nearest`` is a sample of that colour inside the pixel's 2x2 cell."""
    rng = np.random.default_rng(3)
    h, w = 12, 14
    raw = rng.permutation(h * w).reshape(h, w).astype(np.uint16) * 7   # all values distinct
    out = demosaic(raw, pattern, "nearest")
    ch = cfa_channels(h, w, pattern)
    for y in range(h):
        for x in range(w):
            cy, cx = y & ~1, x & ~1
            cell, cell_ch = raw[cy:cy + 2, cx:cx + 2], ch[cy:cy + 2, cx:cx + 2]
            for c in range(3):
                allowed = set(cell[cell_ch == c].tolist())
                if ch[y, x] == c:
                    allowed = {int(raw[y, x])}
                assert int(out[y, x, c]) in allowed, (pattern, y, x, c)


def _reflect_check(raw, pattern, algo):
    p = 4   # even, so the Bayer phase of the padded frame is the same
    big = demosaic(np.pad(raw, p, mode="reflect"), pattern, algo)[p:-p, p:-p]
    return np.array_equal(demosaic(raw, pattern, algo), big)


@pytest.mark.parametrize("algo", ALGOS)
@pytest.mark.parametrize("pattern", PATTERNS)
def test_mirror_reflect_border(pattern, algo):
    rng = np.random.default_rng(11)
    raw = _random_frame(rng, 10, 12)
    assert _reflect_check(raw, pattern, algo)
    # sensitivity of the check: edge-repeating ("symmetric") padding gives other borders
    p = 4
    sym = demosaic(np.pad(raw, p, mode="symmetric"), pattern, algo)[p:-p, p:-p]
    if algo != "nearest":   # nearest never looks outside the frame
        assert not np.array_equal(demosaic(raw, pattern, algo), sym)


# ----------------------------------------------------------------------- hypothesis ----------

@st.composite
def small_frames(draw):
    h = 2 * draw(st.integers(2, 6))
    w = 2 * draw(st.integers(2, 6))
    vals = draw(st.lists(st.sampled_from([0, 1, 2, 2047, 2048, 4094, MAX_VALUE])
                         | st.integers(0, MAX_VALUE), min_size=h * w, max_size=h * w))
    return np.array(vals, np.uint16).reshape(h, w)


@settings(max_examples=150, deadline=None)
@given(raw=small_frames(), pattern=st.sampled_from(PATTERNS), algo=st.sampled_from(ALGOS))
def test_hypothesis_properties(raw, pattern, algo):
    out = demosaic(raw, pattern, algo)
    ch = cfa_channels(*raw.shape, pattern)
    assert (np.take_along_axis(out, ch[..., None].astype(np.intp), 2)[..., 0] == raw).all()
    assert out.max() <= MAX_VALUE
    assert _reflect_check(raw, pattern, algo)
    if algo in ("nearest", "linear", "bilinear"):
        # averages of samples: never outside the range of the frame's samples of that colour
        for c in range(3):
            vals = raw[ch == c]
            assert vals.min() <= out[..., c].min() and out[..., c].max() <= vals.max()


@settings(max_examples=60, deadline=None)
@given(raw=small_frames(), pattern=st.sampled_from(PATTERNS))
def test_hypothesis_bilinear_vs_opencv(raw, pattern):
    d = crop(demosaic(raw, pattern, "bilinear").astype(int) - cv_bilinear(raw, pattern), 2) \
        if min(raw.shape) > 4 else np.zeros(1)
    assert -1 <= d.min() and d.max() <= 0
