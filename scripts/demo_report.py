#!/usr/bin/env python3
"""The closed-loop demo's report (`ubibot demo`, `make demo`): from a finished
:class:`models.loop.ClosedLoop`, write into a folder

    index.html        the page tying them together (open it in a browser)
    monitor.gif       the monitor picture (the chip's overlay output, or the camera's picture
                      when the engine gives none) every k-th frame, at real time, 2x
    trajectories.png  top view of the three robots' paths, the room, the docking positions,
                      every 2 s a marker, the camera's field of view on the floor
    spacing.png       each follower's spacing error over time (distance to its target
                      position, and its longitudinal and lateral parts), the 1-label band
    commands.csv      the decoded IR command log: time s, robot, event (command / repeat /
                      rejected / unknown), detail (the RC-5 word, the action)
    metrics.json      models.loop.metrics of the run
    run.json          the run: scenario, timing, settings, poses per frame, spacing errors,
                      commands, contacts, engine and wall time

:func:`write` writes into a temporary folder beside ``out`` and renames it at the end, so an
interrupted or failed run leaves nothing that looks finished.

    python scripts/demo_report.py RUN.json OUT     re-make the plots and the page of a run
"""
from __future__ import annotations

import argparse
import csv
import html
import io
import json
import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

FILES = ("index.html", "monitor.gif", "trajectories.png", "spacing.png", "commands.csv",
         "metrics.json", "run.json")
COLOURS = ("#d62728", "#1f77b4", "#2ca02c")      # leader, right, left


