"""Noise filter (Yu 2011 eq. 4.5; docs/algorithms.md): rtl/noise_filter.v == models/noise_filter.py
on whole frames and clocks, both simulators, and the model against independent references.

The model is checked against the thesis' causal formula M(i) & M(i-1) & M(i-2), written out
here with loops, and against scipy's binary erosion with a 3x1 structuring element. The RTL
runs on the kit (tb/noise_filter/tb_noise_filter.v + tb/test_video.py): random and structured
masks at small sizes, seeded idle clocks from the HDL source, a glitch, several frames back to
back, one colour and two, and one full 1280x1024 frame of rendered-scene marks on Verilator.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from models.noise_filter import NoiseFilter, min_vblank, noise_filter, output_clocks
from models.stream import Stimulus
from tb.kit import BenchTop, random_frames, run_video
from tests.budget import icarus_sample

TOP = BenchTop("noise_filter", rtl=("noise_filter", "stream_window"), cam_rx=False)
ERR_FILTER = 1


def causal(m: np.ndarray) -> np.ndarray:
    """The thesis' form, by loops: M(i) & M(i-1) & M(i-2), rows before the frame unmarked."""
    h, w = m.shape
    out = np.zeros_like(m)
    for i in range(h):
        for j in range(w):
            a = m[i, j]
            b = m[i - 1, j] if i >= 1 else 0
            c = m[i - 2, j] if i >= 2 else 0
            out[i, j] = a & b & c
    return out


@pytest.mark.parametrize("seed", range(5))
def test_model_is_the_causal_filter_one_row_earlier(seed):
    rng = np.random.default_rng(seed)
    m = (rng.random((11, 9)) < 0.7).astype(np.int64) | ((rng.random((11, 9)) < 0.6) << 1)
    got = noise_filter(m)
    c = causal(m)
    assert np.array_equal(got[:-1], c[1:]), "row y of ours is row y + 1 of the causal form"
    assert not got[-1].any(), "the bottom row has no row below it: always unmarked"


@pytest.mark.parametrize("seed", range(3))
def test_model_against_scipy_erosion(seed):
    m = np.random.default_rng(seed).random((16, 20)) < 0.75
    ref = ndimage.binary_erosion(m, structure=np.ones((3, 1), bool), border_value=0)
    assert np.array_equal(noise_filter(m.astype(np.int64)).astype(bool), ref)


def test_model_hand_worked_column():
    """One column: a run of 4 marks keeps its 2 middle rows; runs of 1 and 2 vanish."""
    col = np.array([1, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1])[:, None]
    assert noise_filter(col)[:, 0].tolist() == [0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0]


def test_model_clocks_hand_worked():
    """4x3 frame, inputs on consecutive clocks 10..21: centre k is out on t(k + 4) + 2, the
    last row during the flush (one advance a clock after clock 21)."""
    t = np.arange(10, 22)
    assert output_clocks(t, 4, 3).tolist() == [16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27]
    assert min_vblank(4) == 5


def marks(seed, n, h, w, bits=2, p=0.8):
    """Mostly-marked random masks with vertical runs, packed one bit per colour."""
    rng = np.random.default_rng(seed)
    out = np.zeros((n, h, w), np.int64)
    for b in range(bits):
        out |= (rng.random((n, h, w)) < p).astype(np.int64) << b
    out[:, :, 0] = (1 << bits) - 1          # a fully marked column
    out[:, :, -1] = 0                       # an empty one
    return out


def run_case(sim, tmp_path, frames, colours=("green", "blue"), **kw):
    return run_video(sim, TOP, NoiseFilter(colours), frames, tmp_path, **kw)


@pytest.mark.parametrize("w, h", icarus_sample([(32, 24), (7, 5), (16, 3)], [(32, 24), (7, 5)]))
def test_rtl_small_frames(sim, tmp_path, w, h):
    frames = marks(100 + w, 2, h, w)
    r = run_case(sim, tmp_path, frames, timing={"hblank": 2, "fv_pre": 1,
                                                "vblank": min_vblank(w) + 2})
    assert r["group0"]["samples"] == frames.size and r["err"] == 0


