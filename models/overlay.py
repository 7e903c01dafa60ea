"""Golden model of rtl/overlay.v: the monitor picture (docs/algorithms.md §6, Yu 2011 3.1, 4.5,
4.7), and the helper that writes it as PNG.

Input sample (39 bits): ``{R, G, B, motion, green, blue}`` (12-bit colours, then the three
marks of that pixel; the bench top puts RGB on the core's ``s_data`` and the marks on
``s_mark``). Output: R, G, B. Per pixel, first match wins:

    window k outline (k = 0..2, enable bit 6 + k)    white  (4095, 4095, 4095)
    docking area k outline (enable bit 3 + k)        yellow (4095, 4095, 0)     [choice]
    motion mark (enable bit 2)                       white
    blue mark (enable bit 1)                         blue   (0, 0, 4095)
    green mark (enable bit 0)                        green  (0, 4095, 0)
    otherwise                                        the input colour

A rectangle (x0, y0, x1, y1) has inclusive corners; its outline is the one-pixel border of the
box, clipped to the frame (cv2.rectangle with thickness 1); x0 > x1 or y0 > y1 draws nothing.
The settings are taken at a frame's first pixel and hold for the frame. Timing: one output
register, LATENCY 1.

Settings: ``enable`` (9 bits) and the six rectangles, docking areas 0..2 then windows 0..2.
Their defaults are the register map's (models/regmap.py: ``ov_enable``, ``dock<k>_p0/p1``);
the windows come from the tracker (default: none, :data:`NO_RECT`). With ``regs=True`` the
enables and docking areas are driven by rtl/regmap.v (no HDL parameter; :meth:`configure`
reads them from a frame's register image) and only the windows are bench parameters.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from models import regmap
from models.pipeline import Stage, as_frames, fields

COLOUR_W = 12
FULL = (1 << COLOUR_W) - 1
LATENCY = 1
N_RECTS = 6                        # docking areas 0..2, windows 0..2
NO_RECT = (1, 1, 0, 0)             # x0 > x1: nothing drawn
WHITE, YELLOW, BLUE, GREEN = (FULL, FULL, FULL), (FULL, FULL, 0), (0, 0, FULL), (0, FULL, 0)
EN_GREEN, EN_BLUE, EN_MOTION, EN_DOCK0, EN_WIN0 = 1, 2, 4, 8, 64

DEFAULT_ENABLE = regmap.defaults()["ov_enable"]
DEFAULT_DOCKS = regmap.docks(regmap.defaults())
DEFAULT_WINDOWS = (NO_RECT,) * 3


def _rects(v, n: int, what: str) -> tuple[tuple[int, int, int, int], ...]:
    t = tuple(tuple(int(c) for c in r) for r in v)
    if len(t) != n or any(len(r) != 4 or not all(0 <= c <= 0xFFFF for c in r) for r in t):
        raise ValueError(f"{what}: {n} rectangles (x0, y0, x1, y1) of 16-bit values, got {v!r}")
    return t


def rect_literal(rects) -> str:
    """Rectangles -> the packed port value as a sized Verilog literal: rectangle k at
    [64k +: 64] = {y1, x1, y0, x0}."""
    v = 0
    for k, (x0, y0, x1, y1) in enumerate(rects):
        v |= ((y1 << 48) | (x1 << 32) | (y0 << 16) | x0) << (64 * k)
    n = 64 * len(rects)
    return f"{n}'h{v:0{n // 4}X}"


def pack_input(rgb: np.ndarray, motion=0, green=0, blue=0) -> np.ndarray:
    """(..., 3) 12-bit RGB and (...) marks -> (...) 39-bit input words {R, G, B, m, g, b}."""
    c = np.asarray(rgb).astype(np.int64)
    if c.shape[-1] != 3 or c.min(initial=0) < 0 or c.max(initial=0) > FULL:
        raise ValueError("rgb must be (..., 3) 12-bit values")
    m = [np.broadcast_to(np.asarray(a, np.int64), c.shape[:-1]) & 1 for a in (motion, green, blue)]
    return (((c[..., 0] << 24) | (c[..., 1] << 12) | c[..., 2]) << 3) | (m[0] << 2) | \
        (m[1] << 1) | m[2]


def outline_mask(h: int, w: int, rect) -> np.ndarray:
    """(h, w) bool: the one-pixel outline of rect (x0, y0, x1, y1), clipped to the frame."""
    x0, y0, x1, y1 = (int(c) for c in rect)
    m = np.zeros((h, w), bool)
    if x0 > x1 or y0 > y1:
        return m
    ys, xs = np.arange(h)[:, None], np.arange(w)[None, :]
    box = (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
    edge = (xs == x0) | (xs == x1) | (ys == y0) | (ys == y1)
    return box & edge


def overlay(words: np.ndarray, enable: int = DEFAULT_ENABLE, docks=DEFAULT_DOCKS,
            windows=DEFAULT_WINDOWS) -> np.ndarray:
    """(F, H, W) 39-bit input words -> (F, H, W, 3) painted R, G, B."""
    x = as_frames(words).astype(np.int64)
    h, w = x.shape[-2:]
    out = np.stack([(x >> 27) & FULL, (x >> 15) & FULL, (x >> 3) & FULL], axis=-1)
    motion, green, blue = (x >> 2) & 1, (x >> 1) & 1, x & 1
    win = np.zeros((h, w), bool)
    dock = np.zeros((h, w), bool)
    for k in range(3):
        if enable >> (6 + k) & 1:
            win |= outline_mask(h, w, windows[k])
        if enable >> (3 + k) & 1:
            dock |= outline_mask(h, w, docks[k])
    # painted lowest priority first, so later layers win
    layers = [(green.astype(bool) & bool(enable & EN_GREEN), GREEN),
              (blue.astype(bool) & bool(enable & EN_BLUE), BLUE),
              (motion.astype(bool) & bool(enable & EN_MOTION), WHITE),
              (np.broadcast_to(dock, x.shape), YELLOW), (np.broadcast_to(win, x.shape), WHITE)]
    for m, colour in layers:
        out[m] = colour
    return out


class Overlay(Stage):
    """The overlay as a pipeline stage: 39-bit {R, G, B, motion, green, blue} in, R, G, B out."""

    name = "overlay"
    in_bits = 3 * COLOUR_W + 3
    out_fields = fields(("r", COLOUR_W), ("g", COLOUR_W), ("b", COLOUR_W))

    def __init__(self, enable: int = DEFAULT_ENABLE, docks=DEFAULT_DOCKS,
                 windows=DEFAULT_WINDOWS, regs: bool = False, name: str = "overlay"):
        if not 0 <= int(enable) < 512:
            raise ValueError(f"overlay enable is 9 bits, got {enable!r}")
        self.enable = int(enable)
        self.docks = _rects(docks, 3, "docks")
        self.windows = _rects(windows, 3, "windows")
        self.regs = bool(regs)
        self.name = name

    def args(self) -> dict:
        return {"enable": self.enable, "docks": [list(r) for r in self.docks],
                "windows": [list(r) for r in self.windows], "regs": self.regs,
                "name": self.name}

    def configure(self, image: dict) -> "Overlay":
        if not self.regs:
            return self
        return Overlay(image["ov_enable"], regmap.docks(image), self.windows, True, self.name)

    def hdl_params(self) -> dict:
        if self.regs:
            return {**regmap.hdl_params(), "OV_WINS": rect_literal(self.windows), "OV_REGS": 1}
        return {"OV_EN": self.enable, "OV_RECTS": rect_literal(self.docks + self.windows)}

    def values(self, frames):
        return overlay(frames, self.enable, self.docks, self.windows)

    def clocks(self, in_clocks):
        return np.asarray(in_clocks, np.int64) + LATENCY


class MarkTee(Stage):
    """colour_disc with the demosaicked colour carried beside its marks: what a bench top
    gives the overlay when it delays {R, G, B} by colour_disc's one clock (tb/monitor). 36-bit
    {R, G, B} in, 39-bit {R, G, B, motion = 0, green, blue} out; the settings and register
    behaviour are models.colour_disc.ColourDisc's (the stage's name is colour_disc: its tap)."""

    in_bits = 3 * COLOUR_W
    out_fields = fields(("r", COLOUR_W), ("g", COLOUR_W), ("b", COLOUR_W), ("motion", 1),
                        ("green", 1), ("blue", 1))

    def __init__(self, regs: bool = True, name: str = "colour_disc", **settings):
        from models.colour_disc import ColourDisc
        self.disc = ColourDisc(**settings, name=name, regs=regs)
        self.name = name

    def args(self) -> dict:
        a = self.disc.args()
        return a

    def configure(self, image: dict) -> "MarkTee":
        d = self.disc.configure(image)
        a = d.args()
        return MarkTee(**a)

    def hdl_params(self) -> dict:
        return self.disc.hdl_params()

    def values(self, frames):
        from models.colour_disc import split_rgb
        x = as_frames(frames)
        marks = self.disc.values(x)
        r, g, b = split_rgb(x)
        return np.stack([r, g, b, np.zeros_like(r), marks[..., 0], marks[..., 1]], axis=-1)

    def clocks(self, in_clocks):
        return self.disc.clocks(in_clocks)


def to_8bit(rgb12: np.ndarray) -> np.ndarray:
    """(H, W, 3) 12-bit RGB -> 8-bit (the top 8 bits)."""
    return (np.asarray(rgb12, np.int64) >> (COLOUR_W - 8)).astype(np.uint8)


def write_png(rgb12: np.ndarray, path) -> Path:
    """Write one (H, W, 3) 12-bit RGB frame (e.g. the captured overlay stream, the fields
    r, g, b of the last stage) as an 8-bit RGB PNG; returns the path."""
    import cv2
    a = np.asarray(rgb12)
    if a.ndim != 3 or a.shape[-1] != 3:
        raise ValueError(f"expected an (H, W, 3) frame, got shape {a.shape}")
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(p), cv2.cvtColor(to_8bit(a), cv2.COLOR_RGB2BGR)):
        raise OSError(f"could not write {p}")
    return p


__all__ = ["COLOUR_W", "LATENCY", "NO_RECT", "DEFAULT_ENABLE", "DEFAULT_DOCKS",
           "DEFAULT_WINDOWS", "rect_literal", "pack_input", "outline_mask", "overlay", "Overlay",
           "MarkTee", "to_8bit", "write_png"]
