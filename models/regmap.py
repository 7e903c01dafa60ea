"""The runtime register map: one table (:data:`TABLE`), the single place of every runtime
setting's default; docs/registers.md, rtl/regmap.v's reset values and the models' defaults are
all made from it.

Write protocol (rtl/regmap.v): a write port ``wr_we_i`` / ``wr_addr_i`` (ADDR_W = 8, word
addresses) / ``wr_data_i`` (DATA_W = 32). A write taken on clock c goes into the *live* bank;
the *active* bank, which drives the cores, copies the live bank on the clock the chain's first
pixel of a frame is taken (``frame_i``, the bench ties it to the stream entering the first core,
``s_valid & s_sof``). So a write applies from the first frame whose first pixel enters the
chain after the write: a write between frames applies to the next frame, a write in mid-frame
also to the next frame (never half a frame). Bits a register does not implement are dropped at
the write (its mask). Reset loads the defaults into both banks. There is no read port.

Every register below is one field in the low bits of its 32-bit word. Rectangles are two
words: ``{y0, x0}`` and ``{y1, x1}`` (x in bits 15:0, y in 31:16), inclusive corners.

    python -m models.regmap --write-docs     rewrite docs/registers.md from the table
    python -m models.regmap --check-docs     exit 1 when docs/registers.md differs
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

ADDR_W = 8                 # word addresses 0x00..0xFF
DATA_W = 32                # bits per register
DOCS = Path(__file__).resolve().parents[1] / "docs" / "registers.md"


@dataclass(frozen=True)
class Reg:
    addr: int
    name: str
    bits: int                 # implemented bits (the low ones)
    default: int
    block: str                # the core it drives
    wired: bool               # True: driven into RTL today; False: declared, to be wired
    doc: str


def _xy(x: int, y: int) -> int:
    return (y << 16) | x


def _bands(base: int, prefix: str, values, block: str, what: str) -> list[Reg]:
    return [Reg(base + n, f"{prefix}{n}", 12, v, block, True, f"{what}, band {n}")
            for n, v in enumerate(values)]


# Colour discrimination defaults (SPEC 3; chosen on the rendered default scene: bluish-green
# carpet G ~ B ~ 1100, label ring G ~ 1800, disc B ~ 2150 at 1280x1024; g in band 1 above the
# carpet's G - max(R, B) (99th percentile ~240), t* about half of g).
_TOL = (160, 384, 512, 640)
_TSTAR = (96, 192, 256, 320)

# The tracker's settings (SPEC 5; rtl/tracker.v, models/tracker.py reads them from here).
# Docking rectangles sized from the frame (default_docks); the table holds them at the
# thesis' 1280x1024 and defaults(width, height) at any other size.
THESIS_FRAME = (1280, 1024)
ROBOTS = 3
TRK_LOCK_MIN = 8           # lock when more blue marks than this in the docking rectangle
TRK_LOST_MIN = 4           # lost when fewer blue marks than this in the window
TRK_WIN_K = 16             # window half side, 1/16 label: models.tracker.win_k(8 label/s, 34 fps)
TRK_WIN_MIN = 4            # smallest window half side (pixels)


def default_docks(width: int, height: int) -> tuple[tuple[int, int, int, int], ...]:
    """Three docking rectangles (x0, y0, x1, y1), inclusive, side by side along the bottom
    quarter of the picture: robot r in the r-th third of the width."""
    y0 = height - max(1, height // 4)
    return tuple((r * width // 3, y0, (r + 1) * width // 3 - 1, height - 1)
                 for r in range(ROBOTS))


_DOCKS = default_docks(*THESIS_FRAME)

TABLE: tuple[Reg, ...] = tuple([
    Reg(0x00, "cd_mode", 1, 1, "colour_disc", True,
        "0 single threshold (t always 0), 1 adaptive boundary (Yu 2011 4.3)"),
    Reg(0x01, "cd_green_skip_b", 1, 0, "colour_disc", True,
        "1: the green test compares G with R only (blue known to be low)"),
    Reg(0x02, "cd_blue_skip_g", 1, 0, "colour_disc", True,
        "1: the blue test compares B with R only"),
    *_bands(0x04, "cd_green_tol", _TOL, "colour_disc", "green tolerance g[n]"),
    *_bands(0x08, "cd_green_tstar", _TSTAR, "colour_disc", "green boundary reset value t*[n]"),
    *_bands(0x0C, "cd_blue_tol", _TOL, "colour_disc", "blue tolerance g[n]"),
    *_bands(0x10, "cd_blue_tstar", _TSTAR, "colour_disc", "blue boundary reset value t*[n]"),
    # 0x14..0x17: the noise filter has no settings (reserved)
    Reg(0x18, "opc_k", 5, 4, "opc", True,
        "minimum low-bit change abs(new - old) of a slot value (SPEC 7)"),
    *[Reg(0x19 + 2 * i + j, f"opc_{lh}_{c}", 12, v, "opc", True,
          f"threshold band {'lower' if j == 0 else 'upper'} bound of {c.upper()}, inclusive")
      for i, c in enumerate("rgb") for j, (lh, v) in enumerate((("lo", 2048), ("hi", 4095)))],
    Reg(0x20, "ov_enable", 9, 0x1FF, "overlay", True,
        "overlay layers: bit 0 green marks, 1 blue marks, 2 motion marks, 3..5 docking "
        "areas 0..2, 6..8 windows 0..2 (the windows' rectangles come from the tracker)"),
    # -- the tracker and the PPIR behind it (0x30..0x3C; rtl/tracker.v samples its settings
    #    on the first pixel of its own frame, rtl/chip.v the PPIR's likewise)
    *[Reg(0x30 + 2 * k + j, f"dock{k}_{'p0' if j == 0 else 'p1'}", 32,
          _xy(*_DOCKS[k][2 * j:2 * j + 2]), "tracker+overlay", True,
          f"docking area {k}, corner {'{y0, x0}' if j == 0 else '{y1, x1}'}; the tracker "
          "takes the low X_W / Y_W bits. Default sized from the frame: the bottom quarter, "
          f"third {k} of the width (shown at 1280x1024)")
      for k in range(3) for j in range(2)],
    Reg(0x36, "trk_lock_min", 16, TRK_LOCK_MIN, "tracker", True,
        "blue marks inside a docking area in one frame above which its robot is locked "
        "(count > trk_lock_min)"),
    Reg(0x37, "trk_lost_min", 16, TRK_LOST_MIN, "tracker", True,
        "blue marks inside a window below which the label is lost (count < trk_lost_min)"),
    Reg(0x38, "trk_win_k", 8, TRK_WIN_K, "tracker", True,
        "window half side in 1/16 label: h = max(trk_win_min, ((w * trk_win_k) >> 4) + 1) "
        "(SPEC 5; models.tracker.win_k from label speed and frame rate)"),
    Reg(0x39, "trk_win_min", 8, TRK_WIN_MIN, "tracker", True,
        "smallest window half side, pixels"),
    Reg(0x3A, "ppir_n", 3, 3, "ppir", True, "PPIR series degree n (SPEC 8; Y: n = 3)"),
    Reg(0x3B, "ppir_tri", 2, 0, "ppir", True,
        "bit f-1: follower f in triangle (virtual width), else beside / in line"),
    Reg(0x3C, "ppir_beta", 8, 95, "ppir", True, "beta x 100 of the PPIR"),
    *[Reg(0x3D + r, f"ir_cmd{r}", 5, 0, "rc5_tx", True,
          f"host command to robot {r}: bits 3:0 the command (models/rc5.py table), bit 4 "
          "host: while set the robot's transmitter takes the command on the clock after "
          "each frame's first pixel and the formation controller's commands to it are dropped")
      for r in range(3)],
    Reg(0x40, "fc_formation", 3, 0, "formation", True,
        "0 line, 1 column, 2 wedge, 3 square, 4 diamond (SPEC 10)"),
    # -- the formation controller (rtl/formation.v ports, models/formation.py Settings, named
    #    there by models.formation.REGISTERS; docs/formation.md)
    Reg(0x41, "fc_spacing", 14, 400, "formation", True,
        "spacing S in label units x100 (4 labels = 24 cm = 400): lateral in the line"),
    Reg(0x42, "fc_t_reset", 10, 17, "formation", True,
        "SBALA re-planning period T_reset in frames (17: 0.5 s at 34 frames/s)"),
    Reg(0x43, "fc_start", 1, 0, "formation", True,
        "1: the formation runs (initialization, then maintenance); 0: every robot stops, "
        "phases back to docking"),
    Reg(0x44, "fc_ac", 14, 800, "formation", True,
        "look-ahead AC (the clearance rectangle), label x100"),
    Reg(0x45, "fc_r0", 14, 200, "formation", True,
        "SBALA's first turning radius R0, label x100 (12 cm = 200)"),
    Reg(0x46, "fc_lead_speed", 3, 2, "formation", True,
        "the leader's speed level 0..4 (5, 7, 10, 12, 15 cm/s); followers' levels around it"),
    Reg(0x47, "fc_head_min", 8, 50, "formation", True,
        "label x100 a robot moves before its heading is measured again"),
    Reg(0x48, "fc_head0", 13, 2000, "formation", True,
        "heading before a robot has moved: bits 10:0 slope m x100, bit 11 nx, bit 12 ny "
        "(2000: up the image)"),
    Reg(0x49, "fc_start_gap", 8, 17, "formation", True,
        "frames between the starts of the leader, the right and the left follower"),
    Reg(0x4A, "fc_cmd_gap", 4, 4, "formation", True,
        "frames between two IR commands to one robot (at least the RC-5 repeat interval)"),
    Reg(0x4B, "fc_lost_max", 8, 17, "formation", True,
        "frames a robot may go unmeasured before it is stopped"),
])

BY_NAME = {r.name: r for r in TABLE}
BY_ADDR = {r.addr: r for r in TABLE}
assert len(BY_NAME) == len(TABLE) and len(BY_ADDR) == len(TABLE), "duplicate register"
N_WORDS = max(BY_ADDR) + 1          # rtl/regmap.v holds addresses 0 .. N_WORDS - 1


def mask(r: Reg) -> int:
    return (1 << r.bits) - 1


def defaults(width: int | None = None, height: int | None = None) -> dict[str, int]:
    """{name: default} of every register; with a frame size, the frame-sized ones (the
    docking rectangles) for that size (without: the table's, at 1280x1024)."""
    d = {r.name: r.default for r in TABLE}
    if width is not None or height is not None:
        if width is None or height is None or int(width) < 2 or int(height) < 2:
            raise ValueError(f"a frame size is a width and a height >= 2, got {width}x{height}")
        for k, (x0, y0, x1, y1) in enumerate(default_docks(int(width), int(height))):
            d[f"dock{k}_p0"], d[f"dock{k}_p1"] = _xy(x0, y0), _xy(x1, y1)
    return d


def encode(name: str, value: int) -> tuple[int, int]:
    """(addr, data) of a write of ``value`` to register ``name``; refuses values that do not
    fit (so a test cannot rely on the write mask by accident)."""
    if name not in BY_NAME:
        raise ValueError(f"unknown register {name!r}")
    r = BY_NAME[name]
    if not 0 <= int(value) <= mask(r):
        raise ValueError(f"register {name}: {value} does not fit its {r.bits} bits")
    return r.addr, int(value)


class RegFile:
    """The model of rtl/regmap.v: live and active banks, written by (addr, data), the active
    bank loaded from the live one at each frame start."""

    def __init__(self, width: int | None = None, height: int | None = None):
        self.live = defaults(width, height)
        self.active = dict(self.live)

    def write(self, addr: int, data: int) -> None:
        r = BY_ADDR.get(int(addr))
        if r is not None:                       # unmapped addresses are ignored, as the RTL
            self.live[r.name] = int(data) & mask(r)

    def frame_start(self) -> dict[str, int]:
        self.active = dict(self.live)
        return dict(self.active)


def frame_images(writes, n: int, width: int | None = None, height: int | None = None
                 ) -> list[dict[str, int]]:
    """Register image at the start of each of ``n`` frames, for writes {"frame", "name",
    "value"[, "at"]}: a write before frame f (no "at") applies from f, a mid-frame write
    (with "at") from f + 1; this is what the RTL must do (rtl/regmap.v)."""
    rf, out = RegFile(width, height), []
    for f in range(n):
        for wr in writes:
            if wr["frame"] == f and wr.get("at") is None:
                rf.write(*encode(wr["name"], wr["value"]))
        out.append(rf.frame_start())
        for wr in writes:
            if wr["frame"] == f and wr.get("at") is not None:
                rf.write(*encode(wr["name"], wr["value"]))
    return out


def hdl_defaults(width: int | None = None, height: int | None = None) -> str:
    """The reset image as rtl/regmap.v's DEFAULTS parameter: a sized hex literal, word a at
    bits [a*32 +: 32] (sized, because Verilator's -G cuts a plain decimal to 32 bits); with a
    frame size, :func:`defaults` at that size."""
    d = defaults(width, height)
    v = sum(d[r.name] << (r.addr * DATA_W) for r in TABLE)
    return f"{N_WORDS * DATA_W}'h{v:0{N_WORDS * DATA_W // 4}X}"


def hdl_masks() -> str:
    v = sum(mask(r) << (r.addr * DATA_W) for r in TABLE)
    return f"{N_WORDS * DATA_W}'h{v:0{N_WORDS * DATA_W // 4}X}"


def hdl_params(width: int | None = None, height: int | None = None) -> dict:
    """The parameters of a bench top holding rtl/regmap.v with this table (every
    register-driven stage returns them; a chain checks they agree). A frame-sized top
    (``tb.kit.BenchTop(reg_frame=True)``: the chip) gets them at its frame size from the kit."""
    return {"REG_WORDS": N_WORDS, "REG_DEFAULTS": hdl_defaults(width, height),
            "REG_MASKS": hdl_masks()}


def colour_disc_settings(regs: dict[str, int]) -> dict:
    """The register image -> models.colour_disc settings."""
    return {"mode": ("single", "adaptive")[regs["cd_mode"]],
            "green_tol": tuple(regs[f"cd_green_tol{n}"] for n in range(4)),
            "green_tstar": tuple(regs[f"cd_green_tstar{n}"] for n in range(4)),
            "green_skip_b": bool(regs["cd_green_skip_b"]),
            "blue_tol": tuple(regs[f"cd_blue_tol{n}"] for n in range(4)),
            "blue_tstar": tuple(regs[f"cd_blue_tstar{n}"] for n in range(4)),
            "blue_skip_g": bool(regs["cd_blue_skip_g"])}


def tracker_settings(regs: dict[str, int]) -> dict:
    """The register image -> models.tracker settings (docks as (x0, x1, y0, y1), the
    tracker's order; the values as written, before the RTL takes its low bits)."""
    return {"docks": tuple((x0, x1, y0, y1) for x0, y0, x1, y1 in docks(regs)),
            "lock_thr": regs["trk_lock_min"], "lost_min": regs["trk_lost_min"],
            "win_k": regs["trk_win_k"], "win_min": regs["trk_win_min"],
            "ppir_n": regs["ppir_n"], "ppir_tri": (regs["ppir_tri"] & 1, regs["ppir_tri"] >> 1 & 1),
            "ppir_beta": regs["ppir_beta"]}


def docks(regs: dict[str, int]) -> tuple[tuple[int, int, int, int], ...]:
    """The three docking rectangles (x0, y0, x1, y1)."""
    out = []
    for k in range(3):
        p0, p1 = regs[f"dock{k}_p0"], regs[f"dock{k}_p1"]
        out.append((p0 & 0xFFFF, p0 >> 16, p1 & 0xFFFF, p1 >> 16))
    return tuple(out)


def render_docs() -> str:
    lines = ["# Runtime register map", "",
             "Generated by `python -m models.regmap --write-docs` from `models/regmap.py` "
             "(`TABLE`), the one place of every runtime default; `rtl/regmap.v` takes its "
             "reset values and write masks from the same table (`hdl_defaults`, `hdl_masks`) "
             "and the models read their defaults from it (`models/colour_disc.py`, "
             "`models/overlay.py`, `models/opc.py`, `models/tracker.py`). Do not edit by hand.",
             "",
             "The docking rectangles' defaults are sized from the frame (`default_docks`: the "
             "bottom quarter of the picture, split in thirds); the table shows them at "
             "1280x1024, `defaults(width, height)` gives them at any size, and a frame-sized "
             "top (the chip, `tb.kit.BenchTop(reg_frame=True)`) resets its regmap to them.",
             "",
             "## Write protocol", "",
             "`rtl/regmap.v` has one write port: `wr_we_i`, `wr_addr_i` (8-bit word address), "
             "`wr_data_i` (32 bits), taken on the rising edge where `wr_we_i` is high. A write "
             "goes into the *live* bank; the *active* bank, whose outputs drive the cores, "
             "copies the live bank on the clock where `frame_i` is high (the bench ties "
             "`frame_i` to the first pixel of a frame entering the chain, `s_valid & s_sof`). "
             "A write on that same clock reaches the live bank only. So every write applies "
             "from the first frame that starts after it: a write between frames changes the "
             "next frame, a write in mid-frame also the next one, never half a frame. "
             "Bits outside a register's field are dropped; writes to unlisted addresses are "
             "ignored. Reset (`rst`) loads the defaults below into both banks. No read port.",
             "",
             "Cores whose frame can still be running when the next frame enters the chain "
             "(the tracker and the overlay, after the noise filter's two-row delay) sample "
             "their settings ports on their own first pixel (the tracker: the sample that "
             "opens its frame; the overlay: `s_sof`) and hold them for the frame, its "
             "end-of-frame decisions included; the chip holds the PPIR settings likewise from "
             "the tracker's first pixel. "
             "colour_disc (one clock behind the demosaicker, which flushes before the next "
             "frame) uses its ports directly; they are stable for its whole frame.", "",
             "From Python: the video harness has a write port (`h.wr_we_o`, `h.wr_addr_o`, "
             "`h.wr_data_o`), driven by `tb.video.VideoBench.write_reg` (one write, between "
             "frames) or scheduled at a clock (`schedule_write`, a mid-frame write without "
             "per-clock Python); `tb.kit.run_video(..., reg_writes=[...])` takes the writes "
             "per frame and the bench scores each frame against the models configured from "
             "the register image of that frame (`models.regmap.RegFile`).", "",
             "Rectangles are two words, `{y0, x0}` then `{y1, x1}` (x in bits 15:0, y in "
             "31:16), corners inclusive.", "",
             "## Wiring a core", "",
             "A core takes its settings as plain ports; the top slices them out of the "
             "active bank: register at address `a` with `b` bits is `regs_o[a*32 +: b]` "
             "(`tb/monitor/tb_monitor.v` wires colour_disc and the overlay this way). The "
             "overlay's `rect_i` is `{win2, win1, win0, dock2, dock1, dock0}`, each "
             "`{y1, x1, y0, x0}` = `{dock<k>_p1, dock<k>_p0}`; the windows come from the "
             "tracker's outputs, not from registers. `tb/opc/tb_opc.v` wires OPC's K and "
             "bands (`k_i`, `lo_<c>_i`, `hi_<c>_i`, used from one clock after a frame's "
             "first pixel: the core registers its input). `rtl/chip.v` wires the tracker "
             "(`dock<k>_p0/p1` low X_W / Y_W bits, `trk_*`), the PPIR (`ppir_*`), the formation "
             "controller (`fc_*`, read when it starts, 14 clocks after the tracker's close) "
             "and the transmitters' host override (`ir_cmd<r>`). Wiring a new core is turning "
             "its parameters into ports, slicing them from `regs_o` in the top, and building "
             "its model stage with `regs=True` and a `configure(image)` (as "
             "`models/colour_disc.py` does), then marking it `wired` here.", "",
             "## Registers", "",
             "| addr | name | bits | default | block | wired | meaning |",
             "|---|---|---|---|---|---|---|"]
    for r in TABLE:
        d = f"0x{r.default:X}" if r.bits > 16 else str(r.default)
        if r.bits == 32:                       # {y, x} pairs
            d += f" (x {r.default & 0xFFFF}, y {r.default >> 16})"
        lines.append(f"| 0x{r.addr:02X} | `{r.name}` | {r.bits} | {d} | {r.block} | "
                     f"{'yes' if r.wired else 'to be wired'} | {r.doc} |")
    lines += ["", "Reserved: 0x03, 0x14-0x17 (the noise filter has no settings), 0x1F, "
              "0x21-0x2F, 0x4C and up. `to be wired`: declared for a core not yet "
              "connected to the register map (none today); the "
              "address and default are fixed here so the cores can be wired without moving "
              "anything.", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m models.regmap", description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write-docs", action="store_true")
    g.add_argument("--check-docs", action="store_true")
    a = ap.parse_args(argv)
    text = render_docs()
    if a.write_docs:
        DOCS.write_text(text)
        print(f"wrote {DOCS}")
        return 0
    if not DOCS.exists() or DOCS.read_text() != text:
        print(f"{DOCS} differs from models/regmap.py: run python -m models.regmap --write-docs",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
