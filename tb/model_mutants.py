"""Hand-written model mutants (issue 13): realistic bugs planted one at a time in the golden
models, each run against the model's *independent* checks only -- OpenCV / scikit-image /
scipy, math and exact-integer references, rules written out in the tests, hand-worked values --
never RTL against model (that comparison cannot tell a model bug the RTL shares). A mutant the
independent checks do not catch is a hole: a bug made in the model and the RTL together would
pass. ``scripts/mutate.py --models`` runs the list and writes the section of docs/mutation.md.

How a mutant is planted: this module is also a pytest plugin (``-p tb.model_mutants``). With
``UBIBOT_MODEL_MUTANT=<name>`` it reads the mutant's model file, replaces its ``old`` text
(which must occur exactly once: a stale entry is an error, not a survivor) by ``new``, and
installs the result as the module (``sys.modules``) when the plugin is imported, before
any conftest or test module imports the model. Without the
variable it does nothing.

The tests of a mutant: the model test files named, with every simulator-parametrized test
deselected (``-k "not icarus and not verilator"``) and the slow ones left out (``-m "not
slow"``); what remains compares the model with independent truths only.
"""
from __future__ import annotations

import importlib.util
import os
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENV = "UBIBOT_MODEL_MUTANT"
DESELECT = "not icarus and not verilator"


@dataclass(frozen=True)
class ModelMutant:
    name: str
    module: str            # models.<x>
    old: str               # text in models/<x>.py, exactly once
    new: str
    what: str              # the bug, in words
    tests: tuple[str, ...]  # test files (independent checks only, see DESELECT)

    @property
    def path(self) -> Path:
        return ROOT / (self.module.replace(".", "/") + ".py")


