"""OPC motion detection (Yu 2011 4.6; docs/algorithms.md section 7, docs/opc.md):
rtl/opc.v == models/opc.py on whole frames and clocks (marks and per-frame counts), both
simulators, and the model against independent references.

The references written here: slot sums by a numpy reshape (the model sums strided slices),
the weighted comparison by plain Python bit tests, the noise filter by scipy's binary erosion
on the slot grid, hand-worked slot values and events. The RTL runs on the kit
(tb/opc/tb_opc.v + tb/test_video.py) fed straight from the source with 36-bit {R, G, B}
samples (cam_rx=False, the demosaicker's output format); the count records of the second
monitor (+count_out) are scored here against the model, values and clocks, by the record
scoreboard (tb/records.py).
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from models import opc as opc_model
from models import regmap
from models.opc import DEFAULTS, Opc, events, min_vblank, pack_rgb, replay_clocks, slot_values
from models.stream import Stimulus
from tb.capture import read_capture
from tb.kit import prepare
from tb.opc.bench import TOP
from tb.records import Records, check_records, records_from_capture, spec_bits
from tests.budget import icarus_sample

ERR_OPC = 1
ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------- independent references
def ref_slots(rgb: np.ndarray, slot_w: int, bands) -> np.ndarray:
    """Band counts per slot by reshape, saturated at 31."""
    h, w, _ = rgb.shape
    lo = np.array([b[0] for b in bands])
    hi = np.array([b[1] for b in bands])
    ones = ((rgb >= lo) & (rgb <= hi)).astype(np.int64)
    return np.minimum(ones.reshape(h, w // slot_w, slot_w, 3).sum(axis=2), 31)


def ref_event(n: int, o: int, k: int) -> bool:
    """Plain Python: a change of bit 4 or bit 3 counts; otherwise a change of the three low
    bits counts when it is at least k."""
    if (n & 0b10000) != (o & 0b10000) or (n & 0b01000) != (o & 0b01000):
        return True
    return n != o and abs(n - o) >= k


def ref_marks(frames_rgb: np.ndarray, slot_w: int, k: int, bands) -> np.ndarray:
    """The whole detector from the references: (F, H, W) marks."""
    out = []
    prev = None
    for rgb in frames_rgb:
        v = ref_slots(rgb, slot_w, bands)
        h, s, _ = v.shape
        mv = np.zeros((h, s), bool)
        if prev is not None:
            for y in range(h):
                for j in range(s):
                    mv[y, j] = all(ref_event(int(v[y, j, c]), int(prev[y, j, c]), k)
                                   for c in range(3))
        prev = v
        kept = ndimage.binary_erosion(mv, structure=np.ones((3, 1), bool), border_value=0)
        out.append(np.kron(kept.astype(np.int64), np.ones((1, slot_w), np.int64)))
    return np.stack(out)


def blocks(seed: int, n: int, h: int, w: int, step: int = 16, size=(5, 30)) -> np.ndarray:
    """(n, h, w, 3) RGB: a dim noisy background (below the default bands) and a bright block
    that moves ``step`` pixels right per frame; a second block that stays put."""
    rng = np.random.default_rng(seed)
    rgb = rng.integers(200, 1800, (n, h, w, 3))
    bh, bw = size
    for f in range(n):
        x0 = (3 + step * f) % max(1, w - bw)
        rgb[f, 1:1 + bh, x0:x0 + bw] = rng.integers(2400, 4095, (bh, bw, 3))
        rgb[f, h - 3:, w - 8:] = 3500                         # static bright corner
    return rgb


# ---------------------------------------------------------------- model vs references
@pytest.mark.parametrize("slot_w, w", [(32, 64), (8, 48), (1, 6), (3, 12)])
def test_slot_values_against_reshape(slot_w, w):
    rng = np.random.default_rng(slot_w)
    rgb = rng.integers(0, 4096, (5, w, 3))
    bands = ((1000, 3000), (0, 2047), (2048, 4095))
    assert np.array_equal(slot_values(rgb, slot_w, bands), ref_slots(rgb, slot_w, bands))


def test_slot_values_hand_worked():
    """One 64-pixel row, 32-pixel slots, band [100, 200] for every colour: slot 0 has R in
    band on 10 pixels (the band edges 100 and 200 included, 99 and 201 not), G on all 32
    (saturates to 31), B on none; slot 1 has R on 31, G on 0, B on 1."""
    bands = ((100, 200),) * 3
    rgb = np.zeros((1, 64, 3), np.int64)
    rgb[0, :8, 0] = 150
    rgb[0, 8, 0], rgb[0, 9, 0], rgb[0, 10, 0], rgb[0, 11, 0] = 100, 200, 99, 201
    rgb[0, :32, 1] = 120
    rgb[0, 32:63, 0] = 180
    rgb[0, 40, 2] = 200
    assert slot_values(rgb, 32, bands).tolist() == [[[10, 31, 0], [31, 0, 1]]]


def test_weighted_comparison_against_plain_python():
    n, o = np.meshgrid(np.arange(32), np.arange(32), indexing="ij")
    for k in (0, 1, 4, 7, 8, 31):
        ref = np.array([[ref_event(int(a), int(b), k) for b in range(32)] for a in range(32)])
        assert np.array_equal(events(n, o, k), ref), k


def test_weighted_comparison_hand_worked():
    """K = 4: 7 -> 8 is one count but crosses into bit 3 (a high-bit change): an event;
    8 -> 11 (3, low bits only) is not; 8 -> 12 (4) is; 31 -> 24 (7, high bits 11 both) is;
    20 -> 17 (3) is not; equal values never are (even with K = 0)."""
    pairs = [(8, 7), (11, 8), (12, 8), (24, 31), (17, 20), (5, 5)]
    assert events([p[0] for p in pairs], [p[1] for p in pairs], 4).tolist() == \
        [True, False, True, True, False, False]
    assert not events(9, 9, 0) and events(9, 8, 0)


@pytest.mark.parametrize("seed", range(3))
def test_model_against_reference_pipeline(seed):
    rgb = blocks(seed, 4, 9, 96, step=20)
    rgb[2, 4, 40:70] = 4000               # a one-row flash: removed by the noise filter
    m = Opc()
    got = m.marks(pack_rgb(rgb))
    ref = ref_marks(rgb, 32, DEFAULTS["k"], DEFAULTS["bands"])
    assert np.array_equal(got, ref)
    assert got[1:].any(), "the case has motion"
    assert not got[0].any(), "the first frame has no page to compare with"
    assert np.array_equal(m.counts(pack_rgb(rgb)), ref[:, :, ::32].sum(axis=(1, 2)))


def test_first_frame_rule():
    """No marks and a count of 0 for the first frame whatever it holds; an identical second
    frame has none either; a changed third one has."""
    rgb = blocks(4, 3, 8, 64)
    rgb[1] = rgb[0]
    rgb[2, 1:6, :32], rgb[2, 1:6, 32:62] = 500, 3000      # the block jumps to slot 1
    m = Opc()
    assert m.counts(pack_rgb(rgb)).tolist()[:2] == [0, 0]
    assert m.counts(pack_rgb(rgb))[2] > 0


def test_model_clocks_hand_worked():
    """4x3 frame, 2-pixel slots, inputs presented on consecutive clocks 10..21: slot ends
    on 11, 13, 15, ...; the input register, then replay pixel i on end + 3 + i; marks on the
    noise filter's clocks of the replay (centre k leaves on te(k + 4) + 2, the last row in
    the flush after te = 24)."""
    t = np.arange(10, 22).reshape(3, 4)
    te = replay_clocks(t, 2)
    assert te.tolist() == [[14, 15, 16, 17], [18, 19, 20, 21], [22, 23, 24, 25]]
    clk = Opc(slot_w=2).clocks(t[None])[0]
    assert clk.tolist() == [[20, 21, 22, 23], [24, 25, 26, 27], [28, 29, 30, 31]]
    assert Opc(slot_w=2).count_clocks(t[None]).tolist() == [32]


def test_bad_parameters_are_refused():
    with pytest.raises(ValueError, match="multiple of the slot width"):
        Opc().marks(np.zeros((2, 48), np.int64))
    with pytest.raises(ValueError, match="K must be"):
        Opc(k=32)
    with pytest.raises(ValueError, match="12-bit"):
        Opc(bands=((0, 4096), (0, 1), (0, 1)))


def test_rtl_defaults_are_the_models():
    """The RTL header's parameter defaults are the model's DEFAULTS (defined once there; the
    benches always pass them explicitly)."""
    text = (ROOT / "rtl" / "opc.v").read_text()
    got = {m.group(1): int(m.group(2)) for m in
           re.finditer(r"parameter integer (\w+)\s*=\s*(\d+)\s*,", text)}
    assert got["SLOT_W"] == Opc().hdl_params()["SLOT_W"] == DEFAULTS["slot_w"]
    assert (got["WIDTH"], got["HEIGHT"]) == (1280, 1024)
    assert not {"LO_R", "HI_R", "K"} & set(got), "K and the bands are runtime inputs"
    d = regmap.defaults()                 # K and the bands: the register map's defaults
    assert (DEFAULTS["k"], DEFAULTS["bands"]) == opc_model.settings_of(d)
    assert all(regmap.BY_NAME[n].wired and regmap.BY_NAME[n].block == "opc"
               for n in ("opc_k",) + opc_model.BAND_REGS)


# ---------------------------------------------------------------- RTL runs
def run_opc(sim: str, model: Opc, rgb: np.ndarray, work: Path, run_name: str = "opc",
            **kw) -> dict:
    """Play RGB frames (F, H, W, 3) through tb_opc; the kit scores the marks (values and
    clocks); here the count records are scored against the model by tb.records.check_records:
    one per complete frame scored, value and clock. Returns the bench's summary with the counts
    and ``frames`` (frames scored, over every group). K and the bands reach the RTL only
    through the register map: a model with other settings than the defaults is written there
    before frame 0 (``Opc.reg_writes``; the kit then plays one frame per group and scores each
    from the model configured by the register images, ``model`` only gives the slot width),
    and ``kw["reg_writes"]`` change them later."""
    frames = pack_rgb(rgb)
    writes = list(kw.pop("reg_writes", None) or [])
    if (model.k, model.bands) != (DEFAULTS["k"], DEFAULTS["bands"]):
        writes = model.reg_writes(0) + writes
    if writes:
        kw["reg_writes"] = writes
        images = regmap.frame_images(writes, len(frames))
        model = model.configure_frames(images)           # the model of the counts below
    case = prepare(TOP, model, frames, work, **kw)
    case.plusargs.append("+count_out=count.bin")
    rdir = case.run(sim, run_name)
    result = json.loads((rdir / "result.json").read_text())
    result["run_dir"] = str(rdir)
    if kw.get("mode", "source") != "source":
        return result
    f, h, w = frames.shape
    glitch = kw.get("stim").glitch if kw.get("stim") is not None else None
    cut = glitch[0] if glitch is not None else kw["reset"][0] if "reset" in kw else None
    clean0 = 0 if cut is None else cut + 1
    n = f - clean0
    cin = read_capture(rdir / "mon_in.bin", 36)
    t_in = cin.cycle[len(cin) - n * h * w:].reshape(n, h, w)
    spec = [("count", int(np.ceil(np.log2((w // model.slot_w) * h + 1))), False)]
    got = records_from_capture(read_capture(rdir / "count.bin", spec_bits(spec)), spec,
                               "count_valid_o")
    got = got[len(got) - n:]                      # the records of the frames scored
    want = Records.from_rows(spec, model.count_clocks(t_in),
                             [[int(c)] for c in model.counts(frames[clean0:])], "count_valid_o")
    check_records(want, got, rdir, "opc-count",
                  context=[f"frame {clean0 + i}" for i in range(n)])
    got = got.fields["count"]
    result["counts"] = got.tolist()
    result["frames"] = sum(v["frames"] for k, v in result.items() if k.startswith("group"))
    result["count_records"] = len(read_capture(rdir / "count.bin", spec_bits(spec)))
    return result


SMALL = {"hblank": 4, "fv_pre": 1, "fv_post": 1, "vblank": min_vblank(64) + 2}


def test_rtl_moving_blocks(sim, tmp_path):
    """64x8, 32-pixel slots, four frames of a moving block: marks and counts exact."""
    rgb = blocks(1, 4, 8, 64)
    r = run_opc(sim, Opc(), rgb, tmp_path, timing=SMALL)
    assert r["group0"]["frames"] == 4 and r["err"] == 0
    assert r["counts"][0] == 0 and sum(r["counts"][1:]) > 0, r["counts"]
    assert r["count_records"] == 4


@pytest.mark.parametrize("slot_w, w, h, k", icarus_sample([(8, 48, 6, 4), (3, 12, 5, 0), (1, 8, 4, 1)],
                                                         [(8, 48, 6, 4)]))
def test_rtl_slot_widths(sim, tmp_path, slot_w, w, h, k):
    """Other slot widths (odd, one pixel), K 0 and 1, other bands; no horizontal blanking."""
    rng = np.random.default_rng(slot_w)
    rgb = rng.integers(0, 4096, (3, h, w, 3))
    rgb[0, :4] = (2000, 1000, 2000)                     # rows in every band ...
    rgb[1, :4] = (4000, 4000, 0)                        # ... then in none: they move
    model = Opc(slot_w=slot_w, k=k, bands=((1000, 3000), (0, 2047), (1500, 4095)))
    run_opc(sim, model, rgb, tmp_path, timing={"hblank": 0, "fv_pre": 0, "fv_post": 0,
                                               "vblank": min_vblank(w)})
    assert model.marks(pack_rgb(rgb))[1:].any()


def test_rtl_random_idles(sim, tmp_path):
    """Seeded idle clocks anywhere in the stream (the HDL source draws them)."""
    rgb = blocks(2, 3, 8, 64, step=24)
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=5, seed=2026)
    r = run_opc(sim, Opc(), rgb, tmp_path, stim=stim, timing={"vblank": min_vblank(64)})
    assert r["group0"]["frames"] == 3


def test_rtl_first_frame_no_marks(sim, tmp_path):
    """After reset the page RAM holds nothing valid: the first frame (full of bright slots, a
    storm against an all-zero page) gives no marks and a count of 0."""
    rgb = np.full((2, 8, 64, 3), 3000)
    rgb[1, 2:6, :32] = 100                               # the second frame changes
    r = run_opc(sim, Opc(), rgb, tmp_path, timing=SMALL,
                save_output=str(tmp_path / "marks.npy"))
    out = np.load(tmp_path / "marks.npy")[..., 0]
    assert not out[0].any() and r["counts"][0] == 0
    assert out[1].any() and r["counts"][1] == 2         # rows 2..5 moved; filter keeps 3, 4
    assert out[1, 3:5, :32].all() and out[1].sum() == 64


def test_rtl_glitch_then_good_frames(sim, tmp_path):
    """A line cut short in frame 1 (err flagged): the page is invalid, so frame 2 -- very
    different from frame 1 -- is a first frame (no motion storm: no marks, count 0) and frame
    3 is compared with frame 2. The kit scores frames 2 and 3 against the model started
    afresh there; the counts come from the frames that completed (0, 2, 3)."""
    rgb = blocks(3, 4, 8, 64)
    rgb[2] = np.where(rgb[1] > 2000, 300, 3500)         # frame 2 inverts frame 1
    m = Opc()
    assert m.moving(pack_rgb(rgb[1:3]))[1].sum() > 8, "compared with frame 1: a storm"
    r = run_opc(sim, m, rgb, tmp_path, stim=Stimulus(glitch=(1, 3, 10)),
                timing={"hblank": 3, "vblank": min_vblank(64) + 2}, expect_err=ERR_OPC)
    assert r["group0"]["frames"] == 2
    assert r["counts"] == m.counts(pack_rgb(rgb[2:])).tolist() and r["counts"][0] == 0
    assert r["count_records"] == 3, "the glitched frame gives no count"


# ---------------------------------------------------------------- the rendered sequences
def accuracy_sequences():
    """scripts/opc_accuracy.py's sequences (the same code makes the accuracy table)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("opc_accuracy",
                                                  ROOT / "scripts" / "opc_accuracy.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


