"""Scenes of the localization pipeline (Ghorbel 2012, 2013; docs/algorithms.md section 13.8):
overhead 640x480 colour frames of a lit floor with four circular landmarks at the corners of
the work area and a round Khepera II robot (55 mm across), ground truth in millimetres.

World frame: the origin is landmark 1 (bottom left), x to the right (towards landmark 2),
y up the picture (towards landmark 4); landmarks 1..4 at (0, 0), (Dx, 0), (Dx, Dy), (0, Dy).
The camera looks straight down: pixel column ``j = j1 + x / mm_per_px`` and row
``i = i1 - y / mm_per_px`` (pixel centres at integers; :func:`to_pixel`). Discs are drawn by
``cv2.circle`` with 4 fractional bits (sub-pixel centres), filled, no anti-aliasing.

* landmarks: dark blue discs (plain: their thresholded edges are thin rims, which the 5x5
  erosion removes);
* robot: a bright disc with a top of 2-pixel stripes (its electronics: edges everywhere
  inside it, which survive the erosion as a filled blob);
* options: lighting gain and a left-to-right gradient, sensor noise, a distractor disc of
  another radius, a landmark partly hidden (a floor-coloured bar across it), no robot.

12-bit RGB, ``(H, W, 3)`` int64, for ``models.grayscale.pack_rgb``.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import cv2
import numpy as np

FLOOR = np.array([1500, 1900, 1300])
LANDMARK = (300, 250, 700)
ROBOT = (3800, 3600, 3400)
STRIPES = (900, 1000, 1100)
SHIFT = 4                                    # cv2.circle fractional bits


@dataclass(frozen=True)
class Layout:
    """The work area in the picture. Defaults: 640x480, 2 mm per pixel, landmarks 1100 mm
    x 800 mm apart (550 x 400 pixels), landmark 1 at pixel (45, 440)."""

    width: int = 640
    height: int = 480
    mm_per_px: float = 2.0
    dx_mm: float = 1100.0
    dy_mm: float = 800.0
    origin_px: tuple[float, float] = (45.0, 440.0)     # (j1, i1)
    landmark_r_mm: float = 20.0
    robot_r_mm: float = 27.5                           # Khepera II: 55 mm across

    def landmarks_mm(self) -> list[tuple[float, float]]:
        return [(0.0, 0.0), (self.dx_mm, 0.0), (self.dx_mm, self.dy_mm), (0.0, self.dy_mm)]

    def to_pixel(self, x_mm: float, y_mm: float) -> tuple[float, float]:
        """(column j, row i) of a world point."""
        return (self.origin_px[0] + x_mm / self.mm_per_px,
                self.origin_px[1] - y_mm / self.mm_per_px)

    def to_mm(self, j: float, i: float) -> tuple[float, float]:
        return ((j - self.origin_px[0]) * self.mm_per_px,
                (self.origin_px[1] - i) * self.mm_per_px)

    @property
    def landmark_r_px(self) -> float:
        return self.landmark_r_mm / self.mm_per_px

    @property
    def robot_r_px(self) -> float:
        return self.robot_r_mm / self.mm_per_px


@dataclass(frozen=True)
class Scene:
    layout: Layout = field(default_factory=Layout)
    robot_mm: tuple[float, float] | None = (300.0, 250.0)
    gain: float = 1.0                       # lighting
    gradient: float = 0.2                   # fraction darker on the left edge
    noise: float = 20.0                     # sensor noise, 12-bit LSB (sigma)
    distractor_mm: tuple[float, float, float] | None = None    # (x, y, radius) in mm
    hide: int | None = None                 # landmark 1..4 partly hidden by a bar
    landmarks: bool = True
    seed: int = 0


def _disc(img: np.ndarray, j: float, i: float, r: float, colour) -> None:
    s = 1 << SHIFT
    cv2.circle(img, (int(round(j * s)), int(round(i * s))), int(round(r * s)), colour, -1,
               lineType=cv2.LINE_8, shift=SHIFT)


def render(scene: Scene) -> np.ndarray:
    """(H, W, 3) int64 12-bit RGB of the scene."""
    lay = scene.layout
    h, w = lay.height, lay.width
    rng = np.random.default_rng(scene.seed)
    ramp = np.linspace(1.0 - scene.gradient, 1.0, w)[None, :, None]
    floor = (FLOOR * ramp * np.ones((h, 1, 1))).astype(np.float64)
    img = floor.copy()
    if scene.landmarks:
        for x, y in lay.landmarks_mm():
            _disc(img, *lay.to_pixel(x, y), lay.landmark_r_px, LANDMARK)
        if scene.hide is not None:
            j, i = lay.to_pixel(*lay.landmarks_mm()[scene.hide - 1])
            r = lay.landmark_r_px
            y0, y1 = int(i - r - 2), int(i - r / 3)       # the top third of the disc
            img[max(0, y0):max(0, y1), max(0, int(j - r - 2)):int(j + r + 3)] = \
                floor[max(0, y0):max(0, y1), max(0, int(j - r - 2)):int(j + r + 3)]
    if scene.distractor_mm is not None:
        x, y, r = scene.distractor_mm
        _disc(img, *lay.to_pixel(x, y), r / lay.mm_per_px, LANDMARK)
    if scene.robot_mm is not None:
        j, i = lay.to_pixel(*scene.robot_mm)
        r = lay.robot_r_px
        _disc(img, j, i, r, ROBOT)
        top = np.zeros((h, w), np.uint8)
        _disc(top, j, i, r - 1, 1)
        stripes = ((np.arange(w) // 2) % 2 == 0)[None, :] & (top > 0)
        img[stripes] = STRIPES
    img = img * scene.gain + rng.normal(0, scene.noise, img.shape)
    return np.clip(np.rint(img), 0, 4095).astype(np.int64)


def window(rgb: np.ndarray, centre_px: tuple[float, float], size: int = 70
           ) -> tuple[np.ndarray, tuple[int, int]]:
    """A size x size crop around (j, i), kept inside the frame: (crop, (j0, i0))."""
    h, w = rgb.shape[:2]
    if size > w or size > h:
        raise ValueError(f"a {size}x{size} window does not fit a {w}x{h} frame")
    j0 = int(min(max(round(centre_px[0]) - size // 2, 0), w - size))
    i0 = int(min(max(round(centre_px[1]) - size // 2, 0), h - size))
    return rgb[i0:i0 + size, j0:j0 + size], (j0, i0)


__all__ = ["Layout", "Scene", "render", "window", "replace"]
