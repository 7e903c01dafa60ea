"""rtl/pixel_fifo.v on its own bench (issue 13: its hold between pops was seen by no test):
tb/units/tb_pixel_fifo.v on the kit's video harness, one request {push, pop, data} a sample,
{err_o, rd_data_o} scored after every sample's clock, values and clocks, on both simulators,
against tb/units/models.py PixelFifoUnit (a deque with the header's rules). Seeded idle
clocks (no request) fall between the samples, so rd_data_o must hold across idle clocks and
across sampled clocks without a pop; the vectors run the buffer through empty, full (256
samples), push and pop on the same clock at 0, 1 and full, and end with one refused request
(a push into the full buffer, a pop from the empty one) after which err_o stays up.
"""
from __future__ import annotations

import numpy as np
import pytest

from models.stream import Stimulus
from tb.units import models as U
from tests.budget import icarus_sample
from tests.test_units import TOPS, play, top

TOPS.setdefault("pixel_fifo", top("pixel_fifo"))
DEPTH = 1 << 8
N = 12 * 128                      # vectors: 12 lines of the units' 128-column frame


def fifo_vectors(ending: str, seed: int = 1) -> np.ndarray:
    """Requests (push, pop, data) through the phases named in the module doc; ``ending``:
    "full" (a push into the full buffer) or "empty" (a pop, with a push, from the empty
    one), then requests until N (err stays up; the buffer keeps working)."""
    rng = np.random.default_rng(seed)
    reqs: list[tuple[int, int]] = []
    held = 0

    def req(p: int, q: int) -> None:
        nonlocal held
        pop_ok = q and held > 0
        push_ok = p and held < DEPTH
        held += int(push_ok) - int(pop_ok)
        reqs.append((p, q))

    req(1, 0)
    req(0, 0)
    req(1, 1)                                  # push and pop at 1: the first sample out
    for _ in range(300):                       # random, pops with gaps between them
        req(int(rng.random() < 0.5), int(held > 0 and rng.random() < 0.3))
    while held < DEPTH:                        # fill to full, with gaps
        req(1, 0) if rng.random() < 0.8 else req(0, 0)
    req(0, 1)                                  # 255
    req(1, 1)                                  # push and pop at 255: stays
    req(1, 0)                                  # full again
    while held:                                # drain with gaps
        req(0, 1) if rng.random() < 0.6 else req(0, 0)
    req(1, 0)
    req(0, 1)                                  # empty again
    if ending == "full":
        while held < DEPTH:
            req(1, 0)
        req(1, 1)                              # refused push (a pop on the same clock)
    else:
        req(1, 1)                              # refused pop, the push stored
    while len(reqs) < N:
        req(int(rng.random() < 0.5), int(rng.random() < 0.4))
    assert len(reqs) == N, len(reqs)
    p, q = np.array(reqs[:N]).T
    data = rng.integers(0, 1 << 36, N, dtype=np.int64)
    return U.pack([p, q, data], [1, 1, 36])


def test_vectors_reach_every_boundary():
    """On the model: the refused request is the last phase's (err rises there and stays),
    rd_data changes only on a clock with a pop, and most clocks have none."""
    for ending in ("full", "empty"):
        v = fifo_vectors(ending)
        out = U.PixelFifoUnit().values(v.reshape(1, 12, 128))[0].reshape(-1, 2)
        err = out[:, 0]
        first = int(np.argmax(err))
        assert err[first] == 1 and err[first:].all() and not err[:first].any()
        p, q, _ = U.unpack(v, [1, 1, 36])
        assert (p[first], q[first]) == (1, 1) and first > 2 * DEPTH
        changes = np.nonzero(np.diff(out[:, 1]))[0] + 1
        assert changes.size > 100 and q[changes].all()
        assert (q == 0).sum() > N // 2


@pytest.mark.parametrize("ending", icarus_sample(["full", "empty"], ["full"]))
def test_rtl_every_clock(sim, tmp_path, ending):
    stim = Stimulus(idle_thr=Stimulus.idle_probability(0.3), idle_max=3, seed=17)
    play(sim, "pixel_fifo", U.PixelFifoUnit(), fifo_vectors(ending), tmp_path,
         icarus_every=1, stim=stim)
