"""Pinhole camera over the floor plane, shared by the renderer, PPIR and the room simulator.

Conventions (all of them; other modules rely on these):

World frame
    Units are centimetres. ``x`` points to the right, ``y`` forward (away from a camera with
    yaw 0), ``z`` up. The floor is the plane ``z = 0``. Angles are in degrees.

Camera pose
    The optical centre is at ``(x_cm, y_cm, height_cm)``.
    ``tilt_deg`` is the angle of the optical axis *below the horizontal*: 0 looks straight
    ahead (horizontally), 30 looks 30 deg down, 90 looks straight down.
    ``yaw_deg`` turns the camera about the vertical axis, counter-clockwise seen from above:
    at yaw 0 the horizontal part of the viewing direction is ``+y`` and the image's right is
    ``+x``; at yaw 90 the camera looks along ``-x``. There is no roll: the image rows stay
    parallel to the floor (the camera's right vector is horizontal).

Camera frame (OpenCV convention)
    ``x_c`` to the image right, ``y_c`` to the image bottom, ``z_c`` along the optical axis
    (forward). A world point ``X`` maps to ``X_c = R @ X + t`` with ``t = -R @ C``.
    :meth:`Camera.extrinsics` returns exactly this ``(R, t)``; ``cv2.Rodrigues(R)`` and
    ``cv2.projectPoints(X, rvec, t, K, None)`` agree with :meth:`Camera.project`.
    For tilt 90 the image top points towards world ``+y`` (forward), so things further
    "forward" from the camera appear higher in the image, as they do for any tilt.

Intrinsics
    Square pixels, no skew, no distortion. Focal length in pixels
    ``f_px = focal_mm * 1000 / pixel_pitch_um``. Pixel coordinates ``(u, v)``: ``u`` is the
    column, ``v`` the row; the *centre* of the top-left pixel is ``(0, 0)``, so the
    principal point (image centre) is ``((width_px - 1) / 2, (height_px - 1) / 2)``.
    A pixel ``(col, row)`` covers ``[col - 0.5, col + 0.5) x [row - 0.5, row + 0.5)``.

Label measurements (docs/algorithms.md §5 / 8)
    A label is a horizontal disc (its plane is parallel to the floor, at the robot's label
    height). Its image is an ellipse; :meth:`Camera.disc_extent` returns the exact bounding
    box of that ellipse, ``(umin, umax, vmin, vmax)`` in continuous pixel coordinates, and
    the projection of the disc's centre (which, under perspective, is *not* the ellipse's
    centre unless the label plane is parallel to the image plane).
    The label **width** ``x' = umax - umin`` is measured along ``u`` (image columns, the
    camera's lateral direction); the label **length** ``y' = vmax - vmin`` is measured along
    ``v`` (image rows, which is the camera's forward direction on the floor).
    The tracker counts marked pixels, ``x' = xmax - xmin + 1``; for a mask made of the pixels
    whose centres lie inside the ellipse that count equals ``umax - umin`` on average (the
    difference is below one pixel), so the continuous extent is the ground truth for it.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from math import copysign
from typing import NamedTuple

import numpy as np

__all__ = ["Camera", "DiscExtent", "LabelMeasurement", "label_measurements", "label_gaps"]


class DiscExtent(NamedTuple):
    """Image bounding box of a projected horizontal disc, in pixels (continuous coordinates).

    ``centre`` is the projection ``(u, v)`` of the disc's 3-D centre.
    """
    umin: float
    umax: float
    vmin: float
    vmax: float
    centre: tuple[float, float]

    @property
    def width(self) -> float:
        """Label width ``x' = umax - umin`` in pixels (along image columns, ``u``)."""
        return self.umax - self.umin

    @property
    def length(self) -> float:
        """Label length ``y' = vmax - vmin`` in pixels (along image rows, ``v``)."""
        return self.vmax - self.vmin

    @property
    def box_centre(self) -> tuple[float, float]:
        """Centre of the bounding box ``((umin+umax)/2, (vmin+vmax)/2)``: what the tracker's
        ``cx = (xmin+xmax)/2``, ``cy = (ymin+ymax)/2`` estimates."""
        return (0.5 * (self.umin + self.umax), 0.5 * (self.vmin + self.vmax))


