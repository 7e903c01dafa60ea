"""The rendered test scenes of the tracking chain (issue 9), described in one place.

Each scene is a short list of :class:`models.render.Scene` frames (the renderer's own scene
description; nothing else describes them) played from reset through camera -> cam_rx ->
demosaic -> colour_disc -> noise_filter -> tracker -> 2 x PPIR. tests/test_scenes.py runs all
of them in one simulator run per simulator (the tracker and the PPIRs reset in the vertical
blanking before every scene, the top's ``py_rst``), scores the RTL against the chained models
(every tap, the marks, the records, values and clocks), and compares the models' outputs with
the stored reference (tests/reference/scenes.npz, written only by ``make reference``: see
tb/reference.py). scripts/detect_accuracy.py takes its lighting cases from these scenes and
scripts/tracker_accuracy.py its box-outlier census and its PPIR sweep's echelon
(:func:`echelon`), both measured against the renderer's truth.

The set's parameters (stated in the docs that use them):

* frame 96 x 72 at the pixel scale of a 160 x 128 frame (pixel pitch 35.2 um, 8 mm lens):
  the camera of the default scene (150 cm high, 45 deg tilt, 150 cm behind the field's
  middle) with the central 60 % of its field of view, so the 6 cm blue discs are 6-8 px wide
  while the Icarus run stays short (at the 128 x 96 scale a far label is 2 rows after the
  noise filter's 3-row AND and does not lock);
* the tracker's docking rectangles are the three column thirds over the full height (so a
  robot anywhere across the field locks in its third); lock_thr 4 and lost_min 2 (a far
  label is about 10 marks at this size; the tracker's defaults, 8 and 4, are sized for
  larger frames); win_k and win_min the defaults (16/16 label, 4 px);
* colour_disc: the register map's defaults (adaptive mode); demosaic linear, GRBG.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from models import tracker as tm
from models.camera import Camera
from models.colour_disc import ColourDisc
from models.demosaic import Demosaic
from models.noise_filter import NoiseFilter
from models.pipeline import Chain
from models.render import Render, Robot, Scene, default_scene, render

W, H = 96, 72
PITCH_UM = 4.4 * 1280 / 160          # the pixel scale of a 160 x 128 frame
PATTERN = "GRBG"
TIMING = {"hblank": 8, "fv_pre": 4, "fv_post": 4, "vblank": 6 * W}
FIRST_CLOCK = 9                      # the harness's first input sample's clock minus fv_pre
#                                      (its input monitor: the first sample on clock 13)
LABEL_Z = 12.0                       # the default robot's label height (cm)


def docks(w: int = W, h: int = H):
    """The column thirds over the full height."""
    return tuple((r * w // 3, (r + 1) * w // 3 - 1, 0, h - 1) for r in range(tm.ROBOTS))


SETTINGS = {"docks": docks(), "lock_thr": 4, "lost_min": 2}


def camera(w: int = W, h: int = H, pitch_um: float = PITCH_UM) -> Camera:
    return Camera(height_cm=150.0, tilt_deg=45.0, focal_mm=8.0, pixel_pitch_um=pitch_um,
                  width_px=w, height_px=h, x_cm=0.0, y_cm=-150.0)


def base(seed: int, **kw) -> Scene:
    """The default scene's lighting, carpet and noise with the set's camera, no robot."""
    kw.setdefault("camera", camera())
    return default_scene(W, H, seed=seed, robots=[], **kw)


def robot_at(cam: Camera, u: float, v: float, **kw) -> Robot:
    """A robot whose label centre projects onto pixel (u, v)."""
    z = kw.get("body_height_cm", LABEL_Z)
    p = cam.ray(np.array([float(u)]), np.array([float(v)]), plane_z=z)
    return Robot(float(p[0][0]), float(p[0][1]), 90.0, **kw)


def thirds_u(w: int = W) -> tuple[float, float, float]:
    return tuple((r + 0.5) * w / 3 - 0.5 for r in range(3))


@dataclass(frozen=True)
class SceneCase:
    name: str
    what: str                        # one line: what the scene is for
    frames: tuple                    # Scene per frame (the tracker keeps its state between)


def _docked(seed: int, **kw) -> Scene:
    cam = kw.get("camera", camera())
    return dataclasses.replace(base(seed, **kw), robots=[robot_at(cam, u, 0.8 * H)
                                                         for u in thirds_u()])


def _specular() -> Scene:
    """A highlight on robot 1's blue disc: the lamp at the camera's mirror image about the
    vertical through the disc centre (same height), so the mirror point is the disc centre."""
    sc = _docked(13)
    cam = sc.camera
    c = sc.robots[1]
    lamp = (2 * c.x_cm - cam.x_cm, 2 * c.y_cm - cam.y_cm, cam.height_cm)
    return dataclasses.replace(sc, specular=0.6, shininess=300.0, lamp_xyz_cm=lamp)


def _shadows() -> Scene:
    """Self-shadow (the side walls turned from the light) and cast shadows: the light low
    from the left (azimuth 180, elevation 30 deg), deep shadows, and robot 1 three times as
    tall as the others, its shadow falling across half of robot 2's label (top_shadows)."""
    cam = camera()
    u0, u1, u2 = thirds_u()
    r1 = robot_at(cam, 56.0, 0.55 * H, body_height_cm=36.0)
    # robot 2 to the right of robot 1, bodies 17 cm apart along x, 6 cm nearer the camera
    # along y, so robot 1's shadow (towards +x) covers the far half of robot 2's top
    r2 = Robot(r1.x_cm + 17.0, r1.y_cm - 6.0, 90.0)
    r0 = robot_at(cam, u0, 0.75 * H)
    return dataclasses.replace(base(12, shadow=0.8, ambient=0.25, light_azimuth_deg=180.0,
                                    light_elevation_deg=30.0, top_shadows=True),
                               robots=[r0, r1, r2])


