"""The one list of the project's cores: ``make lint``, ``make synth``, the CLI and the README
status table read it instead of special-casing file names.

Adding a core is adding one :class:`Core` entry to :data:`CORES` (below); nothing else in
this module, in tb/lint.py, tb/synth.py or README.md needs editing for lint, synthesis or the
status table (run ``python -m tb.cores --write-readme`` to re-render the table).

* :func:`core` -- one entry by name (a clear error listing the names).
* :func:`commands` -- the ``(core, cli)`` pairs of the ``ubibot`` subcommands.
* :func:`rtl_paths` -- the ``rtl/*.v`` files of a core, top first.
* :func:`status_table` -- the README status table (markdown), from ``status`` and ``PLANNED``.

    python -m tb.cores                  print the registry (one line per core)
    python -m tb.cores --check-readme   exit 1 when README.md's table differs from the registry
    python -m tb.cores --write-readme   rewrite the table between the README markers

This module imports nothing heavy (no cocotb, no numpy): tests, lint and the CLI import it.
"""
from __future__ import annotations

import argparse
import difflib
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RTL = ROOT / "rtl"
README = ROOT / "README.md"
README_BEGIN = "<!-- cores:begin -->"
README_END = "<!-- cores:end -->"
CHIP_BEGIN = "<!-- chip:begin -->"
CHIP_END = "<!-- chip:end -->"

KINDS = ("video", "record", "submodule", "kit", "chain")   # chain: a top wiring cores in series


@dataclass(frozen=True)
class SynthConfig:
    """One synthesis run of a core (``make synth``): parameter overrides (the RTL defaults
    otherwise), the row label of docs/synth.md, and the clock the core runs at in the thesis
    design (the place-and-route constraint of tb/pnr.py: Y's 77 MHz pixel clock, or the
    38.5 MHz half clock Y used for SBALA)."""
    params: dict
    label: str
    clock_mhz: float = 77.0


@dataclass(frozen=True)
class Core:
    name: str                        # "demosaic": the registry key (and --core name of synth)
    title: str                       # README status table, first cell after the name
    top: str                         # top module for lint/synth: "demosaic"
    rtl: tuple[str, ...]             # rtl/<name>.v files it needs, top first: ("demosaic",)
    model: str | None                # golden model module: "models.demosaic"
    bench: str | None                # bench runner module: "tb.demosaic.bench"
    lint_params: tuple[dict, ...]    # parameter sets to lint (verilator -Wall, iverilog -g2005)
    synth: tuple[SynthConfig, ...]   # the thesis configuration(s): params + table label
    cli: str | None                  # `ubibot` subcommand, or None
    status: str                      # README status table: what is verified (one cell)
    kind: str                        # "video" | "record" | "submodule" | "kit"
    parent: str | None = None        # for a submodule: the core that instantiates it
    stages: tuple[str, ...] = ()     # for a chain: its cores in stream order

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"core {self.name!r}: kind {self.kind!r} is not one of {KINDS}")
        if not self.rtl or self.rtl[0] != self.top:
            raise ValueError(f"core {self.name!r}: rtl must list the top module "
                             f"{self.top!r} first, got {self.rtl}")
        if not self.lint_params:
            raise ValueError(f"core {self.name!r}: lint_params needs at least one set "
                             "({} = the RTL defaults)")


# ---------------------------------------------------------------------------- parameter sets
# Parameter names follow docs/naming.md.

CAM_RX_SYNTH = {"WIDTH": 1280, "HEIGHT": 1024, "DATA_W": 12}

DEMOSAIC_ALGOS = ("nearest", "linear", "bilinear", "malvar")     # ALGO 0..3
# rtl/demosaic.v at every ALGO x PATTERN 0 and 3, at 1280x1024 and at 32x24 (the generate
# branches and the line-buffer / counter widths differ).
DEMOSAIC_LINT = tuple({"ALGO": a, "PATTERN": p, "WIDTH": w, "HEIGHT": h}
                      for w, h in ((1280, 1024), (32, 24)) for a in range(4) for p in (0, 3))
DEMOSAIC_SYNTH = tuple(
    SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "PATTERN": 1, "ALGO": a, "DATA_W": 12},
                f"demosaic ALGO {a} ({n}), 1280x1024 GRBG")
    for a, n in enumerate(DEMOSAIC_ALGOS))

# stream_window: (ROWS, COLS, BORDER) at the full size and at small sizes (odd, and frames
# smaller than the window for the constant / replicate borders)
WINDOW_LINT = tuple({"ROWS": r, "COLS": c, "BORDER": b, "WIDTH": w, "HEIGHT": h}
                    for w, h in ((1280, 1024), (8, 6), (7, 5))
                    for r, c, b in ((3, 3, 0), (5, 5, 0), (3, 1, 1), (1, 3, 2), (1, 1, 0),
                                    (5, 5, 2), (3, 3, 1))) + \
    tuple({"ROWS": r, "COLS": c, "BORDER": b, "WIDTH": w, "HEIGHT": h}
          for w, h, r, c, b in ((1, 1, 3, 3, 1), (2, 2, 5, 5, 2), (1, 4, 3, 1, 2)))
NOISE_LINT = tuple({"WIDTH": w, "HEIGHT": h, "DATA_W": d}
                   for w, h in ((1280, 1024), (7, 5)) for d in (1, 2))
NOISE_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "DATA_W": 2},
                          "noise_filter 1280x1024, green + blue")

# opc: the thesis size, the test size, odd slot widths (K and the bands are runtime inputs)
OPC_LINT = tuple({"WIDTH": w, "HEIGHT": h, "SLOT_W": sw}
                 for w, h, sw in ((1280, 1024, 32), (64, 8, 32), (8, 4, 1), (12, 5, 3),
                                  (128, 4, 64)))
OPC_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "SLOT_W": 32},
                        "opc 1280x1024, 32-pixel slots (page 40,960 x 15 bits)")