class LabelMeasurement(NamedTuple):
    """Ground-truth label measurement in pixels (see the module docstring for conventions)."""
    width_px: float          # x' = umax - umin (along u, image columns)
    length_px: float         # y' = vmax - vmin (along v, image rows = camera forward)
    centre_uv: tuple[float, float]   # projection of the label's 3-D centre
    box_centre_uv: tuple[float, float]  # centre of the bounding box
    extent: DiscExtent


def _key(v) -> tuple:
    """A cache key that tells apart what computes differently: the type, -0.0 from 0.0."""
    return type(v), v, copysign(1.0, v)


@lru_cache(maxsize=256)
def _rotation(tilt: tuple, yaw: tuple) -> np.ndarray:
    t = np.deg2rad(tilt[1])
    y = np.deg2rad(yaw[1])
    fwd = np.array([-np.sin(y), np.cos(y), 0.0])     # horizontal viewing direction
    right = np.array([np.cos(y), np.sin(y), 0.0])
    up = np.array([0.0, 0.0, 1.0])
    zc = np.cos(t) * fwd - np.sin(t) * up
    xc = right
    yc = np.cross(zc, xc)
    R = np.stack([xc, yc, zc])
    R.flags.writeable = False
    return R


@dataclass(frozen=True)
class Camera:
    """Pinhole camera over the floor; see the module docstring for every convention.

    Parameters: ``height_cm`` optical-centre height above the floor (cm); ``tilt_deg`` angle of
    the optical axis below the horizontal (90 = straight down); ``focal_mm`` focal length (mm);
    ``pixel_pitch_um`` pixel size (micrometres, square pixels); ``width_px``, ``height_px``
    image size in pixels; ``x_cm``, ``y_cm`` floor position of the optical centre (cm);
    ``yaw_deg`` heading about the vertical, counter-clockwise from ``+y`` seen from above.
    """
    height_cm: float
    tilt_deg: float
    focal_mm: float
    pixel_pitch_um: float
    width_px: int
    height_px: int
    x_cm: float = 0.0
    y_cm: float = 0.0
    yaw_deg: float = 0.0

    # ------------------------------------------------------------------ geometry
    @property
    def f_px(self) -> float:
        """Focal length in pixels."""
        return self.focal_mm * 1000.0 / self.pixel_pitch_um

    @property
    def principal_point(self) -> tuple[float, float]:
        """``(cx, cy)`` in pixels: the image centre, ``((W-1)/2, (H-1)/2)``."""
        return ((self.width_px - 1) / 2.0, (self.height_px - 1) / 2.0)

    @property
    def centre(self) -> np.ndarray:
        """Optical centre in world coordinates (cm), shape (3,)."""
        return np.array([self.x_cm, self.y_cm, self.height_cm], dtype=float)

    def rotation(self) -> np.ndarray:
        """World-to-camera rotation ``R`` (3x3); its rows are the camera axes ``x_c``
        (image right), ``y_c`` (image down), ``z_c`` (optical axis) in world coordinates.
        (A new array each call; computed once per tilt and yaw: the renderer asks often.)"""
        try:
            return _rotation(_key(self.tilt_deg), _key(self.yaw_deg)).copy()
        except TypeError:           # a value that cannot be a key (not hashable)
            return _rotation.__wrapped__((None, self.tilt_deg), (None, self.yaw_deg)).copy()

    def intrinsics(self) -> np.ndarray:
        """Camera matrix ``K`` (3x3, pixels), OpenCV convention."""
        cx, cy = self.principal_point
        f = self.f_px
        return np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])

    def extrinsics(self) -> tuple[np.ndarray, np.ndarray]:
        """``(R, t)``: ``X_c = R @ X_world + t`` (cm), OpenCV convention; ``t`` has shape (3,)."""
        R = self.rotation()
        return R, -R @ self.centre

    # ------------------------------------------------------------------ projection
    def to_camera(self, points_xyz: np.ndarray) -> np.ndarray:
        """World points (N,3) or (3,) in cm -> camera-frame points (N,3) in cm."""
        P = np.atleast_2d(np.asarray(points_xyz, dtype=float))
        R, t = self.extrinsics()
        return P @ R.T + t

    def in_front(self, points_xyz: np.ndarray) -> np.ndarray:
        """(N,) bool: the points are strictly in front of the camera (``z_c > 0``)."""
        return self.to_camera(points_xyz)[:, 2] > 0.0

    def project(self, points_xyz: np.ndarray) -> np.ndarray:
        """Project world points (N,3) (or one point (3,)) in cm to pixels, (N,2) float
        ``(u, v)``. Points not in front of the camera give NaN. Points outside the image
        are projected normally (the result may lie outside ``[0, W-1] x [0, H-1]``)."""
        Pc = self.to_camera(points_xyz)
        z = Pc[:, 2]
        ok = z > 0.0
        zs = np.where(ok, z, np.nan)
        cx, cy = self.principal_point
        f = self.f_px
        return np.stack([f * Pc[:, 0] / zs + cx, f * Pc[:, 1] / zs + cy], axis=1)

    def in_image(self, uv: np.ndarray) -> np.ndarray:
        """(N,) bool: pixel coordinates fall on the sensor (inside the pixels' area,
        ``-0.5 <= u < W - 0.5`` and likewise for ``v``); NaN gives False."""
        uv = np.atleast_2d(np.asarray(uv, dtype=float))
        with np.errstate(invalid="ignore"):
            return ((uv[:, 0] >= -0.5) & (uv[:, 0] < self.width_px - 0.5)
                    & (uv[:, 1] >= -0.5) & (uv[:, 1] < self.height_px - 0.5))

    def ray_directions(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """World-frame directions (..., 3) of the rays through pixel coordinates ``(u, v)``
        (not normalised; the component along the optical axis is 1 in camera units)."""
        u = np.asarray(u, dtype=float)
        v = np.asarray(v, dtype=float)
        cx, cy = self.principal_point
        f = self.f_px
        R = self.rotation()
        xn = (u - cx) / f
        yn = (v - cy) / f
        # d_world = R^T @ (xn, yn, 1)
        return (xn[..., None] * R[0] + yn[..., None] * R[1] + R[2])

    def ray(self, u: np.ndarray, v: np.ndarray, plane_z: float = 0.0) -> np.ndarray:
        """Back-project pixel coordinates onto the horizontal plane ``z = plane_z`` (cm).

        ``u``, ``v`` are scalars or arrays of the same shape; returns world points of shape
        ``u.shape + (3,)``. Rays that are parallel to the plane or meet it behind the camera
        give NaN.
        """
        d = self.ray_directions(u, v)
        C = self.centre
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (plane_z - C[2]) / d[..., 2]
        s = np.where(np.isfinite(s) & (s > 0.0), s, np.nan)
        return C + s[..., None] * d

    # ------------------------------------------------------------------ discs / labels
    def plane_homography(self, plane_z: float = 0.0) -> np.ndarray:
        """3x3 homography from plane coordinates ``(x, y, 1)`` on ``z = plane_z`` (cm) to
        homogeneous pixels."""
        R, t = self.extrinsics()
        return self.intrinsics() @ np.column_stack([R[:, 0], R[:, 1], R[:, 2] * plane_z + t])

    def disc_boundary(self, center_xyz, radius_cm: float, n: int = 720) -> np.ndarray:
        """(n,3) world points on the boundary circle of a horizontal disc."""
        c = np.asarray(center_xyz, dtype=float)
        a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
        return np.stack([c[0] + radius_cm * np.cos(a), c[1] + radius_cm * np.sin(a),
                         np.full(n, c[2])], axis=1)

    def disc_extent(self, center_xyz, radius_cm: float, n: int = 720,
                    method: str = "exact") -> DiscExtent:
        """Image bounding box of a horizontal disc (centre (3,) in cm, radius in cm).

        ``method="exact"`` (default) computes the tangent lines of the projected ellipse
        analytically (dual conic), so the box is exact; ``method="sampled"`` projects ``n``
        boundary points and takes their min/max (an inner approximation, error
        ~ (pi/n)^2/2 of the radius). The whole circle must be in front of the camera
        (ValueError otherwise). Returns :class:`DiscExtent`; its ``centre`` is the
        projection of the disc's centre.
        """
        c = np.asarray(center_xyz, dtype=float)
        boundary = self.disc_boundary(c, radius_cm, max(int(n), 16))
        if not np.all(self.in_front(boundary)):
            raise ValueError("the disc is not entirely in front of the camera")
        uc, vc = self.project(c)[0]
        if method == "sampled":
            uv = self.project(boundary)
            return DiscExtent(float(uv[:, 0].min()), float(uv[:, 0].max()),
                              float(uv[:, 1].min()), float(uv[:, 1].max()),
                              (float(uc), float(vc)))
        if method != "exact":
            raise ValueError(f"unknown method {method!r}")
        # circle in plane coordinates relative to its centre: x^2 + y^2 - r^2 = 0
        H = self.plane_homography(c[2]) @ np.array([[1.0, 0.0, c[0]],
                                                     [0.0, 1.0, c[1]],
                                                     [0.0, 0.0, 1.0]])
        # dual conic of the circle: diag(r^2, r^2, -1); image dual conic H C* H^T
        D = H @ np.diag([radius_cm ** 2, radius_cm ** 2, -1.0]) @ H.T
        # vertical tangent line (1, 0, -u): D00 - 2 u D02 + u^2 D22 = 0
        def roots(a: float, b: float, cc: float) -> tuple[float, float]:
            # solve cc*s^2 - 2*b*s + a = 0
            disc = b * b - a * cc
            if disc < 0 or cc == 0:
                raise ValueError("degenerate projected disc")
            r = np.sqrt(disc)
            s1, s2 = (b - r) / cc, (b + r) / cc
            return (min(s1, s2), max(s1, s2))
        umin, umax = roots(D[0, 0], D[0, 2], D[2, 2])
        vmin, vmax = roots(D[1, 1], D[1, 2], D[2, 2])
        return DiscExtent(float(umin), float(umax), float(vmin), float(vmax),
                          (float(uc), float(vc)))

    def label_measurements(self, center_xyz, radius_cm: float) -> LabelMeasurement:
        """Width ``x'``, length ``y'`` (pixels) and centres of a horizontal disc label."""
        return label_measurements(self, center_xyz, radius_cm)


def label_measurements(camera: Camera, center_xyz, radius_cm: float) -> LabelMeasurement:
    """Ground truth for a label (horizontal disc, centre (3,) in cm, radius cm) seen by
    ``camera``: width ``x' = umax - umin`` along ``u``, length ``y' = vmax - vmin`` along ``v``
    (the camera's forward direction), both in pixels, from the exact projected bounding box."""
    ext = camera.disc_extent(center_xyz, radius_cm)
    return LabelMeasurement(ext.width, ext.length, ext.centre, ext.box_centre, ext)


def label_gaps(follower: DiscExtent, leader: DiscExtent) -> tuple[float, float]:
    """Edge-to-edge image gaps between two labels, in pixels (docs/algorithms.md §8).

    ``d'`` (longitudinal, along ``v``): the gap between the leader's near edge and the
    follower's far edge, ``follower.vmin - leader.vmax`` when the leader is above (further
    forward than) the follower in the image, else ``leader.vmin - follower.vmax``.
    ``s'`` (lateral, along ``u``): the gap between the boxes' facing sides,
    ``max(leader.umin - follower.umax, follower.umin - leader.umax)``.
    Negative values mean the boxes overlap in that direction. Returns ``(d', s')``.
    """
    if leader.centre[1] <= follower.centre[1]:
        d = follower.vmin - leader.vmax
    else:
        d = leader.vmin - follower.vmax
    s = max(leader.umin - follower.umax, follower.umin - leader.umax)
    return float(d), float(s)
