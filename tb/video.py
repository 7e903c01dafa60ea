"""Python side of the video harness, shared by every video bench (used inside cocotb).

Frame-level mode (fast): :meth:`VideoBench.play` writes the frames for the HDL frame source in
one file, pulses ``start`` and sleeps until the HDL raises ``done``; Python is not woken per
clock. Then the monitors' files are read in bulk (:mod:`tb.capture`). Seeded idle clocks and
glitches are played by the HDL source too (:class:`models.stream.Stimulus`).

Per-clock driving (only for timing no source file can describe; no bench needs it today):
the harness's ``py_mode`` 1 / 2 hands the camera / stream pins to ``py_*`` (a harness built
with ``PY_DRIVE`` 1).

Every video bench top instantiates tb/hdl/video_harness.v as ``h``; the controls and status
Python touches are there: clk_w, rst_w, cycle_w, start, expect_n, deadline, done, timed_out,
first_cycle, out_count, in_count, src_bad, src_busy, err, py_mode, py_fval, py_lval, py_valid,
py_sof, py_eol, py_data, the register write port's py_wr_at, py_wr_addr, py_wr_data (the one
way to set the cores' runtime settings: tops hold rtl/regmap.v) and py_rst_at (a reset of
the cores mid-stream).
"""
from __future__ import annotations

import json
import os
import threading
import time
from pathlib import Path
from typing import Callable

import numpy as np

from cocotb.triggers import ReadOnly, RisingEdge

from models.stream import HEADER_WORDS, CameraTiming, Stimulus, write_source_file
from tb.capture import (Capture, CaptureError, RawCapture, read_capture, read_records,
                        record_bytes)
from tb.scoreboard import ScoreboardMismatch

PY_SOURCE = 0      # py_mode: the HDL source plays (1: py_* drive the camera, 2: the stream)


def run_dir() -> Path:
    return Path(os.environ.get("UBIBOT_RUN_DIR", "."))


def load_case() -> dict:
    """The test case the pytest side wrote (UBIBOT_CASE names a JSON file)."""
    path = os.environ.get("UBIBOT_CASE")
    if not path:
        raise RuntimeError("UBIBOT_CASE is not set: this bench is started by tests/ or ubibot")
    return json.loads(Path(path).read_text())