SEQ_NAMES = ("robots", "person", "static", "slow light", "sudden light")   # sequences() order
# small frames: bands that see the dark carpet and the dark blob, 8-pixel slots, K 2, so that
# every moving sequence marks something at 64x32 (the defaults see only the robots' white tops)
SMALL_SEQ_MODEL = {"slot_w": 8, "k": 2, "bands": ((0, 400), (0, 1000), (0, 1000))}


def test_rtl_rendered_sequences_small(sim, tmp_path):
    """The five sequences of the accuracy table (robots driving, the person-sized blob walking
    towards and away, a static scene with sensor noise, a slow and a sudden lighting change),
    four 64x32 frames each, played back to back in one run: marks and counts exact."""
    acc = accuracy_sequences()
    seqs = acc.sequences(64, 32, 4)
    assert len(seqs) == len(SEQ_NAMES)
    rgb = np.concatenate([acc.rgb_frames(sc) for sc in seqs.values()])
    m = Opc(**SMALL_SEQ_MODEL)
    raw = m.moving(pack_rgb(rgb)).reshape(5, 4, 32, -1)[:, 1:].sum(axis=(1, 2, 3))
    assert raw[[0, 1, 4]].min() > 0 and raw[[2, 3]].max() == 0, raw    # within each sequence
    r = run_opc(sim, m, rgb, tmp_path, max_frames=20, timing=SMALL)
    assert r["frames"] == 20 and sum(r["counts"]) > 0


