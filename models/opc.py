"""Golden model of rtl/opc.v: one-page-comparison (OPC) motion detection (Yu 2011, 4.6).

docs/algorithms.md section 7 and docs/opc.md. Per frame of 36-bit {R, G, B} samples:

1. band bits: colour c counts 1 when ``lo_c <= c <= hi_c``;
2. slot values: the ones of each run of ``slot_w`` pixels of a row, saturated to 5 bits
   (``v[y, s, c] = min(31, sum)``);
3. the page: the previous frame's slot values; each colour's event is
   ``(n >> 3 != o >> 3) | (n != o & |n - o| >= k)``; a slot moves when R, G and B all have an
   event and the page is valid;
4. the slot's result over its pixels, then the three-line noise filter
   (models.noise_filter.noise_filter, centre-aligned, rows outside the frame unmoved);
5. the count: marked slots of the output frame.

First-frame rule: the page is invalid after reset (and after an input error, which the
kit's glitch mode models by starting the model afresh after the glitched frame): such a
frame gives no marks and a count of 0 and only writes the page.

Timing: a slot's last sample presented on clock A (the core registers its input, then sums);
its replay pixel i is taken by the noise filter on ``A + 3 + i`` (:func:`replay_clocks`), the
marks leave on the noise filter's clocks of that stream, the count one clock after the
frame's last mark.

K and the bands are runtime settings (rtl/opc.v's inputs k_i, lo_<c>_i, hi_<c>_i, driven by
the register map's active bank, models/regmap.py opc_k, opc_lo_<c>, opc_hi_<c>): one value
per frame, the register image at the frame's start. ``Opc(k=, bands=)`` runs every frame with
them; ``schedule`` [(k, bands), ...] gives frame i its own (the last entry for later frames;
what :meth:`Opc.configure_frames` builds from the register images of a run). A frame's slot
values are computed with its own bands, so the page a frame is compared with holds the
previous frame's values under the previous frame's bands (as the RTL's page does).

The defaults (:data:`DEFAULTS`) are the one definition of the core's parameters used by the
tests, the scripts and the CLI (the RTL's header defaults are checked against them).
"""
from __future__ import annotations

import numpy as np

from models import noise_filter as nf
from models import regmap
from models.pipeline import Field, Stage, as_frames

SLOT_BITS = 5
SLOT_MAX = (1 << SLOT_BITS) - 1
INPUT_DELAY = 1           # the core's input register
REPLAY_DELAY = INPUT_DELAY + 2   # slot's last sample presented (A) -> replay pixel 0 taken
COUNT_DELAY = 1           # last mark -> count taken

# k and the bands are runtime settings: their defaults are the register map's
# (models/regmap.py opc_k, opc_lo_<c>, opc_hi_<c>; rtl/opc.v takes them as ports)
_REGS = regmap.defaults()
DEFAULTS: dict = {
    "slot_w": 32,                             # Y: 32-pixel slots
    "k": _REGS["opc_k"],                      # minimum low-bit change (SPEC section 7): 4
    "bands": tuple((_REGS[f"opc_lo_{c}"], _REGS[f"opc_hi_{c}"]) for c in "rgb"),
}                                             # R, G, B: [lo, hi] inclusive, (2048, 4095)
BAND_REGS = tuple(f"opc_{lh}_{c}" for c in "rgb" for lh in ("lo", "hi"))


def settings_of(image: dict) -> tuple[int, tuple]:
    """A register image -> (k, bands)."""
    return int(image["opc_k"]), tuple((int(image[f"opc_lo_{c}"]), int(image[f"opc_hi_{c}"]))
                                      for c in "rgb")


def split_rgb(frame36: np.ndarray) -> np.ndarray:
    """(..., ) packed {R, G, B} 12-bit samples -> (..., 3) int64."""
    f = np.asarray(frame36).astype(np.int64)
    return np.stack([(f >> 24) & 0xFFF, (f >> 12) & 0xFFF, f & 0xFFF], axis=-1)


