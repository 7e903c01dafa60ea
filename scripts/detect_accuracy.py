#!/usr/bin/env python3
"""Colour-mark accuracy against the renderer's truth: precision, recall and IoU of the green and
blue masks of models/colour_disc.py, adaptive against single threshold, under each lighting
case, before and after models/noise_filter.py; the recall inside the shaded and the specular
parts of the labels (Yu 2011 Fig. 4.8 / 4.9: the adaptive boundary fills what the single
threshold misses); the tracker's box and centre against cv2.connectedComponentsWithStats on
the true disc masks.

    python scripts/detect_accuracy.py            writes docs/detect_accuracy.md (make docs)
    python scripts/detect_accuracy.py --print    prints the tables, writes nothing

Scenes: the lighting cases are the scenes of tb/scenes.py (the tests' reference scenes; their
parameters are listed in the doc), rendered with their own camera at SCALES (1: the tests'
96 x 72; 3: the same field of view at 288 x 216, the labels three times as large) and noise
seeds SEEDS. Truth: the renderer's coverage masks (pixels at least half covered by the visible
blue disc / green ring, all robots); the shaded part of a label = its pixels that the same
scene without top shadows renders brighter by more than 5 % of full scale, the specular part =
those that the scene without the highlight renders darker by more than 5 % in every channel.
Models only (demosaic linear GRBG -> colour_disc -> noise_filter -> tracker), which
tests/test_scenes.py and tests/test_tracker.py show equal to the RTL, mark for mark.
Deterministic (the renderer is seeded): no machine figures in the doc.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from models import tracker as tm  # noqa: E402
from models.colour_disc import ColourDisc  # noqa: E402
from models.demosaic import Demosaic  # noqa: E402
from models.noise_filter import noise_filter  # noqa: E402
from models.render import render  # noqa: E402
from tb import scenes as S  # noqa: E402
from tb.docstamp import stamped  # noqa: E402

DOC = ROOT / "docs" / "detect_accuracy.md"
SCALES = (1, 3)
SEEDS = (0, 1, 2, 3, 4)
MODES = ("single", "adaptive")
DELTA = 0.05          # the re-render difference that marks a shaded / specular pixel


def lighting_cases() -> list[tuple[str, str, object]]:
    """(name, what, Scene at the tests' scale) per lighting case."""
    by = {c.name: c.frames[0] for c in S.cases()}
    dock = by["docked"]
    return [
        ("uniform", "the docked scene without gradient or cast shadows",
         dataclasses.replace(dock, light_gradient=0.0, shadow=0.0)),
        ("gradient", "the docked scene with a strong ramp (light_gradient 0.6: 0.7..1.3 "
         "across the image at 30 deg), no cast shadows",
         dataclasses.replace(dock, light_gradient=0.6, shadow=0.0)),
        ("shadows", "tb/scenes.py 'shadows': low light from the left (30 deg), shadow 0.8, "
         "ambient 0.25; robot 2's label half in robot 1's shadow", by["shadows"]),
        ("specular", "tb/scenes.py 'specular': a highlight (0.6, shininess 300) on robot 1's "
         "disc", by["specular"]),
        ("dim carpet", "tb/scenes.py 'carpet': exposure 0.6, read noise 16 DN, no gradient",
         by["carpet"]),
    ]


def at_scale(sc, k: int):
    """The scene with the same camera pose and field of view at k times the resolution."""
    cam = S.camera(S.W * k, S.H * k, S.PITCH_UM / k)
    return dataclasses.replace(sc, camera=cam)


def marks(raw: np.ndarray, mode: str):
    """(colour_disc marks, noise_filter marks), each (H, W, 2) {green, blue} bool."""
    rgb = Demosaic(S.PATTERN, "linear")
    words = rgb.pack(rgb.values(raw[None].astype(np.int64))).astype(np.int64)
    cd = ColourDisc(mode=mode).values(words)[0]
    nf = np.stack([noise_filter(cd[..., c]) for c in range(2)], axis=-1)
    return cd.astype(bool), nf.astype(bool)


def prf(pred: np.ndarray, true: np.ndarray) -> tuple[int, int, int]:
    tp = int((pred & true).sum())
    return tp, int((pred & ~true).sum()), int((~pred & true).sum())


def region_masks(name: str, sc, r) -> np.ndarray | None:
    """The label pixels the lighting effect touches (shaded / specular), or None."""
    if name == "shadows":
        other = render(dataclasses.replace(sc, top_shadows=False))
        d = (other.rgb_clean - r.rgb_clean).max(axis=-1) > DELTA
    elif name == "specular":
        other = render(dataclasses.replace(sc, specular=0.0))
        d = (r.rgb_clean - other.rgb_clean).min(axis=-1) > DELTA
    else:
        return None
    lab = np.zeros(d.shape, bool)
    for t in r.truth:
        lab |= t.disc_mask | t.ring_mask
    return d & lab


def cv2_box(mask: np.ndarray):
    import cv2
    n, _, st, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    if n <= 1:
        return None
    st = st[1:]
    return (int(st[:, 0].min()), int((st[:, 0] + st[:, 2]).max() - 1), int(st[:, 1].min()),
            int((st[:, 1] + st[:, 3]).max() - 1))


def measure():
    """{(case, scale, mode): totals} over seeds."""
    out = {}
    for name, _, sc0 in lighting_cases():
        for k in SCALES:
            w, h = S.W * k, S.H * k
            docks = S.docks(w, h)
            trk = tm.Tracker(w, h, {**S.SETTINGS, "docks": docks,
                                    "lock_thr": S.SETTINGS["lock_thr"] * k * k,
                                    "lost_min": S.SETTINGS["lost_min"] * k * k})
            for mode in MODES:
                acc = {"stage": {}, "region": [0, 0], "locked": 0, "n": 0, "cx": [], "cy": [],
                       "w": [], "l": []}
                for seed in SEEDS:
                    sc = at_scale(dataclasses.replace(sc0, seed=100 + seed), k)
                    r = render(sc)
                    cd, nf = marks(r.bayer(S.PATTERN), mode)
                    true = {"green": np.zeros((h, w), bool), "blue": np.zeros((h, w), bool)}
                    for t in r.truth:
                        true["green"] |= t.ring_mask
                        true["blue"] |= t.disc_mask
                    for stage, m in (("colour_disc", cd), ("noise_filter", nf)):
                        for c, col in ((0, "green"), (1, "blue")):
                            a = acc["stage"].setdefault((stage, col), [0, 0, 0])
                            for i, v in enumerate(prf(m[..., c], true[col])):
                                a[i] += v
                    reg = region_masks(name, sc, r)
                    if reg is not None:
                        # a region pixel is found if its own colour is marked by colour_disc
                        own = np.zeros((h, w), bool)
                        own[true["green"]] = cd[..., 0][true["green"]]
                        own[true["blue"]] = cd[..., 1][true["blue"]]
                        acc["region"][0] += int((own & reg).sum())
                        acc["region"][1] += int(reg.sum())
                    packed = (nf[..., 0].astype(np.int64) << 1) | nf[..., 1]
                    clk = np.arange(h * w).reshape(1, h, w)
                    res = trk.records(packed[None], clk)[0]
                    for rb, t in zip(res.robots, r.truth):
                        acc["n"] += 1
                        box = cv2_box(t.disc_mask)
                        if box is None or not rb["locked"]:
                            continue
                        acc["locked"] += 1
                        x0, x1, y0, y1 = box
                        acc["cx"].append(rb["cx"] - (x0 + x1) / 2)
                        acc["cy"].append(rb["cy"] - (y0 + y1) / 2)
                        acc["w"].append(rb["w"] - (x1 - x0 + 1))
                        acc["l"].append(rb["l"] - (y1 - y0 + 1))
                out[(name, k, mode)] = acc
    return out


def _p(a) -> tuple[str, str, str]:
    tp, fp, fn = a
    p = tp / (tp + fp) if tp + fp else float("nan")
    r = tp / (tp + fn) if tp + fn else float("nan")
    iou = tp / (tp + fp + fn) if tp + fp + fn else float("nan")
    return f"{p:.3f}", f"{r:.3f}", f"{iou:.3f}"


def _e(v) -> str:
    a = np.asarray(v, float)
    return "-" if a.size == 0 else f"{a.mean():+.2f} / {np.abs(a).max():.1f}"


def tables(res) -> str:
    lines = []
    for k in SCALES:
        lines += [f"### {S.W * k} x {S.H * k}", "",
                  "| lighting | mode | stage | green P | green R | green IoU | blue P | "
                  "blue R | blue IoU |", "|---|---|---|---|---|---|---|---|---|"]
        for name, _, _ in lighting_cases():
            for mode in MODES:
                a = res[(name, k, mode)]
                for stage in ("colour_disc", "noise_filter"):
                    g = _p(a["stage"][(stage, "green")])
                    b = _p(a["stage"][(stage, "blue")])
                    lines.append(f"| {name} | {mode} | {stage} | {' | '.join(g)} | "
                                 f"{' | '.join(b)} |")
        lines.append("")
    lines += ["### Recall inside the shaded and the specular parts of the labels (colour_disc)",
              "", "| lighting | frame | region pixels | single: found | adaptive: found |",
              "|---|---|---|---|---|"]
    for name in ("shadows", "specular"):
        for k in SCALES:
            s, a = res[(name, k, "single")]["region"], res[(name, k, "adaptive")]["region"]
            lines.append(f"| {name} | {S.W * k} x {S.H * k} | {s[1]} | {s[0]} "
                         f"({100 * s[0] / max(s[1], 1):.1f} %) | {a[0]} "
                         f"({100 * a[0] / max(a[1], 1):.1f} %) |")
    lines += ["", "### The tracker's box against cv2 on the true disc masks (after the noise "
              "filter)", "", "| lighting | frame | mode | locked | centre x err | centre y err "
              "| width err | length err |", "|---|---|---|---|---|---|---|---|"]
    for name, _, _ in lighting_cases():
        for k in SCALES:
            for mode in MODES:
                a = res[(name, k, mode)]
                lines.append(f"| {name} | {S.W * k} x {S.H * k} | {mode} | {a['locked']}/"
                             f"{a['n']} | {_e(a['cx'])} | {_e(a['cy'])} | {_e(a['w'])} | "
                             f"{_e(a['l'])} |")
    return "\n".join(lines)


def _rates(a) -> tuple[float, float]:
    tp, fp, fn = a
    return tp / max(tp + fp, 1), tp / max(tp + fn, 1)


def after_filter(res) -> str:
    """The adaptive-minus-single differences after the noise filter, worst precision named."""
    dr, worst = [], None
    for name, _, _ in lighting_cases():
        for k in SCALES:
            for col in ("green", "blue"):
                ps, rs = _rates(res[(name, k, "single")]["stage"][("noise_filter", col)])
                pa, ra = _rates(res[(name, k, "adaptive")]["stage"][("noise_filter", col)])
                dr.append(ra - rs)
                if worst is None or pa - ps < worst[0]:
                    worst = (pa - ps, name, col, S.W * k, S.H * k, ps, pa)
    d, name, col, w, h, ps, pa = worst
    return (f"recall {min(dr):+.3f} .. {max(dr):+.3f} (adaptive minus single, every case, "
            f"colour and scale); the largest precision loss is {name}'s {col} at {w} x {h}, "
            f"{ps:.3f} -> {pa:.3f}")


def reading(res) -> list[str]:
    out = []
    for k in SCALES:
        for col in ("green", "blue"):
            dp, dr = [], []
            for name, _, _ in lighting_cases():
                ps, rs = _rates(res[(name, k, "single")]["stage"][("colour_disc", col)])
                pa, ra = _rates(res[(name, k, "adaptive")]["stage"][("colour_disc", col)])
                dp.append(pa - ps)
                dr.append(ra - rs)
            out.append(f"{col} at {S.W * k} x {S.H * k}, colour_disc, adaptive minus single "
                       f"over the five cases: recall {min(dr):+.3f} .. {max(dr):+.3f}, "
                       f"precision {min(dp):+.3f} .. {max(dp):+.3f}")
    for name in ("shadows", "specular"):
        for k in SCALES:
            s, a = res[(name, k, "single")]["region"], res[(name, k, "adaptive")]["region"]
            out.append(f"{name} at {S.W * k} x {S.H * k}: the adaptive boundary finds "
                       f"{a[0] - s[0]:+d} of {s[1]} region pixels more than the single "
                       f"threshold ({100 * s[0] / max(s[1], 1):.1f} % -> "
                       f"{100 * a[0] / max(a[1], 1):.1f} %)")
    return out


def document(res) -> str:
    cases = "\n".join(f"- **{n}**: {w}" for n, w, _ in lighting_cases())
    return "\n".join([
        "# Colour-mark accuracy against the renderer's truth", "",
        "Generated by `scripts/detect_accuracy.py` (models only: demosaic (linear, GRBG) -> "
        "colour_disc (register-map defaults; mode single or adaptive) -> noise_filter -> "
        "tracker; tests/test_scenes.py and tests/test_tracker.py show the RTL equal to these "
        "models mark for mark and record for record on both simulators, so the figures hold "
        "for the RTL).", "",
        "Scenes: the lighting cases below, built from the reference scenes of tb/scenes.py "
        "(default camera pose: 150 cm high, 45 deg tilt, 150 cm behind the field's middle, "
        "8 mm lens; the tests' frame is 96 x 72 at a 35.2 um pitch, the central 60 % of the "
        "default scene's field of view); each rendered at "
        + ", ".join(f"{S.W * k} x {S.H * k}" for k in SCALES) +
        f" (the same field of view), sensor-noise seeds {', '.join(str(100 + s) for s in SEEDS)}"
        "; three robots (6 cm blue discs in 10 cm green rings) on the bluish-green carpet:", "",
        cases, "",
        "Truth: the renderer's coverage masks (pixels at least half covered by a visible blue "
        "disc, resp. green ring, over all robots). P = TP / (TP + FP), R = TP / (TP + FN), "
        "IoU = TP / (TP + FP + FN), summed over the whole frames of all seeds; a false "
        "positive is any marked pixel outside the true mask of its colour (the white top's "
        "colour fringes and the carpet's noise included). The shaded / specular region: the "
        "label pixels that a re-render of the same scene without top shadows is brighter on, "
        f"resp. without the highlight darker on, by more than {DELTA:.0%} of full scale "
        "(every channel for the highlight); a region pixel counts as found when colour_disc "
        "marks it in its own colour (blue on the disc, green on the ring). Tracker: the "
        "docking rectangles are the column thirds over the full height, lock_thr and "
        "lost_min the tests' (4 and 2) times the scale squared; one frame from reset; errors "
        "are the tracker minus the bounding box of cv2.connectedComponentsWithStats on the "
        "true disc mask (centre (x0 + x1) / 2), `mean / max abs` in pixels over the locked "
        "robots.", "",
        tables(res), "",
        "## Reading", "",
        *[f"- {x}" for x in reading(res)],
        "- So Y's claim holds in direction, not in size, here: the adaptive boundary marks "
        "more label pixels in every case, and inside the shaded and specular parts its gain "
        "is of the same order as over the whole labels, a few to ten points of recall (it "
        "does not specifically rescue those parts; the specular part is simply where the "
        "single threshold misses most), paid for with precision (the boundary also runs on "
        "past the label's edge into the white top and the carpet). After the noise filter: "
        + after_filter(res) + ".",
        "- The renderer shades a label only through `Scene.top_shadows` (a taller robot's "
        "shadow on a lower robot's top); self-shadow is the side walls turned from the light "
        "and the cast shadows fall on the carpet, so the 'shadows' case is also the precision "
        "case for the darkened carpet beside the labels.",
        "- Recall after the noise filter is lower than colour_disc's by construction: its "
        "three-row vertical AND removes the top and bottom row of every mark, which at these "
        "sizes (a disc 6-8 rows tall at 96 x 72) is a large share of the disc; the tracker's "
        "length error shows the same.", ""])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--print", action="store_true", help="print the tables, write nothing")
    a = ap.parse_args(argv)
    res = measure()
    if a.print:
        print(tables(res))
        print("\n".join(reading(res)))
        return 0
    DOC.write_text(stamped("docs/detect_accuracy.md", document(res)))
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