def test_rtl_security_chain_from_the_camera(sim, tmp_path):
    """Security mode as the chip feeds it: the rendered robots-driving sequence as Bayer frames
    through camera -> cam_rx -> demosaic -> opc (tb/security), K and the bands written to the
    register map before frame 0 and K changed before frame 2: the demosaic tap and the marks
    scored, values and clocks; the marks are not all empty."""
    from models.demosaic import min_vblank as demosaic_vblank
    from tb.kit import run_video
    from tb.opc.bench import SECURITY_TOP, security_chain
    from models.render import render
    acc = accuracy_sequences()
    scenes = acc.sequences(64, 32, 4)["robots driving (3 cm / frame)"]
    raw = np.stack([render(sc).bayer("GRBG") for sc in scenes])
    m = Opc(**SMALL_SEQ_MODEL)
    writes = m.reg_writes(0) + [{"frame": 2, "name": "opc_k", "value": 1}]
    images = regmap.frame_images(writes, len(raw))
    vb = max(min_vblank(64), demosaic_vblank(64, "linear")) + 2
    r = run_video(sim, SECURITY_TOP, security_chain(m), raw, tmp_path, reg_writes=writes,
                  timing={"hblank": 4, "fv_pre": 1, "fv_post": 1, "vblank": vb})
    assert r["err"] == 0 and r["group0"]["taps"] == ["cam_rx", "demosaic", "opc"]
    marks = np.asarray(security_chain(m).configure_frames(images).values(raw))
    assert marks[1:].any() and not marks[0].any()       # the case is not vacuous