# --------------------------------------------------------------------------- atomic folder
class AtomicFolder:
    """``with AtomicFolder(out) as tmp:`` write into ``tmp``; on success ``out`` is replaced
    by it (a previous ``out`` is removed only then), on any exception ``tmp`` is removed."""

    def __init__(self, out: Path):
        self.out = Path(out)

    def __enter__(self) -> Path:
        if self.out.exists() and not self.out.is_dir():
            raise FileExistsError(f"{self.out}: exists and is not a folder")
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.tmp-", dir=self.out.parent))
        return self.tmp

    def __exit__(self, et, ev, tb):
        if et is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return False
        self.tmp.chmod(0o755)
        old = None
        if self.out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.old-", dir=self.out.parent))
            self.out.rename(old / "x")
        self.tmp.rename(self.out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return False


# --------------------------------------------------------------------------- pieces
def gif(path: Path, pictures, fps: float, every: int, captions=None) -> None:
    """The kept monitor pictures as an animated GIF at real time, enlarged (nearest) to
    about 320 pixels wide, each with a caption strip below the picture (time, and what the
    chip's formation outputs say when it gives them)."""
    from PIL import Image, ImageDraw
    if not pictures:
        return
    scale = max(1, 320 // pictures[0][1].shape[1])
    frames = []
    for f, p in pictures:
        im = Image.fromarray(p).resize((p.shape[1] * scale, p.shape[0] * scale),
                                       Image.NEAREST)
        lines = [f"t = {f / fps:5.2f} s  frame {f}"] + list((captions or {}).get(f, []))
        strip = 12 * len(lines) + 4
        out = Image.new("RGB", (im.width, im.height + strip), (0, 0, 0))
        out.paste(im, (0, 0))
        d = ImageDraw.Draw(out)
        for i, t in enumerate(lines):
            d.text((3, im.height + 2 + 12 * i), t, fill=(255, 255, 255))
        frames.append(out)
    ms = max(20, int(round(1000 * every / fps)))
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=ms, loop=0,
                   optimize=False)


def captions(loop) -> dict:
    """Per kept frame: one line per robot from the chip's formation outputs (phase, motion,
    speed), if the engine gives them."""
    from models.robot import SPEEDS
    out = {}
    for f, _ in loop.pictures:
        o = loop.outputs[f] if f < len(loop.outputs) else None
        if not o:
            continue
        row = []
        for n, d in zip(loop.names, o):
            sp = d.get("speed")
            row.append(f"{n}: {d.get('phase', '?')}, {d.get('motion', '?')}"
                       + (f" {SPEEDS[sp]:g} cm/s" if isinstance(sp, int) and 0 <= sp < 5
                          else ""))
        out[f] = row
    return out


def _plt():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        return None


def trajectories_png(path: Path, run: dict) -> bool:
    plt = _plt()
    if plt is None:
        return False
    p = np.array(run["poses"])
    fps = run["timing"]["fps"]
    room = run["scenario"]["room"]
    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=100)
    ax.add_patch(plt.Rectangle((0, 0), room["width_cm"], room["depth_cm"], fill=False,
                               ec="0.3", lw=1.5))
    if run.get("view"):
        v = np.array(run["view"] + run["view"][:1])
        ax.plot(v[:, 0], v[:, 1], ":", c="0.5", lw=1, label="camera's view of the floor")
    step = max(1, int(round(2 * fps)))
    for i, n in enumerate(run["names"]):
        ax.plot(p[:, i, 0], p[:, i, 1], c=COLOURS[i], lw=1.5, label=n)
        ax.plot(p[::step, i, 0], p[::step, i, 1], "o", c=COLOURS[i], ms=3)
        ax.add_patch(plt.Circle((p[0, i, 0], p[0, i, 1]), 7.5, fill=False, ec=COLOURS[i],
                                ls="--"))
        ax.add_patch(plt.Circle((p[-1, i, 0], p[-1, i, 1]), 7.5, color=COLOURS[i], alpha=0.4))
        x, y, th = p[-1, i]
        ax.arrow(x, y, 10 * math.cos(th), 10 * math.sin(th), color=COLOURS[i], width=0.6)
    allx, ally = p[..., 0].ravel(), p[..., 1].ravel()
    pad = 30
    ax.set_xlim(max(0, allx.min() - pad) - 5, min(room["width_cm"], allx.max() + pad) + 5)
    ax.set_ylim(max(0, ally.min() - pad) - 5, min(room["depth_cm"], ally.max() + pad) + 5)
    ax.set_aspect("equal")
    ax.set_xlabel("x, cm")
    ax.set_ylabel("y, cm")
    ax.set_title(f"top view, {run['t_end']:.1f} s (dashed: start, filled: end, dots every 2 s)",
                 fontsize=9)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def spacing_png(path: Path, run: dict) -> bool:
    plt = _plt()
    if plt is None:
        return False
    e = np.array(run["spacing_error"])            # (frames + 1, 2, 2)
    t = np.arange(e.shape[0]) / run["timing"]["fps"]
    m = run["metrics"]
    fig, axs = plt.subplots(2, 1, figsize=(8, 5.5), dpi=100, sharex=True)
    for j, n in enumerate(run["names"][1:]):
        ax = axs[j]
        ax.plot(t, np.hypot(e[:, j, 0], e[:, j, 1]), c=COLOURS[j + 1], lw=1.5,
                label="distance to target")
        ax.plot(t, e[:, j, 0], c="0.3", lw=0.8, ls="--", label="longitudinal (+ ahead)")
        ax.plot(t, e[:, j, 1], c="0.6", lw=0.8, ls=":", label="lateral (+ right)")
        ax.axhspan(-6, 6, color="0.9", zorder=0, label="within one label (6 cm)")
        if m.get("established_s") is not None:
            ax.axvline(m["established_s"], c="k", lw=0.8)
        if m.get("maintenance_s") is not None:
            ax.axvline(m["maintenance_s"], c="k", lw=0.8, ls="--")
        ax.set_ylabel(f"{n}: error, cm")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axs[-1].set_xlabel("time, s")
    est = m.get("established_s")
    axs[0].set_title("spacing error against the formation's target position; dashed: "
                     "maintenance starts"
                     + (f", solid: established ({est:.2f} s)" if est is not None
                        else " (not established)"), fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def commands_csv(path: Path, commands) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["t_s", "robot", "event", "detail"])
    for c in commands:
        w.writerow([f"{c['t']:.6f}", c["robot"], c["event"], c["detail"]])
    path.write_text(buf.getvalue())


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
    return html.escape(str(v))