# the circle Hough of the localization pipeline (docs/algorithms.md section 13.6)
HOUGH_LINT = tuple({"WIDTH": w, "HEIGHT": h, "RADIUS": r, "VOTE_W": v, "NMS_R": q, "VMIN": m}
                   for w, h, r, v, q, m in ((640, 480, 8, 6, 2, 22), (16, 8, 3, 5, 1, 8),
                                            (4, 2, 1, 3, 3, 1), (640, 480, 20, 7, 4, 60)))
HOUGH_SYNTH = SynthConfig({"WIDTH": 640, "HEIGHT": 480, "RADIUS": 8, "VOTE_W": 6, "NMS_R": 2,
                           "VMIN": 22}, "hough_circle 640x480, radius 8, 5x5 suppression")
HOUGH_ACC_LINT = tuple({k: v for k, v in p.items() if k not in ("NMS_R", "VMIN")}
                       for p in HOUGH_LINT)
HOUGH_PEAK_LINT = tuple({k: v for k, v in p.items() if k != "RADIUS"} for p in HOUGH_LINT)
# the localization pipeline (Ghorbel 2012, 2013; docs/algorithms.md section 13), 640x480
GRAY_LINT = tuple({"GREY_W": g} for g in (8, 12, 1))
GRAY_SYNTH = SynthConfig({"IN_W": 12, "GREY_W": 8, "X_W": 10, "Y_W": 9},
                         "grayscale 12-bit RGB to 8-bit grey")
SOBEL_LINT = tuple({"MODE": m, "GREY_W": g, "WIDTH": w, "HEIGHT": h}
                   for w, h in ((640, 480), (7, 5)) for m in range(3) for g in (8, 12)) + \
    ({"MODE": 2, "GREY_W": 2, "WIDTH": 2, "HEIGHT": 2},)
SOBEL_SYNTH = tuple(SynthConfig({"WIDTH": 640, "HEIGHT": 480, "GREY_W": 8, "MODE": m},
                                f"sobel 640x480, 8-bit grey, MODE {m} ({n})")
                    for m, n in enumerate(("exact root", "L1, abs Gx + abs Gy", "shift-add root")))
ISQRT_LINT = tuple({"IN_W": n, "TAG_W": t} for n, t in ((21, 1), (29, 40), (3, 1)))
THRESH_LINT = tuple({"VALUE_W": v, "THRESH": t} for v, t in ((11, 128), (11, 0), (1, 1),
                                                               (15, 32767)))
THRESH_SYNTH = SynthConfig({"VALUE_W": 11, "THRESH": 128, "X_W": 10, "Y_W": 9},
                           "threshold 11-bit value")
EROSION_LINT = tuple({"WIDTH": w, "HEIGHT": h} for w, h in ((640, 480), (7, 5), (3, 2)))
EROSION_SYNTH = SynthConfig({"WIDTH": 640, "HEIGHT": 480}, "erosion 640x480, 5x5 diamond")
# rtl/colour_disc.v: at the full size and a small one (the settings are ports, driven by
# rtl/regmap.v; their defaults are models/regmap.py's)
COLOUR_DISC_LINT = ({},) + tuple({"WIDTH": w, "HEIGHT": h} for w, h in ((1280, 1024), (7, 5)))
# the thesis size; the settings are ports (runtime, from rtl/regmap.v), so this is the
# runtime-settable design, not one folded for fixed settings
COLOUR_DISC_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "COLOUR_W": 12},
                                "colour_disc 1280x1024, green + blue, settings as ports")

# the chains the benches build, as synthesizable tops (rtl/detect.v, rtl/loc_front.v,
# rtl/nf_chain.v), at the thesis configurations
DETECT_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "PATTERN": 1, "ALGO": 1},
                           "detect chain 1280x1024: cam_rx -> demosaic linear -> colour_disc "
                           "adaptive -> noise_filter")
DETECT_LINT = ({}, {"WIDTH": 32, "HEIGHT": 24, "ALGO": 3})
LOC_FRONT_SYNTH = SynthConfig({"WIDTH": 640, "HEIGHT": 480, "GREY_W": 8, "MODE": 0,
                               "THRESH": 128},
                              "loc_front chain 640x480: grayscale -> sobel exact -> threshold "
                              "-> erosion")
LOC_FRONT_LINT = ({}, {"WIDTH": 7, "HEIGHT": 5, "MODE": 2, "GREY_W": 12},
                  {"WIDTH": 16, "HEIGHT": 8, "ERODE": 0})
NF_CHAIN_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "DATA_W": 2},
                             "nf_chain 1280x1024: noise_filter -> noise_filter")
NF_CHAIN_LINT = ({}, {"WIDTH": 7, "HEIGHT": 5, "DATA_W": 1})

# rtl/chip_top.v (cam_rx -> rtl/chip.v), the chip top, at the thesis configuration (1280x1024, three robots, the RC-5
# timing at Y's 77 MHz pixel clock) with the project's register table (its write masks decide
# which register bits exist: with the RTL's placeholder zeros every setting would be a
# constant and synthesis would fold the cores it drives)
def _chip_params(security: int) -> dict:
    from models import regmap      # no heavy import: the table only
    return {"WIDTH": 1280, "HEIGHT": 1024, "PATTERN": 1, "ALGO": 1, "SECURITY": security,
            "REG_WORDS": regmap.N_WORDS, "REG_DEFAULTS": regmap.hdl_defaults(1280, 1024),
            "REG_MASKS": regmap.hdl_masks()}


CHIP_SYNTH = SynthConfig(_chip_params(0),
                         "chip 1280x1024 (chip_top): cam_rx -> demosaic linear -> colour_disc -> noise_filter -> "
                         "tracker -> 2 x PPIR -> formation -> 3 x rc5_tx, overlay branch, "
                         "regmap")
CHIP_SEC_SYNTH = SynthConfig(_chip_params(1), "chip 1280x1024 with OPC (SECURITY 1)")
CHIP_LINT = ({}, {"SECURITY": 1}, {"WIDTH": 64, "HEIGHT": 48, "SECURITY": 1,
                                   "CARRIER_CLKS": 4, "MARK_CLKS": 1, "HALF_BIT_CLKS": 16,
                                   "REPEAT_CLKS": 1000})