def _close_pair(seed: int, ahead_cm: float = 0.0) -> Scene:
    """Robots 1 and 2 side by side, bodies touching (15.5 cm centre to centre), across the
    boundary of their docking thirds, all three ``ahead_cm`` further up the field."""
    cam = camera()
    u0 = thirds_u()[0]
    r0 = robot_at(cam, u0, 0.6 * H)
    r1 = robot_at(cam, 2 * W / 3 - 7.5, 0.6 * H)
    r2 = Robot(r1.x_cm + 15.5, r1.y_cm, 90.0)
    return dataclasses.replace(base(seed), robots=[
        dataclasses.replace(r, y_cm=r.y_cm + ahead_cm) for r in (r0, r1, r2)])


def cases() -> list[SceneCase]:
    """The scenes, in the order they are played."""
    cam = camera()
    u0, u1, u2 = thirds_u()
    return [
        SceneCase("docked", "three robots in the lower part of their docking thirds, the "
                  "default lighting (gradient, cast shadows, noise)", (_docked(10),)),
        SceneCase("distances", "robots across the field: robot 0 far (row 6), robot 1 in the "
                  "middle (row 40), robot 2 near (row 66)",
                  (dataclasses.replace(base(11), robots=[
                      robot_at(cam, u0, 6.0), robot_at(cam, u1, 40.0),
                      robot_at(cam, u2, 66.0)]),)),
        SceneCase("shadows", "self-shadow and cast shadows, robot 2's label half in robot "
                  "1's shadow", (_shadows(),)),
        SceneCase("specular", "a specular highlight on robot 1's blue disc", (_specular(),)),
        SceneCase("carpet", "the bluish-green carpet dim and noisy (exposure 0.6, read noise "
                  "16 DN), no gradient: stray green marks all over it that the noise filter "
                  "removes", (_docked(14, exposure=0.6, noise_sigma=16.0, shot_noise=2.0,
                                      light_gradient=0.0),)),
        SceneCase("partly_out", "robot 2 half out of the right edge, robot 0 at the bottom "
                  "edge", (dataclasses.replace(base(15), robots=[
                      robot_at(cam, u0, H - 1.5), robot_at(cam, u1, 0.6 * H),
                      robot_at(cam, W - 1.5, 0.6 * H)]),)),
        SceneCase("close_pair", "robots 1 and 2 side by side across their docks' boundary; "
                  "in frame 2 (new noise) all three have driven 1.5 cm up the field (the "
                  "design speed, 8 labels/s at 34 fps) and are "
                  "tracked in the windows re-centred on frame 1", (_close_pair(16),
                                                                   _close_pair(17, 1.5))),
        SceneCase("empty", "no robot at all", (base(18),)),
    ]


