"""The unit benches' stages: each arithmetic unit of a core as a :class:`models.pipeline.Stage`
that takes one packed input vector per sample (the layout tb/units/tb_<unit>.v decodes) and
gives the unit's result, LAT + 1 clocks later (tb/hdl/unit_stage.v).

The values come from the golden models' own functions (models/sbala.py, models/ppir.py,
models/sobel.py); nothing here re-derives the arithmetic, except the saturating divide at
widths other than PPIR's (models/ppir.py fixes RATIO_W = 16; at 16 bits it is the model's own
function). :func:`pack` builds the vectors in the same layout. tests/test_units.py plays whole
tables of vectors through the RTL (exhaustive where the input space is small).
"""
from __future__ import annotations

import numpy as np

from models import ppir as mppir
from models import sbala as msb
from models import sobel as msobel
from models.pipeline import Field, Stage, as_frames


def pack(cols: list[np.ndarray], widths: list[int]) -> np.ndarray:
    """Fields (first most significant) -> one integer per vector; negative values are stored
    as two's complement in their width."""
    out = np.zeros(np.shape(cols[0]), np.uint64)
    for c, w in zip(cols, widths):
        c = np.asarray(c, np.int64) & ((1 << w) - 1)
        out = (out << np.uint64(w)) | c.astype(np.uint64)
    return out


def unpack(words: np.ndarray, widths: list[int], signed: tuple[bool, ...] = ()) -> list:
    w = np.asarray(words).astype(np.uint64)
    out = []
    shift = sum(widths)
    for i, n in enumerate(widths):
        shift -= n
        v = ((w >> np.uint64(shift)) & np.uint64((1 << n) - 1)).astype(np.int64)
        if i < len(signed) and signed[i]:
            v = np.where(v >= 1 << (n - 1), v - (1 << n), v)
        out.append(v)
    return out


class Unit(Stage):
    """A unit as a stage: ``in_widths`` the vector's fields, ``fn`` maps the fields (Python
    ints) to the result fields; latency ``lat`` + 1."""

    in_widths: tuple[int, ...] = ()
    in_signed: tuple[bool, ...] = ()
    lat = 0

    @property
    def in_bits(self) -> int:          # type: ignore[override]
        return sum(self.in_widths)

    def fn(self, *v: int) -> tuple[int, ...]:
        raise NotImplementedError

    def values(self, frames):
        f = as_frames(frames)
        cols = unpack(f.reshape(-1), list(self.in_widths), self.in_signed)
        res = np.array([self.fn(*map(int, t)) for t in zip(*cols)], np.int64)
        return res.reshape(f.shape + (len(self.out_fields),))

    def clocks(self, in_clocks):
        return np.asarray(in_clocks, np.int64) + self.lat + 1


class LutUnit(Unit):
    """rtl/sbala_lut.v: {nx, ny, m} -> direction 0..71 (models.sbala.full_angle)."""
    name = "sbala_lut"
    in_widths = (1, 1, 11)
    out_fields = (Field("ang", 7),)

    def fn(self, nx, ny, m):
        return (msb.full_angle(nx, ny, m),)


class Turn1Unit(Unit):
    """rtl/sbala_turn1.v: {h_nx, h_ny, h_m, bd_nx, bd_ny, bd_m} -> left (Table 6.2)."""
    name = "sbala_turn1"
    in_widths = (1, 1, 11, 1, 1, 11)
    out_fields = (Field("left", 1),)

    def fn(self, *v):
        return (int(msb.turn1(*v) == msb.LEFT),)

    def values(self, frames):          # vectorised: the model's turn1 takes arrays
        f = as_frames(frames)
        cols = [np.asarray(c, np.int64) for c in unpack(f.reshape(-1), list(self.in_widths))]
        left = (np.asarray(msb.turn1(*cols)) == msb.LEFT).astype(np.int64)
        return left.reshape(f.shape + (1,))


class Turn2Unit(Unit):
    """rtl/sbala_turn2.v: {bd_nx, bd_ny, bd_m, ad_nx, ad_ny, ad_m} -> left (Table 6.3)."""
    name = "sbala_turn2"
    in_widths = (1, 1, 11, 1, 1, 11)
    out_fields = (Field("left", 1),)

    def fn(self, *v):
        return (int(msb.turn2(*v) == msb.LEFT),)

    def values(self, frames):          # vectorised: the model's turn2 takes arrays
        f = as_frames(frames)
        cols = [np.asarray(c, np.int64) for c in unpack(f.reshape(-1), list(self.in_widths))]
        left = (np.asarray(msb.turn2(*cols)) == msb.LEFT).astype(np.int64)
        return left.reshape(f.shape + (1,))