MUTANTS: tuple[ModelMutant, ...] = (
    ModelMutant("demosaic_bilinear_rounds", "models.demosaic",
                "return (P(-1, 0) + P(1, 0) + P(0, -1) + P(0, 1)) >> 2",
                "return (P(-1, 0) + P(1, 0) + P(0, -1) + P(0, 1) + 2) >> 2",
                "bilinear green at R/B rounds the 4-sum (+2) instead of truncating",
                ("tests/test_demosaic_model.py",)),
    ModelMutant("demosaic_bilinear_diag_rounds", "models.demosaic",
                "return (P(-1, -1) + P(-1, 1) + P(1, -1) + P(1, 1)) >> 2",
                "return (P(-1, -1) + P(-1, 1) + P(1, -1) + P(1, 1) + 2) >> 2",
                "bilinear diagonal colour at R/B rounds instead of truncating",
                ("tests/test_demosaic_model.py",)),
    ModelMutant("demosaic_linear_pair_rounds", "models.demosaic",
                "return (P(0, -1) + P(0, 1)) >> 1",
                "return (P(0, -1) + P(0, 1) + 1) >> 1",
                "linear / bilinear left-right pair rounds its half up",
                ("tests/test_demosaic_model.py",)),
    ModelMutant("demosaic_malvar_no_round", "models.demosaic",
                "return np.clip((v + 8) >> 4, 0, MAX_VALUE)",
                "return np.clip(v >> 4, 0, MAX_VALUE)",
                "Malvar's sixteenths truncate instead of rounding (+8)",
                ("tests/test_demosaic_model.py",)),
    ModelMutant("ppir_root_rounds_b_half_up", "models.ppir",
                "return max(a, a - (a >> 3) + (b >> 1))",
                "return max(a, a - (a >> 3) + ((b + 1) >> 1))",
                "PPIR's shift-add root takes b/2 rounded up",
                ("tests/test_ppir.py",)),
    ModelMutant("ppir_root_rounds_a_eighth_up", "models.ppir",
                "return max(a, a - (a >> 3) + (b >> 1))",
                "return max(a, a - ((a + 7) >> 3) + (b >> 1))",
                "PPIR's shift-add root takes a/8 rounded up",
                ("tests/test_ppir.py",)),
    ModelMutant("colour_disc_strong_strict", "models.colour_disc",
                "strong = xc >= lc", "strong = xc > lc",
                "colour_disc: a band's strong test X >= L made strict (off by one at L)",
                ("tests/test_colour_disc.py",)),
    ModelMutant("colour_disc_weak_inclusive", "models.colour_disc",
                "weak = ~strong & (xc + t > lc)", "weak = ~strong & (xc + t >= lc)",
                "colour_disc: the weak test X + t > L made inclusive (off by one)",
                ("tests/test_colour_disc.py",)),
    ModelMutant("grayscale_truncates", "models.grayscale",
                "return np.minimum((s + (1 << (sh - 1))) >> sh, (1 << grey_bits) - 1)",
                "return np.minimum(s >> sh, (1 << grey_bits) - 1)",
                "grayscale truncates instead of rounding half up",
                ("tests/test_grayscale.py",)),
    ModelMutant("threshold_strict", "models.threshold",
                "return (np.asarray(values, np.int64) >= int(level)).astype(np.int64)",
                "return (np.asarray(values, np.int64) > int(level)).astype(np.int64)",
                "threshold f >= T made f > T",
                ("tests/test_threshold.py",)),
    ModelMutant("sobel_isqrt_rounds", "models.sobel",
                "r += ((r + 1) * (r + 1) <= v)",
                "r += ((r + 1) * (r + 1) <= v) | (v - r * r > r)",
                "sobel's exact root rounds to nearest instead of flooring",
                ("tests/test_sobel.py",)),
    ModelMutant("erosion_square_element", "models.erosion",
                "return nb[..., DIAMOND].min(axis=-1)",
                "return nb.reshape(nb.shape[:-2] + (-1,)).min(axis=-1)",
                "erosion with the 5x5 square instead of the diamond",
                ("tests/test_erosion.py",)),
    ModelMutant("erosion_zero_border", "models.erosion",
                'ROWS, COLS, "constant", 1)', 'ROWS, COLS, "constant", 0)',
                "erosion pads the frame with 0 instead of 1",
                ("tests/test_erosion.py",)),
    ModelMutant("noise_filter_two_of_three", "models.noise_filter",
                "v = nb[..., 0] & nb[..., 1] & nb[..., 2]",
                "v = nb[..., 0] & nb[..., 1] | nb[..., 1] & nb[..., 2]",
                "noise filter keeps a mark with two of its three rows instead of all three",
                ("tests/test_noise_filter.py",)),
    ModelMutant("opc_band_exclusive", "models.opc",
                "ones = (c >= lo) & (c <= hi)", "ones = (c >= lo) & (c < hi)",
                "OPC's colour band excludes its upper bound",
                ("tests/test_opc.py",)),
    ModelMutant("opc_k_strict", "models.opc",
                "((n != o) & (np.abs(n - o) >= k))", "((n != o) & (np.abs(n - o) > k))",
                "OPC's slot comparison |n - o| >= K made strict",
                ("tests/test_opc.py",)),
    ModelMutant("hough_vmin_strict", "models.hough_circle",
                "return ((v >= vmin) & (v >= nb.max(axis=(-2, -1)))).astype(np.int64)",
                "return ((v > vmin) & (v >= nb.max(axis=(-2, -1)))).astype(np.int64)",
                "Hough peak needs votes > VMIN instead of >= VMIN",
                ("tests/test_hough_circle.py",)),
    ModelMutant("hough_ties_dropped", "models.hough_circle",
                "return ((v >= vmin) & (v >= nb.max(axis=(-2, -1)))).astype(np.int64)",
                "return ((v >= vmin) & (v > nb.max(axis=(-2, -1)))).astype(np.int64)",
                "Hough non-maximum suppression drops ties (plateaus) instead of keeping them",
                ("tests/test_hough_circle.py",)),
    ModelMutant("sbala_lut_threshold_moved", "models.sbala",
                "LUT_THRESH = [6, 13, 22,", "LUT_THRESH = [6, 13, 23,",
                "SBALA's slope LUT: one threshold moved by one (22 -> 23)",
                ("tests/test_sbala.py", "tests/test_units.py")),
    ModelMutant("sbala_table_entry_flipped", "models.sbala",
                "(1, 1, 1): (L, R, R, L),", "(1, 1, 1): (L, R, L, L),",
                "SBALA's Table 6.2: one rule entry flipped",
                ("tests/test_sbala.py", "tests/test_units.py")),
)

BY_NAME = {m.name: m for m in MUTANTS}


def plant(m: ModelMutant) -> None:
    """Install ``m``'s mutated module in ``sys.modules`` (and on its package)."""
    src = m.path.read_text()
    n = src.count(m.old)
    if n != 1:
        raise RuntimeError(f"model mutant {m.name}: {m.path.relative_to(ROOT)} holds its text "
                           f"{n} times, not once (stale list: tb/model_mutants.py)")
    spec = importlib.util.spec_from_file_location(m.module, m.path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[m.module] = mod
    exec(compile(src.replace(m.old, m.new), str(m.path), "exec"), mod.__dict__)
    pkg, _, leaf = m.module.rpartition(".")
    if pkg:
        setattr(importlib.import_module(pkg), leaf, mod)


def _plant_from_env() -> None:
    name = os.environ.get(ENV)
    if not name:
        return
    if name not in BY_NAME:
        raise RuntimeError(f"{ENV}={name!r}: not a model mutant (tb/model_mutants.py)")
    plant(BY_NAME[name])


# as a plugin (-p tb.model_mutants) this module is imported before any conftest or test
# module, so the mutated model is the one every later import finds
_plant_from_env()
