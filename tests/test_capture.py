"""The monitor-file reader and the frame-source writer, without a simulator."""
from __future__ import annotations

import numpy as np
import pytest

from models.stream import CameraTiming, HEADER_WORDS, MAGIC, pixel_clocks, write_source_file
from tb.capture import Capture, CaptureError, read_capture, record_bytes


def write_records(path, cyc, flags, y, x, data, data_bits):
    """Records as the monitor's $fwrite("%u") writes them: the vector {cycle, flags, y, x,
    data} least significant byte first, padded to whole 32-bit words (checked against both
    simulators' output by the RTL benches)."""
    nb = record_bytes(data_bits)
    dp = nb * 8 - 72
    with open(path, "wb") as f:
        for c, fl, yy, xx, d in zip(cyc, flags, y, x, data):
            v = (int(c) << (dp + 40)) | (int(fl) << (dp + 32)) | (int(yy) << (dp + 16)) | \
                (int(xx) << dp) | int(d)
            f.write(v.to_bytes(nb, "little"))


@pytest.mark.parametrize("bits", [12, 36, 56])
def test_round_trip(tmp_path, bits):
    rng = np.random.default_rng(bits)
    n = 500
    cyc = np.sort(rng.choice(2**32, n, replace=False))
    flags = rng.integers(0, 4, n)
    y, x = rng.integers(0, 2**16, n), rng.integers(0, 2**16, n)
    data = rng.integers(0, 2**bits, n, dtype=np.uint64)
    p = tmp_path / "mon.bin"
    write_records(p, cyc, flags, y, x, data, bits)
    assert p.stat().st_size == n * record_bytes(bits)
    cap = read_capture(p, bits)
    assert np.array_equal(cap.cycle, cyc) and np.array_equal(cap.y, y) and np.array_equal(cap.x, x)
    assert np.array_equal(cap.sof, (flags & 1) == 1) and np.array_equal(cap.eol, (flags & 2) == 2)
    assert np.array_equal(cap.data, data.astype(np.uint64))
    # reading from an offset gives the tail
    tail = read_capture(p, bits, start_byte=100 * record_bytes(bits))
    assert np.array_equal(tail.cycle, cyc[100:])


def test_stray_sof_eol_is_refused(tmp_path):
    """stream_monitor.v writes a clock with sof or eol high and valid low as a record with flag
    bit 3; the reader refuses the file naming that clock and the flag (the rule "no sof / eol
    without valid", which kills threshold's reset mutant; the RTL side: test_threshold)."""
    p = tmp_path / "mon.bin"
    write_records(p, [3, 7, 9], [1, 2 | 8, 0], [0, 0, 0], [0, 1, 2], [1, 2, 3], 12)
    with pytest.raises(CaptureError, match=r"clock 7: eol high while valid is low"):
        read_capture(p, 12)


def test_fields_split_msb_first(tmp_path):
    p = tmp_path / "mon.bin"
    write_records(p, [5], [1], [2], [3], [(0xABC << 24) | (0x123 << 12) | 0xFFF], 36)
    cap = read_capture(p, 36)
    assert cap.fields([12, 12, 12]).tolist() == [[0xABC, 0x123, 0xFFF]]


def _pack(values, widths) -> int:
    """Fields packed most significant first, as the bench tops concatenate them ({a, b, c})."""
    v = 0
    for x, w in zip(values, widths):
        assert 0 <= x < 1 << w
        v = (v << w) | x
    return v


