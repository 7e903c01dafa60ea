"""rtl/stream_window.v alone as a pipeline stage (tb/window/tb_window_kit.v, tests/test_window.py
on the kit): models/window.py's neighbourhood and clocks as a :class:`models.pipeline.Stage`.
A module of its own so that models/window.py, an input of many generated docs, stays as it is.
"""
from __future__ import annotations

import numpy as np

from models.pipeline import Field, Stage, as_frames
from models.window import check_vblank, neighbourhood, window_clocks


class Window(Stage):
    """rtl/stream_window.v alone as a pipeline stage (tb/window/tb_window_kit.v): every
    element of the border-resolved neighbourhood of each centre, on the clock the consuming
    register takes it (:func:`window_clocks`). Fields most significant first, as w_data packs
    them: element (i, j) at bits [(i*cols + j)*data_w +: data_w], so ``e<ROWS*COLS-1>`` first
    and ``e0`` (the top-left) last."""

    name = "stream_window"

    def __init__(self, rows=5, cols=5, border="constant", value=1, data_w=1):
        self.rows, self.cols, self.data_w = int(rows), int(cols), int(data_w)
        self.border, self.value = border, int(value)
        self.in_bits = self.data_w
        self.out_fields = tuple(Field(f"e{e}", self.data_w)
                                for e in reversed(range(self.rows * self.cols)))

    def args(self):
        return {"rows": self.rows, "cols": self.cols, "border": self.border,
                "value": self.value, "data_w": self.data_w}

    def values(self, frames):
        out = []
        for fr in as_frames(frames):
            nb = neighbourhood(fr, self.rows, self.cols, self.border, self.value)
            out.append(nb.reshape(fr.shape + (-1,))[..., ::-1])
        return np.stack(out).astype(np.int64)

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        _, h, w = c.shape
        return np.stack([window_clocks(fr, w, h, self.rows, self.cols).reshape(h, w)
                         for fr in c])

    def check_timing(self, in_clocks):
        c = np.asarray(in_clocks)
        check_vblank(c, c.shape[-1], self.rows, self.cols, "stream_window")


__all__ = ["Window"]
