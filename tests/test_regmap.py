"""rtl/regmap.v on its own bench (issue 13: the monitor bench reads only the colour_disc and
overlay words, so a fault in any other word, or in a bit outside a register's field, went
unseen): tb/units/tb_regmap.v on the kit's video harness, one request {we, frame, wr_addr,
wr_data, rd_addr} a sample, both banks' word rd_addr scored after every sample's clock,
values and clocks, on both simulators, against tb/units/models.py RegmapUnit (the header's
rules on the table's reset image and masks). The vectors read every word before any write
(the reset image), then write random data to random addresses (every address of the map,
holes and the addresses past it included), strobe the frame at random (a write on the frame
clock itself too), and sweep rd_addr over every word again and again; seeded idle clocks
fall between the samples.
"""
from __future__ import annotations

import numpy as np

from models import regmap as mr
from models.stream import Stimulus
from tb.units import models as U
from tests.test_units import TOPS, play, top

TOPS.setdefault("regmap", top("regmap"))
N = 24 * 128                      # vectors: 24 lines of the units' 128-column frame
READ_SPAN = mr.N_WORDS + 4        # rd_addr sweeps 0 .. N_WORDS + 3 (the last 4: no word)


def regmap_vectors(seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    k = np.arange(N)
    ra = k % READ_SPAN
    we = (rng.random(N) < 0.5).astype(np.int64)
    fr = (rng.random(N) < 0.08).astype(np.int64)
    we[:READ_SPAN] = 0                                  # the reset image, read first
    fr[:READ_SPAN] = 0
    wa = rng.integers(0, mr.N_WORDS + 8, N)
    wa[rng.random(N) < 0.02] = 255
    wd = rng.integers(0, 1 << 32, N, dtype=np.int64)
    wd[rng.random(N) < 0.1] = (1 << 32) - 1             # every bit, masked
    return U.pack([we, fr, wa, wd, ra], [1, 1, 8, 32, 8])


def test_vectors_touch_every_word_and_bit():
    """On the model: every word is written, every bit of each word's mask is seen both 0 and
    1 in the active bank at a read of that word, and the reset image is read whole first."""
    v = regmap_vectors()
    unit = U.RegmapUnit()
    out = unit.values(v.reshape(1, 24, 128))[0].reshape(-1, 2)
    we, fr, wa, _, ra = U.unpack(v, [1, 1, 8, 32, 8])
    assert set(wa[we == 1].tolist()) >= set(range(mr.N_WORDS))
    assert [int(out[a, 0]) for a in range(mr.N_WORDS)] == unit.reset
    for a in range(mr.N_WORDS):
        seen = out[ra == a, 0]
        ones = np.bitwise_or.reduce(seen) if seen.size else 0
        zeros = np.bitwise_or.reduce(~seen & 0xFFFFFFFF) if seen.size else 0
        assert ones == unit.masks[a] and zeros & unit.masks[a] == unit.masks[a], a
    assert ((we == 1) & (fr == 1)).sum() > 50


def test_rtl_every_word(sim, tmp_path):
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.2), idle_max=3, seed=19)
    play(sim, "regmap", U.RegmapUnit(), regmap_vectors(), tmp_path, icarus_every=1, stim=stim)