class HypotUnit(Unit):
    """rtl/sbala_hypot.v at IN_W = ``w``: {x, y} -> h (models.sbala.hyp)."""
    name = "sbala_hypot"

    def __init__(self, w: int = 15):
        self.w = int(w)
        self.in_widths = (self.w, self.w)
        self.out_fields = (Field("h", self.w + 1),)

    def args(self):
        return {"w": self.w}

    def hdl_params(self):
        return {"HYP_W": self.w}

    def fn(self, x, y):
        return (msb.hyp(x, y),)


class IsqrtUnit(Unit):
    """rtl/isqrt.v at IN_W = ``w``, the radicand also as the tag: x -> {root, tag}
    (models.sobel.isqrt)."""
    name = "isqrt"

    def __init__(self, w: int = 21):
        self.w = int(w)
        self.k = (self.w + 1) // 2
        self.in_widths = (self.w,)
        self.lat = self.k
        self.out_fields = (Field("root", self.k), Field("tag", self.w))

    def args(self):
        return {"w": self.w}

    def hdl_params(self):
        return {"SQ_W": self.w}

    def values(self, frames):          # vectorised: the model's isqrt is numpy
        x = as_frames(frames)
        return np.stack([msobel.isqrt(x), x], axis=-1)


def sat_div(num: int, den: int, quot_w: int) -> int:
    """min(floor(num / den), 2^quot_w - 1), den = 0 saturating: models.ppir._sat_div at its
    RATIO_W, the same rule at other widths."""
    if quot_w == mppir.RATIO_W:
        return mppir._sat_div(num, den)
    return (1 << quot_w) - 1 if num >= (den << quot_w) else num // den


class PpirDivUnit(Unit):
    """rtl/ppir_div.v: {num, den} -> q (saturating)."""
    name = "ppir_div"

    def __init__(self, num_w: int = 40, den_w: int = 24, quot_w: int = 16, stages: int = 6):
        # (not self.stages: Stage.stages is the chain's stage tuple)
        self.num_w, self.den_w, self.quot_w, self.n_stages = map(int, (num_w, den_w, quot_w,
                                                                       stages))
        self.in_widths = (self.num_w, self.den_w)
        self.lat = self.n_stages
        self.out_fields = (Field("q", self.quot_w),)

    def args(self):
        return {"num_w": self.num_w, "den_w": self.den_w, "quot_w": self.quot_w,
                "stages": self.n_stages}

    def hdl_params(self):
        return {"NUM_W": self.num_w, "DEN_W": self.den_w, "QUOT_W": self.quot_w,
                "STAGES": self.n_stages}

    def fn(self, num, den):
        return (sat_div(num, den, self.quot_w),)


