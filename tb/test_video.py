"""The one cocotb bench of every video bench top (started by tb.kit.run_video).

The case (UBIBOT_CASE JSON, written by tb/kit.py) says:
  model     the chain spec (models.pipeline.Stage.spec): the harness's stage (cam_rx or
            source) then the cores of the top
  frames    path of an .npy (F, H, W) of input samples
  mode      "source" (play and score) | "corrupt" (the HDL source must refuse a damaged file)
            | "flags" (malformed timing: play, score nothing, check the error flags)
  timing    CameraTiming fields; stim: Stimulus fields (stream mode, seeded idles, a glitch)
  mon_in    the input monitor records (it is the tap of the harness's stage)
  taps      stages (other than the last) recorded by tap monitors +tap_<stage>=FILE
  per_frame_start  start the source once per frame (each frame its own group)
  poison    {"stage", "frame", "row", "column", "field"}: flip one expected value of that
            stage (tests of the scoreboard itself); later stages are computed from it
  save_output  path of an .npy to write the last stage's (F, H, W, C) output to
  reg_writes   [{"frame", "addr", "data", "at"}]: register writes (tops with rtl/regmap.v),
            each frame its own group; writes without "at" go in before the frame starts, a
            write with "at" is scheduled that many clocks after the frame's start is armed
            (in mid-frame: the bench checks it fell inside the frame's input clocks). Each
            frame is scored against the chain configured from the register image at its start
            (models.regmap.RegFile): a mid-frame write counts from the next frame. A stateful
            chain (opc's page) is scored on frame f from frames 0..f, each with its own image
            (Stage.configure_frames).
  save_png     folder: the last stage's output (fields r, g, b) as frame<i>.png
  reg_frame    [width, height]: the top's regmap resets to the defaults at that frame size
            (BenchTop.reg_frame; models.regmap.defaults(width, height))
  reset_at     rising-edge numbers at which the top's py_rst is high (a reset mid-frame)
  tail         clocks to run after the last output before the end (record monitors whose
            results come after the frame's last sample, e.g. the PPIR behind the tracker;
            the monitors flush while done is high)
  expect_err   mask of the harness's err vector expected at the end (default 0: every DUT
            flag and cam_rx's stay low); corrupt: how to damage the source file
  prelude   path of an .npy (P, H', W') of frames of any size, played (one start of the source,
            same timing and pins, nothing scored) before the frames; the cores are not reset
            in between (malformed frames followed by good ones); a stateful model starts
            afresh at the first scored frame
  reset     [frame, row, column]: reset the cores (not the source) in the middle of the
            stream: they lose that sample (video_harness py_rst_at); scored like a glitch

Scoring: the last stage and the taps are scored live while the frames play (tb.video.LiveScore;
the taps after the run with register writes on a stateful chain, and the input monitor always).
On any difference every tap is scored again after the run, in chain order, and the first
stage whose tap differs is reported: stage, frame, row, column, field, clock. With a glitch
(a line cut short in frame g) or a reset in frame g only the frames after g are scored, and
the flags of ``expect_err`` must have risen.
"""
from __future__ import annotations

import time

import numpy as np

import cocotb
from cocotb.triggers import RisingEdge

from models.pipeline import as_frames, from_spec
from models.stream import CameraTiming, Stimulus, source_schedule
from tb.capture import Capture, read_records
from tb.kit import stim_from_dict
from tb.scoreboard import Expected, ScoreboardMismatch, check_frames
from tb.video import LiveScore, VideoBench, load_case, run_dir, write_result


def expected_taps(chain, frames: np.ndarray, in_clocks: np.ndarray, poison: dict | None,
                  frame0: int = 0, upto: int | None = None) -> list[tuple[object, Expected]]:
    """[(stage, Expected)] at every stage boundary (the first ``upto`` stages) for frames
    (F, H, W) whose first is frame ``frame0`` of the case (for the poison)."""
    words, clk = as_frames(frames), np.asarray(in_clocks, np.int64)
    out = []
    todo = chain.stages[:upto]
    for j, s in enumerate(todo):
        s.check_timing(clk)
        vals, clk = s.values(words), s.clocks(clk)
        if poison and poison["stage"] == s.name and 0 <= poison["frame"] - frame0 < len(vals):
            vals = vals.copy()
            vals[poison["frame"] - frame0, poison["row"], poison["column"],
                 poison.get("field", 0)] ^= 1
        if j + 1 < len(todo):                  # the next stage's input words
            words = s.pack(vals).view(np.int64)
        out.append((s, Expected(vals, clk, s.channel_names, max_value=max(
            (1 << f.width) - 1 for f in s.out_fields))))
    return out


