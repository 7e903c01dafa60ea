"""Reference frames: stored outputs of the renderer and the demosaic models, for regression.

The RTL is compared with the models live, clock for clock; the reference frames catch the other
kind of change, a model (and maybe the RTL with it) that starts giving different frames. They
are in ``tests/reference/video.npz``:

* ``bayer_<P>``: the default scene rendered at 48x32 (seed 3), mosaiced in phase P;
* ``rgb_<P>_<algo>``: the demosaic model's output on it, every phase and algorithm;
* ``clocks_<algo>``: the clock of every output pixel for a fixed camera schedule (fv_pre 4,
  hblank 16, first clock 100).

``tests/test_reference.py`` recomputes them from the models and runs the RTL on the stored
inputs.

The tracking chain's rendered scenes (tb/scenes.py) are in ``tests/reference/scenes.npz``,
per scene ``<name>_bayer`` (the rendered frames), ``<name>_marks`` (the tracker's input
marks, {green, blue}), ``<name>_records`` (frame, robot, field: the fields of
tb.scenes.RECORD_FIELDS) and ``<name>_ppir`` (frame, follower, Rv Rh Rs Rc; -1: no result),
each scene played from reset; tests/test_scenes.py checks the models and the RTL of both
simulators against them.

Both files are regenerated only by ``make reference`` (``python -m tb.reference --write``),
which prints what changed: which file and arrays, how many values, and the first differing
(row, column, channel) with its old and new value.
"""
from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "reference" / "video.npz"
SCENES = ROOT / "tests" / "reference" / "scenes.npz"
W, H, SEED = 48, 32, 3
CLOCK_TIMING = {"fv_pre": 4, "hblank": 16}
FIRST_CLOCK = 100


def compute() -> dict[str, np.ndarray]:
    """Every reference array, computed now from the models."""
    from models.bayer import PATTERNS
    from models.demosaic import ALGOS, demosaic, output_clocks
    from models.render import render_default_scene
    from models.stream import CAM_RX_LATENCY, CameraTiming, pixel_clocks

    scene = render_default_scene(W, H, seed=SEED)
    out: dict[str, np.ndarray] = {}
    for p in PATTERNS:
        raw = scene.bayer(p).astype(np.uint16)
        out[f"bayer_{p}"] = raw
        for a in ALGOS:
            out[f"rgb_{p}_{a}"] = demosaic(raw, p, a).astype(np.uint16)
    in_clk = pixel_clocks(W, H, CameraTiming(**CLOCK_TIMING), 1, FIRST_CLOCK)[0] + CAM_RX_LATENCY
    for a in ALGOS:
        out[f"clocks_{a}"] = output_clocks(in_clk, W, H, a).reshape(H, W).astype(np.int64)
    return out


def compute_scenes() -> dict[str, np.ndarray]:
    """The tracking chain's scene outputs (tb/scenes.py), computed now from the models."""
    from tb import scenes
    out: dict[str, np.ndarray] = {}
    for c in scenes.cases():
        for k, v in scenes.model_outputs(c).items():
            out[f"{c.name}_{k}"] = v
    return out


FILES = {REFERENCE: compute, SCENES: compute_scenes}     # every reference file, its arrays


def load(path: Path = REFERENCE) -> dict[str, np.ndarray]:
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist; create it with 'make reference'")
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


# the axes of the scene arrays (by name suffix; the demosaic frames are row, column, channel)
SCENE_AXES = {"_bayer": ("frame", "row", "column"), "_marks": ("frame", "row", "column"),
              "_records": ("frame", "robot", "field"), "_ppir": ("frame", "follower", "value")}


def _where(shape: tuple[int, ...], flat: int, key: str = "") -> str:
    idx = np.unravel_index(flat, shape)
    names = next((v for k, v in SCENE_AXES.items() if key.endswith(k)), None)
    if names is None or len(names) != len(shape):
        names = ("row", "column", "channel")[:len(shape)] if len(shape) <= 3 else \
            tuple(f"axis{i}" for i in range(len(shape)))
    out = " ".join(f"{n} {int(i)}" for n, i in zip(names, idx))
    if key.endswith("_records"):
        from tb.scenes import RECORD_FIELDS
        out += f" ({RECORD_FIELDS[int(idx[-1])]})"
    elif key.endswith("_ppir"):
        out += f" ({('Rv', 'Rh', 'Rs', 'Rc')[int(idx[-1])]})"
    return out


def diff(old: dict[str, np.ndarray], new: dict[str, np.ndarray]) -> list[str]:
    """One line per array that is new, gone or different (empty: identical)."""
    lines = []
    for k in sorted(set(old) | set(new)):
        if k not in old:
            lines.append(f"{k}: new, shape {new[k].shape} {new[k].dtype}")
        elif k not in new:
            lines.append(f"{k}: no longer produced")
        elif old[k].shape != new[k].shape or old[k].dtype != new[k].dtype:
            lines.append(f"{k}: shape/type {old[k].shape} {old[k].dtype} -> "
                         f"{new[k].shape} {new[k].dtype}")
        else:
            bad = np.flatnonzero(old[k] != new[k])
            if bad.size:
                f = int(bad[0])
                lines.append(f"{k}: {bad.size} of {old[k].size} values differ; first at "
                             f"{_where(old[k].shape, f, k)}: {old[k].flat[f]} -> {new[k].flat[f]}")
    return lines


def save(arrays: dict[str, np.ndarray], path: Path = REFERENCE) -> None:
    from models.stream import atomic_write
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    atomic_write(path, buf.getvalue())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Check (default) or regenerate (--write) the "
                                 "reference frames in tests/reference/, printing what changed.")
    ap.add_argument("--write", action="store_true", help="store the newly computed frames")
    a = ap.parse_args(argv)
    rc = 0
    for path, make in FILES.items():
        name = path.relative_to(ROOT)
        new = make()
        old = load(path) if path.exists() else {}
        changes = diff(old, new)
        for line in changes:
            print(f"{name}: {line}")
        if not changes:
            print(f"{name}: {len(new)} arrays, all unchanged")
        elif a.write:
            save(new, path)
            print(f"wrote {name} ({len(changes)} arrays changed)")
        else:
            print(f"{len(changes)} arrays differ from {name}; 'make reference' stores the "
                  "new ones")
            rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
