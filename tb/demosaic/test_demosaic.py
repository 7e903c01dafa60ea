"""cocotb bench of rtl/demosaic.v: whole frames, values and clocks against models/demosaic.py.

The case (UBIBOT_CASE JSON, written by tests/test_demosaic.py or `ubibot demosaic`) says:
  frames   path of an .npy (F, H, W) uint16 Bayer array
  pattern, algo, mode ("source" | "stream" | "glitch"), timing (CameraTiming fields),
  idle_prob, seed, per_frame_start (bool), save_output (path of an .npy to write the RGB to),
  max_words (the bench's MAX_WORDS), corrupt (mode "corrupt": how to damage the source file),
  poison ([frame, row, column]: flip one expected value, to test the scoreboard itself)
"""
from __future__ import annotations

import time
import numpy as np

import cocotb

from models import demosaic as dm
from models.stream import CAM_RX_LATENCY, CameraTiming, pixel_clocks
from tb.scoreboard import Expected, check_frames
from tb.video import (LiveScore, VideoBench, camera_waveform, drive_camera, drive_stream,
                      load_case, run_dir, write_result)

FIELDS = [12, 12, 12]


def model_values(frames: np.ndarray, pattern, algo) -> np.ndarray:
    return np.stack([dm.demosaic(fr, pattern, algo) for fr in frames]).astype(np.int64)


def expected_for(frames: np.ndarray, in_clocks: np.ndarray, pattern, algo,
                 values: np.ndarray | None = None) -> Expected:
    f, h, w = frames.shape
    vals = model_values(frames, pattern, algo) if values is None else values
    clks = np.stack([dm.output_clocks(in_clocks[i], w, h, algo).reshape(h, w) for i in range(f)])
    return Expected(vals, clks)


