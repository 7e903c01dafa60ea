#!/usr/bin/env python3
"""OPC accuracy on rendered sequences: per-slot detection rate and false alarms against the
renderer's ground-truth motion, for OPC (models/opc.py, bit-exact and clock-exact with
rtl/opc.v by tests/test_opc.py) and for a conventional two-frame detector (OpenCV absdiff +
threshold, judged on the same 32-pixel slots), with the memory each needs.

    python scripts/opc_accuracy.py            writes docs/opc_accuracy.md (make docs)
    python scripts/opc_accuracy.py --print    prints the table, writes nothing

Sequences (models/render.py default scene at WIDTH x HEIGHT, FRAMES frames, new sensor noise
every frame; :func:`sequences` makes them at any size, for the RTL tests too): robots driving
forward; a person-sized blob (a dark cylinder 44 cm wide, 120 cm high) walking towards the
camera and away, 20 cm a frame; a static scene (sensor noise only); a slow lighting change
(exposure +1 % a frame); a sudden lighting change (exposure x1.25 from frame 3).

Ground truth: slot (y, s) of frame i moves when the noiseless image of frame i differs by more
than TRUTH_THR (fraction of full scale, any colour) at some pixel of the slot from the
noiseless image of frame i-1's robots rendered under frame i's lighting; a lighting change
alone is therefore no motion (everything it triggers is a false alarm).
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

from models.opc import DEFAULTS, Opc, pack_rgb  # noqa: E402
from models.render import Robot, default_scene, render  # noqa: E402
from tb.docstamp import stamped  # noqa: E402

DOC = ROOT / "docs" / "opc_accuracy.md"
WIDTH, HEIGHT, FRAMES = 320, 256, 6
SLOT_W = DEFAULTS["slot_w"]
TRUTH_THR = 0.02            # noiseless change that counts as motion (of full scale)
ABSDIFF_THR = 256           # DN, OpenCV threshold on the largest colour difference
ABSDIFF_MIN = 2             # pixels over the threshold that make an absdiff slot move
SPEED_CM = 3.0              # robots' forward step per frame


PERSON = {"x_cm": -40.0, "body_radius_cm": 22.0, "body_height_cm": 120.0,
          "ring_radius_cm": 15.0, "disc_radius_cm": 9.0}   # a person-sized blob: 44 cm wide
PERSON_Y_CM = (60.0, 40.0, 20.0, 0.0, 20.0, 40.0, 60.0, 40.0)   # towards the camera and away


def sequences(width: int = WIDTH, height: int = HEIGHT, frames: int = FRAMES) -> dict[str, list]:
    """The rendered sequences, name -> the scenes of its frames (models.render.Scene), at any
    size (the field of view is the same at every size). tests/test_opc.py plays them through
    the RTL; :func:`rgb_frames` renders them."""
    base = default_scene(width, height, seed=0)

    def moved(i):
        return [Robot(r.x_cm, r.y_cm + SPEED_CM * i, r.heading_deg) for r in base.robots]

    def person(i):
        p = dict(PERSON)
        return list(base.robots) + [Robot(p.pop("x_cm"), PERSON_Y_CM[i % len(PERSON_Y_CM)],
                                          90.0, **p)]

    out = {
        "robots driving (3 cm / frame)":
            [dataclasses.replace(base, robots=moved(i), seed=i) for i in range(frames)],
        "person-sized blob walking towards and away from the camera":
            [dataclasses.replace(base, robots=person(i), seed=i) for i in range(frames)],
        "static scene, sensor noise":
            [dataclasses.replace(base, seed=i) for i in range(frames)],
        "slow lighting change (+1 % / frame)":
            [dataclasses.replace(base, seed=i, exposure=base.exposure * (1 + 0.01 * i))
             for i in range(frames)],
        "sudden lighting change (x1.25 at frame 3)":
            [dataclasses.replace(base, seed=i, exposure=base.exposure * (1.25 if i >= 3 else 1))
             for i in range(frames)],
    }
    return out


def rgb_frames(scenes) -> np.ndarray:
    """(F, H, W, 3) int64 12-bit RGB of the scenes (the renderer's noisy image)."""
    return np.stack([render(s).rgb12 for s in scenes]).astype(np.int64)


def slot_any(mask: np.ndarray, min_count: int = 1) -> np.ndarray:
    h, w = mask.shape
    return mask.reshape(h, w // SLOT_W, SLOT_W).sum(axis=2) >= min_count


def truth(scenes, renders) -> np.ndarray:
    """(F-1, H, S) ground-truth moving slots of frames 1..F-1."""
    out = []
    for i in range(1, len(scenes)):
        ref = render(dataclasses.replace(scenes[i], robots=scenes[i - 1].robots)).rgb_clean
        diff = np.abs(renders[i].rgb_clean.astype(np.float64) - ref).max(axis=2)
        out.append(slot_any(diff > TRUTH_THR))
    return np.stack(out)


def absdiff_slots(rgb: np.ndarray) -> np.ndarray:
    import cv2
    out = []
    for i in range(1, len(rgb)):
        d = cv2.absdiff(rgb[i], rgb[i - 1]).max(axis=2).astype(np.float32)
        _, m = cv2.threshold(d, ABSDIFF_THR, 1, cv2.THRESH_BINARY)
        out.append(slot_any(m > 0, ABSDIFF_MIN))
    return np.stack(out)


def rates(det: np.ndarray, tru: np.ndarray) -> dict:
    tp = int((det & tru).sum())
    fn = int((~det & tru).sum())
    fp = int((det & ~tru).sum())
    tn = int((~det & ~tru).sum())
    return {"tp": tp, "fn": fn, "fp": fp, "tn": tn,
            "det": tp / (tp + fn) if tp + fn else None, "fa": fp / (fp + tn) if fp + tn else None}


def measure() -> list[dict]:
    rows = []
    model = Opc()
    for name, scenes in sequences().items():
        rs = [render(s) for s in scenes]
        rgb = np.stack([r.rgb12 for r in rs])
        tru = truth(scenes, rs)
        frames = pack_rgb(rgb)
        opc = model.marks(frames)[1:, :, ::SLOT_W].astype(bool)
        raw = model.moving(frames)[1:]
        rows.append({"sequence": name, "truth": int(tru.sum()), "slots": int(tru.size),
                     "opc": rates(opc, tru), "opc_raw": rates(raw, tru),
                     "absdiff": rates(absdiff_slots(rgb), tru)})
    return rows


def _pct(v) -> str:
    return "n/a" if v is None else f"{100 * v:.1f} %"


def render_doc(rows: list[dict]) -> str:
    s = WIDTH // SLOT_W
    L = ["# OPC accuracy on rendered sequences", "",
         "Generated by `scripts/opc_accuracy.py` (`make docs`); design in "
         "[`docs/opc.md`](opc.md).", "",
         f"Per-slot detection rate (moving slots found / ground-truth moving slots) and false "
         f"alarms (slots reported moving / slots not moving) over frames 1..{FRAMES - 1} of each "
         f"sequence ({FRAMES} frames, {WIDTH}x{HEIGHT}, {s} x {HEIGHT} slots of {SLOT_W} "
         f"pixels a frame). Scene: `models.render.default_scene` (three robots on the carpet, "
         f"light gradient, cast shadows, read noise sigma 6 DN + shot noise), new noise seed "
         f"every frame.", "",
         f"- **OPC**: `models.opc.Opc()` with the defaults (K = {DEFAULTS['k']}, every band "
         f"[{DEFAULTS['bands'][0][0]}, {DEFAULTS['bands'][0][1]}]), the output marks after the "
         "three-line filter; **OPC raw**: the moving slots before that filter.",
         f"- **absdiff**: OpenCV `absdiff` of consecutive 12-bit RGB frames, the largest colour "
         f"difference thresholded at {ABSDIFF_THR} DN (`cv2.threshold`), a slot moving when "
         f"at least {ABSDIFF_MIN} of its pixels pass.",
         f"- **Ground truth**: a slot moves when the noiseless image differs by more than "
         f"{TRUTH_THR:.0%} of full scale at one of its pixels from the previous frame's robots "
         "rendered under the current lighting (a lighting change alone is no motion).", "",
         "| sequence | true moving slots | OPC detection | OPC false alarms | OPC raw detection "
         "| OPC raw false alarms | absdiff detection | absdiff false alarms |",
         "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        o, w, a = r["opc"], r["opc_raw"], r["absdiff"]
        L.append(f"| {r['sequence']} | {r['truth']} of {r['slots']} | {_pct(o['det'])} | "
                 f"{_pct(o['fa'])} ({o['fp']}) | {_pct(w['det'])} | {_pct(w['fa'])} ({w['fp']}) "
                 f"| {_pct(a['det'])} | {_pct(a['fa'])} ({a['fp']}) |")
    page = (WIDTH // SLOT_W) * HEIGHT * 15
    frame = WIDTH * HEIGHT * 36
    L += ["", "False alarms in brackets: the count of slots.", "",
          "Memory each detector needs:", "",
          "| | this size | 1280x1024 |", "|---|---:|---:|",
          f"| OPC page (5-bit slot values, R, G, B) | {page:,} bits | 614,400 bits |",
          f"| absdiff: the previous 12-bit RGB frame | {frame:,} bits | 47,185,920 bits |",
          f"| two full pages, as Yu 2011 counts the conventional design | {2 * frame:,} bits "
          "| 94,371,840 bits |", "",
          "The person-sized blob: a dark cylinder 44 cm wide and 120 cm high "
          f"(`scripts/opc_accuracy.py` PERSON) beside the robots, at y = "
          f"{', '.join(f'{v:g}' for v in PERSON_Y_CM[:FRAMES])} cm (the camera is at -150 cm): "
          "towards the camera, then away. RTL == model on every sequence: "
          "`tests/test_opc.py` (small frames on both simulators, 1280x1024 on Verilator).",
          ""]
    return "\n".join(L)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--print", action="store_true", help="print the doc, write nothing")
    a = ap.parse_args(argv)
    text = render_doc(measure())
    if a.print:
        print(text)
        return 0
    DOC.write_text(stamped("docs/opc_accuracy.md", text))
    print(f"wrote {DOC.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
