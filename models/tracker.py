"""Golden model of rtl/tracker.v and rtl/ppir_meas.v: docking, tracking windows and label
measurements of three robots, and the PPIR measurements fed from them (docs/algorithms.md
section 5; Yu 2011 4.5, 4.8, 5.2).

Two parts:

* :class:`Tracker`, the pipeline stage: the marks {green, blue} pass through one clock later
  (the RTL's m_* stream, for the overlay), so the tracker sits at the end of a
  :class:`models.pipeline.Chain` like any stream core.
* :func:`track`, the record producer: from the samples the tracker takes (clock, sof, eol,
  blue mark of every valid sample, in order: a well-formed frame or anything else) the
  per-frame records of the RTL, each robot's fields, on the clock a monitor records them; and
  :func:`ppir_records`, the two PPIR instances' records from them.

The settings (docking rectangles, lock and lost thresholds, window sizing, PPIR settings) are
registers of the runtime register map, whose table (models/regmap.py) holds their defaults,
the docking rectangles sized from the frame; :func:`defaults` reads them from there. The
tracker-only bench tops tie the RTL's setting ports to parameters (``Tracker.hdl_params``);
the chip (rtl/chip.v) drives them from rtl/regmap.v (``Tracker(regs=True)``,
:meth:`Tracker.configure`). The RTL samples its settings on the sample that opens a frame and
holds them for that frame, its end-of-frame decisions and window included, so ``settings``
may be one dict or a list: the k-th frame opened in the stream uses ``settings[k]`` (the last
one for later frames). An aborted frame's record shows as its region the docking rectangle
of the frame its s_sof opens (the RTL snapshots the region one clock after that s_sof).

Rules (rtl/tracker.v's header, written out in :func:`track`):

* a frame opens at s_sof, or at any sample while none is open (an orphan: malformed); it closes
  at the end of row HEIGHT-1 (a line ends at s_eol or at column WIDTH-1, whichever is first),
  or is aborted by an s_sof while open (malformed). A line end not at column WIDTH-1 is
  malformed. A malformed frame's record has ``ok = 0`` and changes no state.
* per robot r: region = docking rectangle r until locked, then its window; count, min/max of
  the blue marks inside (inclusive); ``cx = (xmin + xmax) >> 1``, ``w = xmax - xmin + 1``
  (all 0 when count = 0); lock when not locked and count > lock_thr; when locked, lost if
  count < lost_min (window kept), else re-centred:
  ``h = max(win_min, (((w + EDGE_W) * win_k) >> 4) + 1)`` (``l + EDGE_L`` for the rows:
  the label edges the chain loses given back), bounds clamped to the frame. The PPIR gets
  the widths + EDGE_W, lengths + EDGE_L and the gaps - EDGE_W / - EDGE_L (at least 0).

Timing: the closing sample (or the aborting s_sof) taken on clock c -> the record on clock
``c + RECORD_DELAY`` (3; results written on edge c + 2, recorded by a monitor one clock later);
the state for the next frame written on edge c + 3, so after a good frame the next frame's
first sample must come on clock c + 3 or later (:func:`track` raises otherwise; a malformed
frame changes no state, so nothing is due after it). PPIR: start taken on t = c + 4, its
ratio record on t + 9, its distance record on t + 10 (models/ppir.py result_clocks + 1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from models import ppir as ppir_model
from models import regmap
from models.pipeline import Field, Stage, as_frames

ROBOTS = 3                 # robot 0 the leader, 1 and 2 the followers
LATENCY = 1                # the marks pass through one clock later
RECORD_DELAY = 3           # closing sample on clock c -> record on clock c + 3
STATE_DELAY = 3            # the next frame's first sample on c + 3 at the earliest
PPIR_START_DELAY = 4       # the PPIR's start taken on c + 4
PPIR_DONE = 14             # the last PPIR record on c + 14
WIN_K_FRAC = 4             # win_k in 1/16 label
# The label edges the chain loses, given back in the window rule and to the PPIR
# (rtl/tracker.v EDGE_W / EDGE_L, rtl/ppir_meas.v W_ADD / L_ADD): the noise filter's three-row
# AND takes a row off each end of every label, the colour discrimination about half a column
# off each side (measured: docs/formation_metrics.md, "What the chip measures")
EDGE_W = 1
EDGE_L = 2


def widths(width: int, height: int) -> tuple[int, int, int]:
    """(X_W, Y_W, CNT_W) of the RTL."""
    xw = max(1, math.ceil(math.log2(width)))
    yw = max(1, math.ceil(math.log2(height)))
    cw = math.ceil(math.log2(width * height + 1))
    return xw, yw, cw


def win_k(speed_labels_per_s: float, fps: float) -> int:
    """The window half side in 1/16 label, the smallest integer strictly above
    ``16 * (extra + 1/2)``, ``extra = speed * 2 / fps`` (label lengths; Yu 2011 4.10, 4.11)."""
    if speed_labels_per_s < 0 or fps <= 0:
        raise ValueError("speed must be >= 0 and the frame rate > 0")
    need = 16.0 * (speed_labels_per_s * 2.0 / fps + 0.5)
    k = math.floor(need) + 1
    if k > 255:
        raise ValueError(f"win_k {k} does not fit 8 bits (speed {speed_labels_per_s}, fps {fps})")
    return k


# The settings' defaults are the register map's (models/regmap.py); the window sizing's
# label speed and frame rate, from which regmap.TRK_WIN_K is computed (tests check it):
SPEED_LABELS_PER_S = 8.0   # label speed the window is sized for (Y's robots: ~0.5 m/s, 6 cm labels)
FPS = 34.0                 # D5M at SXGA (Yu 2011)
_REG = regmap.tracker_settings(regmap.defaults())
BASE = {k: v for k, v in _REG.items() if k != "docks"}


def default_docks(width: int, height: int) -> tuple[tuple[int, int, int, int], ...]:
    """Three docking rectangles (x0, x1, y0, y1), inclusive, side by side along the bottom
    quarter of the picture: robot r in the r-th third of the width (models.regmap
    default_docks, in the tracker's order)."""
    return tuple((x0, x1, y0, y1) for x0, y0, x1, y1 in regmap.default_docks(width, height))


def defaults(width: int, height: int) -> dict:
    """The settings at a frame size (the register map's defaults at that size)."""
    return regmap.tracker_settings(regmap.defaults(width, height))


def from_image(image: dict, width: int, height: int) -> dict:
    """The settings the RTL takes from a register image: the docking rectangles' low X_W /
    Y_W bits (rtl/chip.v slices them so), the other fields as written."""
    xw, yw, _ = widths(width, height)
    s = regmap.tracker_settings(image)
    mx, my = (1 << xw) - 1, (1 << yw) - 1
    s["docks"] = tuple((x0 & mx, x1 & mx, y0 & my, y1 & my) for x0, x1, y0, y1 in s["docks"])
    return s


def check_settings(s: dict, width: int, height: int, strict: bool = True) -> None:
    """Refuse settings the RTL cannot take. ``strict`` (settings given by hand): docking
    rectangles inside the frame and thresholds below the count's range; otherwise (from
    registers, :func:`from_image`) only what fits the ports (a rectangle beyond the frame
    just holds no pixel)."""
    xw, yw, cw = widths(width, height)
    if len(s["docks"]) != ROBOTS:
        raise ValueError(f"docks: {ROBOTS} rectangles needed, got {len(s['docks'])}")
    xm, ym = (width, height) if strict else (1 << xw, 1 << yw)
    for r, (x0, x1, y0, y1) in enumerate(s["docks"]):
        if not (0 <= x0 < xm and 0 <= x1 < xm and 0 <= y0 < ym and 0 <= y1 < ym):
            raise ValueError(f"docks[{r}] = {(x0, x1, y0, y1)} is outside the {width}x{height} frame")
    thr = (1 << cw) - 1 if strict else (1 << regmap.BY_NAME["trk_lock_min"].bits) - 1
    for k, hi in (("lock_thr", thr), ("lost_min", thr), ("win_k", 255),
                  ("win_min", 255), ("ppir_n", ppir_model.NMAX), ("ppir_beta", 255)):
        if not 0 <= int(s[k]) <= hi:
            raise ValueError(f"{k} = {s[k]} is outside 0..{hi}")
    if len(s["ppir_tri"]) != 2 or any(t not in (0, 1) for t in s["ppir_tri"]):
        raise ValueError(f"ppir_tri must be two 0/1 flags, got {s['ppir_tri']!r}")


def hdl_settings(s: dict, width: int, height: int) -> dict:
    """The bench tops' parameters that drive the tracker's and ppir_meas's setting ports
    (rectangles packed robot r at [r*X_W +: X_W], as the ports)."""
    xw, yw, _ = widths(width, height)

    def pack(vals, w):          # a sized literal: Verilator's -G cuts plain decimals to 32 bits
        return f"48'h{sum(int(v) << (i * w) for i, v in enumerate(vals)):012X}"
    d = s["docks"]
    return {"DOCK_X0": pack([q[0] for q in d], xw), "DOCK_X1": pack([q[1] for q in d], xw),
            "DOCK_Y0": pack([q[2] for q in d], yw), "DOCK_Y1": pack([q[3] for q in d], yw),
            "LOCK_THR": int(s["lock_thr"]), "LOST_MIN": int(s["lost_min"]),
            "WIN_K": int(s["win_k"]), "WIN_MIN": int(s["win_min"]), "PPIR_N": int(s["ppir_n"]),
            "PPIR_TRI": int(s["ppir_tri"][0]) | int(s["ppir_tri"][1]) << 1,
            "PPIR_BETA": int(s["ppir_beta"])}


def record_spec(width: int, height: int) -> list[tuple[str, int, bool]]:
    """Fields of one robot's record (most significant first; the bench top's monitor data)."""
    xw, yw, cw = widths(width, height)
    return [("ok", 1, False), ("locked", 1, False), ("lost", 1, False), ("count", cw, False),
            ("xmin", xw, False), ("xmax", xw, False), ("ymin", yw, False), ("ymax", yw, False),
            ("cx", xw, False), ("cy", yw, False), ("w", xw + 1, False), ("l", yw + 1, False),
            ("rx0", xw, False), ("rx1", xw, False), ("ry0", yw, False), ("ry1", yw, False)]


PPIR_RATIO_SPEC = [("rv", ppir_model.RATIO_W, False), ("rh", ppir_model.RATIO_W, False)]
PPIR_DIST_SPEC = [("rs", ppir_model.RATIO_W, False), ("rc", ppir_model.RATIO_W, False)]


@dataclass
class FrameResult:
    """One closed frame: the record clock, ok, and per robot its record fields."""
    clock: int
    ok: bool
    robots: list                 # [dict of record_spec fields] per robot
    close_clock: int             # the closing (or aborting) sample's clock
    settings: dict | None = None  # the settings the frame ran under (its PPIR's too)


def stream_positions(sof: np.ndarray, eol: np.ndarray, width: int, height: int):
    """The tracker's counters over a sample stream: per sample (px, py, first, close, abort,
    bad) as int64 / bool arrays (``bad``: the frame so far, this sample included, is
    malformed)."""
    n = sof.size
    ideal = n % (width * height) == 0
    if ideal and n:
        k = np.arange(n)
        ideal = (np.array_equal(sof, k % (width * height) == 0)
                 and np.array_equal(eol, k % width == width - 1))
    if ideal:                                   # well-formed frames: the fast path
        k = np.arange(n)
        px, py = k % width, (k // width) % height
        first = px + py == 0
        close = (px == width - 1) & (py == height - 1)
        return px, py, first, close, np.zeros(n, bool), np.zeros(n, bool)
    px = np.zeros(n, np.int64)
    py = np.zeros(n, np.int64)
    first = np.zeros(n, bool)
    close = np.zeros(n, bool)
    abort = np.zeros(n, bool)
    bad = np.zeros(n, bool)
    open_, b, x, y = False, False, 0, 0
    sl, el = sof.tolist(), eol.tolist()
    for i in range(n):
        s, e = sl[i], el[i]
        f = s or not open_
        cx, cy = (0, 0) if f else (x, y)
        at_end = cx == width - 1
        le = e or at_end
        err = (e != at_end) or (not s and not open_)
        cl = le and cy == height - 1
        abort[i] = s and open_
        b = (False if f else b) or err
        px[i], py[i], first[i], close[i], bad[i] = cx, cy, f, cl, b
        open_ = not cl
        x, y = (0, cy + 1) if le else (cx + 1, cy)
    return px, py, first, close, abort, bad


def _window(cx: int, cy: int, w: int, l: int, s: dict, width: int, height: int):
    hx = max(int(s["win_min"]), (((w + EDGE_W) * int(s["win_k"])) >> WIN_K_FRAC) + 1)
    hy = max(int(s["win_min"]), (((l + EDGE_L) * int(s["win_k"])) >> WIN_K_FRAC) + 1)
    return (max(0, cx - hx), min(width - 1, cx + hx), max(0, cy - hy), min(height - 1, cy + hy))


def track(clocks, sof, eol, blue, width: int, height: int, settings: dict | None = None,
          state: dict | None = None, resets=()) -> list[FrameResult]:
    """The tracker's records from the samples it takes (valid samples only, in order).

    ``state``: the tracker's state before the first sample (default: after reset); it is
    updated in place (``locked``, ``lost``, ``win``: per robot). ``resets``: clocks on which
    rst is high mid-run: the sample on that clock is dropped, the open frame gives no record,
    and everything starts as after power-up (the next samples are orphans until an s_sof).
    A reset within PPIR_DONE clocks after a frame's close is refused (not modelled: records
    and PPIR results in flight)."""
    clocks = np.asarray(clocks, np.int64).reshape(-1)
    if len(resets):
        if isinstance(settings, (list, tuple)) and len(settings) > 1:
            raise ValueError("a reset mid-run with settings changing per frame is not modelled")
        if isinstance(settings, (list, tuple)):
            settings = settings[0]
        out: list[FrameResult] = []
        arrs = [np.asarray(a).reshape(-1) for a in (sof, eol, blue)]
        lo = 0
        for rc in sorted(int(c) for c in resets):
            hi = int(np.searchsorted(clocks, rc))
            part = track(clocks[lo:hi], *(a[lo:hi] for a in arrs), width, height, settings,
                         state)
            if any(rc - PPIR_DONE <= x.close_clock <= rc for x in part):
                raise ValueError(f"a reset on clock {rc} within {PPIR_DONE} clocks of a "
                                 "frame's close is not modelled")
            out += part
            state = {}
            lo = hi + int(hi < clocks.size and clocks[hi] == rc)
        return out + track(clocks[lo:], *(a[lo:] for a in arrs), width, height, settings, state)
    per = list(settings) if isinstance(settings, (list, tuple)) else \
        [settings or defaults(width, height)]
    for s in per:
        check_settings(s, width, height, strict=False)
    clocks = np.asarray(clocks, np.int64).reshape(-1)
    sof = np.asarray(sof, bool).reshape(-1)
    eol = np.asarray(eol, bool).reshape(-1)
    blue = np.asarray(blue, bool).reshape(-1)
    px, py, first, close, abort, bad = stream_positions(sof, eol, width, height)
    st = state if state is not None else {}
    st.setdefault("locked", [False] * ROBOTS)
    st.setdefault("lost", [False] * ROBOTS)
    st.setdefault("win", [(0, 0, 0, 0)] * ROBOTS)
    out: list[FrameResult] = []
    starts = np.flatnonzero(first).tolist()
    last_close = None
    for k, a in enumerate(starts):
        nxt = starts[k + 1] if k + 1 < len(starts) else px.size
        if last_close is not None and clocks[a] < last_close + STATE_DELAY:
            raise ValueError(f"a frame starts on clock {int(clocks[a])}, {STATE_DELAY} clocks "
                             f"after the previous frame's close on {last_close} at the earliest")
        last_close = None
        if close[nxt - 1]:                          # after a close the next sample opens
            j, how = nxt - 1, "close"
        elif nxt < px.size and abort[nxt]:
            j, how = nxt, "abort"
        else:
            break                                   # still open at the end of the stream
        hi = j + 1 if how == "close" else j         # samples of this frame: a .. hi-1
        ok = how == "close" and not bad[j]
        s = per[min(k, len(per) - 1)]               # taken by the sample that opened it
        s_reg = s if how == "close" else per[min(k + 1, len(per) - 1)]
        fx, fy, fb = px[a:hi], py[a:hi], blue[a:hi]
        robots = []
        new_state = []
        for r in range(ROBOTS):
            reg = st["win"][r] if st["locked"][r] else s["docks"][r]
            rx0, rx1, ry0, ry1 = (int(v) for v in reg)
            if not st["locked"][r]:                 # the region recorded (an abort: the next's)
                rec = tuple(int(v) for v in s_reg["docks"][r])
            else:
                rec = (rx0, rx1, ry0, ry1)
            hit = fb & (fx >= rx0) & (fx <= rx1) & (fy >= ry0) & (fy <= ry1)
            cnt = int(hit.sum())
            if cnt:
                x0, x1 = int(fx[hit].min()), int(fx[hit].max())
                y0, y1 = int(fy[hit].min()), int(fy[hit].max())
                w, l = x1 - x0 + 1, y1 - y0 + 1
            else:
                x0 = x1 = y0 = y1 = w = l = 0
            cx, cy = (x0 + x1) >> 1, (y0 + y1) >> 1
            locked, lost, win = st["locked"][r], st["lost"][r], st["win"][r]
            if ok:
                lock_now = not locked and cnt > int(s["lock_thr"])
                lost_now = locked and cnt < int(s["lost_min"])
                if lock_now or (locked and not lost_now):
                    win = _window(cx, cy, w, l, s, width, height)
                locked, lost = locked or lock_now, lost_now
            robots.append({"ok": int(ok), "locked": int(locked), "lost": int(lost),
                           "count": cnt, "xmin": x0, "xmax": x1, "ymin": y0, "ymax": y1,
                           "cx": cx, "cy": cy, "w": w, "l": l,
                           "rx0": rec[0], "rx1": rec[1], "ry0": rec[2], "ry1": rec[3]})
            new_state.append((locked, lost, win))
        for r, (lk, ls, wn) in enumerate(new_state):
            st["locked"][r], st["lost"][r], st["win"][r] = lk, ls, wn
        c = int(clocks[j])
        out.append(FrameResult(c + RECORD_DELAY, ok, robots, c, s))
        if ok:                                      # the state changes on c + STATE_DELAY
            last_close = c
    return out


def frames_stream(values: np.ndarray, clocks: np.ndarray):
    """Well-formed frames (F, H, W) of packed {green, blue} marks and their clocks -> the
    sample stream (clocks, sof, eol, blue) the tracker takes."""
    v = np.asarray(values, np.int64)
    f, h, w = v.shape
    k = np.arange(v.size)
    return (np.asarray(clocks, np.int64).reshape(-1), k % (w * h) == 0, k % w == w - 1,
            (v.reshape(-1) & 1).astype(bool))


def ppir_inputs(res: FrameResult, settings: dict, edge_w: int = EDGE_W,
                edge_l: int = EDGE_L) -> list:
    """[(follower index, PpirIn)] of the followers whose PPIR starts after this frame
    (rtl/ppir_meas.v). ``edge_w``, ``edge_l``: the edges given back (the RTL's; 0, 0 for boxes
    that lost none, e.g. exact ones)."""
    rb = res.robots
    out = []
    lead = rb[0]
    if not (res.ok and lead["locked"] and not lead["lost"]):
        return out
    for f in (1, 2):
        fo = rb[f]
        if not (fo["locked"] and not fo["lost"]):
            continue
        d = max(0, fo["ymin"] - lead["ymax"] - 1, lead["ymin"] - fo["ymax"] - 1)
        s_ = max(0, fo["xmin"] - lead["xmax"] - 1, lead["xmin"] - fo["xmax"] - 1)
        d, s_ = max(0, d - edge_l), max(0, s_ - edge_w)      # the edges given back
        out.append((f - 1, ppir_model.PpirIn(fo["w"] + edge_w, fo["l"] + edge_l,
                                              lead["w"] + edge_w, lead["l"] + edge_l, d, s_,
                                              int(settings["ppir_n"]),
                                              int(settings["ppir_tri"][f - 1]),
                                              int(settings["ppir_beta"]))))
    return out


def ppir_records(results: list[FrameResult], settings: dict | None = None):
    """Per follower f (0: robot 1, 1: robot 2): ([ratio clocks], [(rv, rh)], [dist clocks],
    [(rs, rc)], [PpirIn]) as the two PPIR instances' monitors record them. The PPIR settings
    are each frame's own (``FrameResult.settings``; ``settings`` for results without)."""
    out = [([], [], [], [], []) for _ in range(2)]
    for res in results:
        t = res.close_clock + PPIR_START_DELAY
        for f, pin in ppir_inputs(res, res.settings or settings):
            r = ppir_model.ppir_int(pin.x0, pin.y0, pin.x1, pin.y1, pin.d, pin.s, pin.n,
                                    pin.triangle, pin.beta_x100)
            ck = ppir_model.result_clocks(t)
            o = out[f]
            o[0].append(ck["ratio"] + 1)
            o[1].append((r["Rv"], r["Rh"]))
            o[2].append(ck["dist"] + 1)
            o[3].append((r["Rs"], r["Rc"]))
            o[4].append(pin)
    return out


class Tracker(Stage):
    """The tracker as a pipeline stage: {green, blue} marks in, the same marks out one clock
    later (the records: :func:`track` on the same input)."""

    name = "tracker"
    in_bits = 2
    out_fields = (Field("green", 1), Field("blue", 1))

    def __init__(self, width: int, height: int, settings: dict | None = None,
                 name: str = "tracker", regs: bool = False):
        """``regs``: the settings come from rtl/regmap.v (the chip): no HDL parameters, and
        :meth:`configure` takes them from a frame's register image (:func:`from_image`)."""
        self.width, self.height = int(width), int(height)
        self.regs = bool(regs)
        s = dict(defaults(self.width, self.height))
        s.update(settings or {})
        s["docks"] = tuple(tuple(int(v) for v in q) for q in s["docks"])
        s["ppir_tri"] = tuple(int(v) for v in s["ppir_tri"])
        check_settings(s, self.width, self.height, strict=not self.regs)
        self.settings = s
        self.name = name

    def args(self) -> dict:
        s = dict(self.settings)
        s["docks"] = [list(q) for q in s["docks"]]
        s["ppir_tri"] = list(s["ppir_tri"])
        return {"width": self.width, "height": self.height, "settings": s, "name": self.name,
                "regs": self.regs}

    def hdl_params(self) -> dict:
        if self.regs:
            return regmap.hdl_params()
        return hdl_settings(self.settings, self.width, self.height)

    def configure(self, image: dict) -> "Tracker":
        if not self.regs:
            return self
        return Tracker(self.width, self.height, from_image(image, self.width, self.height),
                       self.name, True)

    def values(self, frames):
        f = as_frames(frames)
        return np.stack([(f >> 1) & 1, f & 1], axis=-1)

    def clocks(self, in_clocks):
        return np.asarray(in_clocks, np.int64) + LATENCY

    def records(self, frames, in_clocks, state: dict | None = None) -> list[FrameResult]:
        """The records of well-formed frames (F, H, W) taken on ``in_clocks``."""
        return track(*frames_stream(frames, in_clocks), self.width, self.height, self.settings,
                     state)
