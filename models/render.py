"""Deterministic scene renderer: an overhead pinhole camera over a textured floor with round
robots carrying bull's-eye labels, rendered to 12-bit RGB and to raw Bayer frames.

Conventions
    Geometry follows :mod:`models.camera` (world cm, ``x`` right, ``y`` forward, ``z`` up,
    floor ``z = 0``; pixel ``(u, v)`` = (column, row), top-left pixel centre at ``(0, 0)``).
    A robot is a vertical cylinder of radius ``body_radius_cm`` and height ``body_height_cm``
    standing on the floor; its flat top (at ``z = body_height_cm``, the *label height*)
    carries the label: a blue disc of radius ``disc_radius_cm`` inside a green ring of outer
    radius ``ring_radius_cm``, both centred on the robot's axis, on a white top. A small black
    dot near the top's rim marks the heading (degrees, counter-clockwise from ``+x``; 90 is
    ``+y``) when the top is wide enough to hold it outside the ring.

Rendering
    Inverse ray casting: for every sub-sample of every pixel (``supersample`` x
    ``supersample`` sub-pixel grid, default 2x2) the ray through it is intersected with the
    floor, each robot's top disc and each robot's side wall; the nearest hit wins. Sub-samples
    are averaged (box filter), which anti-aliases the edges.
    What does not move is computed once per scene -- the floor's albedo for every sub-sample
    offset, the image of the bare floor and its signal and noise level in DN -- and kept in a
    bounded LRU cache (:data:`CACHE_BYTES`, 256 MB by default; a 1280x1024 scene at 2x2 with
    noise takes 110 MB); a frame then re-casts only the pixel boxes its robots and their
    shadows can touch, and adds the noise (drawn on a second thread meanwhile). The result
    is bit-identical to casting every pass over the whole image (the stored digests of
    ``tests/test_render_digest.py`` hold it; ``python -m models.render --write-digests``
    regenerates them, printing what changed).

Radiometry (linear, values relative to full scale 1.0 = 4095 DN)
    ``value = exposure * albedo * E * gradient + specular``, where ``E`` is the irradiance of a
    directional light plus ambient, normalised so a horizontal surface in full light has
    ``E = 1``: ``E = ambient + (1 - ambient) * max(0, n.L) / sin(elevation) * lit``;
    ``lit = 1 - shadow`` inside a robot's cast shadow on the floor, else 1 (robots do not
    shadow each other's tops unless ``Scene.top_shadows``: then a robot's shadow also falls
    on the tops of robots lower than it, with the same ``lit``). ``gradient`` is an
    image-space illumination ramp, ``1 + light_gradient * (s - 0.5)`` with ``s`` from 0 to 1
    across the image along the direction ``gradient_deg`` (0: increasing to the right, 90:
    increasing downwards).
    ``specular`` is a Phong lobe ``specular * max(0, R.V)^shininess`` (white) on the robots'
    glossy tops (labels included), where ``R`` mirrors the direction to a *lamp* (a point
    light at ``lamp_xyz_cm``, by default ``lamp_distance_cm`` from the world origin along the
    light direction) and ``V`` points to the camera; with the default high shininess the
    highlight is a blob a few cm wide around the lamp's mirror point, so it can cover part
    of a label. The diffuse light and the shadows come from the direction
    ``light_azimuth_deg`` (direction *towards* the light, counter-clockwise from ``+x``) at
    ``light_elevation_deg``.
    Sensor noise is added in 12-bit DN to every colour sample: Gaussian with variance
    ``noise_sigma**2 + shot_noise * value_dn``; the result is rounded and clipped to
    ``0..4095``. ``Render.bayer(pattern)`` samples the noisy 12-bit RGB image through the
    colour filter array (:func:`models.bayer.mosaic`), so all four phases see the same
    scene and noise.

Determinism
    ``Scene.texture_seed`` fixes the floor texture (keep it constant over the frames of a
    sequence); ``Scene.seed`` fixes the sensor noise. Same scene and seeds give bit-identical
    output.

Ground truth (``Render.truth``, one :class:`LabelTruth` per robot)
    Coverage fractions (0..1, from the sub-samples, occlusion included) and masks
    (coverage >= 0.5) of the blue disc and of the green ring (annulus only), the projection
    of the label centre, and the exact projected bounding boxes of the disc and of the ring
    (:meth:`models.camera.Camera.disc_extent`, occlusion *not* included): width
    ``x' = umax - umin`` along ``u``, length ``y' = vmax - vmin`` along ``v``.

User images
    :func:`mosaic_image` mosaics any RGB image into 12-bit Bayer; 8-bit samples are scaled
    by ``<< 4`` (0..255 -> 0..4080).
"""
from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from models.bayer import MAX_VALUE, cfa_channels, mosaic, pattern_index
from models.camera import Camera, DiscExtent

__all__ = ["Robot", "Scene", "LabelTruth", "Render", "render", "mosaic_image",
           "render_default_scene", "default_scene", "COLOURS", "FLOORS", "clear_cache",
           "cache_bytes"]

# Linear reflectances (R, G, B).
COLOURS: dict[str, tuple[float, float, float]] = {
    "green": (0.12, 0.52, 0.17),        # label ring: clearly green
    "blue": (0.09, 0.20, 0.62),         # label disc: clearly blue
    "top": (0.78, 0.78, 0.74),          # robot top outside the label (white plastic)
    "side": (0.20, 0.20, 0.23),         # robot side wall (dark grey)
    "marker": (0.04, 0.04, 0.04),       # heading dot
    "carpet": (0.13, 0.33, 0.31),       # bluish-green carpet: G ~ B, the hard case
    "wood": (0.52, 0.33, 0.17),
    "grey": (0.38, 0.38, 0.38),
    "checker_dark": (0.14, 0.14, 0.14),
    "checker_light": (0.62, 0.62, 0.62),
    "wall": (0.30, 0.30, 0.30),         # rays that miss the floor (above the horizon)
}
FLOORS = ("carpet", "wood", "grey", "checker")


@dataclass(frozen=True)
class Robot:
    """A round robot at floor position ``(x_cm, y_cm)`` (its axis), heading in degrees
    counter-clockwise from ``+x``. The label lies on its top at ``z = body_height_cm``."""
    x_cm: float
    y_cm: float
    heading_deg: float = 90.0
    body_radius_cm: float = 7.5
    body_height_cm: float = 12.0
    ring_radius_cm: float = 5.0
    disc_radius_cm: float = 3.0

    def __post_init__(self) -> None:
        if not (0 < self.disc_radius_cm < self.ring_radius_cm <= self.body_radius_cm):
            raise ValueError("need 0 < disc_radius_cm < ring_radius_cm <= body_radius_cm")
        if self.body_height_cm <= 0:
            raise ValueError("body_height_cm must be positive")

    @property
    def label_centre(self) -> np.ndarray:
        """World coordinates (cm) of the label centre, shape (3,)."""
        return np.array([self.x_cm, self.y_cm, self.body_height_cm])


@dataclass(frozen=True)
class Scene:
    """Everything :func:`render` needs. See the module docstring for the radiometry.

    ``floor``: one of :data:`FLOORS`. ``light_gradient``: fractional illumination change
    across the image (0 = none, 0.4 = from 0.8 to 1.2). ``shadow``: depth of the robots' cast
    shadows on the floor (0 = none, 1 = no direct light). ``specular``: peak of the specular
    highlight on the robot tops (fraction of full scale; ``shininess``, ``lamp_xyz_cm``,
    ``lamp_distance_cm`` shape and place it). ``noise_sigma``: Gaussian read noise
    in 12-bit DN. ``shot_noise``: extra variance per DN of signal. ``exposure``: full-scale
    fraction reached by a white surface in full light. ``supersample``: sub-samples per pixel
    side (1, 2, 3...). ``top_shadows``: a taller robot's cast shadow also falls on the tops
    (labels) of lower robots (off by default: tops are then always in full light)."""
    camera: Camera
    robots: Sequence[Robot] = ()
    floor: str = "carpet"
    light_gradient: float = 0.0
    gradient_deg: float = 0.0
    shadow: float = 0.0
    specular: float = 0.0
    shininess: float = 1500.0
    lamp_xyz_cm: tuple[float, float, float] | None = None
    lamp_distance_cm: float = 250.0
    light_azimuth_deg: float = 90.0
    light_elevation_deg: float = 55.0
    ambient: float = 0.4
    exposure: float = 0.85
    noise_sigma: float = 0.0
    shot_noise: float = 0.0
    supersample: int = 2
    seed: int = 0
    texture_seed: int = 0
    top_shadows: bool = False

    def __post_init__(self) -> None:
        if self.floor not in FLOORS:
            raise ValueError(f"unknown floor {self.floor!r}; expected one of {FLOORS}")
        if int(self.supersample) < 1:
            raise ValueError("supersample must be >= 1")
        if not 0.0 < self.light_elevation_deg <= 90.0:
            raise ValueError("light_elevation_deg must be in (0, 90]")