# rtl/overlay.v: full size and a small odd one
OVERLAY_LINT = ({}, {"WIDTH": 7, "HEIGHT": 5})
PPIR_MEAS_SYNTH = SynthConfig({}, "ppir_meas (X_W 11, Y_W 10, two followers)")
# rtl/regmap.v: the project's table (models/regmap.py: hdl_defaults, hdl_masks), one word
def _regmap_lint() -> tuple[dict, ...]:
    from models import regmap      # no heavy import: the table only
    return ({}, {"N_WORDS": regmap.N_WORDS, "DEFAULTS": regmap.hdl_defaults(),
                 "MASKS": regmap.hdl_masks()}, {"N_WORDS": 2, "ADDR_W": 1, "DATA_W": 8})


REGMAP_LINT = _regmap_lint()
OVERLAY_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024}, "overlay 1280x1024")
REGMAP_SYNTH = SynthConfig(REGMAP_LINT[1], "regmap, the project's register table "
                           "(models/regmap.py)")
# the chains built since the first chain tops: the security chain (tb/security) and the
# localization chain (tb/loc_hough), one netlist each
_REG = {"REG_WORDS": REGMAP_LINT[1]["N_WORDS"], "REG_DEFAULTS": REGMAP_LINT[1]["DEFAULTS"],
        "REG_MASKS": REGMAP_LINT[1]["MASKS"]}
SECURITY_LINT = (_REG, {**_REG, "WIDTH": 64, "HEIGHT": 8, "SLOT_W": 32, "ALGO": 3})
SECURITY_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "PATTERN": 1, "ALGO": 1,
                              "SLOT_W": 32, **_REG},
                             "security chain 1280x1024: cam_rx -> demosaic linear -> opc "
                             "(32-pixel slots), settings from regmap (the project's table)")
LOC_HOUGH_LINT = ({}, {"WIDTH": 64, "HEIGHT": 48, "RADIUS": 4, "VOTE_W": 5, "NMS_R": 2,
                       "VMIN": 10, "ERODE": 0}, {"WIDTH": 16, "HEIGHT": 8, "RADIUS": 3,
                                                 "VOTE_W": 5, "NMS_R": 1, "VMIN": 8,
                                                 "MODE": 2, "GREY_W": 12, "THRESH": 300})
LOC_HOUGH_SYNTH = SynthConfig({"WIDTH": 640, "HEIGHT": 480, "GREY_W": 8, "MODE": 0,
                               "THRESH": 128, "RADIUS": 8, "VOTE_W": 6, "NMS_R": 2,
                               "VMIN": 22, "ERODE": 1},
                              "loc_hough chain 640x480: grayscale -> sobel exact -> threshold "
                              "-> erosion -> hough_circle radius 8")

# rtl/track.v, the tracking chain of tb/track (settings as ports)
TRACK_LINT = ({}, {"WIDTH": 32, "HEIGHT": 12, "ALGO": 3})
TRACK_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024, "PATTERN": 1, "ALGO": 1},
                          "track chain 1280x1024: cam_rx -> demosaic linear -> colour_disc -> "
                          "noise_filter -> tracker -> ppir_meas -> 2 x ppir, settings as ports")
PPIR_SYNTH = SynthConfig({}, "ppir (MW 12, BW 8, RW 16, SCALE 100)")
# rtl/tracker.v: the thesis size, the chain's test sizes, the smallest (settings are ports)
TRACKER_LINT = tuple({"WIDTH": w, "HEIGHT": h} for w, h in ((1280, 1024), (128, 96), (32, 12),
                                                            (2, 2)))
TRACKER_SYNTH = SynthConfig({"WIDTH": 1280, "HEIGHT": 1024}, "tracker 1280x1024, three robots")
PPIR_MEAS_LINT = ({}, {"X_W": 5, "Y_W": 4})
SBALA_SYNTH = SynthConfig({}, "sbala (FDIV_BPC 5, one follower)", clock_mhz=38.5)

RC5_TX_SYNTH = SynthConfig({}, "rc5_tx (77 MHz: 36 kHz carrier, 889 us half bit, 113.8 ms repeat)")

FORMATION_SPEED_SYNTH = SynthConfig({}, "formation_speed (COORD_W 18, SLOPE_W 11, LEN_W 14)")

FORMATION_SYNTH = SynthConfig({}, "formation (3 robots, 2 SBALA, 1280x1024 record widths)")
FORMATION_LINT = ({}, {"X_W": 8, "Y_W": 7})

DEFAULTS = ({},)      # lint at the RTL defaults only


def _sub(name: str, parent: str, status: str, title: str,
         lint_params: tuple[dict, ...] = DEFAULTS) -> Core:
    """A submodule: linted as its own top (at its defaults unless told), synthesized inside
    its parent."""
    return Core(name=name, title=title, top=name, rtl=(name,), model=None, bench=None,
                lint_params=lint_params, synth=(), cli=None, status=status, kind="submodule",
                parent=parent)