@cocotb.test()
async def run_case(dut):
    case = load_case()
    frames = np.load(case["frames"])
    if frames.ndim == 2:
        frames = frames[None]
    nf, h, w = frames.shape
    pattern, algo = case["pattern"], case["algo"]
    timing = CameraTiming(**case.get("timing", {}))
    mode = case.get("mode", "source")
    bench = VideoBench(dut, out_bits=36)
    await bench.reset()
    out_dir = run_dir()
    t0 = time.perf_counter()
    summary: dict = {"mode": mode, "frames": nf, "width": w, "height": h}

    if mode == "source":
        period = timing.frame_period(w, h)
        groups = [frames[i:i + 1] for i in range(nf)] if case.get("per_frame_start") else [frames]
        caps = []
        score_s = 0.0
        poison = case.get("poison")              # [frame, row, column] (tests only)
        for gi, g in enumerate(groups):
            # frames are scored while the simulator plays the next ones (tb.video.LiveScore)
            def expect(i, first, g=g):
                in_clk = pixel_clocks(w, h, timing, 1, first + i * period) + CAM_RX_LATENCY
                dm.check_vblank(in_clk, w, algo)
                exp = expected_for(g[i:i + 1], in_clk, pattern, algo)
                if poison and poison[0] == i:   # the scoreboard's own test: a wrong model
                    exp.values[0, poison[1], poison[2], 1] ^= 1
                return exp

            def compare(i, exp, cap):
                return check_frames(exp, cap, FIELDS, out_dir, images=False)

            live = LiveScore(bench, h * w, len(g), expect, compare)
            cap, first, timed_out = await bench.play(g, timing, g.size, period * len(g) + 4 * w,
                                                     max_words=case.get("max_words"), live=live)
            assert not timed_out, f"timed out after {len(cap)} of {g.size} outputs"
            t_score = time.perf_counter()
            in_clk = None
            if bench.in_path.exists() or live.failed is not None:
                in_clk = pixel_clocks(w, h, timing, len(g), first) + CAM_RX_LATENCY
            if bench.in_path.exists():
                # the input monitor saw exactly the schedule the model assumes
                icap = bench.read_in()
                assert np.array_equal(icap.cycle, in_clk.reshape(-1)), "input schedule differs"
                assert np.array_equal(icap.data.astype(np.int64), g.reshape(-1)), "input data differs"
            if live.failed is None:
                summary[f"group{gi}"] = {"samples": g.size, "frames": len(g),
                                         "first_clock": live.results[0]["first_clock"],
                                         "last_clock": live.results[-1]["last_clock"]}
            else:
                # score the whole group at once for the full report (counts, first
                # difference, images); this raises
                exp = expected_for(g, in_clk, pattern, algo)
                if poison:
                    exp.values[poison[0], poison[1], poison[2], 1] ^= 1
                summary[f"group{gi}"] = check_frames(exp, cap, FIELDS, out_dir, stem=f"group{gi}")
                raise AssertionError(f"live scoring failed ({live.failed}) but the whole "
                                     "group matched: a harness bug")
            summary[f"live_score_s{gi}"] = live.busy_s
            caps.append(cap)
            score_s += time.perf_counter() - t_score
        summary["timings"] = {**bench.timings, "score": score_s}
        if case.get("save_output"):
            out = np.concatenate([c.fields(FIELDS) for c in caps]).reshape(nf, h, w, 3)
            np.save(case["save_output"], out.astype(np.uint16))
        summary["wall_s"] = time.perf_counter() - t0

    elif mode == "corrupt":
        # the HDL frame source must refuse a damaged file and play nothing
        how = case["corrupt"]

        def mangle(path):
            raw = bytearray(path.read_bytes())
            if how == "truncated":
                raw = raw[:-2]                 # the last pixel is missing
            elif how == "trailing":
                raw += b"\x00\x01"             # one pixel more than the header says
            elif how == "magic":
                raw[0] ^= 0xFF
            elif how == "huge":                # width * height * frames overflows 32 bits
                raw[4:12] = (65536).to_bytes(4, "big") * 2
            path.write_bytes(bytes(raw))

        try:
            await bench.play(frames, timing, frames.size, 2 * timing.frame_period(w, h),
                             max_words=case.get("max_words"), mangle=mangle)
        except RuntimeError as exc:
            assert "rejected" in str(exc), exc
            summary["rejected"] = True
        else:
            raise AssertionError(f"the frame source accepted a {how} file")
        assert int(dut.out_count.value) == 0, "outputs came from a rejected file"

    elif mode == "stream":
        rng = np.random.default_rng(case.get("seed", 0))
        idle = float(case.get("idle_prob", 0.3))
        gap = dm.min_vblank(w, algo) + int(rng.integers(0, 8))
        drv = drive_stream(dut, frames, rng, idle_prob=idle, gap_after_frame=gap)
        cap, timed_out = await bench.run_driven(drv, frames.size, 10 * frames.size + 16 * w)
        assert not timed_out, f"timed out after {len(cap)} of {frames.size} outputs"
        icap = bench.read_in()
        assert len(icap) == frames.size, f"input monitor saw {len(icap)} samples"
        assert np.array_equal(icap.data.astype(np.int64), frames.reshape(-1))
        in_clk = icap.cycle.reshape(nf, h * w)
        exp = expected_for(frames, in_clk, pattern, algo)
        summary["check"] = check_frames(exp, cap, FIELDS, out_dir, stem="stream")
        summary["idle_clocks"] = int(icap.cycle[-1] - icap.cycle[0] + 1 - frames.size)

    elif mode == "glitch":
        # frame 0 has a line cut short by 3 pixels; frame 1 is clean: the core must flag the
        # error and give frame 1 exactly.
        wave = camera_waveform(frames[:2], timing)
        t = timing.resolved(w)
        line0 = t.fv_pre + 2 * (w + t.hblank)          # start of row 2 of frame 0
        wave[line0 + w - 3: line0 + w, 1] = 0           # lval drops 3 pixels early
        drv = drive_camera(dut, wave)
        cap, timed_out = await bench.run_driven(drv, 2 * h * w, len(wave) + 16 * w)
        await bench.cycle_now()
        assert int(dut.rx_err.value) == 1, "cam_rx did not flag the short line"
        assert int(dut.dm_err.value) == 1, "demosaic did not flag the short line"
        icap = bench.read_in()
        sofs = np.nonzero(icap.sof)[0]
        assert sofs.size == 2, f"expected two frame starts at the core input, saw {sofs.size}"
        in_clk = icap.cycle[sofs[1]:].reshape(1, h * w)
        osof = np.nonzero(cap.sof)[0]
        assert osof.size >= 1
        last = cap[int(osof[-1]):]
        exp = expected_for(frames[1:2], in_clk, pattern, algo)
        summary["check"] = check_frames(exp, last, FIELDS, out_dir, stem="glitch")
        summary["frame0_outputs"] = int(osof[-1])
    else:
        raise ValueError(f"unknown mode {mode!r}")
    write_result(summary)