@dataclass
class LabelTruth:
    """Ground truth of one robot's label (pixels; see the module docstring)."""
    disc_coverage: np.ndarray      # (H, W) float32, 0..1, visible fraction of blue disc
    ring_coverage: np.ndarray      # (H, W) float32, 0..1, visible fraction of green ring
    centre_uv: tuple[float, float]  # projection of the label centre (NaN if behind camera)
    disc_extent: DiscExtent | None  # exact projected bbox of the blue disc
    ring_extent: DiscExtent | None  # exact projected bbox of the ring's outer circle
    in_view: bool                   # the disc's bbox lies inside the image

    @property
    def disc_mask(self) -> np.ndarray:
        """(H, W) bool: pixels at least half covered by the visible blue disc."""
        return self.disc_coverage >= 0.5

    @property
    def ring_mask(self) -> np.ndarray:
        """(H, W) bool: pixels at least half covered by the visible green ring."""
        return self.ring_coverage >= 0.5

    @property
    def width_px(self) -> float:
        """Blue-disc width ``x' = umax - umin`` (pixels, along ``u``); NaN if unknown."""
        return self.disc_extent.width if self.disc_extent else float("nan")

    @property
    def length_px(self) -> float:
        """Blue-disc length ``y' = vmax - vmin`` (pixels, along ``v``); NaN if unknown."""
        return self.disc_extent.length if self.disc_extent else float("nan")

    @property
    def box_centre_uv(self) -> tuple[float, float]:
        """Centre of the blue disc's exact projected bounding box (what the tracker's
        ``((xmin+xmax)/2, (ymin+ymax)/2)`` estimates); differs from :attr:`centre_uv` under
        perspective (by a fraction of a pixel for small labels)."""
        if self.disc_extent is None:
            return (float("nan"), float("nan"))
        return self.disc_extent.box_centre

    def mask_box(self) -> tuple[int, int, int, int] | None:
        """``(xmin, xmax, ymin, ymax)`` of :attr:`disc_mask` (inclusive pixel indices), as the
        tracker would record them; None if the mask is empty."""
        m = self.disc_mask
        cols = np.flatnonzero(m.any(axis=0))
        rows = np.flatnonzero(m.any(axis=1))
        if cols.size == 0:
            return None
        return int(cols[0]), int(cols[-1]), int(rows[0]), int(rows[-1])


@dataclass
class Render:
    """Result of :func:`render`. ``rgb``: (H, W, 3) float32 linear 0..1 with sensor noise
    (``rgb12 / 4095``); ``rgb12``: the same as uint16 12-bit DN; ``rgb_clean``: float32
    noiseless linear image (clipped to 0..1). ``truth[i]`` belongs to ``scene.robots[i]``.
    ``rgb`` and ``rgb_clean`` are made when first read (most callers only want the Bayer
    frame): ``rgb`` from ``rgb12`` as it is then, ``rgb_clean`` from ``_clean_parts``, the
    bare-floor image and the rendered rectangles; pass None for them to be made so."""
    scene: Scene
    _rgb: np.ndarray | None
    rgb12: np.ndarray
    _rgb_clean: np.ndarray | None
    truth: list[LabelTruth] = field(default_factory=list)
    _clean_parts: tuple | None = field(default=None, repr=False, compare=False)

    @property
    def rgb_clean(self) -> np.ndarray:
        if self._rgb_clean is None:
            base, patches = self._clean_parts
            clean = base.copy()
            for (r0, r1, c0, c1), patch in patches:
                clean[r0:r1, c0:c1] = patch
            self._rgb_clean, self._clean_parts = clean, None
        return self._rgb_clean

    @rgb_clean.setter
    def rgb_clean(self, value: np.ndarray) -> None:
        self._rgb_clean, self._clean_parts = value, None

    @property
    def rgb(self) -> np.ndarray:
        if self._rgb is None:
            self._rgb = np.divide(self.rgb12, np.float32(MAX_VALUE), dtype=np.float32)
        return self._rgb

    @rgb.setter
    def rgb(self, value: np.ndarray) -> None:
        self._rgb = value

    def bayer(self, pattern: str | int = "GRBG") -> np.ndarray:
        """(H, W) uint16 12-bit raw frame in the given Bayer phase (name or index)."""
        pattern_index(pattern)
        # the same samples as models.bayer.mosaic, one strided copy per site of the 2x2 cell
        src = self.rgb12
        ch = cfa_channels(2, 2, pattern)
        out = np.empty(src.shape[:2], np.uint16)
        for y in range(2):
            for x in range(2):
                out[y::2, x::2] = src[y::2, x::2, ch[y, x]]
        return out


# ---------------------------------------------------------------------------- textures
class _ValueNoise:
    """Periodic 2-D value noise on a ``period x period`` lattice, smooth (smoothstep) bilinear
    interpolation; output roughly in [-1, 1]."""

    def __init__(self, rng: np.random.Generator, period: int = 256) -> None:
        self.period = period
        self.grid = rng.uniform(-1.0, 1.0, (period, period)).astype(np.float32)
        self._padded = np.pad(self.grid, ((0, 1), (0, 1)), mode="wrap").ravel()

    def __call__(self, x: np.ndarray, y: np.ndarray, scale: float) -> np.ndarray:
        # Same arithmetic, in the same order and precision, as the straightforward
        # ``g[iy, ix] + fx * (g[iy, ix1] - g[iy, ix])`` form with ``ix1 = (ix + 1) % p``; only
        # the look-ups differ: one flat index into the lattice padded with its first row and
        # column (so ``ix + 1``, ``iy + 1`` need no wrap), and ``% p`` an ``& (p - 1)`` when p
        # is a power of two (equal for every int64 in two's complement).
        p = self.period
        xs = (x / scale).astype(np.float32)
        ys = (y / scale).astype(np.float32)
        x0 = np.floor(xs)
        y0 = np.floor(ys)
        ix = x0.astype(np.int64)
        iy = y0.astype(np.int64)
        fx = np.subtract(xs, x0, out=xs)
        fy = np.subtract(ys, y0, out=ys)
        fx = fx * fx * (3.0 - 2.0 * fx)
        fy = fy * fy * (3.0 - 2.0 * fy)
        if p & (p - 1) == 0:
            ix &= p - 1
            iy &= p - 1
        else:
            ix %= p
            iy %= p
        iy *= p + 1
        iy += ix                                  # flat index of (iy, ix) in the padded grid
        g = self._padded
        g00 = g.take(iy)
        g01 = g[1:].take(iy)
        g10 = g[p + 1:].take(iy)
        g11 = g[p + 2:].take(iy)
        g01 -= g00
        g01 *= fx
        a = np.add(g00, g01, out=g01)           # g00 + fx * (g01 - g00)
        g11 -= g10
        g11 *= fx
        b = np.add(g10, g11, out=g11)           # g10 + fx * (g11 - g10)
        b -= a
        b *= fy
        return np.add(a, b, out=b)              # a + fy * (b - a)