def test_model_support_hand_worked():
    """Rule A on blue (bit 0) only: a 1-px-wide vertical run of blue is dropped, a 2-px-wide
    one kept, green (bit 1) untouched; the window one column wider: one clock later."""
    m = np.zeros((5, 8), np.int64)
    m[:, 1] = 3                      # a 1-px streak in both colours
    m[:, 4:6] = 1                    # a 2-px-wide blue run
    m[2, 7] = 1                      # a lone mark at the right edge
    plain = noise_filter(m)
    got = noise_filter(m, support=1)
    assert plain[1:4, 1].tolist() == [3, 3, 3] and plain[1:4, 4:6].tolist() == [[1, 1]] * 3
    assert got[1:4, 1].tolist() == [2, 2, 2]          # blue gone, green kept
    assert got[1:4, 4:6].tolist() == [[1, 1]] * 3     # the pair supports itself
    assert (got[[0, 4]] == 0).all() and got[:, 7].sum() == 0
    t = np.arange(10, 22)
    assert (output_clocks(t, 4, 3, support=1) - output_clocks(t, 4, 3))[:-1].tolist() == \
        [1] * 11
    assert min_vblank(4, support=1) == min_vblank(4) + 1
    assert NoiseFilter(("green", "blue"), support=("blue",)).hdl_params() == \
        {"DATA_W": 2, "SUPPORT": 1}
    with pytest.raises(ValueError, match="support"):
        NoiseFilter(("green", "blue"), support=("red",))


@pytest.mark.parametrize("support", icarus_sample(["blue", "green+blue"], ["blue"]))
def test_rtl_support(sim, tmp_path, support):
    """The mark support mode against the model, random marks with runs, idle-free and with
    the narrowest vblank the 3 x 3 window takes."""
    frames = marks(77, 2, 12, 16, p=0.6)
    nf = NoiseFilter(("green", "blue"), support=support.split("+"))
    r = run_video(sim, TOP, nf, frames, tmp_path,
                  timing={"hblank": 2, "fv_pre": 1, "vblank": min_vblank(16, 1) + 1})
    assert r["group0"]["samples"] == frames.size and r["err"] == 0


def test_rtl_one_colour(sim, tmp_path):
    frames = marks(5, 2, 12, 16, bits=1)
    run_case(sim, tmp_path, frames, colours=("blue",))


def test_rtl_random_idles(sim, tmp_path):
    """Seeded idle clocks anywhere (the HDL source draws them)."""
    frames = marks(9, 3, 12, 20)
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=5, seed=2026)
    r = run_case(sim, tmp_path, frames, stim=stim, timing={"vblank": min_vblank(20)})
    assert r["group0"]["frames"] == 3


def test_rtl_glitch_flagged_and_recovered(sim, tmp_path):
    frames = marks(3, 2, 10, 16)
    r = run_case(sim, tmp_path, frames, stim=Stimulus(glitch=(0, 4, 5)),
                 timing={"hblank": 3, "vblank": 64}, expect_err=ERR_FILTER)
    assert r["group0"]["frames"] == 1


def test_rtl_random_values_all_bits(sim, tmp_path):
    frames = random_frames(4, 2, 8, 12, bits=2)
    run_case(sim, tmp_path, frames, per_frame_start=True)


@pytest.mark.full
def test_full_frame_1280x1024(sim, tmp_path):
    """One full frame: the marks of a rendered scene's labels (the renderer's true masks, blue
    in bit 0 and green in bit 1) plus sparse noise, which the filter must remove."""
    from models.render import render_default_scene
    sc = render_default_scene(1280, 1024, seed=3)
    green, blue = _true_masks(sc)
    rng = np.random.default_rng(1)
    noise = rng.random((1024, 1280)) < 0.01
    m = ((green | noise).astype(np.int64) << 1) | (blue | noise[::-1]).astype(np.int64)
    r = run_case(sim, tmp_path, m[None], mon_in=False, max_frames=1,
                 timing={"hblank": 32, "fv_pre": 8, "fv_post": 8})
    assert r["group0"]["samples"] == 1280 * 1024


