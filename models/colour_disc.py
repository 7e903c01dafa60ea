"""Golden model of rtl/colour_disc.v: green and blue marks by Yu's adaptive multi-threshold.

docs/algorithms.md §3 (Yu 2011 section 4.3, eqs. 4.2-4.4) has our reading, with its [choice]
marks. For the tested colour X (G for green, B for blue), the other two colours R and O (O = B
for green, G for blue) and a running boundary t per line:

    n    = X >> (COLOUR_W - 2)                 band: the two MSBs of X           [choice]
    C    = max(R, O), or R with the O check disabled (GREEN_SKIP_B / BLUE_SKIP_G)
    L    = C + g[n]                            the limit X must clear
    t_in = 0 at column 0 of every line, and always in the single-threshold mode (MODE 0)
    strong  X >= L          -> mark 1, t = t*[n]                    (boundary re-armed)
    weak    X + t_in > L    -> mark 1, t = t_in - (L - X)           (consumed by the deficit)
    else                    -> mark 0, t = 0                        (region dropped)

Integer arithmetic, no saturation needed: L and X + t_in are COLOUR_W + 1 bits, and a weak
pixel leaves 0 < t < t_in, so t stays within 0..max(t*). Timing: the mark is registered,
taken by the next core one clock after the pixel (LATENCY 1); no window, no blanking needed.

The settings' defaults are :data:`DEFAULTS`, read from the register map's table
(models/regmap.py). The RTL takes the settings as ports: bench tops either tie them to their
parameters (:meth:`ColourDisc.hdl_params`) or drive them from rtl/regmap.v
(``regs=True``: no HDL parameters; :meth:`ColourDisc.configure` gives the stage of a frame
from that frame's register image).
"""
from __future__ import annotations

import numpy as np

from models import regmap
from models.pipeline import Stage, as_frames, fields

COLOUR_W = 12              # bits per colour of the demosaicker's {R, G, B}
BANDS = 4                  # bands n = the two MSBs of the tested colour
MODES = ("single", "adaptive")   # MODE 0: t always 0 (the baseline); MODE 1: Yu's boundary
LATENCY = 1                # pixel taken on clock c -> its mark taken by the next core on c + 1
COLOURS = ("green", "blue")      # m_data bit 1, bit 0

# The settings' defaults live in the runtime register map (models/regmap.py TABLE, the one
# place of every runtime default; docs/registers.md lists them).
DEFAULTS: dict = regmap.colour_disc_settings(regmap.defaults())


def mode_index(mode: str | int) -> int:
    if isinstance(mode, (int, np.integer)) and not isinstance(mode, bool):
        if 0 <= int(mode) < len(MODES):
            return int(mode)
    elif mode in MODES:
        return MODES.index(mode)
    raise ValueError(f"colour_disc mode must be one of {MODES} (or 0..{len(MODES) - 1}), "
                     f"got {mode!r}")


def _bands(v, what: str) -> tuple[int, ...]:
    t = tuple(int(x) for x in v)
    if len(t) != BANDS or not all(0 <= x < (1 << COLOUR_W) for x in t):
        raise ValueError(f"{what} needs {BANDS} values in 0..{(1 << COLOUR_W) - 1}, got {v!r}")
    return t


def pack_bands(v) -> int:
    """Band values -> the RTL's packed parameter (band n at bits [n*COLOUR_W +: COLOUR_W])."""
    return sum(int(x) << (n * COLOUR_W) for n, x in enumerate(_bands(v, "a band vector")))


def band_literal(v) -> str:
    """Band values -> the packed parameter as a sized Verilog literal, e.g. (160, 384, 512,
    640) -> "48'h2802001800A0" (band 3 first, three hex digits a band). Sized, because
    Verilator's -G truncates a plain decimal to 32 bits (Icarus takes either)."""
    return f"{BANDS * COLOUR_W}'h{pack_bands(v):0{BANDS * COLOUR_W // 4}X}"