class SbalaDivUnit(Unit):
    """rtl/sbala_div.v: {num (signed), den} -> {ovf, q} (models.sbala.div)."""
    name = "sbala_div"

    def __init__(self, num_w: int = 30, den_w: int = 15, quot_w: int = 14, bpc: int = 7):
        self.num_w, self.den_w, self.quot_w, self.bpc = map(int, (num_w, den_w, quot_w, bpc))
        self.in_widths = (self.num_w, self.den_w)
        self.in_signed = (True, False)
        self.lat = -(-self.quot_w // self.bpc) + 1
        self.out_fields = (Field("ovf", 1), Field("q", self.quot_w + 1))

    def args(self):
        return {"num_w": self.num_w, "den_w": self.den_w, "quot_w": self.quot_w,
                "bpc": self.bpc}

    def hdl_params(self):
        return {"NUM_W": self.num_w, "DEN_W": self.den_w, "QUOT_W": self.quot_w,
                "BPC": self.bpc}

    def fn(self, num, den):
        q, ovf = msb.div(num, den, self.quot_w)
        return (int(ovf), q & ((1 << (self.quot_w + 1)) - 1))


class AllUnits(Unit):
    """tb/units/tb_units.v: every unit on every 39-bit vector {turn vector (26), low (13)},
    results {ang, left1, left2, h, root, tag, q}, latency 7 + 1."""
    name = "units"
    in_widths = (39,)
    lat = 7
    out_fields = (Field("ang", 7), Field("left1", 1), Field("left2", 1), Field("h", 7),
                  Field("root", 7), Field("tag", 13), Field("q", 5))

    def fn(self, v):
        nx, ny, m = (v >> 12) & 1, (v >> 11) & 1, v & 0x7FF
        tv = v >> 13
        t = ((tv >> 25) & 1, (tv >> 24) & 1, (tv >> 13) & 0x7FF, (tv >> 12) & 1, (tv >> 11) & 1,
             tv & 0x7FF)
        x13 = v & 0x1FFF
        return (msb.full_angle(nx, ny, m), int(msb.turn1(*t) == msb.LEFT),
                int(msb.turn2(*t) == msb.LEFT), msb.hyp((v >> 6) & 63, v & 63),
                int(msobel.isqrt(np.array([x13]))[0]), x13,
                sat_div((v >> 4) & 0xFF, v & 0xF, 5))


class PixelFifoUnit(Unit):
    """rtl/pixel_fifo.v (tb/units/tb_pixel_fifo.v): one request {push, pop, data} per sample
    -> {err, rd_data} after that clock (latency 1 + 1), the FIFO's rules as its header states
    them: a push stores when fewer than 2^DEPTH_W samples are held (a push into a full buffer
    is refused, even with a pop on the same clock), a pop reads the oldest sample when one is
    held; rd_data changes only on a pop and holds until the next; err is sticky from the first
    refused request. Stateful over the raster order (a Python deque); rd_data shows 0 until the
    first pop request, and that request must find a sample (the bench top's mask, rd_data_o
    having no reset value)."""
    name = "pixel_fifo"
    lat = 1
    stateful = True

    def __init__(self, data_w: int = 36, depth_w: int = 8):
        self.data_w, self.depth_w = int(data_w), int(depth_w)
        self.in_widths = (1, 1, self.data_w)
        self.out_fields = (Field("err", 1), Field("rd_data", self.data_w))

    def args(self):
        return {"data_w": self.data_w, "depth_w": self.depth_w}

    def hdl_params(self):
        return {"DATA_W": self.data_w, "DEPTH_W": self.depth_w}

    def values(self, frames):
        from collections import deque
        f = as_frames(frames)
        push, pop, data = unpack(f.reshape(-1), list(self.in_widths))
        held: deque = deque()
        rd, err, primed = 0, 0, False
        out = np.zeros((f.size, 2), np.int64)
        for i, (p, q, d) in enumerate(zip(push.tolist(), pop.tolist(), data.tolist())):
            can_pop = q and len(held) > 0
            can_push = p and len(held) < (1 << self.depth_w)
            if q and not primed and not can_pop:
                raise ValueError(f"vector {i}: the first pop request finds the buffer empty "
                                 "(rd_data_o would be undefined)")
            primed = primed or bool(q)
            if can_pop:
                rd = held.popleft()
            if can_push:
                held.append(d)
            err |= int((p and not can_push) or (q and not can_pop))
            out[i] = (err, rd)
        return out.reshape(f.shape + (2,))


class RegmapUnit(Unit):
    """rtl/regmap.v with the project's table (tb/units/tb_regmap.v): one request {we, frame,
    wr_addr, wr_data, rd_addr} per sample -> {active[rd_addr], live[rd_addr]} after that
    clock (latency 1 + 1; 0 for rd_addr >= N_WORDS), the register file's rules as its header
    states them: a write stores wr_data & MASK in the live word (addresses >= N_WORDS
    ignored); a frame strobe copies the live bank, as it was before that clock's write, into
    the active one; both start at the reset image. The image and masks are the table's
    (models.regmap: defaults(), mask()), the words put together here from the registers."""
    name = "regmap"
    lat = 1
    stateful = True
    in_widths = (1, 1, 8, 32, 8)
    out_fields = (Field("active", 32), Field("live", 32))

    def __init__(self):
        from models import regmap as mr
        self.n = mr.N_WORDS
        d = mr.defaults()
        self.reset = [0] * self.n
        self.masks = [0] * self.n
        for r in mr.TABLE:
            self.reset[r.addr] = d[r.name]
            self.masks[r.addr] = mr.mask(r)

    def hdl_params(self):
        from models import regmap as mr
        return {"N_WORDS": self.n, "DEFAULTS": mr.hdl_defaults(), "MASKS": mr.hdl_masks()}

    def values(self, frames):
        f = as_frames(frames)
        we, fr, wa, wd, ra = unpack(f.reshape(-1), list(self.in_widths))
        live, active = list(self.reset), list(self.reset)
        out = np.zeros((f.size, 2), np.int64)
        for i, (w, s, a, d, r) in enumerate(zip(*(c.tolist() for c in (we, fr, wa, wd, ra)))):
            if s:
                active = list(live)
            if w and a < self.n:
                live[a] = d & self.masks[a]
            out[i] = (active[r], live[r]) if r < self.n else (0, 0)
        return out.reshape(f.shape + (2,))


class PpirMeasUnit(Unit):
    """rtl/ppir_meas.v (tb/units/tb_ppir_meas.v): one sample {v, sel, payload} per clock ->
    {start (robot 2, robot 1), fol_w, fol_l, lead_w, lead_l, gap_d, gap_s (robot 2's, robot
    1's each), n, tri, beta} after that clock (latency 1 + 1). sel 0..2 loads robot sel's box
    {xmin, xmax, ymin, ymax, w, l}, sel 3 {ok, locked, lost, n, tri, beta}, at the sample's
    edge; with v the core takes a result from the groups as the samples before left them:
    the measurements are models.tracker.ppir_inputs's of the three boxes with every robot
    live (the RTL writes them whatever the lock state; held until the next result, 0 before
    the first), start the followers ppir_inputs gives for the actual ok / locked / lost (one
    clock); n, tri and beta pass through (after this sample's load)."""
    name = "ppir_meas"
    lat = 1
    stateful = True

    def __init__(self, x_w: int = 7, y_w: int = 7, meas_w: int = 12, beta_w: int = 8):
        self.x_w, self.y_w, self.meas_w, self.beta_w = map(int, (x_w, y_w, meas_w, beta_w))
        self.in_widths = (1, 2, 61)
        self.box_widths = [self.x_w, self.x_w, self.y_w, self.y_w, self.x_w + 1, self.y_w + 1]
        self.ctl_widths = [1, 3, 3, 3, 2, self.beta_w]
        meas = [Field(f"{q}{r}", self.meas_w) for q in
                ("fol_w", "fol_l", "lead_w", "lead_l", "gap_d", "gap_s") for r in (2, 1)]
        self.out_fields = (Field("start2", 1), Field("start1", 1), *meas, Field("n", 3),
                           Field("tri", 2), Field("beta", self.beta_w))

    def args(self):
        return {"x_w": self.x_w, "y_w": self.y_w, "meas_w": self.meas_w, "beta_w": self.beta_w}

    def hdl_params(self):
        return {"X_W": self.x_w, "Y_W": self.y_w, "MEAS_W": self.meas_w, "BETA_W": self.beta_w}

    def box(self, xmin: int, xmax: int, ymin: int, ymax: int, w: int, l: int) -> int:
        """A box group's payload (the low bits of a sel 0..2 sample)."""
        return int(pack([np.array([v]) for v in (xmin, xmax, ymin, ymax, w, l)],
                        self.box_widths)[0])

    def ctl(self, ok: int, locked: int, lost: int, n: int, tri: int, beta: int) -> int:
        """The control group's payload (sel 3); locked, lost: bit r for robot r."""
        return int(pack([np.array([v]) for v in (ok, locked, lost, n, tri, beta)],
                        self.ctl_widths)[0])

    def values(self, frames):
        from types import SimpleNamespace

        from models import tracker as mt
        settings = {"ppir_n": 3, "ppir_tri": (0, 0), "ppir_beta": 95}   # not part of these

        def ppir_in(ok, robots):
            return mt.ppir_inputs(SimpleNamespace(ok=ok, robots=robots), settings)
        f = as_frames(frames)
        v, sel, pay = unpack(f.reshape(-1).astype(np.uint64), list(self.in_widths))
        keys = ("xmin", "xmax", "ymin", "ymax", "w", "l")
        robots = [dict.fromkeys(keys + ("locked", "lost"), 0) for _ in range(3)]
        ok, n, tri, beta = 0, 0, 0, 0
        held = [(0,) * 6, (0,) * 6]
        top = (1 << self.meas_w) - 1
        out = np.zeros((f.size, len(self.out_fields)), np.int64)
        for i, (vi, si, p) in enumerate(zip(v.tolist(), sel.tolist(), pay.tolist())):
            start = [False, False]
            if vi:
                start = [f in dict(ppir_in(ok, robots)) for f in (0, 1)]
                live = [{**rb, "locked": 1, "lost": 0} for rb in robots]
                pins = dict(ppir_in(1, live))
                held = [tuple(x & top for x in (p.x0, p.y0, p.x1, p.y1, p.d, p.s))
                        for p in (pins[0], pins[1])]
            if si == 3:
                ok, lk, ls, n, tri, beta = (int(c[0]) for c in unpack(
                    np.array([p], np.uint64), self.ctl_widths))
                for r in range(3):
                    robots[r]["locked"], robots[r]["lost"] = lk >> r & 1, ls >> r & 1
            else:
                robots[si].update(zip(keys, (int(c[0]) for c in unpack(
                    np.array([p], np.uint64), self.box_widths))))
            meas = [held[f][q] for q in range(6) for f in (1, 0)]
            out[i] = (int(start[1]), int(start[0]), *meas, n, tri, beta)
        return out.reshape(f.shape + (len(self.out_fields),))