# ---------------------------------------------------------------------------------- the list
CORES: tuple[Core, ...] = (
    Core(name="cam_rx", title="D5M capture ([algorithms §1](docs/algorithms.md#1-camera-stream-and-cam_rx))",
         top="cam_rx", rtl=("cam_rx",),
         model="models.stream", bench="tb.demosaic.bench", lint_params=DEFAULTS,
         synth=(SynthConfig(CAM_RX_SYNTH, "cam_rx 1280x1024, 12 bit"),), cli=None,
         status="output values, clocks, rows and columns scored in every video run; wrong line "
                "lengths (any width), frames a line short or long and lines without blanking "
                "flagged, the next frame exact",
         kind="video"),
    Core(name="stream_window", title="the kit's ROWS x COLS window: line RAM, fill and flush, "
         "reflect / constant / replicate borders", top="stream_window", rtl=("stream_window",),
         model="models.window", bench=None, lint_params=WINDOW_LINT, synth=(), cli=None,
         status="model against numpy pad; RTL against the model for 15 shapes x borders with "
                "idles; through demosaic and noise_filter", kind="kit"),
    Core(name="demosaic",
         title="([algorithms §2](docs/algorithms.md#2-demosaicking)) nearest, linear (Yu 2011 "
               "Table 4.1), bilinear, Malvar–He–Cutler",
         top="demosaic", rtl=("demosaic", "stream_window"), model="models.demosaic",
         bench="tb.demosaic.bench",
         lint_params=DEMOSAIC_LINT, synth=DEMOSAIC_SYNTH, cli="demosaic",
         status="bit-exact, clock-exact (see below)", kind="video"),
    Core(name="colour_disc",
         title="green and blue marks, adaptive multi-threshold (Yu 2011 4.3) or single "
               "threshold ([algorithms §3](docs/algorithms.md#3-colour-discrimination))",
         top="colour_disc", rtl=("colour_disc",), model="models.colour_disc",
         bench="tests.test_colour_disc", lint_params=COLOUR_DISC_LINT,
         synth=(COLOUR_DISC_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators (both modes, idles, glitch, other "
                "settings); model against the rule pixel by pixel and hand-worked rows; mark "
                "one clock after the pixel from the dump; in the detection chain "
                "(tests/test_detect.py)",
         kind="video"),
    Core(name="noise_filter",
         title="three-row vertical noise filter ([algorithms §4](docs/algorithms.md#4-noise-filter))",
         top="noise_filter", rtl=("noise_filter", "stream_window"),
         model="models.noise_filter", bench="tests.test_noise_filter", lint_params=NOISE_LINT,
         synth=(NOISE_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators (idles, glitch, 1 to 64 colours, "
                "a two-filter chain); model against the thesis formula and scipy erosion",
         kind="video"),
    Core(name="opc",
         title="one-page-comparison motion detection ([algorithms §7](docs/algorithms.md#7-one-page-comparison-opc-motion-detection))",
         top="opc", rtl=("opc", "noise_filter", "stream_window"), model="models.opc",
         bench="tests.test_opc", lint_params=OPC_LINT, synth=(OPC_SYNTH,), cli="motion",
         status="bit-exact, clock-exact marks and per-frame counts on both simulators (moving "
                "blocks, idles, first-frame rule, malformed frames, reset mid-frame, K and "
                "bands from the register map between frames and mid-frame, the five rendered "
                "sequences small, white marks on the RTL overlay; 1280x1024 on Verilator); model "
                "against numpy reshape sums and the comparison in plain Python; page 614,400 "
                "bits by synthesis (`docs/opc.md`)",
         kind="video"),
    Core(name="grayscale",
         title="RGB to grey, BT.601 weights in 1/256ths ([algorithms §13](docs/algorithms.md#13-absolute-localization))",
         top="grayscale", rtl=("grayscale",), model="models.grayscale",
         bench="tests.test_grayscale", lint_params=GRAY_LINT, synth=(GRAY_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators (8- and 12-bit grey, idles); model "
                "against the integer formula, hand-worked rounding cases and OpenCV cvtColor "
                "(8 LSB at 12 bits, 1 LSB at 8 bits)",
         kind="video"),
    Core(name="sobel",
         title="3x3 Sobel, exact / L1 / shift-add magnitude ([algorithms §13](docs/algorithms.md#13-absolute-localization))",
         top="sobel", rtl=("sobel", "stream_window", "isqrt"), model="models.sobel",
         bench="tests.test_sobel", lint_params=SOBEL_LINT, synth=SOBEL_SYNTH, cli=None,
         status="bit-exact, clock-exact on both simulators (three magnitudes, 8- and 12-bit "
                "grey, idles, glitch); Gx, Gy equal cv2.Sobel (REFLECT_101), exact magnitude "
                "equals math.isqrt",
         kind="video"),
    _sub("isqrt", "sobel", "through `sobel`; every radicand at 13 bits on its own bench "
         "(`tests/test_units.py`)", "pipelined integer square root, one bit per stage",
         ISQRT_LINT),
    Core(name="threshold",
         title="binary threshold f >= T ([algorithms §13](docs/algorithms.md#13-absolute-localization))",
         top="threshold", rtl=("threshold",), model="models.threshold",
         bench="tests.test_threshold", lint_params=THRESH_LINT, synth=(THRESH_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators; model against cv2.threshold; "
                "in the grayscale -> sobel -> threshold chain (`tests/test_loc_front.py`)",
         kind="video"),
    Core(name="erosion",
         title="binary erosion, 5x5 diamond ([algorithms §13](docs/algorithms.md#13-absolute-localization))",
         top="erosion", rtl=("erosion", "stream_window"), model="models.erosion",
         bench="tests.test_erosion", lint_params=EROSION_LINT, synth=(EROSION_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators (idles, glitch); model against "
                "cv2.erode (MORPH_DIAMOND) and skimage erosion (diamond(2)); last stage of the "
                "grayscale -> sobel -> threshold -> erosion chain, every tap scored",
         kind="video"),
    Core(name="hough_circle",
         title="fixed-radius circle Hough, ring accumulator, non-maximum suppression ([algorithms §13](docs/algorithms.md#13-absolute-localization))",
         top="hough_circle", rtl=("hough_circle", "hough_acc", "hough_peak", "stream_window"),
         model="models.hough_circle", bench="tb.hough_circle.bench", lint_params=HOUGH_LINT,
         synth=(HOUGH_SYNTH,), cli=None,
         status="bit-exact, clock-exact votes, peaks and peak records on both simulators "
                "(idles, mirrored frames); accumulator equal to skimage hough_circle with the "
                "same perimeter table, peaks against hough_circle_peaks and OpenCV HoughCircles; "
                "last stage of the localization chain (`tests/test_loc_hough.py`)",
         kind="video"),
    Core(name="hough_acc", title="ring accumulator of 2r+1 rows", top="hough_acc",
         rtl=("hough_acc", "stream_window"), model=None, bench=None,
         lint_params=HOUGH_ACC_LINT, synth=(), cli=None, status="through `hough_circle`",
         kind="submodule", parent="hough_circle"),
    Core(name="hough_peak", title="non-maximum suppression, ties kept", top="hough_peak",
         rtl=("hough_peak", "stream_window"), model=None, bench=None,
         lint_params=HOUGH_PEAK_LINT, synth=(), cli=None, status="through `hough_circle`",
         kind="submodule", parent="hough_circle"),
    Core(name="ppir", title="relative distance from label sizes ([algorithms §8](docs/algorithms.md#8-ppir-distance-from-label-sizes))",
         top="ppir", rtl=("ppir", "ppir_div"),
         model="models.ppir", bench="tb.ppir.test_ppir", lint_params=DEFAULTS,
         synth=(PPIR_SYNTH,), cli="ppir",
         status="bit-exact, 8 + 1 clock claim from the dump; Table 5.1 in `docs/ppir.md`",
         kind="record"),
    _sub("ppir_div", "ppir", "through `ppir`; every input at 8 / 4 bits, boundary classes at "
         "40 / 24 on its own bench (`tests/test_units.py`)", "pipelined restoring divider"),
    Core(name="tracker",
         title="docking, tracking windows and label boxes of three robots ([algorithms §5](docs/algorithms.md#5-label-tracker))",
         top="tracker", rtl=("tracker",), model="models.tracker", bench="tb.tracker.bench",
         lint_params=TRACKER_LINT, synth=(TRACKER_SYNTH,), cli=None,
         status="bit-exact, clock-exact per-frame records and pass-through marks on both "
                "simulators (blobs, idles, frames short / long / doubled, lval cut: malformed "
                "frames flagged ok = 0, state kept); in the camera -> ... -> tracker -> 2 x PPIR "
                "chain on rendered scenes (`tests/test_tracker.py`); model against "
                "cv2.connectedComponentsWithStats and the window rule",
         kind="video"),
    Core(name="ppir_meas",
         title="PPIR inputs x0' y0' x1' y1' d' s' of the two followers from the tracker's boxes ([algorithms §5](docs/algorithms.md#5-label-tracker))",
         top="ppir_meas", rtl=("ppir_meas",), model="models.tracker", bench="tb.tracker.bench",
         lint_params=PPIR_MEAS_LINT, synth=(PPIR_MEAS_SYNTH,), cli=None,
         status="bit-exact, clock-exact: both PPIR instances' ratio and distance records in "
                "the tracking chain on both simulators; every output after every sample over "
                "every gap case and lock state on its own bench (tests/test_ppir_meas.py)",
         kind="record"),
    Core(name="sbala", title="slope-based arc-line-arc steering ([algorithms §9](docs/algorithms.md#9-sbala-slope-based-arc-line-arc-steering))",
         top="sbala",
         rtl=("sbala", "sbala_div", "sbala_fsm", "sbala_hypot", "sbala_lut", "sbala_turn1",
              "sbala_turn2"),
         model="models.sbala", bench="tb.sbala.bench", lint_params=DEFAULTS,
         synth=(SBALA_SYNTH,), cli="sbala",
         status="bit-exact, 8- and 70-clock claims; pursuit study in `docs/sbala.md`",
         kind="record"),
    _sub("sbala_div", "sbala", "through `sbala`; every input at 8 / 4 bits, boundary classes "
         "at SBALA's widths (`tests/test_units.py`, slow)",
         "sequential divider, BPC quotient bits per clock"),
    _sub("sbala_hypot", "sbala", "through `sbala`; every input at 6 bits (`tests/test_units.py`)", "shift-add hypotenuse"),
    _sub("sbala_lut", "sbala", "through `sbala`; every input (`tests/test_units.py`)", "slope to direction, 5-degree steps"),
    _sub("sbala_turn1", "sbala", "through `sbala`; 16 flag combinations x a slope set and "
         "random inputs (`tests/test_units.py`)", "first-arc turning rules, Yu 2011 Table 6.2"),
    _sub("sbala_turn2", "sbala", "through `sbala`; 16 flag combinations x a slope set and "
         "random inputs (`tests/test_units.py`)", "second-arc turning rules, Yu 2011 Table 6.3"),
    _sub("sbala_fsm", "sbala", "through `sbala`", "manoeuvre state machine"),
    Core(name="rc5_tx", title="RC-5 infrared transmitter, SP-URC-81 command table "
         "([algorithms §11](docs/algorithms.md#11-infrared-link-to-the-robots))",
         top="rc5_tx", rtl=("rc5_tx",), model="models.rc5", bench="tb.rc5_tx.bench",
         lint_params=({}, {"CARRIER_CLKS": 8, "MARK_CLKS": 3, "HALF_BIT_CLKS": 256,
                           "REPEAT_CLKS": 15840},
                      {"CARRIER_CLKS": 8, "MARK_CLKS": 3, "HALF_BIT_CLKS": 263,
                       "REPEAT_CLKS": 16280},
                      {"CARRIER_CLKS": 4, "MARK_CLKS": 1, "HALF_BIT_CLKS": 4,
                       "REPEAT_CLKS": 150}),
         synth=(RC5_TX_SYNTH,), cli=None,
         status="every pin change and frame start clock-exact on both simulators (scaled "
                "clock: 8 clocks per carrier period, 36 and 37 kHz); decoded by the independent "
                "receiver `models/rc5_rx.py` (Linux ir-rc5-decoder margins), which rejects "
                "wrong length, bad Manchester pairs, wrong start bits, gaps, jitter beyond "
                "tolerance",
         kind="record"),
    Core(name="formation_speed", title="five-level follower speed controller, first piece of "
         "the formation controller ([algorithms §10](docs/algorithms.md#10-formation-control-to-come))",
         top="formation_speed", rtl=("formation_speed", "sbala_hypot"),
         model="models.formation_speed", bench="tb.formation_speed.bench", lint_params=DEFAULTS,
         synth=(FORMATION_SPEED_SYNTH,), cli=None,
         status="bit-exact, clock-exact levels on both simulators (random, extreme and "
                "threshold vectors, back to back); model against hand-worked thresholds and "
                "the float projection on the true heading (stated tolerance)",
         kind="record"),
    Core(name="formation", title="formation controller: initialization, maintenance, five "
         "shapes, speed, re-planning, IR command choice ([docs/formation.md](docs/formation.md))",
         top="formation",
         rtl=("formation", "formation_head", "formation_speed", "sbala", "sbala_div",
              "sbala_fsm", "sbala_hypot", "sbala_lut", "sbala_turn1", "sbala_turn2"),
         model="models.formation", bench="tb.formation.bench", lint_params=FORMATION_LINT,
         synth=(FORMATION_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators (a scripted room sequence: "
                "initialization, start order, maintenance, every shape, both re-planning "
                "triggers, lost robots, reset; random records and settings); the model "
                "steers the room's robots into a line (`scripts/formation_sim.py`)",
         kind="record"),
    Core(name="formation_head", title="a robot's heading from its label's displacement",
         top="formation_head", rtl=("formation_head", "sbala_div", "sbala_hypot"), model=None,
         bench=None, lint_params=FORMATION_LINT, synth=(), cli=None,
         status="through `formation`", kind="submodule", parent="formation"),
    Core(name="overlay",
         title="monitor picture: marks painted saturated, docking areas and windows outlined "
               "([algorithms §6](docs/algorithms.md#6-display-overlay))",
         top="overlay", rtl=("overlay",), model="models.overlay", bench="tests.test_overlay",
         lint_params=OVERLAY_LINT, synth=(OVERLAY_SYNTH,), cli=None,
         status="bit-exact, clock-exact on both simulators (random marks and rectangles, "
                "idles, glitch, full frame on Verilator); model against cv2.rectangle and "
                "numpy mask painting; behind colour_disc with settings from the register map "
                "(tests/test_monitor.py)",
         kind="video"),
    Core(name="regmap",
         title="runtime register map: write port, live and frame-synchronous active bank "
               "([docs/registers.md](docs/registers.md))",
         top="regmap", rtl=("regmap",), model="models.regmap", bench="tests.test_monitor",
         lint_params=REGMAP_LINT, synth=(REGMAP_SYNTH,), cli=None,
         status="writes between frames change the next frame exactly as the models say, a "
                "mid-frame write the frame after (colour_disc and overlay settings, both "
                "simulators); every word of both banks read back after every clock on its "
                "own bench (tests/test_regmap.py); table, docs and RTL reset image from one "
                "Python table",
         kind="kit"),
    Core(name="pixel_fifo",
         title="pixel FIFO with a registered read: the picture beside a core's late marks "
               "(the OPC -> overlay chain, [docs/opc.md](docs/opc.md))",
         top="pixel_fifo", rtl=("pixel_fifo",), model=None, bench="tests.test_pixel_fifo",
         lint_params=({}, {"DATA_W": 1, "DEPTH_W": 1}, {"DATA_W": 36, "DEPTH_W": 12}),
         synth=(), cli=None,
         status="its own bench on both simulators (tb/units/tb_pixel_fifo.v: rd_data_o and "
                "err_o after every request, through empty, full and refused requests, "
                "against a deque); through the OPC -> overlay chain (the RGB waits there "
                "for its motion mark; every pixel and clock of the overlay scored)",
         kind="kit"),
    # ------------------------------------------------------------------ chains (one netlist)
    Core(name="detect", title="detection chain: cam_rx -> demosaic -> colour_disc -> "
         "noise_filter", top="detect",
         rtl=("detect", "cam_rx", "demosaic", "colour_disc", "noise_filter", "stream_window"),
         model="models.pipeline", bench="tests.test_detect", lint_params=DETECT_LINT,
         synth=(DETECT_SYNTH,), cli=None,
         status="the cores bit-exact and clock-exact in the bench chain tb/detect "
                "(tests/test_detect.py, every tap scored); this top, the same wiring, is "
                "linted, synthesized and placed and routed", kind="chain",
         stages=("cam_rx", "demosaic", "colour_disc", "noise_filter")),
    Core(name="loc_front", title="localization front: grayscale -> sobel -> threshold -> "
         "erosion", top="loc_front",
         rtl=("loc_front", "grayscale", "sobel", "threshold", "erosion", "stream_window",
              "isqrt"),
         model="models.pipeline", bench="tests.test_loc_front", lint_params=LOC_FRONT_LINT,
         synth=(LOC_FRONT_SYNTH,), cli=None,
         status="simulated as itself: the bench top tb/loc_front instantiates this top "
                "(tests/test_loc_front.py, every stage tapped inside it, both simulators); "
                "linted, synthesized and placed and routed", kind="chain",
         stages=("grayscale", "sobel", "threshold", "erosion")),
    Core(name="nf_chain", title="two noise filters in series (the kit's chain test)",
         top="nf_chain", rtl=("nf_chain", "noise_filter", "stream_window"),
         model="models.pipeline", bench="tests.test_noise_filter", lint_params=NF_CHAIN_LINT,
         synth=(NF_CHAIN_SYNTH,), cli=None,
         status="bit-exact, clock-exact in the bench chain tb/nf_chain; this top, the same "
                "wiring, is linted, synthesized and placed and routed", kind="chain",
         stages=("noise_filter", "noise_filter")),
    Core(name="security", title="security chain: cam_rx -> demosaic -> regmap -> opc",
         top="security",
         rtl=("security", "cam_rx", "demosaic", "stream_window", "regmap", "opc",
              "noise_filter"),
         model="models.pipeline", bench="tests.test_opc", lint_params=SECURITY_LINT,
         synth=(SECURITY_SYNTH,), cli=None,
         status="simulated as itself: the bench top tb/security instantiates this top, "
                "its own cam_rx from the camera pins (tests/test_opc.py, the security chain "
                "tests, both simulators); linted, synthesized and placed and routed",
         kind="chain", stages=("cam_rx", "demosaic", "regmap", "opc")),
    Core(name="loc_hough", title="localization chain: grayscale -> sobel -> threshold -> "
         "[erosion] -> hough_circle", top="loc_hough",
         rtl=("loc_hough", "loc_front", "grayscale", "sobel", "threshold", "erosion",
              "stream_window", "isqrt", "hough_circle", "hough_acc", "hough_peak"),
         model="models.pipeline", bench="tests.test_loc_hough", lint_params=LOC_HOUGH_LINT,
         synth=(LOC_HOUGH_SYNTH,), cli=None,
         status="simulated as itself: the bench top tb/loc_hough instantiates this top "
                "(tests/test_loc_hough.py, every stage tapped inside it, both modes, both "
                "simulators); linted, synthesized and placed and routed", kind="chain",
         stages=("grayscale", "sobel", "threshold", "erosion", "hough_circle")),
    Core(name="track", title="tracking chain: cam_rx -> demosaic -> colour_disc -> "
         "noise_filter -> tracker -> ppir_meas -> 2 x ppir", top="track",
         rtl=("track", "detect", "cam_rx", "demosaic", "colour_disc", "noise_filter",
              "stream_window", "track_core", "tracker", "ppir_meas", "ppir", "ppir_div"),
         model="models.pipeline", bench="tests.test_tracker", lint_params=TRACK_LINT,
         synth=(TRACK_SYNTH,), cli=None,
         status="simulated as itself: the bench top tb/track instantiates this top, its own "
                "cam_rx from the camera pins (tests/test_tracker.py, tests/test_scenes.py: "
                "every tap, the tracker's and the PPIRs' records, both simulators); linted, "
                "synthesized and placed and routed", kind="chain",
         stages=("cam_rx", "demosaic", "colour_disc", "noise_filter", "tracker", "ppir_meas",
                 "2 x ppir")),
    Core(name="chip", title="the chip top (rtl/chip_top.v): cam_rx -> demosaic -> colour_disc -> noise_filter -> tracker "
         "-> 2 x PPIR -> formation -> 3 x rc5_tx, overlay branch, one register map",
         top="chip_top",
         rtl=("chip_top", "cam_rx", "chip", "regmap", "demosaic", "stream_window", "colour_disc", "noise_filter",
              "track_core", "tracker", "ppir_meas", "ppir", "ppir_div", "formation", "formation_head",
              "formation_speed", "sbala", "sbala_div", "sbala_hypot", "sbala_lut",
              "sbala_turn1", "sbala_turn2", "sbala_fsm", "rc5_tx", "pixel_fifo", "overlay",
              "opc"),
         model="models.chip", bench="tests.test_chip", lint_params=CHIP_LINT,
         synth=(CHIP_SYNTH, CHIP_SEC_SYNTH), cli=None,
         status="simulated as itself: tb/chip instantiates rtl/chip_top.v (its own cam_rx "
                "from the camera pins, then rtl/chip.v); every stage and record scored "
                "against models/chip.py over whole frames on both simulators "
                "(tests/test_chip.py), fed frame by frame in the closed loop; OPC security "
                "mode as a build option (SECURITY)", kind="chain",
         stages=("cam_rx", "demosaic", "colour_disc", "noise_filter", "tracker", "ppir_meas",
                 "2 x ppir", "formation", "3 x rc5_tx (overlay branch: pixel_fifo, overlay)")),
)

# Blocks of the thesis design not built yet (the status table's last row). A planned block
# drops out of that row by itself once CORES has an entry of that name ("noise filter" ==
# "noise_filter").
PLANNED = ("noise filter", "tracker", "OPC", "overlay",
           "localisation")


# The chip's streams (SPEC 0, docs/algorithms.md), for the README block diagram: each stage
# is (label, registry names that implement it); None = outside the chip. A stage shows as
# built when CORES has one of its names, so a core added later changes the diagram by itself
# (python -m tb.cores --write-readme); the names are those the cores' branches use.
CHIP_MAIN = (("D5M camera", None), ("cam_rx", ("cam_rx",)), ("demosaic", ("demosaic",)),
             ("colour_disc", ("colour_disc",)), ("noise_filter", ("noise_filter",)),
             ("tracker", ("tracker",)), ("ppir", ("ppir",)), ("sbala", ("sbala",)),
             ("formation", ("formation",)), ("rc5_tx", ("rc5_tx",)), ("IR to the robots", None))
# (the main-line stage it branches from, then the branch's stages)
CHIP_BRANCHES = (
    ("demosaic", (("opc", ("opc",)), ("motion marks (security mode)", None))),
    ("tracker", (("overlay", ("overlay",)), ("VGA monitor", None))),
)
CHIP_LOC = (("640x480 RGB frame", None), ("grayscale", ("grayscale",)), ("sobel", ("sobel",)),
            ("threshold", ("threshold",)), ("erosion", ("erosion",)),
            ("hough_circle", ("hough_circle", "hough")),
            ("pixel to cm", ("loc_coords", "localisation")))


def _stage(label: str, impl, have: set) -> str:
    if impl is None:
        return label
    return label if any(n in have for n in impl) else f"[{label}]"


def chip_diagram() -> str:
    """The README block diagram (a fenced text block, no trailing newline): the video stream
    from the camera through the cores to the IR link, its branches, and the localization
    pipeline; stages with no registry entry in brackets, the chains with an rtl/ top named."""
    have = {c.name for c in CORES}
    main = [_stage(l, i, have) for l, i in CHIP_MAIN]
    line = " -> ".join(main)
    cols, pos = {}, 0
    for (label, _), text in zip(CHIP_MAIN, main):
        cols[label] = pos + len(text) // 2
        pos += len(text) + 4
    out = [line]
    for src, stages in CHIP_BRANCHES:
        c = cols[src]
        out.append(" " * c + "|")
        out.append(" " * c + "\\-> " + " -> ".join(_stage(l, i, have) for l, i in stages))
    out.append("")
    out.append(" -> ".join(_stage(l, i, have) for l, i in CHIP_LOC))
    chains = [c for c in CORES if c.kind == "chain"]
    out.append("")
    out.append("[name] = not built yet (no entry in tb/cores.py); every other name is a core, "
               "rtl/<name>.v")
    for c in chains:
        out.append(f"chain top rtl/{c.top}.v (tb/cores.py {c.name!r}): "
                   f"{' -> '.join(c.stages or c.rtl[1:])}")
    return "```\n" + "\n".join(out) + "\n```"


# ------------------------------------------------------------------------------- look-ups
class UnknownCore(KeyError):
    """A name that no entry has; ``str()`` is the one-line message (not KeyError's repr)."""

    def __str__(self) -> str:
        return str(self.args[0])


def names(kind: str | None = None) -> tuple[str, ...]:
    return tuple(c.name for c in CORES if kind is None or c.kind == kind)


def core(name: str) -> Core:
    """The entry called ``name``; :class:`UnknownCore` (a ``KeyError``) naming every entry
    otherwise."""
    for c in CORES:
        if c.name == name:
            return c
    raise UnknownCore(f"unknown core {name!r}; the cores are: {', '.join(names())} "
                   "(tb/cores.py CORES)")


def commands() -> tuple[tuple[str, str], ...]:
    """``(core name, ubibot subcommand)`` for every core that has a CLI entry."""
    return tuple((c.name, c.cli) for c in CORES if c.cli)


def rtl_paths(c: Core | str, rtl_dir: Path = RTL) -> list[Path]:
    """The Verilog files of a core, top first (``rtl/<name>.v``)."""
    c = core(c) if isinstance(c, str) else c
    return [rtl_dir / f"{n}.v" for n in c.rtl]


def entry_for_file(path: Path) -> Core | None:
    """The entry whose top module lives in ``path`` (``rtl/<top>.v``), if any."""
    for c in CORES:
        if c.top == path.stem:
            return c
    return None


def named_files() -> set[str]:
    """File names (``x.v``) that some entry lists in its ``rtl``."""
    return {f"{n}.v" for c in CORES for n in c.rtl}


def validate() -> list[str]:
    """Problems with the registry itself (duplicate names, unknown parents, missing files)."""
    probs = []
    seen = set()
    for c in CORES:
        if c.name in seen:
            probs.append(f"duplicate core name {c.name!r}")
        seen.add(c.name)
    for c in CORES:
        if c.kind == "submodule" and c.parent not in seen:
            probs.append(f"submodule {c.name!r}: parent {c.parent!r} is not a core")
        for p in rtl_paths(c):
            if not p.is_file():
                probs.append(f"core {c.name!r} names {p.relative_to(ROOT)}, which does not exist")
    return probs


# ------------------------------------------------------------------------ the status table
def _module_path(mod: str | None) -> str:
    return f"`{mod.replace('.', '/')}.py`" if mod else ""


def _norm(s: str) -> str:
    return s.lower().replace("_", " ").strip()


def status_table() -> str:
    """The README status table (markdown, no trailing newline): one row per core that is not
    a submodule (its submodules named in the RTL cell), then the planned blocks."""
    rows = ["| core | RTL | model | what is verified |", "|---|---|---|---|"]
    for c in CORES:
        if c.kind == "submodule":
            continue
        first = f"`{c.name}`" + (f": {c.title}" if c.title else "")
        if c.kind == "kit":
            first += ", kit module"
        rtl = ", ".join(f"`{n}.v`" for n in c.rtl)
        rows.append(f"| {first} | {rtl} | {_module_path(c.model)} | {c.status} |")
    built = {_norm(c.name) for c in CORES}
    planned = [p for p in PLANNED if _norm(p) not in built]
    if planned:
        rows.append(f"| {', '.join(planned)} | not yet | | later issues |")
    return "\n".join(rows)


def readme_table(text: str) -> tuple[int, int]:
    """(start, end) offsets of the text between the README markers; ValueError if absent."""
    b, e = text.find(README_BEGIN), text.find(README_END)
    if b < 0 or e < 0 or e < b or text.count(README_BEGIN) != 1 or text.count(README_END) != 1:
        raise ValueError(f"README.md needs exactly one {README_BEGIN} ... {README_END} pair")
    return b + len(README_BEGIN), e


def render_readme(text: str) -> str:
    """README text with the table between the markers replaced by :func:`status_table`, and
    the block diagram between the chip markers (if the README has them) by
    :func:`chip_diagram`."""
    b, e = readme_table(text)
    text = text[:b] + "\n" + status_table() + "\n" + text[e:]
    b, e = text.find(CHIP_BEGIN), text.find(CHIP_END)
    if b >= 0 and e > b:
        b += len(CHIP_BEGIN)
        text = text[:b] + "\n" + chip_diagram() + "\n" + text[e:]
    return text


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tb.cores", description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--write-readme", action="store_true",
                   help="rewrite the status table between the README.md markers")
    g.add_argument("--check-readme", action="store_true",
                   help="exit 1 (printing the diff) when README.md's table is stale")
    args = ap.parse_args(argv)
    probs = validate()
    if probs:
        for p in probs:
            print(f"error: {p}", file=sys.stderr)
        return 2
    if not (args.write_readme or args.check_readme):
        for c in CORES:
            print(f"{c.name:12s} {c.kind:9s} top={c.top} rtl={','.join(c.rtl)} "
                  f"model={c.model} bench={c.bench} cli={c.cli} lint_sets={len(c.lint_params)} "
                  f"synth={len(c.synth)}")
        return 0
    try:
        old = README.read_text()
        new = render_readme(old)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    diff = list(difflib.unified_diff(old.splitlines(), new.splitlines(), "README.md (now)",
                                     "README.md (registry)", lineterm="", n=0))
    if not diff:
        print("README.md status table is up to date")
        return 0
    print("\n".join(diff))
    if args.check_readme:
        print("README.md status table is stale: python -m tb.cores --write-readme",
              file=sys.stderr)
        return 1
    tmp = README.with_suffix(".md.tmp")
    tmp.write_text(new)
    tmp.replace(README)
    print("rewrote the status table in README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