def echelon(w: int, h: int, y: float, d: float, seed: int, lateral: float = 35.0) -> Scene:
    """The end-to-end PPIR sweep's scene (scripts/tracker_accuracy.py; the slow RTL test):
    the default scene at w x h, the leader (robot 0) at x = -lateral, d cm ahead of follower
    1 at x = 0, follower 2 at x = +lateral d cm behind it; follower 1 at floor y = y."""
    sc = default_scene(w, h, seed=seed)
    return dataclasses.replace(sc, robots=[Robot(-lateral, y + d, 90.0), Robot(0.0, y, 90.0),
                                           Robot(lateral, y - d, 90.0)])


def chain(settings: dict | None = None, mode: str | None = None, w: int = W,
          h: int = H) -> Chain:
    """The model chain of the set (other settings or frame size: ``settings`` over
    SETTINGS; at another size pass the docks too)."""
    cd = ColourDisc() if mode is None else ColourDisc(mode=mode)
    return Chain(Demosaic(PATTERN, "linear"), cd, NoiseFilter(("green", "blue")),
                 tm.Tracker(w, h, {**SETTINGS, **(settings or {})}))


def render_case(c: SceneCase) -> list[Render]:
    return [render(s) for s in c.frames]


def frames_of(all_cases: list[SceneCase] | None = None):
    """(bayer (F, H, W) uint16, [scene index per frame], [renders])."""
    cs = all_cases if all_cases is not None else cases()
    raws, idx, rs = [], [], []
    for k, c in enumerate(cs):
        for r in render_case(c):
            raws.append(r.bayer(PATTERN))
            idx.append(k)
            rs.append(r)
    return np.stack(raws), idx, rs


def reset_clocks(scene_of_frame: list[int], timing: dict = TIMING, w: int = W, h: int = H):
    """Rising edges on which to pulse the tracker's reset: halfway through the vertical
    blanking before the first frame of every scene but the first."""
    from models.stream import CameraTiming
    t = CameraTiming(**timing)
    period = t.frame_period(w, h)
    end = t.fv_pre + h * w + (h - 1) * t.hblank + t.fv_post     # fval falls
    return [FIRST_CLOCK + (k - 1) * period + end + t.vblank // 2
            for k in range(1, len(scene_of_frame)) if scene_of_frame[k] != scene_of_frame[k - 1]]


def model_outputs(c: SceneCase, renders: list[Render] | None = None) -> dict:
    """The chained models' outputs of one scene played from reset: per frame the tracker's
    input marks (packed {green, blue}), the three robots' records and the two followers' PPIR
    results (-1: none)."""
    rs = renders if renders is not None else render_case(c)
    raw = np.stack([r.bayer(PATTERN) for r in rs]).astype(np.int64)
    model = chain()
    f = raw.shape[0]
    clk = (np.arange(f)[:, None, None] * (H * (W + 8) + 6 * W) +
           np.arange(H)[None, :, None] * (W + 8) + np.arange(W)[None, None, :])
    s, v, cl = Chain(*model.stages[:-1]).taps(raw, clk)[-1]
    marks = s.pack(v).astype(np.int64)
    trk = model.stages[-1]
    res = trk.records(marks, cl)
    names = [n for n, _, _ in tm.record_spec(W, H)]
    recs = np.array([[[rb[n] for n in names] for rb in x.robots] for x in res], np.int64)
    ppir = np.full((f, 2, 4), -1, np.int64)
    from models.ppir import ppir_int
    for k, x in enumerate(res):
        for fo, pin in tm.ppir_inputs(x, trk.settings):
            r = ppir_int(pin.x0, pin.y0, pin.x1, pin.y1, pin.d, pin.s, pin.n, pin.triangle,
                         pin.beta_x100)
            ppir[k, fo] = [r["Rv"], r["Rh"], r["Rs"], r["Rc"]]
    return {"bayer": raw.astype(np.uint16), "marks": marks.astype(np.uint8), "records": recs,
            "ppir": ppir}


RECORD_FIELDS = tuple(n for n, _, _ in tm.record_spec(W, H))
