"""Landmark reference and pixel-to-centimetre transform of Ghorbel 2012 (C.6) and 2013, on
the peak records of the Hough stage (docs/algorithms.md section 13.7).

**[choice]** As in the papers (the Nios II and PowerPC software), this last step runs in
software, here in Python on the peak records the RTL gives out: four landmarks and a few
divisions per reference image, one subtraction and multiply per robot fix. It is not a
per-pixel stage, and the hardware's job (every pixel, every clock) ends at the peaks.

* **Peaks -> circles.** The peak stage keeps ties (every centre of a plateau of equal maxima
  is a peak), so :func:`merge` joins peaks closer than ``join`` pixels (Chebyshev distance,
  transitively) into one circle at their mean position with their largest vote count;
  circles are ordered by votes, then by row and column of the mean (a rule independent of the
  raster direction, so a mirrored frame gives the mirrored circles).
* **Reference mode** (:func:`reference`): the four strongest circles are the landmarks; the
  two lowest in the picture (largest row) are 1 (left, the origin) and 2 (right), the other
  two 4 (left) and 3 (right). ``Kx = Dx / (j2 - j1)``, ``Ky = Dy / (i4 - i1)`` (cm per pixel;
  Ky is negative since rows grow downwards, so y grows up the picture).
* **Tracking mode** (:func:`track`): the strongest circle is the robot;
  ``x = (j_r - j1) Kx``, ``y = (i_r - i1) Ky``. On a tracking window (70x70 in the papers)
  the window's origin is added to the peak's column and row first.
* **Degenerate cases** raise :class:`LocalizeError` with one line saying what is wrong: fewer
  than four landmark circles ("reference image: 2 landmark circles found, 4 needed"), two
  landmarks closer than ``min_sep`` pixels ("landmarks 1 and 2 coincide ..."), a transform
  whose spacing is under ``min_sep`` pixels (division by (almost) zero); a frame of the wrong
  size is refused before anything runs (:func:`check_frame`). A tracking image without a
  robot circle gives ``None`` (no fix), not a position.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models import hough_circle as hc
from models.erosion import Erosion
from models.grayscale import Grayscale, pack_rgb
from models.loc_scene import Layout
from models.pipeline import Chain
from models.sobel import Sobel
from models.threshold import Threshold

THRESH = 120                  # on the 8-bit-grey Sobel magnitude (full scale 1442)


class LocalizeError(ValueError):
    """A reference or a frame that gives no valid transform; str() is one line."""


@dataclass(frozen=True)
class Config:
    """Radii in pixels of the two Hough runs, the peak settings and the real spacings."""

    width: int = 640
    height: int = 480
    landmark_r: int = 10
    robot_r: int = 12             # the eroded robot blob's radius (robot radius less ~2 px)
    nms_r: int = 2
    vmin_frac: float = 0.6        # least votes, a fraction of the perimeter's pixels
    thresh: int = THRESH
    dx_cm: float = 110.0
    dy_cm: float = 80.0
    join: int = 3                 # peaks this close (pixels) are one circle
    min_sep: float = 4.0          # landmarks closer than this (pixels) coincide

    @staticmethod
    def for_layout(lay: Layout, **kw) -> "Config":
        return Config(width=lay.width, height=lay.height,
                      landmark_r=max(1, int(round(lay.landmark_r_px))),
                      robot_r=max(1, int(lay.robot_r_px) - 1),
                      dx_cm=lay.dx_mm / 10, dy_cm=lay.dy_mm / 10, **kw)

    def vmin(self, r: int) -> int:
        return max(1, int(self.vmin_frac * len(hc.perimeter(r))))


def front(cfg: Config) -> Chain:
    return Chain(Grayscale(8), Sobel(8, "exact"), Threshold(cfg.thresh, value_bits=11,
                                                            in_bits=33))


def reference_chain(cfg: Config) -> Chain:
    """grayscale -> sobel -> threshold -> hough (landmark radius): tb/loc_hough (ERODE 0)."""
    return Chain(front(cfg), hc.hough_circle(cfg.landmark_r, cfg.nms_r,
                                             cfg.vmin(cfg.landmark_r)))


def tracking_chain(cfg: Config) -> Chain:
    """grayscale -> sobel -> threshold -> erosion -> hough (robot radius): tb/loc_hough (ERODE 1)."""
    return Chain(front(cfg), Erosion(), hc.hough_circle(cfg.robot_r, cfg.nms_r,
                                                        cfg.vmin(cfg.robot_r)))


def check_frame(rgb: np.ndarray, width: int, height: int, what: str = "image") -> None:
    a = np.asarray(rgb)
    if a.ndim != 3 or a.shape[2] != 3:
        raise LocalizeError(f"{what}: expected an (H, W, 3) colour frame, got shape {a.shape}")
    if a.shape[:2] != (height, width):
        raise LocalizeError(f"{what}: frame is {a.shape[1]}x{a.shape[0]}, the pipeline is "
                            f"built for {width}x{height}")


def peaks_of(values: np.ndarray) -> list[tuple[int, int, int]]:
    """(H, W, 2) {peak, votes} of one frame -> [(x, y, votes)], raster order."""
    v = np.asarray(values)
    ys, xs = np.nonzero(v[..., 0])
    return [(int(x), int(y), int(v[y, x, 1])) for y, x in zip(ys, xs)]


def merge(peaks, join: int) -> list[tuple[float, float, int]]:
    """Peaks within ``join`` pixels (Chebyshev, transitively) -> [(x, y, votes)] circles."""
    pts = [tuple(map(int, p)) for p in peaks]
    seen = [False] * len(pts)
    out = []
    for a in range(len(pts)):
        if seen[a]:
            continue
        seen[a] = True
        group, todo = [pts[a]], [pts[a]]
        while todo:
            x, y, _ = todo.pop()
            for b in range(len(pts)):
                if not seen[b] and max(abs(pts[b][0] - x), abs(pts[b][1] - y)) <= join:
                    seen[b] = True
                    group.append(pts[b])
                    todo.append(pts[b])
        g = np.array(group, np.float64)
        out.append((float(g[:, 0].mean()), float(g[:, 1].mean()), int(g[:, 2].max())))
    return sorted(out, key=lambda c: (-c[2], c[1], c[0]))


@dataclass(frozen=True)
class Reference:
    landmarks: tuple[tuple[float, float], ...]   # (j, i) of landmarks 1..4
    kx: float                                    # cm per pixel along x
    ky: float                                    # cm per pixel along y (negative)

    def to_cm(self, j: float, i: float) -> tuple[float, float]:
        j1, i1 = self.landmarks[0]
        return ((j - j1) * self.kx, (i - i1) * self.ky)

    def as_dict(self) -> dict:
        return {"landmarks_px": [{"n": n + 1, "j": round(j, 2), "i": round(i, 2)}
                                 for n, (j, i) in enumerate(self.landmarks)],
                "kx_cm_per_px": round(self.kx, 6), "ky_cm_per_px": round(self.ky, 6)}


def reference(peaks, cfg: Config) -> Reference:
    """Reference mode: the four landmarks and (Kx, Ky); LocalizeError when degenerate."""
    circles = merge(peaks, cfg.join)
    if len(circles) < 4:
        raise LocalizeError(f"reference image: {len(circles)} landmark circle"
                            f"{'' if len(circles) == 1 else 's'} found, 4 needed")
    four = circles[:4]
    for a in range(4):
        for b in range(a + 1, 4):
            if np.hypot(four[a][0] - four[b][0], four[a][1] - four[b][1]) < cfg.min_sep:
                raise LocalizeError("reference image: two landmarks coincide (closer than "
                                    f"{cfg.min_sep} px): {four[a][:2]} and {four[b][:2]}")
    by_row = sorted(four, key=lambda c: (c[1], c[0]))
    top, bottom = sorted(by_row[:2]), sorted(by_row[2:])
    l1, l2, l4, l3 = bottom[0], bottom[1], top[0], top[1]
    sx, sy = l2[0] - l1[0], l4[1] - l1[1]
    if abs(sx) < cfg.min_sep or abs(sy) < cfg.min_sep:
        raise LocalizeError(f"reference image: degenerate transform, landmark spacing "
                            f"j2 - j1 = {sx:.1f} px, i4 - i1 = {sy:.1f} px (need at least "
                            f"{cfg.min_sep} px)")
    return Reference(tuple((c[0], c[1]) for c in (l1, l2, l3, l4)), cfg.dx_cm / sx,
                     cfg.dy_cm / sy)


def track(peaks, ref: Reference, cfg: Config, offset: tuple[int, int] = (0, 0)
          ) -> dict | None:
    """Tracking mode: the robot in cm (None when no robot circle was found)."""
    circles = merge(peaks, cfg.join)
    if not circles:
        return None
    j, i, v = circles[0]
    j, i = j + offset[0], i + offset[1]
    x, y = ref.to_cm(j, i)
    return {"j": round(j, 2), "i": round(i, 2), "votes": v, "x_cm": round(x, 3),
            "y_cm": round(y, 3)}


def model_peaks(chain: Chain, rgb: np.ndarray) -> list[tuple[int, int, int]]:
    """The peaks of one frame through a chain's model."""
    return peaks_of(chain.values(pack_rgb(rgb)[None])[0])


__all__ = ["THRESH", "LocalizeError", "Config", "front", "reference_chain", "tracking_chain",
           "check_frame", "peaks_of", "merge", "Reference", "reference", "track",
           "model_peaks"]
