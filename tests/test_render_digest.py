"""The renderer's output, held bit for bit: stored sha256 digests of every frame and every
ground-truth field for the scenes of models.render.digest_cases (default scene at five sizes up
to 1280x1024, every floor, shadows, specular highlights, noise, robots partly or wholly out of
view, a robot straddling the camera plane, occlusion, a three-frame sequence).

The digests (tests/reference/render_digests.json) were written by the renderer as it was before
it was made fast; they change only through `python -m models.render --write-digests`, which
prints every case and field that changed. If a change of the output is intended, regenerate
them and say so in the commit.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from models import render as rd


def _stored() -> dict:
    return json.loads(rd.DIGESTS.read_text())


def test_renderer_reproduces_the_stored_digests() -> None:
    lines = rd.diff_digests(_stored(), rd.compute_digests())
    assert not lines, ("the renderer's output changed (if intended: python -m models.render "
                       "--write-digests):\n" + "\n".join(lines))


def test_digests_see_a_one_value_change() -> None:
    """The check above cannot pass vacuously: one DN, one coverage sample, one extent bit
    change a digest, and the diff names the case and field."""
    name, scene = rd.digest_cases()[0]
    r = rd.render(scene)
    base = rd.frame_digests(r)
    assert base == _stored()[name]
    r.rgb12[3, 5, 1] += 1                  # green, sampled by GRBG at odd row, odd column
    assert rd.frame_digests(r)["rgb12"] != base["rgb12"]
    assert rd.frame_digests(r)["bayer_GRBG"] != base["bayer_GRBG"]
    r.truth[1].disc_coverage[0, 0] = np.float32(1e-7)
    new = rd.frame_digests(r)
    assert new["truth1.disc_coverage"] != base["truth1.disc_coverage"]
    de = r.truth[2].disc_extent
    r.truth[2].disc_extent = de._replace(umin=float(np.nextafter(de.umin, np.inf)))
    new = rd.frame_digests(r)
    assert new["truth2.geometry"] != base["truth2.geometry"]
    lines = rd.diff_digests({name: base}, {name: new})
    assert [ln.split(" changed")[0] for ln in lines] == [
        f"{name}: bayer_GRBG", f"{name}: rgb12", f"{name}: truth1.disc_coverage", f"{name}: truth2.geometry"]
    assert rd.diff_digests({name: base}, {}) == [f"{name}: no longer rendered"]


def _cases(*prefixes: str) -> list:
    return [(n, s) for n, s in rd.digest_cases() if n.startswith(prefixes)]


def test_output_does_not_depend_on_the_cache(monkeypatch) -> None:
    """Without the per-scene cache (every frame from scratch), after a cold start and with
    the cache warm, the frames are the stored ones; what a caller gets is its own."""
    stored = _stored()
    cases = _cases("sequence", "edges", "occlusion", "no_robots", "wood_t3")
    monkeypatch.setattr(rd, "CACHE_BYTES", 0)
    rd.clear_cache()
    for name, scene in cases:
        assert rd.frame_digests(rd.render(scene)) == stored[name], name
        assert rd.cache_bytes() == 0
    monkeypatch.setattr(rd, "CACHE_BYTES", 256 << 20)
    rd.clear_cache()
    for _ in range(2):                       # cold, then warm
        for name, scene in cases:
            r = rd.render(scene)
            assert rd.frame_digests(r) == stored[name], name
            r.rgb_clean[:] = 0.5              # the caller's arrays are not the cache's
            for t in r.truth:
                t.disc_coverage[:] = 1.0
            r.rgb12[:] = 7


def test_cache_is_bounded(monkeypatch) -> None:
    """The cache never holds more than CACHE_BYTES, dropping the least recently used arrays:
    with room for about two 64x48 scenes (measured from the cache itself, not from a formula
    of what an entry holds), the oldest scene's floor is dropped, the newest is kept whole (a
    second render of it makes nothing new), and an array larger than the bound is not kept."""
    rd.clear_cache()
    rd.render(rd.default_scene(64, 48, texture_seed=0))
    one = rd.cache_bytes()
    assert one > 0
    bound = 2 * one
    monkeypatch.setattr(rd, "CACHE_BYTES", bound)
    rd.clear_cache()
    for t in range(4):
        rd.render(rd.default_scene(64, 48, texture_seed=t))
        assert 0 < rd.cache_bytes() <= bound
    albedo_seeds = [k[3] for k in rd._cache if k[0] == "albedo"]
    assert repr(3) in albedo_seeds and repr(0) not in albedo_seeds, albedo_seeds
    keys, held = list(rd._cache), rd.cache_bytes()
    rd.render(rd.default_scene(64, 48, texture_seed=3))   # the newest scene: all cached
    assert sorted(map(repr, rd._cache)) == sorted(map(repr, keys)) and rd.cache_bytes() == held
    rd.render(rd.default_scene(640, 512))                  # too big for the cache: not kept
    assert rd.cache_bytes() <= bound
    assert not [k for k in rd._cache if k[0] == "albedo" and "width_px=640" in k[1]]
    rd.clear_cache()
    assert rd.cache_bytes() == 0


def test_a_failed_frame_leaves_no_trace(monkeypatch) -> None:
    """A frame that fails while its robots are rendered (the noise worker thread drawing
    meanwhile) raises on the caller's thread and does not hang; the worker stops, and the
    next frames are the stored ones."""
    stored = _stored()
    name, scene = _cases("sequence_320x256_frame0")[0]
    assert scene.camera.width_px * scene.camera.height_px >= rd._THREAD_PIXELS  # threaded

    def fail(*args, **kwargs):
        raise RuntimeError("a pass failed")
    real = rd._render_pass
    monkeypatch.setattr(rd, "_render_pass", fail)
    with pytest.raises(RuntimeError, match="a pass failed"):
        rd.render(scene)
    monkeypatch.setattr(rd, "_render_pass", real)
    for _ in range(2):
        assert rd.frame_digests(rd.render(scene)) == stored[name]


def test_lazy_images_are_the_callers_own() -> None:
    """``rgb`` and ``rgb_clean``, made when first read, are new arrays each frame: writing
    to them changes neither the cache nor the next frame."""
    name, scene = _cases("default_160x128")[0]
    a = rd.render(scene)
    a.rgb_clean[:] = 0.25
    a.rgb[:] = 0.75
    b = rd.render(scene)
    assert rd.frame_digests(b) == _stored()[name]
    assert not np.shares_memory(a.rgb_clean, b.rgb_clean)
    np.testing.assert_array_equal(b.rgb, b.rgb12 / np.float32(4095))


@pytest.mark.parametrize("guess", [rd._U32_PER_DRAW, 1.3])
def test_noise_drawn_on_two_threads_is_the_single_draw(monkeypatch, guess) -> None:
    """The frame's noise, its second half drawn by a second thread from a copy of the
    generator advanced to about where that half starts, is bit for bit one draw of the whole
    (``rng.standard_normal``); with a bad guess of where the second half starts (1.3) no
    junction is found and the rest is drawn after the first half, the same values again."""
    monkeypatch.setattr(rd, "_U32_PER_DRAW", guess)
    junctions = []
    real = rd._junction
    monkeypatch.setattr(rd, "_junction", lambda a, b: junctions.append(real(a, b)) or
                        junctions[-1])
    for seed, n in ((0, 300_001), (5, 1 << 20)):
        ref = np.random.default_rng([seed, 0xB0B]).standard_normal(n, dtype=np.float32)
        out = np.full(n, np.nan, np.float32)
        shown = []
        rd._draw_normals(np.random.default_rng([seed, 0xB0B]), out, 1 << 16,
                         lambda k: shown.append(k) or True)
        assert np.array_equal(out.view(np.uint32), ref.view(np.uint32))
        assert shown == sorted(shown) and shown[-1] == n
    assert len(junctions) == 2
    assert all((i is None) == (guess == 1.3) for i, _ in junctions)