class VideoBench:
    """Frame-level driver of a bench top: source file in, monitor files out."""

    def __init__(self, dut, out_bits: int, in_bits: int = 12,
                 out_file: str = "mon_out.bin", in_file: str = "mon_in.bin"):
        self.top = dut
        self.dut = dut.h                   # the video_harness instance: controls and status
        self.clk = self.dut.clk_w
        self.out_bits = out_bits
        self.in_bits = in_bits
        self.out_path = run_dir() / out_file
        self.in_path = run_dir() / in_file
        self._out_off = 0
        self._in_off = 0
        self.timings: dict[str, float] = {}   # wall seconds per phase, summed over calls

    def _tick(self, key: str, t0: float) -> float:
        t = time.perf_counter()
        self.timings[key] = self.timings.get(key, 0.0) + t - t0
        return t

    async def reset(self) -> None:
        while True:
            await RisingEdge(self.clk)
            await ReadOnly()
            if int(self.dut.rst_w.value) == 0:
                break
        await RisingEdge(self.clk)

    async def cycle_now(self) -> int:
        """Number of the next clock edge (read in ReadOnly, see tb/selftest)."""
        await ReadOnly()
        return int(self.dut.cycle_w.value)

    async def _arm(self, n_out: int, max_clocks: int) -> None:
        await RisingEdge(self.clk)
        now = int(self.dut.cycle_w.value)  # within a clock of the truth; only bounds a watchdog
        self.dut.expect_n.value = int(self.dut.out_count.value) + n_out if n_out else 0
        self.dut.deadline.value = now + max_clocks + 64

    async def _wait_done(self, on_start: Callable[[int], None] | None = None) -> bool:
        """Sleep until the HDL raises `done` (one value-change callback; Python is not woken
        per clock), let the monitors flush, and say whether the watchdog fired. ``on_start``
        gets the source's first_cycle as soon as it is known (before the sleep)."""
        await RisingEdge(self.clk)
        await ReadOnly()
        if on_start is not None:
            on_start(int(self.dut.first_cycle.value))
        if not int(self.dut.done.value):
            await RisingEdge(self.dut.done)
        for _ in range(3):                # the monitors flush while done is high
            await RisingEdge(self.clk)
        await ReadOnly()
        return bool(int(self.dut.timed_out.value))

    async def play(self, frames: np.ndarray, timing: CameraTiming, n_out: int,
                   max_clocks: int, source_file: str = "frame.bin",
                   max_words: int | None = None, stim: Stimulus | None = None,
                   mangle=None, live: "LiveScore | None" = None,
                   first_at: int | None = None) -> tuple[Capture, int, bool]:
        """Replay frames from the HDL source; returns (capture, first_cycle, timed_out).

        ``n_out`` 0 waits for the deadline alone (runs whose output count is not known, e.g.
        a glitch). ``stim``: stream mode, seeded idles, a glitch (:class:`Stimulus`).

        ``max_words`` is the bench's replay capacity (its MAX_WORDS parameter): a larger file
        is refused here with a clear message (the HDL source would reject it). ``mangle``
        (tests of the source's own checks) edits the written file before ``start``. ``live``
        scores the frames while they play (see :class:`LiveScore`); it has read the whole
        capture when this returns.

        ``first_at``: the clock the first frame's fval is to rise on (the source's
        ``first_cycle``; frames fed one at a time on a fixed frame clock, tb/chip): the
        source's ``lead`` is set to get there; it must be at least 2 clocks ahead.
        """
        if first_at is not None:
            from dataclasses import replace
            n = await self.cycle_now()          # _arm's edge; start is taken on n + 1
            lead = int(first_at) - (n + 2)
            if lead < 0:
                raise ValueError(f"first_at {first_at}: the source can start on clock {n + 2} "
                                 "at the earliest")
            timing = replace(timing, lead=lead)
        words = HEADER_WORDS + int(np.asarray(frames).size)
        if max_words is not None and words > max_words:
            raise ValueError(f"{words} words of frames do not fit the bench, which holds "
                             f"{max_words} (MAX_WORDS): rebuild it for more frames")
        t0 = time.perf_counter()
        write_source_file(run_dir() / source_file, frames, timing, self.in_bits, stim)
        if mangle is not None:
            mangle(run_dir() / source_file)
        t0 = self._tick("write_source", t0)
        await self._arm(n_out, max_clocks)
        self.dut.py_mode.value = PY_SOURCE
        self.dut.start.value = 1
        await RisingEdge(self.clk)
        self.dut.start.value = 0
        try:
            timed_out = await self._wait_done(live.start if live is not None else None)
        finally:
            if live is not None:
                live.stop()
        if int(self.dut.src_bad.value):
            raise RuntimeError(f"the HDL frame source rejected {run_dir() / source_file} (bad "
                               "header, truncated, or more words than the bench's MAX_WORDS)")
        first = int(self.dut.first_cycle.value)
        if first_at is not None and first != first_at:
            raise RuntimeError(f"the source started on clock {first}, not on {first_at}")
        await RisingEdge(self.clk)
        t0 = self._tick("simulate", t0)
        cap = live.finish() if live is not None else self.read_out()
        self._tick("read_capture", t0)
        return cap, first, timed_out

    async def run_to(self, clock: int) -> None:
        """Let the simulation run until the next rising edge is number ``clock`` (Python
        wakes once, a quarter period after the falling edge before it: a value set then is
        taken on edge ``clock``). No-op if that edge has passed."""
        from cocotb.triggers import FallingEdge, Timer
        from tb.waves import PERIOD_PS
        await FallingEdge(self.clk)
        now = int(self.dut.cycle_w.value)          # the number of the next rising edge
        if clock > now:
            await Timer((clock - now) * PERIOD_PS + PERIOD_PS // 4, "ps")
        else:
            await Timer(PERIOD_PS // 4, "ps")

    async def write_reg(self, addr: int, data: int) -> int:
        """One register write through the harness's write port (tops with rtl/regmap.v),
        between frames: returns the number of the clock on which the regmap took it."""
        n = await self.cycle_now()            # the next edge's number
        await RisingEdge(self.clk)            # edge n has passed
        self.schedule_write(addr, data, n + 2)
        for _ in range(3):                    # edges n + 1 (wr_we_o rises), n + 2 (taken), n + 3
            await RisingEdge(self.clk)
        return n + 2

    def schedule_write(self, addr: int, data: int, at: int) -> None:
        """Arm one register write, taken by the regmap on clock ``at`` (in the future, at
        least two clocks on), without waking Python per clock: e.g. in mid-frame."""
        self.dut.py_wr_addr.value = int(addr)
        self.dut.py_wr_data.value = int(data)
        self.dut.py_wr_at.value = int(at)

    def read_out(self) -> Capture:
        cap = read_capture(self.out_path, self.out_bits, self._out_off)
        self._out_off = self.out_path.stat().st_size
        return cap

    def read_in(self) -> Capture:
        cap = read_capture(self.in_path, self.in_bits, self._in_off)
        self._in_off = self.in_path.stat().st_size
        return cap

    def read_in_records(self) -> RawCapture:
        """The input monitor's new records as they are (:class:`~tb.capture.RawCapture`: the
        scoreboard compares them undecoded, and decodes them, with every check, only when
        they differ from the model)."""
        cap = read_records(self.in_path, self.in_bits, self._in_off)
        self._in_off = self.in_path.stat().st_size
        return cap

    async def run_driven(self, coro, n_out: int, max_clocks: int) -> tuple[Capture, bool]:
        """Run a per-clock driver coroutine, then wait for n_out outputs (or the deadline).
        The top's harness must be built with PY_DRIVE 1 (py_mode hands the pins to py_*)."""
        if not int(self.dut.py_drive.value):
            raise RuntimeError("per-clock driving needs the harness built with PY_DRIVE=1 "
                               "(tb/hdl/video_harness.v)")
        await self._arm(n_out, max_clocks)
        await coro
        timed_out = await self._wait_done()
        await RisingEdge(self.clk)
        return self.read_out(), timed_out


class LiveScore:
    """Score frames while the simulator plays them, in a worker thread.

    The thread follows the output monitor's file as the simulator writes it; for each frame
    it computes the expectation (``expect(i, first_cycle)``, the model, while that frame is
    still being simulated), waits for the frame's records and compares them
    (``compare(i, expected, capture)``). Python's main thread sleeps through a frame-level
    run (and the Verilator main loop, tb/hdl/verilator_main.cpp, hands the GIL back
    meanwhile), so on a machine with a second core all but the last frame are scored
    without costing wall time. :meth:`finish` (called by :meth:`VideoBench.play` once
    ``done`` is seen) scores what is left and returns the whole capture; ``results`` holds
    one summary per frame.

    A mismatch or a surplus sample is not reported from the thread: it is remembered
    (``failed``), and the caller then scores the whole capture in one piece the usual way,
    which gives the complete report (counts, first difference, images). A corrupt capture
    file raises :class:`~tb.capture.CaptureError` from :meth:`finish`.
    """

    def __init__(self, bench: VideoBench, samples_per_frame: int, n_frames: int,
                 expect: Callable[[int, int], object],
                 compare: Callable[..., dict], poll_s: float = 0.02,
                 taps: dict[str, tuple[Path, int, int]] | None = None):
        self.bench = bench
        # tap monitors scored with the output ({stage: (file, data bits, start byte)}): then
        # ``expect`` returns {stage: Expected} (the taps' and the output's) and ``compare``
        # gets the frame's tap captures too, compare(i, expected, capture, {stage: capture})
        self._taps = {name: _Follow(*spec) for name, spec in (taps or {}).items()}
        self.per = samples_per_frame
        self.n = n_frames
        self.expect = expect
        self.compare = compare
        self.poll_s = poll_s
        self.results: list[dict] = []
        self.failed: str | None = None
        self.busy_s = 0.0                  # wall seconds the thread spent working
        self.cpu_s = 0.0                   # its CPU seconds (the thread's own)
        # the output monitor's records are read as they arrive, as bytes (no decoding), into a
        # buffer sized for the expected samples (in the thread); none is dropped, since
        # finish() returns the whole capture
        self._out = _Follow(bench.out_path, bench.out_bits, bench._out_off,
                            capacity=samples_per_frame * n_frames)
        self._first: int | None = None
        self._stop = threading.Event()
        self._tap_per: dict[str, int] = {}     # each tap's samples per frame (once known)
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None

    # -- called from the cocotb coroutine
    def start(self, first_cycle: int) -> None:
        self._first = first_cycle
        self._thread = threading.Thread(target=self._run, name="live-score", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """The simulation reached ``done`` (or failed): the thread reads to the end and ends."""
        self._stop.set()

    def finish(self) -> Capture:
        self.stop()
        if self._thread is not None:
            self._thread.join()
        else:                              # never started (the run failed before the start)
            self._out.read()
            self.failed = self.failed or "not started"
        if self._error is not None:
            raise self._error
        self.bench._out_off = self._out.off
        return self._out.capture(0, self._out.count)

    # -- the worker thread
    def _run(self) -> None:
        c0 = time.thread_time()
        try:
            expected = None
            while True:
                final = self._stop.is_set()
                t0 = time.perf_counter()
                if self.failed is None and expected is None and len(self.results) < self.n:
                    expected = self.expect(len(self.results), self._first)
                self._out.read()
                for f in self._taps.values():
                    f.read()
                while (self.failed is None and expected is not None
                       and self._out.count >= (len(self.results) + 1) * self.per
                       and self._taps_have(expected, len(self.results) + 1)):
                    i = len(self.results)
                    try:
                        cap = self._out.capture(i * self.per, (i + 1) * self.per)
                        if self._taps:
                            per = {t: _per_frame(expected[t]) for t in self._taps}
                            taps = {t: f.capture(i * per[t], (i + 1) * per[t])
                                    for t, f in self._taps.items()}
                            self.results.append(self.compare(i, expected, cap, taps))
                            for t, f in self._taps.items():
                                f.drop_before((i + 1) * per[t])
                        else:
                            self.results.append(self.compare(i, expected, cap))
                    except ScoreboardMismatch as exc:
                        self.failed = f"frame {i}: {exc}"
                    self._tap_per = {t: _per_frame(expected[t]) for t in self._taps}
                    expected = None
                    if self.failed is None and len(self.results) < self.n:
                        expected = self.expect(len(self.results), self._first)
                self.busy_s += time.perf_counter() - t0
                if final:
                    break
                self._stop.wait(self.poll_s)
            if self.failed is None and len(self.results) < self.n:
                self.failed = f"{len(self.results)} of {self.n} frames complete"
            if self.failed is None and self._out.count > self._out.capacity:
                self.failed = "samples after the last frame"
            for t, f in self._taps.items():
                if self.failed is None and f.count > self.n * self._tap_per.get(t, 0):
                    self.failed = f"tap {t}: samples after the last frame"
        except BaseException as exc:       # noqa: BLE001 - handed to the coroutine
            self._error = exc
        self.cpu_s = time.thread_time() - c0

    def _taps_have(self, expected, frames: int) -> bool:
        """Every tap has the records of ``frames`` frames."""
        return all(f.count >= frames * _per_frame(expected[t]) for t, f in self._taps.items())

    def tap_offsets(self) -> dict[str, int]:
        """Where each tap's file has been read to (its records of these frames end there)."""
        return {t: f.off for t, f in self._taps.items()}


def _per_frame(exp) -> int:
    """Samples per frame of an expectation ((F, H, W) samples)."""
    _, h, w = exp.shape
    return h * w


class _Follow:
    """A monitor's file followed while the simulator writes it (tb/video.py: LiveScore): its
    whole records as bytes, undecoded, read as they arrive; the clocks must increase from one
    read to the next (within a read the scoreboard or the decoder checks them).

    ``capacity`` records (the samples expected, the output monitor's) are read straight into
    one preallocated buffer and kept; records beyond it, and every record when ``capacity`` is
    0 (a tap's), are kept in the chunks they were read in, and :meth:`drop_before` drops the
    chunks of frames already scored."""

    def __init__(self, path: Path | str, data_bits: int, start_byte: int = 0,
                 capacity: int = 0):
        self.path = Path(path)
        self.bits = data_bits
        self.nb = record_bytes(data_bits)
        self.off = start_byte
        self.count = 0                     # records read
        self.capacity = capacity
        self._buf = np.empty((capacity, self.nb), np.uint8)
        self._chunks: list[tuple[int, np.ndarray]] = []   # (index of the first record, records)
        self._last: int | None = None      # the clock of the last record read

    def _clock(self, rec: np.ndarray) -> int:
        return int.from_bytes(bytes(rec[self.nb - 4:]), "little")

    def read(self) -> None:
        """Reads the whole records written since the last call."""
        try:
            size = self.path.stat().st_size
        except FileNotFoundError:
            return
        nb = self.nb
        k = (size - self.off) // nb
        if k <= 0:
            return
        into = min(max(0, self.capacity - self.count), k)
        with open(self.path, "rb") as f:
            f.seek(self.off)
            if into:
                view = memoryview(self._buf.reshape(-1))[self.count * nb:(self.count + into) * nb]
                if f.readinto(view) != into * nb:
                    raise CaptureError(f"{self.path}: the file shrank while it was read")
            if k > into:
                data = f.read((k - into) * nb)
                if len(data) != (k - into) * nb:
                    raise CaptureError(f"{self.path}: the file shrank while it was read")
                self._chunks.append((self.count + into,
                                     np.frombuffer(data, np.uint8).reshape(k - into, nb)))
        first = self._clock(self._buf[self.count] if into else self._chunks[-1][1][0])
        if self._last is not None and first <= self._last:
            raise CaptureError(f"{self.path}: clock numbers do not increase at byte {self.off}")
        self._last = self._clock(self._chunks[-1][1][-1] if k > into
                                 else self._buf[self.count + into - 1])
        self.off += k * nb
        self.count += k

    def capture(self, lo: int, hi: int) -> RawCapture:
        """Records lo..hi (read already, not dropped) as a capture, undecoded."""
        cap = self.capacity
        parts = [self._buf[lo:min(hi, cap)]] if lo < cap else []
        parts += [r[max(lo - a, 0):hi - a] for a, r in self._chunks if a < hi and a + len(r) > lo]
        rec = (parts[0] if len(parts) == 1 else np.concatenate(parts) if parts
               else np.empty((0, self.nb), np.uint8))
        return RawCapture(rec, self.bits, self.path)

    def drop_before(self, j: int) -> None:
        """Forgets the chunks whose records all come before record ``j`` (the buffer stays)."""
        self._chunks = [(a, r) for a, r in self._chunks if a + len(r) > j]


def write_result(result: dict, name: str = "result.json") -> None:
    (run_dir() / name).write_text(json.dumps(result, indent=2, default=int))