def test_rtl_security_chain_flags_its_own_cam_rx(sim, tmp_path):
    """rtl/security.v holds its own cam_rx (tb/security: the harness has none, DUT_CAM 1): a
    frame a line short into the 64x32 build raises that cam_rx's flag, which the harness takes
    as its cam_rx bit (ERR_N = 2: above demosaic, opc); the demosaicker sees no short frame
    by itself (tests/test_demosaic.py), so its flag stays low."""
    from tb.kit import run_video
    from tb.opc.bench import SECURITY_TOP, security_chain
    frames = np.full((1, 31, 64), 2048, dtype=np.int64)
    r = run_video(sim, SECURITY_TOP, security_chain(Opc(**SMALL_SEQ_MODEL)), frames, tmp_path,
                  mode="flags", hdl_size=(64, 32), timing={"hblank": 4}, expect_err=0b100)
    assert r["err"] == 0b100


def test_security_top_takes_camera_pins_only(tmp_path):
    """The security bench's device under test holds cam_rx: a stream-pins run is refused."""
    from tb.kit import prepare
    from tb.opc.bench import SECURITY_TOP, security_chain
    with pytest.raises(ValueError, match="holds cam_rx"):
        prepare(SECURITY_TOP, security_chain(Opc()), np.zeros((1, 8, 64)), tmp_path,
                cam_rx=False)


