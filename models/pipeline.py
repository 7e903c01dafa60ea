"""The model protocol of the video pipeline: one :class:`Stage` per stream core, chains of them.

Every golden model of a stream core is a :class:`Stage`. A stage

* states the HDL parameters of its RTL instance (:meth:`Stage.hdl_params`),
* names and sizes its output fields (:attr:`Stage.out_fields`, most significant first, as the
  monitor packs them) and its input width (:attr:`Stage.in_bits`),
* computes its output values from its input frames (:meth:`Stage.values`: the input stream's
  samples ``(F, H, W)``, one integer each as on ``s_data`` -> ``(F, H, W, C)``, one channel
  per output field; a chain hands the next stage :meth:`Stage.pack` of them),
* computes the clock of every output from the clocks its inputs were taken on
  (:meth:`Stage.clocks`: ``(F, H, W)`` -> ``(F, H, W)``), and
* says whether an input schedule is legal (:meth:`Stage.check_timing`, e.g. the vertical
  blanking a window core needs to flush).

A :class:`Chain` is the composition of its stages and is itself a stage; :meth:`Chain.taps`
gives every stage boundary's expected values and clocks, so a bench scores each tap and the
report names the first stage whose output differs.

Stages are rebuilt inside the simulator's Python from :meth:`Stage.spec` (a JSON-able dict
naming the class and its arguments) by :func:`from_spec`.

Clock numbers are clk_gen's ``cycle`` at the rising edge on which the next block takes the
sample (see models/stream.py).
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass

import numpy as np

from models.stream import CAM_RX_LATENCY


@dataclass(frozen=True)
class Field:
    name: str
    width: int


def fields(*spec: tuple[str, int]) -> tuple[Field, ...]:
    return tuple(Field(n, w) for n, w in spec)


class Stage:
    """Golden model of one stream core (subclasses set name, in_bits, out_fields)."""

    name: str = "stage"
    in_bits: int = 12
    out_fields: tuple[Field, ...] = ()
    # True for a stage whose output depends on earlier frames (opc's page): its expectation
    # of a frame is computed from the group's first frame on, not from that frame alone
    stateful: bool = False

    # -- what subclasses provide
    def hdl_params(self) -> dict:
        return {}

    def values(self, frames: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def clocks(self, in_clocks: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def check_timing(self, in_clocks: np.ndarray) -> None:
        """Raise ValueError if the core cannot take inputs on these clocks ((F, H, W))."""

    def configure(self, image: dict) -> "Stage":
        """The stage as it runs a frame whose runtime register image is ``image``
        ({name: value} of models/regmap.py). A stage without runtime settings (or one built
        with its settings as HDL parameters) returns itself."""
        return self

    def configure_frames(self, images: list) -> "Stage":
        """The stage as it runs frames 0..n-1 of a run whose register images are
        ``images[i]`` (tb/test_video.py, a stateful chain with register writes). A stateful
        stage overrides it (its output depends on earlier frames' settings); a stateless one
        runs frame i as :meth:`configure` (images[i]) gives it."""
        stages = [self.configure(im) for im in images]
        if all(s is self for s in stages):
            return self
        return PerFrame(stages)

    def args(self) -> dict:
        """Constructor arguments (JSON-able) that rebuild this stage (see :meth:`spec`)."""
        return {}

    # -- derived
    @property
    def out_bits(self) -> int:
        return sum(f.width for f in self.out_fields)

    @property
    def widths(self) -> list[int]:
        return [f.width for f in self.out_fields]

    @property
    def channel_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.out_fields)

    @property
    def stages(self) -> tuple["Stage", ...]:
        return (self,)

    def spec(self) -> dict:
        cls = type(self)
        return {"model": f"{cls.__module__}:{cls.__qualname__}", "args": self.args()}

    def pack(self, values: np.ndarray) -> np.ndarray:
        """(..., C) field values -> one integer per sample, first field most significant."""
        v = np.asarray(values)
        out = None
        for i, f in enumerate(self.out_fields):
            field = v[..., i].astype(np.uint64)        # a copy: worked on in place
            field &= np.uint64((1 << f.width) - 1)
            if out is None:
                out = field
            else:
                out <<= np.uint64(f.width)
                out |= field
        return out if out is not None else np.zeros(v.shape[:-1], np.uint64)

    def taps(self, frames: np.ndarray, in_clocks: np.ndarray
             ) -> list[tuple["Stage", np.ndarray, np.ndarray]]:
        """[(stage, values, clocks)] at every stage boundary, in order (one for a stage)."""
        self.check_timing(in_clocks)
        return [(self, self.values(as_frames(frames)), self.clocks(in_clocks))]

    def __repr__(self) -> str:
        a = ", ".join(f"{k}={v!r}" for k, v in self.args().items())
        return f"{type(self).__name__}({a})"


def as_frames(frames: np.ndarray) -> np.ndarray:
    """(H, W) or (F, H, W) samples -> (F, H, W) int64."""
    f = np.asarray(frames)
    if f.ndim == 2:
        f = f[None]
    if f.ndim != 3:
        raise ValueError(f"frames must be (H, W) or (F, H, W), got shape {f.shape}")
    return f.astype(np.int64)


def unpack(words: np.ndarray, widths: list[int]) -> np.ndarray:
    """One integer per sample -> (..., C) fields, first most significant (inverse of pack)."""
    w = np.asarray(words, np.uint64)
    out = np.empty(w.shape + (len(widths),), np.int64)
    shift = sum(widths)
    for i, b in enumerate(widths):
        shift -= b
        out[..., i] = (w >> np.uint64(shift)) & np.uint64((1 << b) - 1)
    return out


class PerFrame(Stage):
    """A stateless stage configured per frame: frame i is run by ``stages[i]`` (the last one
    for later frames). Built by :meth:`Stage.configure_frames`; not a bench model itself."""

    def __init__(self, stages):
        self._per = tuple(stages)
        s = self._per[0]
        self.name, self.in_bits, self.out_fields = s.name, s.in_bits, s.out_fields

    def _of(self, i: int) -> Stage:
        return self._per[min(i, len(self._per) - 1)]

    def hdl_params(self) -> dict:
        return self._per[0].hdl_params()

    def values(self, frames):
        f = as_frames(frames)
        return np.concatenate([self._of(i).values(f[i:i + 1]) for i in range(len(f))])

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        return np.concatenate([self._of(i).clocks(c[i:i + 1]) for i in range(len(c))])

    def check_timing(self, in_clocks):
        self._per[-1].check_timing(in_clocks)


class Chain(Stage):
    """Stages in series: the output of each is the input of the next."""

    def __init__(self, *stages: Stage):
        flat: list[Stage] = []
        for s in stages:
            flat.extend(s.stages)
        if not flat:
            raise ValueError("a chain needs at least one stage")
        names = [s.name for s in flat]
        if len(set(names)) != len(names):
            raise ValueError(f"stage names must be unique in a chain (they name the taps): {names}")
        for a, b in zip(flat, flat[1:]):
            if a.out_bits != b.in_bits:
                raise ValueError(f"stage {a.name} gives {a.out_bits}-bit samples but {b.name} "
                                 f"takes {b.in_bits}")
        self._stages = tuple(flat)
        self.name = "->".join(names)
        self.in_bits = flat[0].in_bits
        self.out_fields = flat[-1].out_fields

    @property
    def stages(self) -> tuple[Stage, ...]:
        return self._stages

    @property
    def stateful(self) -> bool:
        return any(s.stateful for s in self._stages)

    def hdl_params(self) -> dict:
        out: dict = {}
        for s in self._stages:
            for k, v in s.hdl_params().items():
                if k in out and out[k] != v:
                    raise ValueError(f"HDL parameter {k} is {out[k]!r} for one stage and {v!r} "
                                     f"for {s.name}")
                out[k] = v
        return out

    def spec(self) -> dict:
        return {"chain": [s.spec() for s in self._stages]}

    def configure(self, image: dict) -> "Chain":
        return Chain(*(s.configure(image) for s in self._stages))

    def configure_frames(self, images: list) -> "Chain":
        return Chain(*(s.configure_frames(images) for s in self._stages))

    def taps(self, frames, in_clocks):
        out = []
        words, clk = as_frames(frames), np.asarray(in_clocks, np.int64)
        for s in self._stages:
            s.check_timing(clk)
            vals, clk = s.values(words), s.clocks(clk)
            words = s.pack(vals).view(np.int64)
            out.append((s, vals, clk))
        return out

    def values(self, frames):
        words = as_frames(frames)
        for s in self._stages:
            v = s.values(words)
            words = s.pack(v).view(np.int64)
        return v

    def clocks(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        for s in self._stages:
            c = s.clocks(c)
        return c

    def check_timing(self, in_clocks):
        c = np.asarray(in_clocks, np.int64)
        for s in self._stages:
            s.check_timing(c)
            c = s.clocks(c)

    def __repr__(self) -> str:
        return "Chain(" + ", ".join(map(repr, self._stages)) + ")"


def from_spec(spec: dict) -> Stage:
    """Rebuild a stage or chain from :meth:`Stage.spec`."""
    if "chain" in spec:
        return Chain(*(from_spec(s) for s in spec["chain"]))
    mod, _, qual = spec["model"].partition(":")
    obj = importlib.import_module(mod)
    for part in qual.split("."):
        obj = getattr(obj, part)
    return obj(**spec.get("args", {}))


class _PassThrough(Stage):
    """A stage that hands its samples on unchanged, LATENCY clocks later."""

    LATENCY = 0

    def __init__(self, data_bits: int = 12):
        self.data_bits = int(data_bits)
        self.in_bits = self.data_bits
        self.out_fields = (Field("data", self.data_bits),)

    def args(self) -> dict:
        return {"data_bits": self.data_bits}

    def values(self, frames):
        return as_frames(frames)[..., None]

    def clocks(self, in_clocks):
        return np.asarray(in_clocks, np.int64) + self.LATENCY


class CamRx(_PassThrough):
    """rtl/cam_rx.v: camera pins -> stream; values pass through, CAM_RX_LATENCY clocks later.

    Its input clocks are the clocks the pixels are on the camera pins."""

    name = "cam_rx"
    LATENCY = CAM_RX_LATENCY


class Source(_PassThrough):
    """The frame source in stream mode: what it sends is what the first core takes (the
    input monitor's tap when there is no cam_rx)."""

    name = "source"