class _Floor:
    """Procedural floor textures in world coordinates (cm)."""

    def __init__(self, kind: str, texture_seed: int) -> None:
        self.kind = kind
        rng = np.random.default_rng([int(texture_seed), 0x5EED])
        self.n = [_ValueNoise(rng) for _ in range(4)]
        self.plank = rng.uniform(-1.0, 1.0, (64, 3)).astype(np.float32)

    def albedo(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(..., 3) float32 reflectance at floor points."""
        n = self.n
        if self.kind == "carpet":
            base = np.asarray(COLOURS["carpet"], np.float32)
            bright = 1.0 + 0.10 * n[0](x, y, 6.0) + 0.08 * n[1](x, y, 1.2) + 0.10 * n[2](x, y, 0.25)
            hue = 0.07 * n[3](x, y, 0.6)        # fibres lean greener or bluer
            out = np.empty(x.shape + (3,), np.float32)
            out[..., 0] = base[0] * bright
            out[..., 1] = base[1] * bright * (1.0 + hue)
            out[..., 2] = base[2] * bright * (1.0 - hue)
            return out
        if self.kind == "wood":
            base = np.asarray(COLOURS["wood"], np.float32)
            width = 14.0
            k = np.floor(x / width).astype(np.int64) % self.plank.shape[0]
            tint = 1.0 + 0.12 * self.plank[k]                       # per-plank tint
            warp = 1.5 * n[0](x, y, 8.0) + 0.3 * n[1](x, y, 1.0)
            grain = 0.5 + 0.5 * np.sin(2.0 * np.pi * (x + warp) / 0.9)
            shade = (1.0 - 0.18 * grain ** 3) * (1.0 + 0.05 * n[2](x, y, 0.3))
            seam = np.abs(x / width - np.round(x / width)) * width < 0.15
            shade = np.where(seam, 0.45, shade)
            return (base * tint * shade[..., None]).astype(np.float32)
        if self.kind == "grey":
            base = np.asarray(COLOURS["grey"], np.float32)
            bright = 1.0 + 0.04 * n[0](x, y, 5.0) + 0.04 * n[2](x, y, 0.3)
            return (base * bright[..., None]).astype(np.float32)
        # checker: 10 cm squares
        par = (np.floor(x / 10.0).astype(np.int64) + np.floor(y / 10.0).astype(np.int64)) & 1
        dark = np.asarray(COLOURS["checker_dark"], np.float32)
        light = np.asarray(COLOURS["checker_light"], np.float32)
        return np.where(par[..., None] == 1, light, dark).astype(np.float32)


# ---------------------------------------------------------------------------- rendering
# How a frame is made (the result is the same, bit for bit, as rendering every pass over the
# whole image; tests/test_render_digest.py holds it):
#   * per scene (camera, floor, texture, lighting, supersampling -- what does not move), kept in
#     a bounded cache: the floor albedo of every sub-sample pass, and the image the bare floor
#     gives (the passes summed and clipped), see :func:`_scene_base`;
#   * per frame: only the pixel boxes that a robot or its cast shadow can touch
#     (:func:`_image_box`, merged into disjoint rectangles) are ray-cast again, with every
#     operation of the whole-image pass applied to that rectangle's pixels; the rest of the
#     image is the bare-floor image. Then the sensor noise over the whole image.
def _image_box(cam: Camera, pts: np.ndarray, pad: int = 2) -> tuple[int, int, int, int] | None:
    """Pixel index box ``(r0, r1, c0, c1)`` (half-open) covering the projections of ``pts``;
    the whole image if any point is not in front; None if it misses the image."""
    H, W = cam.height_px, cam.width_px
    if not np.all(cam.in_front(pts)):
        return 0, H, 0, W
    uv = cam.project(pts)
    c0 = max(int(np.floor(uv[:, 0].min())) - pad, 0)
    c1 = min(int(np.ceil(uv[:, 0].max())) + pad + 1, W)
    r0 = max(int(np.floor(uv[:, 1].min())) - pad, 0)
    r1 = min(int(np.ceil(uv[:, 1].max())) + pad + 1, H)
    if c0 >= c1 or r0 >= r1:
        return None
    return r0, r1, c0, c1


def _box_corners(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> np.ndarray:
    return np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)])


def _light_dir(scene: Scene) -> np.ndarray:
    az = np.deg2rad(scene.light_azimuth_deg)
    el = np.deg2rad(scene.light_elevation_deg)
    return np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])


def _lamp(scene: Scene) -> np.ndarray:
    """World position (cm) of the lamp that makes the specular highlight."""
    if scene.lamp_xyz_cm is not None:
        return np.asarray(scene.lamp_xyz_cm, dtype=float)
    return scene.lamp_distance_cm * _light_dir(scene)


Box = tuple[int, int, int, int]
# colours by material code (see _render_pass), one float32 row per channel
_PALETTE = np.array([(0.0, 0.0, 0.0), COLOURS["blue"], COLOURS["green"], COLOURS["top"],
                     COLOURS["marker"], COLOURS["side"]], np.float32).T.copy()


def _rays(cam: Camera, du: float, dv: float, reg: Box):
    """Ray directions ``(dx, dy, dz)`` through the sub-sample ``(du, dv)`` of the pixels of
    ``reg = (r0, r1, c0, c1)``, the floor hits ``hit``, the ray parameter of the floor hit
    ``s`` (inf: none) and the floor point ``(fx, fy)`` (0 where none). Every value depends
    only on its own pixel, so a rectangle gives the same numbers as the whole image."""
    r0, r1, c0, c1 = reg
    h, w = r1 - r0, c1 - c0
    R = cam.rotation()
    C = cam.centre
    cx, cy = cam.principal_point
    f = cam.f_px
    xn = ((np.arange(c0, c1) + du - cx) / f)[None, :]
    yn = ((np.arange(r0, r1) + dv - cy) / f)[:, None]
    dx = np.broadcast_to(xn * R[0, 0] + yn * R[1, 0] + R[2, 0], (h, w))
    dy = np.broadcast_to(xn * R[0, 1] + yn * R[1, 1] + R[2, 1], (h, w))
    dz = np.broadcast_to(xn * R[0, 2] + yn * R[1, 2] + R[2, 2], (h, w))
    hit = dz < -1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(hit, -C[2] / dz, np.inf)
    fx = np.where(hit, C[0] + s * dx, 0.0)
    fy = np.where(hit, C[1] + s * dy, 0.0)
    return dx, dy, dz, hit, s, fx, fy


def _floor_colour(scene: Scene, floor: _Floor, du: float, dv: float) -> np.ndarray:
    """(H, W, 3) float32 albedo of the floor (wall colour above the horizon), one pass."""
    cam = scene.camera
    _, _, _, hit, _, fx, fy = _rays(cam, du, dv, (0, cam.height_px, 0, cam.width_px))
    colour = floor.albedo(fx, fy)
    colour[~hit] = np.asarray(COLOURS["wall"], np.float32)
    return colour


def _shadows_on(scene: Scene) -> bool:
    return bool(scene.shadow > 0 and scene.robots)


def _lit_irradiance(scene: Scene) -> np.ndarray:
    """(1, 1) float32: ``E`` of a floor pixel in full light, computed as a pass computes it."""
    irr = np.ones((1, 1), np.float32)
    if _shadows_on(scene):
        amb = scene.ambient
        irr = amb + (1.0 - amb) * irr
    return irr


def _render_pass(scene: Scene, colour: np.ndarray, du: float, dv: float, reg: Box,
                 shadow_boxes: Sequence[tuple[int, Box]], body_boxes: Sequence[tuple[int, Box]],
                 acc: np.ndarray, cov: np.ndarray) -> None:
    """Render one sub-sample offset ``(du, dv)`` (pixels) over the image rectangle ``reg``
    and add it into ``acc`` (h, w, 3) and the per-robot coverage ``cov`` (n_robots, 2, h, w)
    (0: disc, 1: ring), both of the rectangle's size. ``colour`` is the floor's albedo over
    the rectangle for this pass (modified). ``shadow_boxes`` / ``body_boxes``: ``(robot
    index, image box)`` of the cast shadows and the robots to draw, every box inside ``reg``
    (in image coordinates), in robot order."""
    cam = scene.camera
    C = cam.centre
    R0, _, C0, _ = reg
    dx, dy, dz, hit_floor, s_best, fx, fy = _rays(cam, du, dv, reg)
    h, w = hit_floor.shape
    L = _light_dir(scene)
    sin_el = L[2]
    amb = scene.ambient
    irr = np.ones((h, w), np.float32)       # E for horizontal surfaces in full light

    # --- cast shadows of the robots on the floor
    if _shadows_on(scene):
        k = L[:2] / max(L[2], 1e-6)              # horizontal drift per cm of height
        lit = np.ones((h, w), np.float32)
        for i, (r0, r1, c0, c1) in shadow_boxes:
            rb = scene.robots[i]
            r0, r1, c0, c1 = r0 - R0, r1 - R0, c0 - C0, c1 - C0
            rr = rb.body_radius_cm
            c = np.array([rb.x_cm, rb.y_cm])
            px = fx[r0:r1, c0:c1]
            py = fy[r0:r1, c0:c1]
            seg = rb.body_height_cm * k          # floor point p sees the light along p + z*k
            wx = c[0] - px
            wy = c[1] - py
            ss = float(seg @ seg)
            t = np.clip((wx * seg[0] + wy * seg[1]) / ss, 0.0, 1.0) if ss > 0 else 0.0
            ex = wx - t * seg[0]
            ey = wy - t * seg[1]
            inside = (ex * ex + ey * ey < rr * rr) & hit_floor[r0:r1, c0:c1]
            lit[r0:r1, c0:c1][inside] = 1.0 - scene.shadow
        irr = amb + (1.0 - amb) * lit
    spec = np.zeros((h, w), np.float32)
    owner = np.zeros((h, w), np.int16)      # 0: floor/wall, i + 1: robot i
    kind = np.zeros((h, w), np.int8)        # 1: blue disc, 2: green ring, 0: anything else

    # --- robots: top discs and side walls, nearest hit wins
    for i, (r0, r1, c0, c1) in body_boxes:
        rb = scene.robots[i]
        rr = rb.body_radius_cm
        hgt = rb.body_height_cm
        sl = (slice(r0 - R0, r1 - R0), slice(c0 - C0, c1 - C0))
        bx, by, bz = dx[sl], dy[sl], dz[sl]
        sb = s_best[sl]
        ox, oy = C[0] - rb.x_cm, C[1] - rb.y_cm
        # top disc at z = hgt
        with np.errstate(divide="ignore", invalid="ignore"):
            st = (hgt - C[2]) / bz
        tx = ox + st * bx
        ty = oy + st * by
        r2 = tx * tx + ty * ty
        top = (st > 0) & (r2 <= rr * rr) & (st < sb)
        # side wall: entry point of the ray into the infinite vertical cylinder
        a = bx * bx + by * by
        b = 2.0 * (ox * bx + oy * by)
        cc = ox * ox + oy * oy - rr * rr
        disc = b * b - 4.0 * a * cc
        with np.errstate(divide="ignore", invalid="ignore"):
            sw = (-b - np.sqrt(np.maximum(disc, 0.0))) / (2.0 * a)
        zw = C[2] + sw * bz
        side = (disc > 0) & (a > 0) & (sw > 0) & (zw >= 0.0) & (zw <= hgt) & (sw < sb)
        side &= ~top | (sw < st)
        top &= ~side
        # colours of the top: disc / ring / white / heading marker
        csl = colour[sl]
        isl = irr[sl]
        r_ = np.sqrt(r2)
        in_disc = top & (r_ <= rb.disc_radius_cm)
        in_ring = top & (r_ > rb.disc_radius_cm) & (r_ <= rb.ring_radius_cm)
        rest = top & (r_ > rb.ring_radius_cm)
        # material of every sample (0: leave the floor's colour); the sets are disjoint but
        # for the heading mark, which lies on the rest of the top and wins over it
        mat = in_disc.view(np.int8) + 2 * in_ring.view(np.int8)
        mat += 3 * rest.view(np.int8)
        mr = min(1.0, 0.35 * (rr - rb.ring_radius_cm))
        if mr >= 0.3:
            hd = np.deg2rad(rb.heading_deg)
            md = rr - mr - 0.2
            mx, my = md * np.cos(hd), md * np.sin(hd)
            # rest & (|t - m| <= mr), computed on the samples of rest only
            mark = (tx[rest] - mx) ** 2 + (ty[rest] - my) ** 2 <= mr * mr
            mat[rest] += mark.view(np.int8)
        isl[top] = 1.0
        if scene.top_shadows and _shadows_on(scene) and top.any():
            # a taller robot's shadow on this top: the same test as on the floor, with the
            # shadow segment from this top's height up to the other robot's
            kk = L[:2] / max(L[2], 1e-6)
            qx = (C[0] + st * bx)[top]
            qy = (C[1] + st * by)[top]
            lit_t = np.ones(qx.shape, np.float32)
            for j, rb2 in enumerate(scene.robots):
                if j == i or rb2.body_height_cm <= hgt:
                    continue
                seg = (rb2.body_height_cm - hgt) * kk
                wx, wy = rb2.x_cm - qx, rb2.y_cm - qy
                ss = float(seg @ seg)
                t = np.clip((wx * seg[0] + wy * seg[1]) / ss, 0.0, 1.0) if ss > 0 else 0.0
                ex, ey = wx - t * seg[0], wy - t * seg[1]
                lit_t[ex * ex + ey * ey < rb2.body_radius_cm ** 2] = 1.0 - scene.shadow
            isl[top] = amb + (1.0 - amb) * lit_t
        # side wall: Lambert with the outward normal (on the side's samples only)
        sws = sw[side]
        nx = (ox + sws * bx[side]) / rr
        ny = (oy + sws * by[side]) / rr
        ndl = np.maximum(nx * L[0] + ny * L[1], 0.0) / sin_el
        mat += 5 * side.view(np.int8)
        paint = mat > 0
        for ch in range(3):         # csl[in_disc] = COLOURS["blue"] ... a channel at a time
            plane = csl[..., ch]
            np.copyto(plane, _PALETTE[ch].take(mat), where=paint)
        isl[side] = (amb + (1.0 - amb) * ndl).astype(np.float32)
        # specular highlight on the glossy top, from the lamp (a point light)
        if scene.specular > 0:
            lamp = _lamp(scene)
            norm = np.sqrt(bx * bx + by * by + bz * bz)
            lx = lamp[0] - (C[0] + st * bx)
            ly = lamp[1] - (C[1] + st * by)
            lz = np.float64(lamp[2] - hgt)
            ln = np.sqrt(lx * lx + ly * ly + lz * lz)
            # V = -d/|d|; mirror of the light direction about +z is (-lx, -ly, lz)/|l|
            rv = (lx * bx + ly * by - lz * bz) / (norm * ln)
            lobe = scene.specular * np.maximum(rv, 0.0) ** scene.shininess
            spsl = spec[sl]
            spsl[top] = lobe[top]
            spsl[side] = 0.0
        # this robot is now the nearest surface on these samples (hides earlier ones)
        s_best[sl] = np.where(top, st, np.where(side, sw, sb))
        osl = owner[sl]
        osl[top | side] = i + 1
        ksl = kind[sl]
        ksl[top | side] = 0
        ksl[in_disc] = 1
        ksl[in_ring] = 2

    # --- combine
    gradient = _gradient(scene, du, dv, reg)
    # acc += colour * (irr * gradient * exposure)[..., None] + spec[..., None], a channel at
    # a time (the same operations on every sample; numpy's broadcast over a 3-long last axis
    # is slow)
    light = irr * gradient * scene.exposure
    for ch in range(3):
        val = colour[..., ch] * light
        val += spec
        acc[..., ch] += val
    for i, (r0, r1, c0, c1) in body_boxes:     # robot i owns no sample outside its box
        sl = (slice(r0 - R0, r1 - R0), slice(c0 - C0, c1 - C0))
        mine = owner[sl] == i + 1
        ksl = kind[sl]
        cov[i, 0][sl] += mine & (ksl == 1)
        cov[i, 1][sl] += mine & (ksl == 2)


def _gradient(scene: Scene, du: float, dv: float, reg: Box) -> np.ndarray:
    """Image-space illumination ramp ``1 + g * (s - 0.5)``, ``s`` in 0..1 across the image,
    over the pixels of ``reg`` (or (1, 1) ones without a gradient)."""
    if scene.light_gradient == 0:
        return np.ones((1, 1), np.float32)
    H, W = scene.camera.height_px, scene.camera.width_px
    r0, r1, c0, c1 = reg
    a = np.deg2rad(scene.gradient_deg)
    ca, sa = np.cos(a), np.sin(a)
    uu = (np.arange(c0, c1) + du)[None, :] / max(W - 1, 1)
    vv = (np.arange(r0, r1) + dv)[:, None] / max(H - 1, 1)
    proj = uu * ca + vv * sa
    lo = min(0.0, ca) + min(0.0, sa)
    hi = max(0.0, ca) + max(0.0, sa)
    s = (proj - lo) / (hi - lo)
    return (1.0 + scene.light_gradient * (s - 0.5)).astype(np.float32)


# ---------------------------------------------------------------------------- per-scene cache
CACHE_BYTES = 256 << 20
"""Bound of the per-scene cache (bytes, LRU); 0 disables it. A 1280x1024 scene at the
default 2x2 supersampling holds 63 MB of floor albedo, 16 MB of bare-floor image and, with
noise, 31 MB of its signal and noise level (:func:`_scene_sensor`)."""

_cache: "OrderedDict[tuple, np.ndarray]" = OrderedDict()
_cache_lock = threading.Lock()


def clear_cache() -> None:
    """Forget every per-scene precomputation (the output does not depend on the cache)."""
    with _cache_lock:
        _cache.clear()


def cache_bytes() -> int:
    """Bytes the per-scene cache holds now (at most :data:`CACHE_BYTES`)."""
    with _cache_lock:
        return sum(a.nbytes for a in _cache.values())


def _cached(key: tuple, make) -> np.ndarray:
    """The read-only array cached under ``key``, made by ``make()`` if it is not there."""
    with _cache_lock:
        arr = _cache.get(key)
        if arr is not None:
            _cache.move_to_end(key)
            return arr
    arr = make()
    arr.flags.writeable = False
    with _cache_lock:
        if arr.nbytes <= CACHE_BYTES:
            _cache[key] = arr
            _cache.move_to_end(key)
            total = sum(a.nbytes for a in _cache.values())
            while total > CACHE_BYTES:
                total -= _cache.popitem(last=False)[1].nbytes
    return arr


def _passes(scene: Scene) -> list[tuple[float, float]]:
    ss = int(scene.supersample)
    offsets = [(k + 0.5) / ss - 0.5 for k in range(ss)]
    return [(du, dv) for dv in offsets for du in offsets]


def _scene_albedo(scene: Scene) -> np.ndarray:
    """(passes, H, W, 3) float32 floor albedo of every sub-sample pass (read-only, cached per
    camera, floor, texture seed and supersampling)."""
    key = ("albedo", repr(scene.camera), scene.floor, repr(scene.texture_seed),
           int(scene.supersample))

    def make() -> np.ndarray:
        floor = _Floor(scene.floor, scene.texture_seed)
        cam = scene.camera
        passes = _passes(scene)
        out = np.empty((len(passes), cam.height_px, cam.width_px, 3), np.float32)

        def fill(ks: Sequence[int]) -> None:
            for k in ks:
                out[k] = _floor_colour(scene, floor, *passes[k])
        # the passes are independent: half of them on a second thread (numpy releases the
        # GIL on these whole-image operations)
        if len(passes) > 1 and cam.height_px * cam.width_px >= _THREAD_PIXELS:
            errors: list[BaseException] = []

            def work() -> None:
                try:
                    fill(range(1, len(passes), 2))
                except BaseException as e:      # re-raised below, on the caller's thread
                    errors.append(e)
            t = threading.Thread(target=work, daemon=True)
            t.start()
            fill(range(0, len(passes), 2))
            t.join()
            if errors:
                raise errors[0]
        else:
            fill(range(len(passes)))
        return out
    return _cached(key, make)


def _scene_base(scene: Scene, albedo: np.ndarray) -> np.ndarray:
    """(H, W, 3) float32 clipped image of the bare floor: what every pixel that no robot or
    shadow box touches is (read-only, cached per albedo and lighting)."""
    irr = _lit_irradiance(scene)
    key = _base_key(scene)

    def make() -> np.ndarray:
        cam = scene.camera
        full = (0, cam.height_px, 0, cam.width_px)
        acc = np.zeros(albedo.shape[1:], np.float32)
        zero = np.zeros((1, 1), np.float32)        # the floor's specular term
        for k, (du, dv) in enumerate(_passes(scene)):
            light = irr * _gradient(scene, du, dv, full) * scene.exposure
            for ch in range(3):         # as in _render_pass
                val = albedo[k, ..., ch] * light
                val += zero
                acc[..., ch] += val
        return np.clip(acc * (1.0 / len(albedo)), 0.0, 1.0)
    return _cached(key, make)


def _merge_boxes(boxes: list[Box]) -> list[Box]:
    """Disjoint rectangles covering ``boxes``: overlapping boxes are merged into their
    bounding rectangle until no two overlap."""
    out = list(boxes)
    merged = True
    while merged:
        merged = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                a, b = out[i], out[j]
                if a[0] < b[1] and b[0] < a[1] and a[2] < b[3] and b[2] < a[3]:
                    out[i] = (min(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]),
                              max(a[3], b[3]))
                    del out[j]
                    merged = True
                    break
            if merged:
                break
    return out


def _inside(box: Box, reg: Box) -> bool:
    return reg[0] <= box[0] and box[1] <= reg[1] and reg[2] <= box[2] and box[3] <= reg[3]


def render(scene: Scene) -> Render:
    """Render ``scene``: returns :class:`Render` with the noisy 12-bit RGB image, the clean
    linear image and per-robot ground truth. Deterministic in ``scene`` (seeds included).

    What does not move (the floor under the camera, its lighting) is computed once per scene
    and kept in a bounded cache (:data:`CACHE_BYTES`, :func:`clear_cache`); the output is the
    same with or without it."""
    cam = scene.camera
    H, W = cam.height_px, cam.width_px
    n = len(scene.robots)
    passes = _passes(scene)
    albedo = _scene_albedo(scene)
    base = _scene_base(scene, albedo)
    patches: list[tuple[Box, np.ndarray]] = []     # the rectangles rendered, then clipped
    cov = np.zeros((n, 2, H, W), np.float32)

    # the pixels a robot (its top and side) or its cast shadow can touch
    shadow_boxes: list[tuple[int, Box]] = []
    body_boxes: list[tuple[int, Box]] = []
    if _shadows_on(scene):
        L = _light_dir(scene)
        k = L[:2] / max(L[2], 1e-6)
        for i, rb in enumerate(scene.robots):
            rr = rb.body_radius_cm
            c = np.array([rb.x_cm, rb.y_cm])
            far = c - rb.body_height_cm * k      # the shadow extends away from the light
            box = _image_box(cam, _box_corners(min(c[0], far[0]) - rr, max(c[0], far[0]) + rr,
                                               min(c[1], far[1]) - rr, max(c[1], far[1]) + rr,
                                               0.0, 0.0))
            if box is not None:
                shadow_boxes.append((i, box))
    for i, rb in enumerate(scene.robots):
        rr = rb.body_radius_cm
        box = _image_box(cam, _box_corners(rb.x_cm - rr, rb.x_cm + rr, rb.y_cm - rr,
                                           rb.y_cm + rr, 0.0, rb.body_height_cm))
        if box is not None:
            body_boxes.append((i, box))

    regions = _merge_boxes([b for _, b in shadow_boxes + body_boxes])
    # the sensor noise is drawn meanwhile, on other threads
    sensor = _Sensor(scene, base, patches, regions, _scene_sensor(scene, base))
    inv = 1.0 / len(passes)
    try:
        for reg in regions:
            r0, r1, c0, c1 = reg
            sh = [(i, b) for i, b in shadow_boxes if _inside(b, reg)]
            bd = [(i, b) for i, b in body_boxes if _inside(b, reg)]
            acc = np.zeros((r1 - r0, c1 - c0, 3), np.float32)
            creg = cov[:, :, r0:r1, c0:c1]
            for k, (du, dv) in enumerate(passes):
                _render_pass(scene, albedo[k, r0:r1, c0:c1].copy(), du, dv, reg, sh, bd, acc,
                             creg)
            patches.append((reg, np.clip(acc * inv, 0.0, 1.0)))
            creg *= inv
    except BaseException:
        sensor.abandon()
        raise
    rgb12 = sensor.finish()

    truth: list[LabelTruth] = []
    for i, rb in enumerate(scene.robots):
        c = rb.label_centre
        uv = cam.project(c)[0]
        try:
            de = cam.disc_extent(c, rb.disc_radius_cm)
            re = cam.disc_extent(c, rb.ring_radius_cm)
        except ValueError:
            de = re = None
        in_view = bool(de is not None and de.umin >= -0.5 and de.umax <= W - 0.5
                       and de.vmin >= -0.5 and de.vmax <= H - 0.5)
        truth.append(LabelTruth(cov[i, 0], cov[i, 1], (float(uv[0]), float(uv[1])),
                                de, re, in_view))
    return Render(scene, None, rgb12, None, truth, (base, patches))


_SENSOR_ROWS = 16          # rows per band at 1280 columns (~250 kB of float32 per array)
_DRAW_ROWS = 128           # rows of noise the worker draws per call at 1280 columns
_THREAD_PIXELS = 1 << 16   # smaller images are done on the calling thread only


def _base_key(scene: Scene) -> tuple:
    """The cache key of :func:`_scene_base` (what the bare-floor image depends on)."""
    return ("base", repr(scene.camera), scene.floor, repr(scene.texture_seed),
            int(scene.supersample), _lit_irradiance(scene).tobytes(),
            repr(scene.light_gradient), repr(scene.gradient_deg), repr(scene.exposure))


def _noisy(scene: Scene) -> bool:
    return bool(scene.noise_sigma > 0 or scene.shot_noise > 0)


def _noise_params(scene: Scene) -> tuple[np.float32, np.float32]:
    """``(sigma^2, shot)`` of the sensor noise, float32, as the sensor stage uses them."""
    return np.float32(scene.noise_sigma) ** 2, np.float32(scene.shot_noise)


def _scene_sensor(scene: Scene, base: np.ndarray) -> np.ndarray:
    """The sensor stage's per-sample terms for the bare-floor image ``base``: ``[0]`` the
    signal ``dn = base * 4095`` and, with noise, ``[1]`` its standard deviation
    ``sqrt(sigma^2 + shot * dn)``, float32, with the very operations :meth:`_Sensor._band`
    applies to a pixel of the clean image; (1 or 2, H, W, 3), read-only, cached per base
    image and noise. A frame uses them where no robot or shadow box lies (there the clean
    image is ``base``), so only the noise draw and the rounding remain per frame there."""
    noisy = _noisy(scene)
    key = ("sensor",) + _base_key(scene)[1:] + ((repr(scene.noise_sigma),
                                                 repr(scene.shot_noise)) if noisy else ())

    def make() -> np.ndarray:
        out = np.empty((1 + noisy,) + base.shape, np.float32)
        np.multiply(base, np.float32(MAX_VALUE), out=out[0])
        if noisy:
            var0, shot = _noise_params(scene)
            sigma = np.multiply(out[0], shot, out=out[1])
            sigma += var0
            np.sqrt(sigma, out=sigma)
        return out
    return _cached(key, make)


# a noise buffer per image shape (the last few shapes) for the next frame of that shape:
# the worker draws into memory already mapped instead of a new 16 MB array per 1280x1024 frame
_zpool: "OrderedDict[tuple, list[np.ndarray]]" = OrderedDict()
# the second half of a frame's noise is drawn by a second worker (see _draw_normals)
_SPLIT_SAMPLES = 1 << 18   # frames of fewer samples are drawn by one worker
_SPLIT_MARGIN = 8192       # draws either side of the split point searched for the junction
_SPLIT_MATCH = 64          # consecutive draws that must agree at the junction
_U32_PER_DRAW = 1.022      # 32-bit words a float32 normal takes on average (a guess only)
_ZPOOL_SHAPES = 4
_zpool_lock = threading.Lock()


class _Sensor:
    """The sensor stage: ``rgb12`` from the clean image (``base`` with the rectangles of
    ``patches`` in place, complete when :meth:`finish` is called), with the noise.

    The operations are those of the whole-image form ``dn = clean * 4095; dn = dn +
    sqrt(sigma^2 + shot * dn) * N(0, 1); clip(rint(dn))``, applied to bands of rows that fit
    in the CPU cache. The Gaussian draws are one draw of the whole image from one generator,
    made by worker threads that do nothing else (the second half of a large frame on a
    second thread, :func:`_draw_normals`): numpy's generator releases the GIL, so the noise
    is drawn while the caller renders the robots and then rounds the bands already drawn.
    Where no box in ``busy`` (the rectangles of ``patches``) lies, the clean image is the
    bare-floor image and ``dn`` and the standard deviation come from ``quiet``
    (:func:`_scene_sensor`)."""

    def __init__(self, scene: Scene, base: np.ndarray,
                 patches: list[tuple[Box, np.ndarray]], busy: Sequence[Box],
                 quiet: np.ndarray) -> None:
        H, W = base.shape[:2]
        self.base = base
        self.patches = patches
        self.quiet = quiet
        self.rgb12 = np.empty(base.shape, np.uint16)
        self.var0, self.shot = _noise_params(scene)
        self.z = None
        step = max(1, _SENSOR_ROWS * 1280 // max(W, 1))
        self.bands = []
        for r0 in range(0, H, step):
            r1 = min(r0 + step, H)
            # the columns of the busy boxes in these rows, merged, and the gaps between them
            spans = sorted((c0, c1) for b0, b1, c0, c1 in busy if b0 < r1 and r0 < b1)
            segments: list[tuple[int, int, bool]] = []
            at = 0
            for c0, c1 in spans:
                if segments and segments[-1][2] and c0 <= segments[-1][1]:
                    if c1 > segments[-1][1]:
                        segments[-1] = (segments[-1][0], c1, True)
                        at = c1
                    continue
                if c0 > at:
                    segments.append((at, c0, False))
                segments.append((c0, c1, True))
                at = c1
            if at < W:
                segments.append((at, W, False))
            self.bands.append((r0, r1, segments))
        self.drawn = 0                          # rows of self.z drawn so far
        self.cond = threading.Condition()
        self.abandoned = False
        self.error: BaseException | None = None
        self.thread = None
        if not _noisy(scene):
            self.drawn = H
            return
        self.rng = np.random.default_rng([int(scene.seed), 0xB0B])
        with _zpool_lock:
            pool = _zpool.get(base.shape)
            self.z = pool.pop() if pool else np.empty(base.shape, np.float32)
        if H * W < _THREAD_PIXELS:
            self.rng.standard_normal(out=self.z, dtype=np.float32)
            self.drawn = H
            return
        self.draw_rows = max(1, _DRAW_ROWS * 1280 // max(W, 1))
        self.thread = threading.Thread(target=self._draw, daemon=True)
        self.thread.start()

    def _draw(self) -> None:
        try:
            H = self.z.shape[0]
            row = self.z[0].size

            def rows_done(rows: int) -> bool:
                with self.cond:
                    self.drawn = rows
                    self.cond.notify_all()
                return not self.abandoned
            _draw_normals(self.rng, self.z.reshape(-1), self.draw_rows * row,
                          lambda n: rows_done(H if n == self.z.size else n // row))
        except BaseException as e:      # re-raised by finish() on the caller's thread
            self.error = e
            with self.cond:
                self.drawn = -1
                self.cond.notify_all()

    def _band(self, r0: int, r1: int, segments: list[tuple[int, int, bool]]) -> None:
        full = np.float32(MAX_VALUE)
        for c0, c1, busy in segments:
            z = None if self.z is None else self.z[r0:r1, c0:c1]
            if busy:
                dn = self.base[r0:r1, c0:c1] * full          # then the rectangles' pixels
                for (p0, p1, q0, q1), patch in self.patches:
                    a0, a1, b0, b1 = max(p0, r0), min(p1, r1), max(q0, c0), min(q1, c1)
                    if a0 < a1 and b0 < b1:
                        np.multiply(patch[a0 - p0:a1 - p0, b0 - q0:b1 - q0], full,
                                    out=dn[a0 - r0:a1 - r0, b0 - c0:b1 - c0])
                if z is not None:
                    sigma = np.multiply(dn, self.shot)
                    sigma += self.var0
                    np.sqrt(sigma, out=sigma)
                    z *= sigma
                    dn += z
            elif z is not None:
                z *= self.quiet[1, r0:r1, c0:c1]
                dn = np.add(z, self.quiet[0, r0:r1, c0:c1], out=z)     # dn + noise
            else:
                dn = self.quiet[0, r0:r1, c0:c1].copy()
            np.rint(dn, out=dn)
            np.clip(dn, 0, MAX_VALUE, out=dn)
            np.copyto(self.rgb12[r0:r1, c0:c1], dn, casting="unsafe")

    def abandon(self) -> None:
        """The frame failed: let the worker stop drawing."""
        self.abandoned = True
        if self.thread is not None:
            self.thread.join()

    def finish(self) -> np.ndarray:
        """Call once every rectangle is in ``patches``: ``rgb12``."""
        try:
            for r0, r1, segments in self.bands:
                if self.drawn < r1:
                    with self.cond:
                        self.cond.wait_for(lambda: self.drawn >= r1 or self.drawn < 0)
                    if self.error is not None:
                        raise self.error
                self._band(r0, r1, segments)
        except BaseException:
            self.abandon()
            raise
        if self.thread is not None:
            self.thread.join()
        if self.z is not None:
            with _zpool_lock:
                pool = _zpool.setdefault(self.z.shape, [])
                _zpool.move_to_end(self.z.shape)
                if not pool:
                    pool.append(self.z)
                while len(_zpool) > _ZPOOL_SHAPES:
                    _zpool.popitem(last=False)
            self.z = None
        return self.rgb12


def _draw_normals(rng: np.random.Generator, out: np.ndarray, chunk: int, done,
                  second: bool = True) -> None:
    """Fill the flat float32 array ``out`` with ``rng.standard_normal(out.size,
    dtype=np.float32)``: the very values, drawn on two threads.

    The calling thread draws the first half (and ``_SPLIT_MARGIN`` more) in chunks of
    ``chunk``, calling ``done(n)`` after each with the count of leading values final (it
    stops if that returns False). A second thread draws meanwhile from a copy of the
    generator advanced to about where the second half begins in its stream of 64-bit words
    (a guess: a draw takes one 32-bit word mostly, more when the ziggurat rejects). Both
    threads' draws are the generator's from where each starts; once the second thread's
    run starts at a draw of the first's, they agree from there on. The junction is found by
    ``_SPLIT_MATCH`` consecutive equal values (two runs at different places of the stream
    do not give those); without one, the calling thread draws the rest after its own
    (the generator's continuation), so the result is always the single draw's."""
    N = out.size
    S, M = N // 2, _SPLIT_MARGIN
    if not second or N < _SPLIT_SAMPLES or S <= 4 * M:
        for a in range(0, N, chunk):
            rng.standard_normal(out=out[a:min(a + chunk, N)], dtype=np.float32)
            if not done(min(a + chunk, N)):
                return
        return
    bg = type(rng.bit_generator)()
    bg.state = rng.bit_generator.state
    bg.advance(int(S * _U32_PER_DRAW) // 2)
    tail = np.empty(N - S + M + 64, np.float32)
    errors: list[BaseException] = []

    def draw_tail() -> None:
        try:
            np.random.Generator(bg).standard_normal(out=tail, dtype=np.float32)
        except BaseException as e:          # re-raised below
            errors.append(e)
    t = threading.Thread(target=draw_tail, daemon=True)
    t.start()
    try:
        for a in range(0, S + M, chunk):
            b = min(a + chunk, S + M)
            rng.standard_normal(out=out[a:b], dtype=np.float32)
            if not done(min(b, S - M)):
                return
    finally:
        t.join()
    if errors:
        raise errors[0]
    i, j = _junction(out[S - M:S + M], tail[:64 + _SPLIT_MATCH])
    if i is None:
        rng.standard_normal(out=out[S + M:], dtype=np.float32)
    else:
        i += S - M
        out[i:] = tail[j:j + N - i]
    done(N)


def _junction(head: np.ndarray, tail: np.ndarray) -> tuple[int | None, int | None]:
    """``(i, j)``: ``head[i:i + K] == tail[j:j + K]`` bit for bit (``K = _SPLIT_MATCH``),
    the first ``j`` that has one; ``(None, None)`` if none."""
    K = _SPLIT_MATCH
    a = head.view(np.uint32)
    b = tail.view(np.uint32)
    for j in range(b.size - K + 1):
        for i in np.flatnonzero(a[:a.size - K + 1] == b[j]).tolist():
            if np.array_equal(a[i:i + K], b[j:j + K]):
                return i, j
    return None, None


def mosaic_image(image: str | Path | np.ndarray, pattern: str | int = "GRBG") -> np.ndarray:
    """Mosaic an RGB image into a 12-bit Bayer frame, (H, W) uint16.

    ``image`` is a path to any image PIL reads (PNG, JPEG...; converted to 8-bit RGB, alpha
    dropped, grey replicated) or an array: (H, W, 3) or (H, W, 4) (alpha dropped) or (H, W)
    grey. Scaling to 12 bits: uint8 samples are shifted left by 4 (``v << 4``: 0..255 ->
    0..4080); integer arrays of any other type must already be 12-bit (0..4095, else
    ValueError); float arrays are taken as 0..1 and mapped to ``round(v * 4095)``.
    The frame is not cropped: odd sizes are returned as they are (the RTL models reject them,
    see :func:`models.bayer.check_frame`).
    """
    if isinstance(image, (str, Path)):
        from PIL import Image
        with Image.open(image) as im:
            arr = np.asarray(im.convert("RGB"), dtype=np.uint8)
    else:
        arr = np.asarray(image)
    if arr.ndim == 2:
        arr = np.repeat(arr[:, :, None], 3, axis=2)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise ValueError(f"expected an (H, W), (H, W, 3) or (H, W, 4) image, got {arr.shape}")
    arr = arr[:, :, :3]
    if arr.dtype == np.uint8:
        rgb12 = arr.astype(np.uint16) << 4
    elif np.issubdtype(arr.dtype, np.integer) or arr.dtype == np.bool_:
        if arr.size and (arr.min() < 0 or arr.max() > MAX_VALUE):
            raise ValueError(f"integer images other than uint8 must be 12-bit (0..{MAX_VALUE})")
        rgb12 = arr.astype(np.uint16)
    elif np.issubdtype(arr.dtype, np.floating):
        rgb12 = np.rint(np.clip(arr, 0.0, 1.0) * MAX_VALUE).astype(np.uint16)
    else:
        raise ValueError(f"unsupported image dtype {arr.dtype}")
    return mosaic(rgb12, pattern).astype(np.uint16)


def default_scene(width: int = 1280, height: int = 1024, seed: int = 0, **overrides) -> Scene:
    """The demo scene: three robots in a line (leader ahead, two followers behind it, 24 cm =
    4 labels centre to centre), 6 cm blue discs on 10 cm green rings, on the bluish-green
    carpet, seen by a camera 150 cm high at 45 deg tilt, 150 cm behind the middle robot
    (D5M-like 4.4 um pitch at SXGA with an 8 mm lens, scaled for other sizes so the field of
    view stays the same). Mild light gradient, cast shadows and noise. ``overrides`` replace
    any :class:`Scene` field."""
    pitch = 4.4 * 1280.0 / width
    cam = Camera(height_cm=150.0, tilt_deg=45.0, focal_mm=8.0, pixel_pitch_um=pitch,
                 width_px=width, height_px=height, x_cm=0.0, y_cm=-150.0)
    robots = [Robot(0.0, 24.0, 90.0), Robot(0.0, 0.0, 90.0), Robot(0.0, -24.0, 90.0)]
    kw = dict(camera=cam, robots=robots, floor="carpet", light_gradient=0.25,
              gradient_deg=30.0, shadow=0.5, specular=0.0, noise_sigma=6.0, shot_noise=0.5,
              seed=seed)
    kw.update(overrides)
    return Scene(**kw)


def render_default_scene(width: int = 1280, height: int = 1024, seed: int = 0,
                         **overrides) -> Render:
    """Render :func:`default_scene` (leader first in ``truth``, then the two followers)."""
    return render(default_scene(width, height, seed, **overrides))


# ---------------------------------------------------------------------------- digests
# A stored fingerprint of the renderer's output (tests/test_render_digest.py): for every scene
# of :func:`digest_cases`, the sha256 of the Bayer frame, of every image and of every
# ground-truth field. Any change to any output value changes a digest. Regenerate (only for a
# deliberate change of the output, documented in the commit) with
#     python -m models.render --write-digests
# which prints every case and field that changed.
DIGESTS = Path(__file__).resolve().parents[1] / "tests" / "reference" / "render_digests.json"


def digest_cases() -> list[tuple[str, Scene]]:
    """The scenes whose output :data:`DIGESTS` holds, in the order they are rendered (some
    follow one another as frames of a sequence: same floor and camera, robots moved)."""
    cases: list[tuple[str, Scene]] = []
    for (w, h), seed in (((48, 32), 3), ((160, 128), 0), ((320, 256), 0), ((640, 512), 1),
                         ((1280, 1024), 0)):
        cases.append((f"default_{w}x{h}_seed{seed}", default_scene(w, h, seed)))
    cam = Camera(120.0, 45.0, 4.0, 13.6, 160, 128, y_cm=-120.0)
    two = [Robot(-8.0, 20.0, 90.0), Robot(10.0, 0.0, 45.0)]
    for i, (floor, tseed) in enumerate((("carpet", 7), ("wood", 0), ("wood", 3), ("grey", 1),
                                        ("checker", 0))):
        cases.append((f"{floor}_t{tseed}_specular_shadow", Scene(
            cam, two, floor=floor, texture_seed=tseed, light_gradient=0.3, gradient_deg=120.0,
            shadow=0.6, specular=0.4, noise_sigma=8.0, shot_noise=0.5, seed=10 + i)))
    # a sequence: the default scene at 320x256, robots moving and partly leaving the view
    moves = (((-40.0, 24.0, 90.0), (0.0, 0.0), (60.0, -24.0, 300.0)),
             ((-5.0, 27.0, 110.0), (5.0, 0.0), (63.0, -40.0, 300.0)),    # right edge
             ((-75.0, 40.0, 130.0), (10.0, 0.0), (-20.0, -75.0, 300.0)))  # left, bottom edges
    for k, poses in enumerate(moves):
        cases.append((f"sequence_320x256_frame{k}",
                      default_scene(320, 256, seed=20 + k, robots=[Robot(*q) for q in poses],
                                    specular=0.5)))
    wide = Camera(150.0, 45.0, 8.0, 4.4 * 4, 320, 256, y_cm=-150.0, yaw_deg=20.0)
    cases.append(("edges_yaw_lamp_ss3", Scene(
        wide, [Robot(-70.0, 40.0, 10.0), Robot(20.0, -60.0, 200.0), Robot(-90.0, 100.0),
               Robot(900.0, 0.0), Robot(-20.0, 10.0, 135.0, body_radius_cm=5.0)],
        floor="wood", supersample=3, shadow=1.0, specular=0.8, lamp_xyz_cm=(30.0, 60.0, 200.0),
        shininess=300.0, light_azimuth_deg=210.0, light_elevation_deg=30.0, ambient=0.25,
        light_gradient=0.4, gradient_deg=270.0, exposure=1.1, noise_sigma=3.0, seed=4)))
    low = Camera(40.0, 15.0, 4.0, 13.6, 160, 128, y_cm=-120.0)
    cases.append(("occlusion_behind_camera_ss1", Scene(
        low, [Robot(0.0, 16.0), Robot(0.0, 0.0, body_height_cm=14.0), Robot(3.0, -125.0)],
        floor="checker", supersample=1, shadow=0.5, specular=0.3, shot_noise=1.0, seed=6)))
    cases.append(("no_robots_saturated", Scene(cam, [], floor="carpet", exposure=3.0,
                                               noise_sigma=5.0, seed=8)))
    cases.append(("noiseless_no_gradient", Scene(cam, two, floor="grey", shadow=0.3)))
    return cases


def _sha(*parts) -> str:
    h = __import__("hashlib").sha256()
    for p in parts:
        if isinstance(p, np.ndarray):
            h.update(f"{p.dtype.str}{p.shape}".encode())
            h.update(np.ascontiguousarray(p).tobytes())
        else:
            h.update(repr(p).encode())
    return h.hexdigest()


def frame_digests(r: Render) -> dict[str, str]:
    """sha256 of everything :func:`render` returns: the GRBG Bayer frame, ``rgb12``, ``rgb``,
    ``rgb_clean`` and every field of every :class:`LabelTruth`."""
    out = {"bayer_GRBG": _sha(r.bayer("GRBG")), "rgb12": _sha(r.rgb12), "rgb": _sha(r.rgb),
           "rgb_clean": _sha(r.rgb_clean)}
    for i, t in enumerate(r.truth):
        out[f"truth{i}.disc_coverage"] = _sha(t.disc_coverage)
        out[f"truth{i}.ring_coverage"] = _sha(t.ring_coverage)
        out[f"truth{i}.geometry"] = _sha(t.centre_uv, t.disc_extent, t.ring_extent, t.in_view)
    return out


def compute_digests() -> dict[str, dict[str, str]]:
    """Render every :func:`digest_cases` scene now; ``{case: {field: sha256}}``."""
    return {name: frame_digests(render(scene)) for name, scene in digest_cases()}


def diff_digests(old: dict, new: dict) -> list[str]:
    """One line per case or field that is new, gone or different (empty: identical)."""
    lines = []
    for case in sorted(set(old) | set(new), key=lambda c: (c not in new, c)):
        if case not in old:
            lines.append(f"{case}: new case")
        elif case not in new:
            lines.append(f"{case}: no longer rendered")
        else:
            for f in sorted(set(old[case]) | set(new[case])):
                if old[case].get(f) != new[case].get(f):
                    lines.append(f"{case}: {f} changed ({str(old[case].get(f))[:12]} -> "
                                 f"{str(new[case].get(f))[:12]})")
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    import argparse
    import json
    import sys
    p = argparse.ArgumentParser(prog="python -m models.render",
                                description="check or regenerate the renderer's stored digests")
    p.add_argument("--write-digests", action="store_true",
                   help=f"write {DIGESTS.relative_to(DIGESTS.parents[2])}, printing what changed")
    args = p.parse_args(argv)
    old = json.loads(DIGESTS.read_text()) if DIGESTS.exists() else {}
    new = compute_digests()
    lines = diff_digests(old, new)
    for line in lines:
        print(line)
    if args.write_digests:
        if lines or not DIGESTS.exists():
            tmp = DIGESTS.with_suffix(".tmp")
            tmp.write_text(json.dumps(new, indent=1, sort_keys=True) + "\n")
            tmp.replace(DIGESTS)
            print(f"wrote {DIGESTS} ({len(lines)} change(s))")
        else:
            print(f"{DIGESTS}: unchanged")
        return 0
    print("identical to the stored digests" if not lines else f"{len(lines)} difference(s)",
          file=sys.stderr)
    return 1 if lines else 0


if __name__ == "__main__":
    raise SystemExit(main())