@pytest.mark.full
def test_full_robots_driving_1280x1024(sim, tmp_path):
    """The accuracy table's first sequence at 1280x1024, two frames, the thesis configuration
    (32-pixel slots, K 4, bands [2048, 4095]): the first gives nothing, the second marks the
    robots' white tops; every mark and clock and both counts exact."""
    acc = accuracy_sequences()
    rgb = acc.rgb_frames(acc.sequences(1280, 1024, 2)["robots driving (3 cm / frame)"])
    r = run_opc(sim, Opc(), rgb, tmp_path, max_frames=2,
                timing={"hblank": 32, "fv_pre": 8, "fv_post": 8})
    assert r["group0"]["samples"] == 2 * 1280 * 1024
    assert r["counts"][0] == 0 and r["counts"][1] > 100, r["counts"]


@pytest.mark.slow
@pytest.mark.full
@pytest.mark.parametrize("index", range(5), ids=SEQ_NAMES)
def test_slow_rendered_sequence_1280x1024(sim, tmp_path, index):
    """Each sequence of the accuracy table at 1280x1024, four frames, the thesis
    configuration, on Verilator (the conftest hook keeps Icarus full frames out)."""
    if sim != "verilator":
        pytest.skip("full frames: Verilator only")
    acc = accuracy_sequences()
    rgb = acc.rgb_frames(list(acc.sequences(1280, 1024, 4).values())[index])
    r = run_opc(sim, Opc(), rgb, tmp_path, timing={"hblank": 32, "fv_pre": 8, "fv_post": 8})
    assert r["group0"]["samples"] == 4 * 1280 * 1024 and r["counts"][0] == 0