@pytest.mark.parametrize("widths", [
    [18, 18, 18, 18, 18, 18],                                  # 108 bits: 6 coordinates
    [18, 18, 18, 18, 18, 18, 1, 14, 18, 11, 1, 1, 1, 1, 1, 2, 2, 7],   # 150 bits
    [40, 24],                                                   # exactly 64 bits
    [63, 63, 2],                                                # fields spanning words
])
def test_wide_records_split_into_fields(tmp_path, widths):
    """Data wider than 64 bits (a record monitor's packed result fields): written as the
    monitor writes it (Python ints, not the reader's code), read as (N, words) uint64 and
    split into the same fields; the fields that straddle a 64-bit word boundary included."""
    bits = sum(widths)
    rng = np.random.default_rng(bits)
    n = 300
    vals = [[int(rng.integers(0, 1 << w, dtype=np.uint64)) if w < 64 else 0 for w in widths]
            for _ in range(n)]
    vals[0] = [(1 << w) - 1 for w in widths]                   # all ones
    vals[1] = [0] * len(widths)
    cyc = np.arange(n) * 3 + 17
    p = tmp_path / "rec.bin"
    write_records(p, cyc, [0] * n, [0] * n, [0] * n, [_pack(v, widths) for v in vals], bits)
    assert p.stat().st_size == n * record_bytes(bits)
    cap = read_capture(p, bits)
    assert len(cap) == n and cap.cycle.tolist() == cyc.tolist()
    assert cap.data.shape == ((n,) if bits <= 64 else (n, (bits + 63) // 64))
    assert cap.fields(widths).tolist() == vals
    # slicing and concatenation keep whole records
    both = Capture.concat([cap[:10], cap[10:]])
    assert both.fields(widths).tolist() == vals
    assert cap[5:7].fields(widths).tolist() == vals[5:7]


def test_wide_records_refuse_bits_above_the_width(tmp_path):
    p = tmp_path / "rec.bin"
    write_records(p, [1], [0], [0], [0], [1 << 108], 109)    # bit 108 set: 109 bits of data
    assert read_capture(p, 109).fields([1, 54, 54]).tolist() == [[1, 0, 0]]
    with pytest.raises(CaptureError, match="wider than 108"):
        read_capture(p, 108)
    with pytest.raises(ValueError, match="1..64"):
        read_capture(p, 109).fields([109])


def test_a_64_bit_field_reads_as_its_twos_complement(tmp_path):
    """A 64-bit sample (the kit carries up to 64) is one field; int64 holds it bit for bit."""
    p = tmp_path / "rec.bin"
    v = (1 << 64) - 5
    write_records(p, [1], [0], [0], [0], [v], 64)
    got = read_capture(p, 64).fields([64])
    assert got.dtype == np.int64 and int(got[0, 0]) == v - (1 << 64)


def test_corrupt_files_are_refused(tmp_path):
    p = tmp_path / "mon.bin"
    write_records(p, [1, 2, 3], [0, 0, 0], [0, 0, 0], [0, 1, 2], [7, 8, 9], 12)
    good = p.read_bytes()
    p.write_bytes(good[:-3])
    with pytest.raises(CaptureError, match="whole number"):
        read_capture(p, 12)
    write_records(p, [1, 2], [0, 4], [0, 0], [0, 1], [7, 8], 12)
    with pytest.raises(CaptureError, match="X or Z"):
        read_capture(p, 12)
    write_records(p, [5, 2], [0, 0], [0, 0], [0, 1], [7, 8], 12)
    with pytest.raises(CaptureError, match="do not increase"):
        read_capture(p, 12)
    p.write_bytes(good)
    with pytest.raises(CaptureError):
        read_capture(p, 36)          # 12-bit records read as 36-bit ones


def test_a_file_still_being_written_is_read_up_to_its_last_whole_record(tmp_path):
    """LiveScore reads the monitor file while the simulator writes it: a partial record at
    the end is left for the next read, not taken for corruption."""
    p = tmp_path / "m.bin"
    write_records(p, [1, 2, 3], [0, 0, 0], [0, 0, 0], [0, 1, 2], [7, 8, 9], 12)
    whole = p.read_bytes()
    p.write_bytes(whole[:len(whole) - 5])       # the third record is half written
    cap = read_capture(p, 12, complete_only=True)
    assert cap.x.tolist() == [0, 1] and cap.data.tolist() == [7, 8]
    with pytest.raises(CaptureError, match="truncated"):
        read_capture(p, 12)
    n = record_bytes(12)
    assert read_capture(p, 12, start_byte=2 * n, complete_only=True).x.tolist() == []
    p.write_bytes(whole)
    assert read_capture(p, 12, start_byte=2 * n, complete_only=True).x.tolist() == [2]
    both = Capture.concat([read_capture(p, 12)[:1], read_capture(p, 12)[1:]])
    assert both.cycle.tolist() == [1, 2, 3] and Capture.concat([]).cycle.size == 0


def test_source_file_layout_and_schedule(tmp_path):
    frames = np.arange(2 * 4 * 6, dtype=np.uint16).reshape(2, 4, 6)
    t = CameraTiming(fv_pre=2, hblank=3, fv_post=1, vblank=50, lead=0)
    p = tmp_path / "f.bin"
    n = write_source_file(p, frames, t)
    raw = p.read_bytes()
    # decoded by hand (big-endian, as $fread reads it), not with the writer's own dtype
    hdr = [int.from_bytes(raw[4 * i:4 * i + 4], "big") for i in range(HEADER_WORDS)]
    off = 4 * HEADER_WORDS
    pix = [int.from_bytes(raw[off + 2 * i:off + 2 + 2 * i], "big") for i in range(frames.size)]
    assert n == HEADER_WORDS + frames.size and len(raw) == 4 * HEADER_WORDS + 2 * frames.size
    # words 9..15: camera mode, no idles, idle_max 4, seed 0, no glitch (frame 0xFFFFFFFF)
    assert hdr == [MAGIC, 6, 4, 2, 2, 3, 1, 50, 0, 0, 0, 4, 0, 0xFFFFFFFF, 0, 0]
    assert raw[:4] == b"UBIB"
    assert pix == frames.reshape(-1).tolist()
    clk = pixel_clocks(6, 4, t, 2, first_cycle=100)
    assert clk[0, 0, 0] == 102 and clk[0, 0, 5] == 107 and clk[0, 1, 0] == 102 + 9
    assert clk[1, 0, 0] - clk[0, 0, 0] == t.frame_period(6, 4) == 2 + 24 + 9 + 1 + 50
    with pytest.raises(ValueError):
        write_source_file(p, frames + 5000, t)
    assert p.read_bytes() == raw, "a refused write left the old file intact"


@pytest.mark.parametrize("bits", [1, 2, 24, 36, 64])
def test_wide_and_narrow_samples_are_packed_as_fread_reads_them(tmp_path, bits):
    """ceil(bits / 8) big-endian bytes per sample, decoded here by hand."""
    rng = np.random.default_rng(bits)
    frames = rng.integers(0, 2**bits, (1, 3, 4), dtype=np.uint64)
    p = tmp_path / "f.bin"
    write_source_file(p, frames, CameraTiming(), data_bits=bits)
    raw = p.read_bytes()[4 * HEADER_WORDS:]
    nb = (bits + 7) // 8
    got = [int.from_bytes(raw[nb * i:nb * (i + 1)], "big") for i in range(frames.size)]
    assert got == [int(v) for v in frames.reshape(-1)]


def test_stream_schedule_with_idles_and_a_glitch():
    """The source's schedule in stream mode: idles from the xorshift32 draws (worked here
    independently), a glitch leaves its clocks blank and shifts nothing."""
    from models.stream import Stimulus, source_schedule
    t = CameraTiming(fv_pre=1, hblank=2, fv_post=1, vblank=5)
    stim = Stimulus(stream=True, idle_thr=30000, idle_max=3, seed=12345, glitch=(0, 1, 2))
    clk, sent = source_schedule(4, 3, t, 2, 100, stim)
    assert sent.sum() == 2 * 12 - 2 and not sent[0, 1, 2:].any()
    # replay the draws by hand
    s, idles = 12345, []
    for _ in range(int(sent.sum())):
        s ^= (s << 13) & 0xFFFFFFFF
        s ^= s >> 17
        s ^= (s << 5) & 0xFFFFFFFF
        idles.append(1 + (s >> 16) % 3 if (s & 0xFFFF) < 30000 else 0)
    base = pixel_clocks(4, 3, t, 2, 100).reshape(-1)
    idle_at = np.zeros(base.size, np.int64)
    idle_at[sent.reshape(-1)] = idles
    assert np.array_equal(clk.reshape(-1), base + np.cumsum(idle_at))
    assert sum(idles) > 0


def _frame_records(tmp_path, nf=2, h=3, w=5, bits=36):
    """Records of nf frames of h x w samples as the monitor writes them (write_records, not
    the reader's code), the Expected that predicts them, and the file."""
    from tb.scoreboard import Expected
    rng = np.random.default_rng(7)
    vals = rng.integers(0, 4096, (nf, h, w, 3))
    clocks = (100 + np.arange(nf * h * w) * 3).reshape(nf, h, w)
    yy, xx = np.mgrid[0:h, 0:w]
    flags = np.tile((((yy == 0) & (xx == 0)) | ((xx == w - 1) << 1)).reshape(-1), nf)
    data = [(int(a) << 24) | (int(b) << 12) | int(c) for a, b, c in vals.reshape(-1, 3)]
    p = tmp_path / "frames.bin"
    write_records(p, clocks.reshape(-1), flags, np.tile(yy.reshape(-1), nf),
                  np.tile(xx.reshape(-1), nf), data, bits)
    return Expected(vals, clocks), p


@pytest.mark.parametrize("where", [None, "data", "data_high", "x", "y", "flags", "xz", "cycle",
                                   "short", "long"])
def test_records_match_agrees_with_the_field_by_field_scoreboard(tmp_path, where):
    """The live scoreboard compares a capture's records with the model's at once
    (tb/scoreboard.py: records_match) and decodes them only when they differ: exact records
    pass without decoding; any changed byte makes check_frames give the same report (or the
    same CaptureError) as a capture decoded by read_capture."""
    from pathlib import Path
    from tb.capture import RawCapture, read_records
    from tb.scoreboard import ScoreboardMismatch, check_frames, records_match
    exp, p = _frame_records(tmp_path)
    nb = record_bytes(36)
    raw = bytearray(p.read_bytes())
    k = 17 * nb                                 # record 17: frame 1, row 0, column 2
    off = {"data": 0, "data_high": 5, "x": 7, "y": 9, "flags": 11, "xz": 11, "cycle": 12}
    if where in off:
        raw[k + off[where]] ^= {"data_high": 0x40, "flags": 2, "xz": 4, "cycle": 0x80}.get(
            where, 1)
    elif where == "short":
        raw = raw[:-nb]
    elif where == "long":
        raw += raw[-nb:]
    p.write_bytes(bytes(raw))
    cap = read_records(p, 36)
    assert isinstance(cap, RawCapture) and cap._dec is None
    assert records_match(exp, cap, [12, 12, 12]) == (where is None)
    if where is None:
        assert check_frames(exp, cap, [12, 12, 12], Path(tmp_path), images=False) == {
            "samples": 30, "frames": 2, "first_clock": 100, "last_clock": 187}
        assert cap._dec is None, "an exact capture was decoded"
        return

    def report(c):
        try:
            check_frames(exp, c, [12, 12, 12], Path(tmp_path), images=False)
        except (ScoreboardMismatch, CaptureError) as e:
            return type(e).__name__, str(e)
        return None

    try:
        slow = report(read_capture(p, 36))
    except CaptureError as e:
        slow = ("CaptureError", str(e))
    assert slow is not None and report(read_records(p, 36)) == slow


def test_records_match_refuses_data_above_the_monitor_width(tmp_path):
    """Fields wider than the monitor's data (37 bits of fields on a 36-bit monitor): a record
    with bit 36 set is corrupt for the reader, so the quick comparison must not pass it even
    when the model predicts that bit."""
    from pathlib import Path
    from tb.capture import read_records
    from tb.scoreboard import Expected, check_frames, records_match
    vals = np.array([[[[4096 + 5, 6, 7]]]])          # R needs 13 bits
    p = tmp_path / "m.bin"
    write_records(p, [10], [3], [0], [0], [(4101 << 24) | (6 << 12) | 7], 36)
    exp = Expected(vals, np.array([[[10]]]))
    assert not records_match(exp, read_records(p, 36), [13, 12, 12])
    with pytest.raises(CaptureError, match="wider than 36"):
        check_frames(exp, read_records(p, 36), [13, 12, 12], Path(tmp_path), images=False)


def test_live_score_reads_records_as_they_arrive(tmp_path):
    """tb/video.py: LiveScore, without a simulator: the monitor file grows in pieces (a record
    cut in two between them); the frames are scored as they complete, a record after the last
    frame is kept and reported, and the capture it returns decodes to the file's records."""
    import time
    from pathlib import Path
    from types import SimpleNamespace
    from tb.scoreboard import check_frames
    from tb.video import LiveScore
    exp, p = _frame_records(tmp_path, nf=2)
    whole = p.read_bytes() + p.read_bytes()[-record_bytes(36):].replace(
        (187).to_bytes(4, "little"), (190).to_bytes(4, "little"))   # one more, on clock 190
    out = tmp_path / "mon_out.bin"
    out.write_bytes(b"")
    bench = SimpleNamespace(out_path=out, out_bits=36, _out_off=0)
    seen = []

    def expect(i, first):
        assert first == 99
        from tb.scoreboard import Expected
        return Expected(exp.values[i:i + 1], exp.clocks[i:i + 1])

    def compare(i, e, cap):
        seen.append((i, len(cap)))
        return check_frames(e, cap, [12, 12, 12], Path(tmp_path), images=False)

    live = LiveScore(bench, 15, 2, expect, compare, poll_s=0.005)
    live.start(99)
    for a, b in ((0, 100), (100, 300), (300, len(whole))):   # 100: inside record 6
        with open(out, "ab") as f:
            f.write(whole[a:b])
        time.sleep(0.05)
    cap = live.finish()
    assert seen == [(0, 15), (1, 15)] and [r["frames"] for r in live.results] == [1, 1]
    assert live.failed == "samples after the last frame"
    assert len(cap) == 31 and cap.cycle.tolist() == read_capture(out, 36).cycle.tolist()
    assert bench._out_off == len(whole)
    # clocks that go back between two reads are refused
    out.write_bytes(whole[:5 * record_bytes(36)])
    bench2 = SimpleNamespace(out_path=out, out_bits=36, _out_off=0)
    live = LiveScore(bench2, 15, 2, expect, compare, poll_s=0.005)
    live.start(99)
    time.sleep(0.05)
    with open(out, "ab") as f:
        f.write(whole[:record_bytes(36)])
    with pytest.raises(CaptureError, match="do not increase"):
        live.finish()