def _true_masks(render):
    """Green ring and blue disc pixels of the rendered labels (the renderer's ground truth)."""
    green = np.zeros(render.rgb12.shape[:2], bool)
    blue = np.zeros_like(green)
    for t in render.truth:
        green |= t.ring_mask
        blue |= t.disc_mask
    assert blue.sum() > 100 and green.sum() > 100, "the scene's labels are not in view"
    return green, blue


@pytest.mark.parametrize("bits", icarus_sample([36, 64], [64]))
def test_rtl_wide_samples(sim, tmp_path, bits):
    """The kit carries samples up to 64 bits (source $fread of 5 and 8 bytes a word, monitor
    records of 160 bits): the filter with one mark bit per colour for 36 and 64 colours."""
    frames = random_frames(bits, 1, 6, 8, extremes=False, bits=bits).astype(np.uint64)
    frames |= np.uint64((1 << bits) - 1) * (np.arange(6)[None, :, None] % 3 != 0)
    run_case(sim, tmp_path, frames, colours=[f"c{i}" for i in range(bits)])


# ---------------------------------------------------------------- a two-stage chain
CHAIN = BenchTop("nf_chain", rtl=("noise_filter", "stream_window"), cam_rx=False, taps=("nf1",))


def chain_model():
    from models.pipeline import Chain
    return Chain(NoiseFilter(name="nf1"), NoiseFilter(name="nf2"))


def test_chain_five_row_filter(sim, tmp_path):
    """Two filters in series keep a mark with two marked rows above and below it; every stage
    boundary (the source, the tap between the filters, the output) is scored."""
    frames = marks(21, 2, 16, 12, p=0.9)
    r = run_video(sim, CHAIN, chain_model(), frames, tmp_path,
                  timing={"vblank": 2 * min_vblank(12)})
    assert r["group0"]["taps"] == ["nf1", "nf2", "source"]
    # independent: scipy erosion with a 5x1 element, border unmarked
    from models.pipeline import unpack
    out = np.load(tmp_path / "frames.npy")
    ref = np.stack([sum(ndimage.binary_erosion((f >> b) & 1, structure=np.ones((5, 1), bool),
                                               border_value=0).astype(np.int64) << b
                        for b in range(2)) for f in out])
    assert np.array_equal(chain_model().pack(chain_model().values(frames)), ref)
    assert unpack(ref, [1, 1]).shape == (2, 16, 12, 2)


@pytest.mark.parametrize("stage", icarus_sample(["nf1", "nf2"], ["nf2"]))
def test_chain_names_the_first_broken_stage(sim, tmp_path, stage):
    """One expected value wrong in one stage: the report names that stage first (a wrong nf1
    also makes nf2's expectation differ; a wrong nf2 leaves nf1 exact)."""
    from tb.runner import SimulationFailed
    frames = marks(22, 1, 16, 12, p=0.9)
    frames[0, 5:12, 4] = 3                              # a long run: marked after both filters
    pattern = (rf"first differing stage {stage}: 1 samples differ in value; first: frame 0 "
               r"row 8 column 4 channel green")
    with pytest.raises(SimulationFailed, match=pattern) as exc:
        run_video(sim, CHAIN, chain_model(), frames, tmp_path, run_name=f"poison-{stage}",
                  poison={"stage": stage, "frame": 0, "row": 8, "column": 4, "field": 0})
    msg = str(exc.value)
    assert ("later stages differ too" in msg) == (stage == "nf1")
    # the model's expected waves of that stage were written beside the run: read them back and
    # find the reported value on the reported clock, at the simulator's time of that edge
    import re
    from tb.claims import Dump
    from tb.waves import edge_time_ps
    m = re.search(r"channel green expected (\d+) got (\d+) \(clock (\d+)\).*?Expected waves: "
                  rf"(\S+group0-{stage}-expected\.vcd)", msg)
    assert m, msg
    want, got, clock, vcd = int(m.group(1)), int(m.group(2)), int(m.group(3)), m.group(4)
    assert want != got
    ts, vs = Dump(vcd).changes("expected.m_green")
    i = int(np.searchsorted(ts, edge_time_ps(clock) - 1, side="right")) - 1
    assert int(vs[i]) == want, "the expected VCD does not hold the reported value there"