# ---------------------------------------------------------------- malformed frames, reset, K
@pytest.mark.parametrize("lines", icarus_sample([7, 9], [7]))
def test_rtl_short_or_long_frame_then_good_frames(sim, tmp_path, lines):
    """A frame a line short (7 lines) or long (9) into the 8-line build (the kit's prelude),
    then three good frames, the first of them the inverse of the bad one (compared with it: a
    storm). The bad frame leaves the page invalid: the first good frame gives no marks and a
    count of 0 (the kit scores the good frames against the model started afresh), the next
    ones are compared normally."""
    bad = blocks(6, 1, lines, 64)
    rgb = blocks(7, 3, 8, 64)
    rgb[0, :7] = np.where(bad[0, :7] > 2000, 300, 3500)
    storm = Opc().moving(pack_rgb(np.stack([bad[0, :7], rgb[0, :7]])))[1]
    assert storm.sum() > 8, "compared with the bad frame: a storm"
    r = run_opc(sim, Opc(), rgb, tmp_path, prelude=pack_rgb(bad), timing=SMALL,
                expect_err=ERR_OPC)
    assert r["prelude"]["height"] == lines and r["prelude"]["nonzero"] == 0
    assert r["group0"]["frames"] == 3 and r["counts"][0] == 0 and sum(r["counts"]) > 0


@pytest.mark.parametrize("where, err", [((1, 4, 10), ERR_OPC), ((1, 7, 63), 0)],
                         ids=["inside", "last-sample"])
def test_rtl_reset_mid_frame(sim, tmp_path, where, err):
    """The cores are reset in frame 1 (the harness's mid-stream reset; the source goes on),
    at row 4, column 10 -- the rest of frame 1 then arrives outside a frame (err_o, ignored)
    -- or on its last sample (nothing follows: no error; only the reset can invalidate the
    page there). Frame 2 -- the inverse of frame 1 -- is a first frame (no marks, count 0),
    frame 3 is compared with frame 2; counts of frames 0, 2, 3."""
    rgb = blocks(8, 4, 8, 64)
    rgb[2] = np.where(rgb[1] > 2000, 300, 3500)
    m = Opc()
    assert m.moving(pack_rgb(rgb[1:3]))[1].sum() > 8
    r = run_opc(sim, m, rgb, tmp_path, reset=list(where), timing=SMALL, expect_err=err)
    assert r["err"] == err
    assert r["group0"]["frames"] == 2
    assert r["counts"] == m.counts(pack_rgb(rgb[2:])).tolist() and r["counts"][0] == 0
    assert r["counts"][1] > 0 and r["count_records"] == 3


@pytest.mark.icarus_slow          # Icarus: the bands change (same register path) stands for it
def test_rtl_k_change_between_frames(sim, tmp_path):
    """K through the register map (opc_k, written between frames 2 and 3 over the harness's
    write port): 31 for frames 0..2, 1 from frame 3 on. Slot changes of 2 in the low bits: no
    event at K 31, an event at K 1; scored exactly against the model configured from each
    frame's register image, and frame 3 differs from what K 31 gives."""
    rgb = np.full((4, 8, 64, 3), 500)
    for f in range(4):
        n = 12 + 2 * (f % 2)                       # slot values 12, 14, 12, 14 (low bits)
        rgb[f, 1:7, :n] = 3000
        rgb[f, 1:7, 32:32 + n] = 3000
    writes = Opc(k=31).reg_writes(0)[:1] + [{"frame": 3, "name": "opc_k", "value": 1}]
    m = Opc().configure_frames(regmap.frame_images(writes, 4))
    counts = m.counts(pack_rgb(rgb)).tolist()
    assert counts == [0, 0, 0, 8], counts           # 2 slots x 4 rows after the filter
    assert Opc(k=31).counts(pack_rgb(rgb))[3] == 0 and Opc(k=1).counts(pack_rgb(rgb))[1] == 8
    r = run_opc(sim, Opc(), rgb, tmp_path, timing=SMALL, reg_writes=writes)
    assert r["counts"] == counts and r["frames"] == 4