def page(run: dict, have_plots: bool) -> str:
    m = run["metrics"]
    sc = run["scenario"]
    tm = run["timing"]
    eng = run.get("engine", {})
    rows = []
    for n, d in m["followers"].items():
        d = dict(d)
        if d.get("within_label_share") is not None:
            d["within_label_share"] = f"{100 * d['within_label_share']:.0f} %"
        rows.append("<tr><td>" + html.escape(n) + "</td>" + "".join(
            f"<td>{_fmt(d.get(k))}</td>" for k in ("rms_cm", "max_cm", "longitudinal_rms_cm",
                                                   "lateral_rms_cm", "within_label_share",
                                                   "final_spacing_error_cm",
                                                   "final_heading_error_deg")) + "</tr>")
    ir = "".join(f"<tr><td>{html.escape(n)}</td><td>{d['commands']}</td><td>{d['per_s']}</td>"
                 f"<td>{d['repeats']}</td><td>{d['rejected']}</td></tr>"
                 for n, d in m["ir"].items())
    cmds = run["commands"]
    head = "".join(f"<tr><td>{c['t']:.3f}</td><td>{html.escape(c['robot'])}</td>"
                   f"<td>{html.escape(c['event'])}</td><td>{html.escape(c['detail'])}</td></tr>"
                   for c in cmds[:40])
    est, mt = m["established_s"], m["maintenance_s"]
    verdict = (f"The formation was established at <b>{est:.2f} s</b> (both followers within one "
               f"label of their targets for {run['established_window_s']:g} s without a break)."
               if est is not None else
               f"<b>The formation was not established</b> by that measure (both followers "
               f"within one label of their targets for {run['established_window_s']:g} s "
               f"without a break).")
    if mt is not None:
        verdict += (f" Maintenance from {mt:.2f} s to the end: both followers within one label "
                    f"<b>{100 * m['held_share']:.0f} %</b> of the time; per follower below.")
    plots = ("<h2>Top view</h2><img src='trajectories.png' alt='trajectories'>"
             "<h2>Spacing error</h2><img src='spacing.png' alt='spacing error'>"
             if have_plots else
             "<p>matplotlib is not installed: no trajectories.png, no spacing.png.</p>")
    ph = m.get("phases_first_s")
    ph_html = ("<p>Phases reported by the chip (first time): " + ", ".join(
        f"{html.escape(k)} {_fmt(v)} s" for k, v in ph.items()) + "</p>") if ph else ""
    return f"""<!doctype html>
<html><head><meta charset="utf-8"><title>ubibot closed loop: {html.escape(m['shape'])}</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:1em auto;padding:0 1em}}
table{{border-collapse:collapse;margin:0.5em 0}}td,th{{border:1px solid #bbb;padding:2px 8px;
text-align:right}}th{{background:#eee}}img.px{{image-rendering:pixelated;width:640px}}
code{{background:#f4f4f4}}</style></head><body>
<h1>ubibot: three Eyebots in a {html.escape(m['shape'])} formation, closed loop</h1>
<p>Engine: <b>{html.escape(str(eng.get('engine')))}</b>{(' on ' + html.escape(str(eng['sim']))) if eng.get('sim') else ''}.
{run['frames']} frames, {run['t_end']:.2f} simulated seconds at {tm['fps']:g} frames/s,
{tm['width']}x{tm['height']} pixels; wall time {_fmt(eng.get('wall_s'))} s.
Seed {sc['seed']}. Camera {sc['camera']['height_cm']:g} cm high, tilted
{sc['camera']['tilt_deg']:g} deg; spacing {m['spacing_cm']:g} cm
({sc['formation']['spacing_labels']:g} labels); the chip's settings in
<a href="run.json">run.json</a>.</p>
<p>{verdict}</p>
{ph_html}
<h2>Monitor</h2>
<p>The chip's monitor output (the overlay) every {run['gif_every']} frames, real time.</p>
<img class="px" src="monitor.gif" alt="monitor animation">
<h2>Metrics</h2>
<p>From the room's true poses, during maintenance (from the first frame with both followers in
the chip's maintain phase to the end); cm. Spacing error: distance from a follower's target position (its place in the shape,
in the leader's frame) and its longitudinal / lateral parts.</p>
<table><tr><th>follower</th><th>RMS</th><th>max</th><th>longitudinal RMS</th>
<th>lateral RMS</th><th>share within one label</th><th>final error</th>
<th>final heading error, deg</th></tr>
{''.join(rows)}</table>
<p>Contacts between robots: <b>{m['contacts']}</b>; robots that left the room:
<b>{m['left_room']}</b>; labels that left the picture: <b>{m['left_picture']}</b>.</p>
<table><tr><th>robot</th><th>IR commands</th><th>per s</th><th>repeats</th><th>rejected</th></tr>
{ir}</table>
<p>All figures: <a href="metrics.json">metrics.json</a>; the run (poses per frame, settings,
timing): <a href="run.json">run.json</a>.</p>
{plots}
<h2>Decoded IR commands</h2>
<p>What each robot's receiver decoded from the chip's IR pin (first 40 of {len(cmds)}; all in
<a href="commands.csv">commands.csv</a>).</p>
<table><tr><th>t, s</th><th>robot</th><th>event</th><th>detail</th></tr>{head}</table>
<h2>Timing</h2>
<p>Clock {tm['clk_hz']:.0f} Hz ({tm['frame_clocks']} clocks a frame: hblank {tm['hblank']},
vblank {tm['vblank']}); RC-5 carrier {tm['carrier_hz']:.0f} Hz, half bit
{tm['half_bit_us']:.1f} us.</p>
</body></html>
"""