def split_rgb(words: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Packed {R, G, B} samples (36 bits) -> R, G, B (int64)."""
    w = np.asarray(words, np.int64)
    m = (1 << COLOUR_W) - 1
    return (w >> 2 * COLOUR_W) & m, (w >> COLOUR_W) & m, w & m


def discriminate(x: np.ndarray, r: np.ndarray, o: np.ndarray, tol, tstar,
                 mode: str | int = "adaptive", skip_other: bool = False) -> np.ndarray:
    """Marks (..., H, W) of the tested colour x against r and the other colour o, one line
    at a time along the last axis (t restarts at 0 at column 0 of every line)."""
    x, r, o = (np.asarray(a, np.int64) for a in (x, r, o))
    tol = np.array(_bands(tol, "tolerance"), np.int64)
    tstar = np.array(_bands(tstar, "boundary reset value"), np.int64)
    adaptive = mode_index(mode) == 1
    band = x >> (COLOUR_W - 2)
    comp = r if skip_other else np.maximum(r, o)
    lim = comp + tol[band]
    arm = tstar[band]
    mark = np.zeros(x.shape, np.int64)
    t = np.zeros(x.shape[:-1], np.int64)          # 0 at the start of every line
    for c in range(x.shape[-1]):
        xc, lc = x[..., c], lim[..., c]
        strong = xc >= lc
        weak = ~strong & (xc + t > lc)
        mark[..., c] = strong | weak
        if adaptive:
            t = np.where(strong, arm[..., c], np.where(weak, t - (lc - xc), 0))
    return mark


def colour_disc(rgb_words: np.ndarray, settings: dict | None = None) -> np.ndarray:
    """(..., H, W) packed {R, G, B} -> (..., H, W, 2) marks {green, blue}."""
    s = {**DEFAULTS, **(settings or {})}
    r, g, b = split_rgb(rgb_words)
    green = discriminate(g, r, b, s["green_tol"], s["green_tstar"], s["mode"],
                         s["green_skip_b"])
    blue = discriminate(b, r, g, s["blue_tol"], s["blue_tstar"], s["mode"], s["blue_skip_g"])
    return np.stack([green, blue], axis=-1)


class ColourDisc(Stage):
    """The colour discriminator as a pipeline stage: 36-bit {R, G, B} in, marks {green, blue}
    out (green in bit 1, blue in bit 0 of m_data, as NoiseFilter(("green", "blue")) takes)."""

    name = "colour_disc"
    in_bits = 3 * COLOUR_W
    out_fields = fields(("green", 1), ("blue", 1))

    def __init__(self, mode: str | int = DEFAULTS["mode"],
                 green_tol=DEFAULTS["green_tol"], green_tstar=DEFAULTS["green_tstar"],
                 green_skip_b: bool = DEFAULTS["green_skip_b"],
                 blue_tol=DEFAULTS["blue_tol"], blue_tstar=DEFAULTS["blue_tstar"],
                 blue_skip_g: bool = DEFAULTS["blue_skip_g"], name: str = "colour_disc",
                 regs: bool = False):
        self.name = name
        self.regs = bool(regs)
        self.mode = MODES[mode_index(mode)]
        self.green_tol = _bands(green_tol, "green_tol")
        self.green_tstar = _bands(green_tstar, "green_tstar")
        self.blue_tol = _bands(blue_tol, "blue_tol")
        self.blue_tstar = _bands(blue_tstar, "blue_tstar")
        self.green_skip_b = bool(green_skip_b)
        self.blue_skip_g = bool(blue_skip_g)

    def settings(self) -> dict:
        return {"mode": self.mode, "green_tol": self.green_tol, "green_tstar": self.green_tstar,
                "green_skip_b": self.green_skip_b, "blue_tol": self.blue_tol,
                "blue_tstar": self.blue_tstar, "blue_skip_g": self.blue_skip_g}

    def args(self) -> dict:
        a = {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.settings().items()}
        return {**a, "name": self.name, "regs": self.regs}

    def configure(self, image: dict) -> "ColourDisc":
        """The stage for a frame whose register image is ``image`` (models/regmap.py names);
        only a register-driven stage (``regs=True``) follows it."""
        if not self.regs:
            return self
        return ColourDisc(**regmap.colour_disc_settings(image), name=self.name, regs=True)

    def hdl_params(self) -> dict:
        if self.regs:
            return regmap.hdl_params()
        return {"MODE": mode_index(self.mode),
                "GREEN_TOL": band_literal(self.green_tol),
                "GREEN_TSTAR": band_literal(self.green_tstar),
                "GREEN_SKIP_B": int(self.green_skip_b),
                "BLUE_TOL": band_literal(self.blue_tol),
                "BLUE_TSTAR": band_literal(self.blue_tstar),
                "BLUE_SKIP_G": int(self.blue_skip_g)}

    def values(self, frames):
        return colour_disc(as_frames(frames), self.settings())

    def clocks(self, in_clocks):
        return np.asarray(in_clocks, np.int64) + LATENCY


__all__ = ["COLOUR_W", "BANDS", "MODES", "LATENCY", "COLOURS", "DEFAULTS", "mode_index",
           "pack_bands", "band_literal", "split_rgb", "discriminate", "colour_disc", "ColourDisc"]