def pack_rgb(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) 12-bit R, G, B -> (...) packed 36-bit int64 (the demosaicker's m_data)."""
    c = np.asarray(rgb).astype(np.int64)
    if c.shape[-1] != 3:
        raise ValueError(f"expected (..., 3) RGB, got shape {c.shape}")
    if c.min(initial=0) < 0 or c.max(initial=0) > 4095:
        raise ValueError("RGB samples must be 12-bit (0..4095)")
    return (c[..., 0] << 24) | (c[..., 1] << 12) | c[..., 2]


def check_params(width: int, slot_w: int, k: int, bands) -> None:
    if not 1 <= slot_w <= 1024:
        raise ValueError(f"slot width must be 1..1024 pixels, got {slot_w}")
    if width % slot_w:
        raise ValueError(f"frame width {width} is not a multiple of the slot width {slot_w}")
    if not 0 <= k <= 31:
        raise ValueError(f"K must be 0..31, got {k}")
    if len(bands) != 3 or any(len(b) != 2 or not (0 <= b[0] <= 4095 and 0 <= b[1] <= 4095)
                              for b in bands):
        raise ValueError(f"bands must be three 12-bit (lo, hi) pairs, got {bands!r}")


def slot_values(rgb: np.ndarray, slot_w: int, bands) -> np.ndarray:
    """(H, W, 3) RGB -> (H, W // slot_w, 3) 5-bit slot values (band counts, saturated)."""
    c = np.asarray(rgb).astype(np.int64)
    h, w, _ = c.shape
    lo = np.array([b[0] for b in bands])
    hi = np.array([b[1] for b in bands])
    ones = (c >= lo) & (c <= hi)
    sums = np.zeros((h, w // slot_w, 3), np.int64)
    for i in range(slot_w):                      # strided sum: no reshape (the tests use one)
        sums += ones[:, i::slot_w, :]
    return np.minimum(sums, SLOT_MAX)


def events(new: np.ndarray, old: np.ndarray, k: int) -> np.ndarray:
    """The weighted comparison, elementwise on 5-bit values."""
    n, o = np.asarray(new, np.int64), np.asarray(old, np.int64)
    return ((n >> 3) != (o >> 3)) | ((n != o) & (np.abs(n - o) >= k))


def moving_slots(new: np.ndarray, old: np.ndarray | None, k: int) -> np.ndarray:
    """(H, S, 3) new and old slot values -> (H, S) bool: R, G and B all changed (all False
    when there is no valid page)."""
    if old is None:
        return np.zeros(np.asarray(new).shape[:2], bool)
    return events(new, old, k).all(axis=-1)


def replay_clocks(in_clocks: np.ndarray, slot_w: int) -> np.ndarray:
    """(H, W) input clocks -> (H, W) clocks the noise filter takes the replayed pixels on:
    the slot's last sample's clock + REPLAY_DELAY + the pixel's index in the slot."""
    t = np.asarray(in_clocks, np.int64)
    h, w = t.shape
    end = t[:, slot_w - 1::slot_w]                              # (H, S)
    return np.repeat(end, slot_w, axis=1) + REPLAY_DELAY + np.tile(np.arange(slot_w), w // slot_w)


def min_vblank(width: int) -> int:
    """Clocks from a frame's last sample to the next one's first (the noise filter's)."""
    return nf.min_vblank(width)


class Opc(Stage):
    """OPC motion detection as a pipeline stage: 36-bit {R, G, B} in, one motion bit per
    pixel out. Stateful across frames (the page): the kit scores it from the first frame of
    the group on (``stateful``)."""

    name = "opc"
    in_bits = 36
    out_fields = (Field("motion", 1),)
    stateful = True

    def __init__(self, slot_w: int = DEFAULTS["slot_w"], k: int = DEFAULTS["k"],
                 bands=DEFAULTS["bands"], name: str = "opc", schedule=None):
        self.slot_w, self.k = int(slot_w), int(k)
        self.bands = tuple((int(a), int(b)) for a, b in bands)
        self.name = name
        self.schedule = None if schedule is None else tuple(
            (int(kk), tuple((int(a), int(b)) for a, b in bb)) for kk, bb in schedule)
        check_params(self.slot_w, self.slot_w, self.k, self.bands)
        for kk, bb in self.schedule or ():
            check_params(self.slot_w, self.slot_w, kk, bb)

    def args(self) -> dict:
        return {"slot_w": self.slot_w, "k": self.k, "bands": [list(b) for b in self.bands],
                "name": self.name, "schedule": None if self.schedule is None else
                [[kk, [list(b) for b in bb]] for kk, bb in self.schedule]}

    def settings(self, i: int) -> tuple[int, tuple]:
        """(K, bands) of frame i: the schedule's entry i (its last one past its end), else
        k and bands."""
        if not self.schedule:
            return self.k, self.bands
        return self.schedule[min(i, len(self.schedule) - 1)]

    def k_of(self, i: int) -> int:
        return self.settings(i)[0]

    def reg_writes(self, frame: int = 0) -> list[dict]:
        """Register writes (tb.kit run_video reg_writes) that give the RTL this stage's k and
        bands from ``frame`` on (the writes before that frame)."""
        vals = {"opc_k": self.k, **{f"opc_{lh}_{c}": b[j] for c, b in zip("rgb", self.bands)
                                     for j, lh in enumerate(("lo", "hi"))}}
        return [{"frame": frame, "name": n, "value": v} for n, v in vals.items()]

    def configure(self, image: dict) -> "Opc":
        k, bands = settings_of(image)
        return Opc(self.slot_w, k, bands, self.name)

    def configure_frames(self, images) -> "Opc":
        """The stage as it runs frames 0..n-1 whose register images are ``images``."""
        sched = [settings_of(im) for im in images]
        return Opc(self.slot_w, *sched[0], self.name, schedule=sched)

    def hdl_params(self) -> dict:
        return {"SLOT_W": self.slot_w, **regmap.hdl_params()}

    # -- per frame
    def slots(self, frames) -> np.ndarray:
        """(F, H, S, 3) slot values of each frame."""
        f = as_frames(frames)
        check_params(f.shape[2], self.slot_w, self.k, self.bands)
        return np.stack([slot_values(split_rgb(fr), self.slot_w, self.settings(i)[1])
                         for i, fr in enumerate(f)])

    def moving(self, frames) -> np.ndarray:
        """(F, H, S) bool: the moving slots before the noise filter (first frame: none)."""
        v = self.slots(frames)
        return np.stack([moving_slots(v[i], v[i - 1] if i else None, self.k_of(i))
                         for i in range(len(v))])

    def marks(self, frames) -> np.ndarray:
        """(F, H, W) 0/1: the output marks."""
        mv = self.moving(frames).astype(np.int64)
        return np.stack([nf.noise_filter(np.repeat(m, self.slot_w, axis=1)) for m in mv])

    def counts(self, frames) -> np.ndarray:
        """(F,) marked slots per output frame."""
        return self.marks(frames)[:, :, ::self.slot_w].sum(axis=(1, 2))

    def count_clocks(self, in_clocks) -> np.ndarray:
        """(F,) the clock the count is taken on: one after the frame's last mark."""
        return self.clocks(in_clocks)[:, -1, -1] + COUNT_DELAY

    # -- the Stage protocol
    def values(self, frames):
        return self.marks(frames)[..., None]

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        _, h, w = c.shape
        return np.stack([nf.output_clocks(replay_clocks(fr, self.slot_w), w, h).reshape(h, w)
                         for fr in c])

    def check_timing(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        check_params(c.shape[-1], self.slot_w, self.k, self.bands)
        te = np.stack([replay_clocks(fr, self.slot_w) for fr in c])
        from models import window as win
        win.check_vblank(te, c.shape[-1], nf.ROWS, nf.COLS, "OPC noise filter")


class OpcTee(Stage):
    """OPC with the picture carried beside its marks: what tb/opc_overlay/tb_opc_overlay.v
    gives the overlay (the RGB held in rtl/pixel_fifo.v until the pixel's mark leaves opc,
    the mark delayed one clock for the FIFO's registered read). 36-bit {R, G, B} in, 39-bit
    {R, G, B, motion, green = 0, blue = 0} out (models.overlay.Overlay's input), one clock
    after opc's marks; settings and register behaviour are :class:`Opc`'s. The stage is
    named opc (its tap)."""

    in_bits = 36
    out_fields = (Field("r", 12), Field("g", 12), Field("b", 12), Field("motion", 1),
                  Field("green", 1), Field("blue", 1))
    stateful = True
    ALIGN_DELAY = 1                 # the FIFO's registered read

    def __init__(self, name: str = "opc", **opc_args):
        self.opc = Opc(name=name, **opc_args)
        self.name = name

    def args(self) -> dict:
        return self.opc.args()

    def _wrap(self, o: Opc) -> "OpcTee":
        return OpcTee(**o.args())

    def configure(self, image: dict) -> "OpcTee":
        return self._wrap(self.opc.configure(image))

    def configure_frames(self, images) -> "OpcTee":
        return self._wrap(self.opc.configure_frames(images))

    def reg_writes(self, frame: int = 0) -> list[dict]:
        return self.opc.reg_writes(frame)

    def hdl_params(self) -> dict:
        return self.opc.hdl_params()

    def values(self, frames):
        x = as_frames(frames)
        rgb = split_rgb(x)
        m = self.opc.marks(x)
        z = np.zeros_like(m)
        return np.concatenate([rgb, np.stack([m, z, z], axis=-1)], axis=-1)

    def clocks(self, in_clocks):
        return self.opc.clocks(in_clocks) + self.ALIGN_DELAY

    def check_timing(self, in_clocks):
        self.opc.check_timing(in_clocks)