@pytest.mark.icarus_slow          # Icarus: the mid-frame band write stands for it
def test_rtl_mid_frame_k_write_applies_from_the_next_frame(sim, tmp_path):
    """opc_k := 1 written in the middle of frame 2 (K 31 before): frame 2 is compared whole
    at K 31 (no marks; at K 1 its slots would move, checked on the model), frame 3 at K 1
    (8 marked slots). The bench checks the write's clock is inside frame 2."""
    from models.stream import CameraTiming
    rgb = np.full((4, 8, 64, 3), 500)
    for f in range(4):
        n = 12 + 2 * (f % 2)
        rgb[f, 1:7, :n] = 3000
        rgb[f, 1:7, 32:32 + n] = 3000
    period = CameraTiming(**SMALL).frame_period(64, 8)
    writes = [{"frame": 0, "name": "opc_k", "value": 31},
              {"frame": 2, "name": "opc_k", "value": 1, "at": period // 2}]
    imgs = regmap.frame_images(writes, 4)
    assert [im["opc_k"] for im in imgs] == [31, 31, 31, 1]
    counts = Opc().configure_frames(imgs).counts(pack_rgb(rgb)).tolist()
    assert counts == [0, 0, 0, 8], counts
    assert Opc(k=1).counts(pack_rgb(rgb))[2] == 8, "K 1 at once would mark frame 2"
    r = run_opc(sim, Opc(), rgb, tmp_path, timing=SMALL, reg_writes=writes)
    assert r["counts"] == counts and r["frames"] == 4 and r["err"] == 0


def band_frames() -> np.ndarray:
    """(4, 8, 64, 3): slot 1 (columns 32..51) of rows 1..6 is (3000, 3000, 3000) in every
    frame; slot 0 holds (1500, 1500, 1500) in columns 0..7 of row 0 (every frame) and in
    columns 0..19 of rows 1..6 (frames 0..2), the rest dark (100). The default bands
    (2048..4095) see only slot 1; a band of 1000..2047 on every colour only slot 0. Row 0's
    slot 0 counts exactly 8 under the low band, 7 without its first pixel (the frame's first
    sample): bit 3 of the slot value depends on that one pixel."""
    rgb = np.full((4, 8, 64, 3), 100)
    rgb[:, 0, :8] = 1500
    rgb[:3, 1:7, :20] = 1500
    rgb[:, 1:7, 32:52] = 3000
    return rgb


BAND_LOW = [{"frame": 2, "name": f"opc_{lh}_{c}", "value": v}
            for c in "rgb" for lh, v in (("lo", 1000), ("hi", 2047))]


def test_rtl_bands_change_between_frames(sim, tmp_path):
    """The six band bounds through the register map, written before frame 2. Frame 2's slot
    values are taken under the new bands and compared with frame 1's under the old ones:
    slot 0 moves in rows 0..6 (5 marks after the filter), slot 1 in rows 1..6 (4): 9. Frame
    3, under the new bands like frame 2: slot 0 of rows 1..6 goes dark (4 marks), row 0
    stays 8 = 8. A core that took frame 2's first sample under the old bands (the register
    map's active bank switches on that very clock) would have stored 7 there: row 0 would
    move in frame 3 too and slot 0 of row 1 be marked (5, checked on the model by darkening
    that pixel). Either band setting throughout gives other counts."""
    rgb = band_frames()
    imgs = regmap.frame_images(BAND_LOW, 4)
    m = Opc().configure_frames(imgs)
    counts = m.counts(pack_rgb(rgb)).tolist()
    assert counts == [0, 0, 9, 4], counts
    stale = rgb.copy()
    stale[2, 0, 0] = 100                             # frame 2's first pixel outside the band
    assert m.counts(pack_rgb(stale)).tolist() == [0, 0, 9, 5]
    assert Opc(bands=((1000, 2047),) * 3).counts(pack_rgb(rgb)).tolist() == [0, 0, 0, 4]
    assert Opc().counts(pack_rgb(rgb)).tolist() == [0, 0, 0, 0]
    r = run_opc(sim, Opc(), rgb, tmp_path, timing=SMALL, reg_writes=BAND_LOW)
    assert r["counts"] == counts and r["frames"] == 4 and r["err"] == 0


def test_rtl_band_edges_and_k_1(sim, tmp_path):
    """Band bounds and K where one bit decides (make mutate: opc). Bands 1001..2000 on every
    colour: frame 1 has red 1000 in slot 0 (one below the odd lower bound: a red bit 0 stuck
    at 1 would count it) and red 993 in slot 1 (a red bit 3 stuck at 1 would make it 1001),
    green and blue in the band in both; frames 0 and 2 are dark. Green and blue have events
    every frame, red none: no slot moves (a slot needs all three). Then K = 1 with the default
    bands: slot 0 counts 10, then 11 bright pixels per row (they differ in bit 0 only: the
    event |n - o| >= 1 must see it)."""
    rgb = np.full((3, 8, 64, 3), 100)
    rgb[1, 1:7, :32] = (1000, 1500, 1500)
    rgb[1, 1:7, 32:] = (993, 1500, 1500)
    bands = ((1001, 2000),) * 3
    assert Opc(bands=bands).counts(pack_rgb(rgb)).tolist() == [0, 0, 0]
    assert Opc(bands=((1000, 2000),) * 3).counts(pack_rgb(rgb)).tolist()[1] > 0
    assert Opc(bands=((993, 2000),) * 3).counts(pack_rgb(rgb)).tolist()[1] > 0
    r = run_opc(sim, Opc(bands=bands), rgb, tmp_path, timing=SMALL, run_name="edges")
    assert r["counts"] == [0, 0, 0] and r["err"] == 0
    rgb = np.full((3, 8, 64, 3), 100)
    rgb[0, 1:7, :10] = 3000
    rgb[1, 1:7, :11] = 3000
    rgb[2, 1:7, :11] = 3000
    counts = Opc(k=1).counts(pack_rgb(rgb)).tolist()
    assert counts[1] > 0 and Opc(k=2).counts(pack_rgb(rgb)).tolist()[1] == 0
    r = run_opc(sim, Opc(k=1), rgb, tmp_path, timing=SMALL, run_name="k1")
    assert r["counts"] == counts and r["err"] == 0


def test_rtl_mid_frame_band_write_applies_from_the_next_frame(sim, tmp_path):
    """opc_lo_r := 4095 (R of 3000 no longer in its band) written in the middle of frame 1.
    Slot 1 of rows 1..6 keeps R at 3000 and flips G and B between 3000 and 100 every frame:
    G and B change every frame, R decides. Frame 1 is taken whole under the old bands (no
    marks), frame 2 under the new one (R drops from 20 to 0: slot 1 moves, 4 marked slots
    after the filter), frame 3 again none. Applied at once, frame 1's lower half would already
    differ (checked on the model); the bench checks the write's clock is inside frame 1."""
    from models.stream import CameraTiming
    rgb = np.full((4, 8, 64, 3), 100)
    rgb[:, 1:7, 32:52, 0] = 3000
    rgb[0::2, 1:7, 32:52, 1:] = 3000
    period = CameraTiming(**SMALL).frame_period(64, 8)
    mid = [{"frame": 1, "name": "opc_lo_r", "value": 4095, "at": period // 2}]
    imgs = regmap.frame_images(mid, 4)
    assert imgs[1]["opc_lo_r"] == 2048 and imgs[2]["opc_lo_r"] == 4095
    m = Opc().configure_frames(imgs)
    counts = m.counts(pack_rgb(rgb)).tolist()
    assert counts == [0, 0, 4, 0], counts
    assert Opc().counts(pack_rgb(rgb)).tolist() == [0, 0, 0, 0]
    at_once = Opc().configure_frames([imgs[0], imgs[2]]).moving(pack_rgb(rgb[:2]))[1]
    assert at_once[4:].any() and not m.moving(pack_rgb(rgb[:2]))[1].any()
    r = run_opc(sim, Opc(), rgb, tmp_path, timing=SMALL, reg_writes=mid)
    assert r["counts"] == counts and r["frames"] == 4 and r["err"] == 0