def floor_view(loop) -> list[list[float]]:
    """The picture's corners on the floor (cm), for the top view."""
    cam = loop.room.camera()
    w, h = loop.width, loop.height
    u = np.array([0, w - 1, w - 1, 0], float)
    v = np.array([0, 0, h - 1, h - 1], float)
    p = cam.ray(u, v, plane_z=0.0)
    return [[float(a), float(b)] for a, b, _ in p]


def run_doc(loop, engine: dict) -> dict:
    from models import loop as L
    run = loop.record()
    run["engine"] = engine
    run["view"] = floor_view(loop)
    run["gif_every"] = loop.keep_pictures
    run["established_window_s"] = L.ESTABLISHED_S
    return run


def write_folder(d: Path, run: dict, pictures=None, caps=None) -> bool:
    (d / "run.json").write_text(json.dumps(run) + "\n")
    (d / "metrics.json").write_text(json.dumps(run["metrics"], indent=2) + "\n")
    commands_csv(d / "commands.csv", run["commands"])
    if pictures is not None:
        gif(d / "monitor.gif", pictures, run["timing"]["fps"], run["gif_every"], caps)
    ok = trajectories_png(d / "trajectories.png", run)
    ok = spacing_png(d / "spacing.png", run) and ok
    (d / "index.html").write_text(page(run, ok))
    return ok


def write(out: Path, loop, engine: dict) -> Path:
    """The whole report of a finished loop into ``out`` (atomically); the page's path."""
    out = Path(out)
    run = run_doc(loop, engine)
    with AtomicFolder(out) as tmp:
        write_folder(tmp, run, loop.pictures, captions(loop))
    return out / "index.html"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path, help="run.json of a demo")
    ap.add_argument("out", type=Path, help="folder for the plots, the page and the logs "
                                           "(monitor.gif is copied if it is beside run.json)")
    a = ap.parse_args(argv)
    run = json.loads(a.run.read_text())
    with AtomicFolder(a.out) as tmp:
        write_folder(tmp, run)
        g = a.run.parent / "monitor.gif"
        if g.exists():
            shutil.copy(g, tmp / "monitor.gif")
    print(a.out / "index.html")
    return 0


if __name__ == "__main__":
    sys.exit(main())