def tail_frames(cap: Capture, n: int) -> Capture:
    """The samples from the n-th last start of frame on (a glitched frame before is dropped)."""
    sofs = np.nonzero(cap.sof)[0]
    return cap[int(sofs[-n]):] if sofs.size >= n else cap


async def pulse_reset(dut, bench, clocks: list[int]) -> None:
    """Hold the top's ``py_rst`` high at each rising edge numbered in ``clocks`` (the top
    ORs it into its cores' reset; only tops that have it can take case field reset_at).
    Python wakes only around each pulse: one Timer to a quarter period after the falling edge
    before edge ``c`` (edges come one clock period apart), not once per clock; a Timer landing
    on the falling edge itself could resolve before the edge in that time step."""
    from cocotb.triggers import FallingEdge, Timer
    from tb.waves import PERIOD_PS
    for c in sorted(clocks):
        await FallingEdge(bench.clk)
        now = int(bench.dut.cycle_w.value)          # the number of the next rising edge
        if c > now:
            await Timer((c - now) * PERIOD_PS + PERIOD_PS // 4, "ps")
        dut.py_rst.value = 1
        await FallingEdge(bench.clk)
        dut.py_rst.value = 0


@cocotb.test()
async def run_case(dut):
    case = load_case()
    chain = from_spec(case["model"])
    stages = chain.stages
    frames = np.load(case["frames"])         # uint16, or uint64 for samples over 16 bits
    if frames.ndim == 2:
        frames = frames[None]
    nf, h, w = frames.shape
    timing = CameraTiming(**case.get("timing", {}))
    stim = stim_from_dict(case.get("stim"))
    mode = case.get("mode", "source")
    last = stages[-1]
    bench = VideoBench(dut, out_bits=last.out_bits, in_bits=stages[0].in_bits)
    h_ = bench.dut
    await bench.reset()
    if case.get("reset_at"):                   # a reset pulse mid-run (the top's py_rst)
        cocotb.start_soon(pulse_reset(dut, bench, [int(c) for c in case["reset_at"]]))
    reset = case.get("reset")
    if reset is not None:
        rf, rr, rc = (int(v) for v in reset)
        at = (rf * h + rr) * w + rc
        if stim.glitch is not None or not (0 <= rf < nf and 0 <= rr < h and 0 <= rc < w) \
                or at == 0:
            raise ValueError(f"reset {reset}: a sample inside the frames other than the first, "
                             "and no glitch besides")
        h_.py_rst_at.value = at
    out_dir = run_dir()
    t0 = time.perf_counter()
    summary: dict = {"mode": mode, "frames": nf, "width": w, "height": h,
                     "stages": [s.name for s in stages]}
    poison = case.get("poison")
    expect_err = int(case.get("expect_err", 0))

    if mode == "corrupt":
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
            else:
                raise ValueError(f"unknown corruption {how!r}")
            path.write_bytes(bytes(raw))

        try:
            await bench.play(frames, timing, frames.size, 2 * timing.frame_period(w, h),
                             max_words=case.get("max_words"), stim=stim, mangle=mangle)
        except RuntimeError as exc:
            assert "rejected" in str(exc), exc
            summary["rejected"] = True
        else:
            raise AssertionError(f"the frame source accepted a {how} file")
        assert int(h_.out_count.value) == 0, "outputs came from a rejected file"
        write_result(summary)
        return
    if mode == "flags":
        # malformed timing on purpose: nothing is scored, the error flags must be expect_err
        period = timing.frame_period(w, h)
        await bench.play(frames, timing, 0, period * nf + 8 * w + 64,
                         max_words=case.get("max_words"), stim=stim)
        summary["outputs"] = int(h_.out_count.value)
    elif mode != "source":
        raise ValueError(f"unknown mode {mode!r}")

    prelude = case.get("prelude")
    if prelude is not None and mode == "source":
        pf = np.load(prelude)
        pn, ph, pw = pf.shape
        pcap, _, _ = await bench.play(pf, timing, 0, timing.frame_period(pw, ph) * pn + 8 * pw
                                      + 64, max_words=case.get("max_words"), stim=Stimulus(
                                          stream=stim.stream))
        if case.get("mon_in", True):
            bench.read_in()
        summary["prelude"] = {"frames": pn, "width": pw, "height": ph, "outputs": len(pcap),
                              "nonzero": int(np.count_nonzero(pcap.data)) if len(pcap) else 0}
    glitch = stim.glitch
    cut_frame = glitch[0] if glitch is not None else reset[0] if reset is not None else None
    reg_writes = case.get("reg_writes")
    regfile = None
    if reg_writes is not None:
        from models.regmap import RegFile
        regfile = RegFile(*(case.get("reg_frame") or ()))   # a frame-sized top: its defaults
    images: list = []                        # register image of each frame played
    hist_clk: list = []                      # input clocks of the groups played before
    stateful_regs = regfile is not None and chain.stateful
    groups = [] if mode == "flags" else \
        [(i, frames[i:i + 1]) for i in range(nf)] \
        if case.get("per_frame_start") or reg_writes is not None else [(0, frames)]
    if cut_frame is not None and len(groups) != 1:
        raise ValueError("a glitch or reset case plays its frames as one group")
    score_s = 0.0
    outs = []
    base_chain = chain
    for gi, (f0, g) in enumerate(groups):
        gn = len(g)
        period = timing.frame_period(w, h)
        sched: dict = {}
        mids = []
        if regfile is not None:
            for wr in reg_writes:
                if wr["frame"] == f0 and wr.get("at") is None:
                    await bench.write_reg(wr["addr"], wr["data"])
                    regfile.write(wr["addr"], wr["data"])
            images.append(regfile.frame_start())
            chain = base_chain.configure_frames(images) if stateful_regs else \
                base_chain.configure(images[-1])
            mids = [wr for wr in reg_writes if wr["frame"] == f0 and wr.get("at") is not None]
            if len(mids) > 1:
                raise ValueError("one mid-frame write per frame (the harness holds one)")
            for wr in mids:
                wr["clock"] = await bench.cycle_now() + int(wr["at"])
                await RisingEdge(bench.clk)
                bench.schedule_write(wr["addr"], wr["data"], wr["clock"])
                regfile.write(wr["addr"], wr["data"])      # in the live bank: next frame on

        def in_clocks(first, g=g):
            if "clk" not in sched:                # the whole group's schedule, once
                sched["clk"], sched["sent"] = source_schedule(w, h, timing, len(g), first, stim)
            return sched["clk"]

        # frames scored: all, or those after the glitched one
        clean0 = 0 if cut_frame is None else cut_frame + 1
        n_scored = gn - clean0

        def history(first, g=g, f0=f0):
            """(frames, clocks, frame0): what a stage is scored from (a stateful chain with
            register writes: every frame so far, each its group's clocks)."""
            if not stateful_regs:
                return g[clean0:], in_clocks(first)[clean0:], f0 + clean0
            return frames[:f0 + 1], np.concatenate(hist_clk + [in_clocks(first)]), 0

        # the tap monitors are scored while the frames play too (the model computes every
        # stage for the output anyway), except with register writes on a stateful chain
        live_taps = [] if cut_frame is not None or stateful_regs else \
            [t for t in case.get("taps", []) if t != last.name]

        def expect(i, first, g=g, f0=f0, chain=chain):
            if stateful_regs:                 # one frame per group: the last of the history
                hf, hc, h0 = history(first)
                e = expected_taps(chain, hf, hc, poison, h0)[-1][1]
                return Expected(e.values[-1:], e.clocks[-1:], e.channel_names, e.max_value)
            k = clean0 + i
            lo = clean0 if chain.stateful else k      # a stage that remembers earlier frames
            every = expected_taps(chain, g[lo:k + 1], in_clocks(first)[lo:k + 1], poison,
                                  f0 + lo)
            def this(e):                      # frame k of a run from frame lo
                return e if lo == k else Expected(e.values[-1:], e.clocks[-1:],
                                                  e.channel_names, e.max_value)

            if not live_taps:
                return this(every[-1][1])
            exp = {s.name: this(e) for s, e in every[:-1] if s.name in live_taps}
            exp[last.name] = this(every[-1][1])   # (a configured chain: stages of its own)
            return exp

        def compare(i, exp, cap, taps=None):
            if taps:                          # the taps in chain order, then the output
                for s in stages:
                    if s.name in taps:
                        check_frames(exp[s.name], taps[s.name], s.widths, out_dir,
                                     images=False)
                exp = exp[last.name]
            return check_frames(exp, cap, last.widths, out_dir, images=False)

        max_clocks = period * gn + 8 * w + 64 + int(stim.idle_thr > 0) * (
            g.size * stim.idle_max)
        live = None
        if cut_frame is None:
            tap_files = {t: (out_dir / f"tap_{t}.bin",
                             next(s for s in stages if s.name == t).out_bits,
                             getattr(bench, f"_tap_off_{t}", 0)) for t in live_taps}
            live = LiveScore(bench, h * w, gn, expect, compare, taps=tap_files)
        cap, first, timed_out = await bench.play(
            g, timing, g.size if cut_frame is None else 0, max_clocks,
            max_words=case.get("max_words"), stim=stim, live=live)
        if cut_frame is None:
            assert not timed_out, f"timed out after {len(cap)} of {g.size} outputs"
        for wr in mids:
            c = in_clocks(first)
            assert int(c.min()) < wr["clock"] < int(c.max()), (
                f"the mid-frame write on clock {wr['clock']} is not inside frame {f0} "
                f"(clocks {int(c.min())}..{int(c.max())})")
        t_score = time.perf_counter()
        caps = {stages[-1].name: cap}
        if case.get("mon_in", True):
            caps[stages[0].name] = bench.read_in_records()
        # stages scored while the frames played (a live failure scores every tap again)
        live_done = ({last.name, *live_taps} if live is not None and live.failed is None
                     else set())
        for t in case.get("taps", []):
            path = out_dir / f"tap_{t}.bin"
            st = next(s for s in stages if s.name == t)
            caps[t] = None if t in live_done else \
                read_records(path, st.out_bits, getattr(bench, f"_tap_off_{t}", 0))
            setattr(bench, f"_tap_off_{t}", path.stat().st_size)
        if cut_frame is not None:
            caps = {k: tail_frames(c, n_scored) for k, c in caps.items()}
        # every tap, in chain order: the first stage that differs is the one reported
        todo = [i for i, s in enumerate(stages) if s.name in caps and s.name not in live_done]
        hf, hc, h0 = history(first)
        exp_all = expected_taps(chain, hf, hc, poison, h0, upto=max(todo) + 1) if todo else []
        if stateful_regs:
            exp_all = [(s, Expected(e.values[-1:], e.clocks[-1:], e.channel_names, e.max_value))
                       for s, e in exp_all]
        hist_clk.append(in_clocks(first))
        problems = []
        for i, (s, exp) in enumerate(exp_all):
            if i not in todo:
                continue
            try:
                check_frames(exp, caps[s.name], s.widths, out_dir,
                             stem=f"group{gi}-{s.name}")
            except ScoreboardMismatch as exc:
                problems.append(f"stage {s.name}: {exc}")
        if problems:
            later = "" if len(problems) == 1 else (
                " (later stages differ too: " + ", ".join(p.split(":")[0] for p in problems[1:])
                + ")")
            raise ScoreboardMismatch(f"first differing {problems[0]}{later}")
        if live is not None and live.failed is not None:
            raise AssertionError(f"live scoring failed ({live.failed}) but the whole group "
                                 "matched: a harness bug")
        first_clock, last_clock = caps[last.name].edge_clocks()
        summary[f"group{gi}"] = {
            "samples": n_scored * h * w, "frames": n_scored, "taps": sorted(caps),
            "first_clock": first_clock, "last_clock": last_clock}
        if live is not None:
            summary[f"live_score_s{gi}"] = live.busy_s
            summary[f"live_score_cpu_s{gi}"] = live.cpu_s
        outs.append(caps[last.name])
        score_s += time.perf_counter() - t_score

    if case.get("tail"):                       # results that come after the last output
        from cocotb.triggers import ClockCycles
        await ClockCycles(bench.clk, int(case["tail"]))
    await bench.cycle_now()
    err = int(h_.err.value)
    names = [s.name for s in stages[1:]] + [stages[0].name if stages[0].name == "cam_rx"
                                            else "cam_rx (absent)"]
    flagged = [names[i] for i in range(len(names)) if err >> i & 1]
    wanted = [names[i] for i in range(len(names)) if expect_err >> i & 1]
    assert err == expect_err, (f"error flags at the end: {flagged or 'none'} raised, expected "
                               f"{wanted or 'none'}")
    summary["err"] = err
    summary["timings"] = {**bench.timings, "score": score_s}
    if (case.get("save_output") or case.get("save_png")) and outs:
        out = np.concatenate([c.fields(last.widths) for c in outs])
        out = out.reshape(-1, h, w, len(last.widths)).astype(np.uint16)
        if case.get("save_output"):
            np.save(case["save_output"], out)
        if case.get("save_png"):
            from models.overlay import write_png
            for i, f in enumerate(out):
                write_png(f, f"{case['save_png']}/frame{i}.png")
    summary["wall_s"] = time.perf_counter() - t0
    write_result(summary)
