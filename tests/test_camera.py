"""Tests for models/camera.py: projection conventions, OpenCV agreement, disc extents."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from models.camera import Camera, label_gaps, label_measurements

CAMERAS = [
    Camera(150.0, 45.0, 8.0, 4.4, 1280, 1024, y_cm=-150.0),
    Camera(111.0, 30.0, 7.1, 2.2, 2592, 1944, x_cm=5.0, y_cm=-200.0, yaw_deg=17.0),
    Camera(51.0, 90.0, 4.0, 4.4, 160, 128),
    Camera(80.0, 75.0, 12.0, 5.2, 640, 480, x_cm=-20.0, y_cm=-30.0, yaw_deg=-120.0),
]


def _points_in_front(cam: Camera, n: int, rng: np.random.Generator) -> np.ndarray:
    """World points spread over the field of view at various heights and depths."""
    u = rng.uniform(-50, cam.width_px + 50, n)
    v = rng.uniform(-50, cam.height_px + 50, n)
    z = rng.uniform(0.0, 0.6 * cam.height_cm, n)
    pts = np.stack([cam.ray(u[i], v[i], z[i]) for i in range(n)])
    return pts[np.all(np.isfinite(pts), axis=1)]


@pytest.mark.parametrize("cam", CAMERAS)
def test_project_agrees_with_opencv(cam: Camera) -> None:
    rng = np.random.default_rng(1)
    pts = _points_in_front(cam, 200, rng)
    assert len(pts) > 50
    R, t = cam.extrinsics()
    rvec, _ = cv2.Rodrigues(R)
    uv_cv, _ = cv2.projectPoints(pts, rvec, t, cam.intrinsics(), None)
    np.testing.assert_allclose(cam.project(pts), uv_cv[:, 0, :], atol=1e-6, rtol=0)


@pytest.mark.parametrize("cam", CAMERAS)
def test_rotation_is_proper(cam: Camera) -> None:
    R, _ = cam.extrinsics()
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    # no roll: the image's right vector is horizontal
    assert abs(R[0, 2]) < 1e-12


@pytest.mark.parametrize("cam", CAMERAS)
def test_ray_inverts_project(cam: Camera) -> None:
    rng = np.random.default_rng(2)
    u = rng.uniform(0, cam.width_px - 1, 50)
    v = rng.uniform(0, cam.height_px - 1, 50)
    for h in (0.0, 10.0):
        P = cam.ray(u, v, plane_z=h)
        ok = np.all(np.isfinite(P), axis=1)
        assert ok.any()
        np.testing.assert_allclose(P[ok, 2], h, atol=1e-9)
        np.testing.assert_allclose(cam.project(P[ok]), np.stack([u, v], 1)[ok], atol=1e-7)


def test_point_below_topdown_camera_hits_principal_point() -> None:
    for w, h in ((160, 128), (1280, 1024), (64, 48)):
        cam = Camera(100.0, 90.0, 8.0, 4.4, w, h, x_cm=12.0, y_cm=-7.0, yaw_deg=33.0)
        uv = cam.project([12.0, -7.0, 0.0])[0]
        np.testing.assert_allclose(uv, [(w - 1) / 2, (h - 1) / 2], atol=1e-9)


def test_orientation_conventions() -> None:
    cam = Camera(100.0, 90.0, 8.0, 4.4, 160, 128)
    c = np.array(cam.principal_point)
    right = cam.project([10.0, 0.0, 0.0])[0] - c
    fwd = cam.project([0.0, 10.0, 0.0])[0] - c
    assert right[0] > 0 and abs(right[1]) < 1e-9      # +x -> image right
    assert fwd[1] < 0 and abs(fwd[0]) < 1e-9          # +y (forward) -> image up
    # tilted camera: further points are higher in the image
    cam = Camera(100.0, 40.0, 8.0, 4.4, 640, 480, y_cm=-100.0)
    assert cam.project([0.0, 30.0, 0.0])[0, 1] < cam.project([0.0, -10.0, 0.0])[0, 1]
    # yaw 90 looks along -x
    cam = Camera(100.0, 10.0, 8.0, 4.4, 640, 480, yaw_deg=90.0)
    assert cam.in_front([[-100.0, 0.0, 50.0]])[0] and not cam.in_front([[100.0, 0.0, 50.0]])[0]


def test_behind_camera_is_nan() -> None:
    cam = Camera(100.0, 30.0, 8.0, 4.4, 160, 128)
    pts = np.array([[0.0, -100.0, 100.0], [0.0, 200.0, 0.0]])
    assert list(cam.in_front(pts)) == [False, True]
    uv = cam.project(pts)
    assert np.all(np.isnan(uv[0])) and np.all(np.isfinite(uv[1]))


@pytest.mark.parametrize("cam", CAMERAS)
def test_disc_extent_matches_dense_sampling(cam: Camera) -> None:
    rng = np.random.default_rng(3)
    for _ in range(5):
        u = rng.uniform(0.2, 0.8) * cam.width_px
        v = rng.uniform(0.2, 0.8) * cam.height_px
        z = rng.uniform(0.0, 15.0)
        centre = cam.ray(u, v, plane_z=z)
        r = rng.uniform(2.0, 8.0)
        ext = cam.disc_extent(centre, r)
        brute = cam.project(cam.disc_boundary(centre, r, 200_000))
        assert ext.umin == pytest.approx(brute[:, 0].min(), abs=1e-5)
        assert ext.umax == pytest.approx(brute[:, 0].max(), abs=1e-5)
        assert ext.vmin == pytest.approx(brute[:, 1].min(), abs=1e-5)
        assert ext.vmax == pytest.approx(brute[:, 1].max(), abs=1e-5)
        # the sampled method agrees at n=720 to the expected chord error
        samp = cam.disc_extent(centre, r, n=720, method="sampled")
        tol = 1e-4 * max(ext.width, ext.length)
        assert samp.umin >= ext.umin - 1e-9 and samp.umin - ext.umin < tol
        assert samp.vmax <= ext.vmax + 1e-9 and ext.vmax - samp.vmax < tol
        np.testing.assert_allclose(ext.centre, cam.project(centre)[0], atol=1e-9)


def test_disc_extent_topdown_is_circle() -> None:
    cam = Camera(100.0, 90.0, 8.0, 4.4, 160, 128)
    ext = cam.disc_extent([0.0, 0.0, 10.0], 3.0)
    r_px = cam.f_px * 3.0 / 90.0
    assert ext.width == pytest.approx(2 * r_px)
    assert ext.length == pytest.approx(2 * r_px)
    np.testing.assert_allclose(ext.box_centre, ext.centre, atol=1e-9)


def test_label_measurements_and_gaps() -> None:
    cam = Camera(150.0, 45.0, 8.0, 4.4, 1280, 1024, y_cm=-150.0)
    lead = label_measurements(cam, [0.0, 24.0, 12.0], 3.0)
    foll = cam.label_measurements([0.0, 0.0, 12.0], 3.0)
    # the nearer (follower) label is bigger, and tilt shortens the length
    assert foll.width_px > lead.width_px and foll.length_px > lead.length_px
    assert lead.length_px < lead.width_px
    assert lead.width_px == lead.extent.umax - lead.extent.umin
    d, s = label_gaps(foll.extent, lead.extent)
    assert d > 0 and s < 0          # gap along v, overlapping along u
    assert d == pytest.approx(foll.extent.vmin - lead.extent.vmax)


def test_disc_behind_camera_rejected() -> None:
    cam = Camera(100.0, 0.0, 8.0, 4.4, 160, 128)
    with pytest.raises(ValueError):
        cam.disc_extent([0.0, 0.0, 100.0], 5.0)
