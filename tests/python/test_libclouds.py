"""The Python module against the C++ library: bits, no copies, errors.

Run by ctest (python.pytest, tests/python/CMakeLists.txt) with PYTHONPATH at the built
module and CLOUDS_CLOUDRENDER, CLOUDS_QUERY_REFERENCE naming the C++ programs it compares
with; run by hand, the comparisons without them are skipped.
"""
import json
import os
import subprocess

import numpy as np
import pytest

import libclouds

CLOUDRENDER = os.environ.get("CLOUDS_CLOUDRENDER")
QUERY_REFERENCE = os.environ.get("CLOUDS_QUERY_REFERENCE")


def tiny_scene(**clouds):
    """The default plate at 64 x 36 with few steps: a few milliseconds a render."""
    d = libclouds.Scene.default().to_dict()
    d["image"] = {"width": 64, "height": 36}
    d["clouds"].update({"steps": 32, **clouds})
    return libclouds.Scene.from_dict(d)


@pytest.fixture(scope="module")
def scene():
    return tiny_scene()


@pytest.fixture(scope="module")
def textures(scene):
    return libclouds.TextureSet(scene)


@pytest.fixture(scope="module")
def plate(scene, textures):
    return libclouds.render(scene, textures)


def test_plate_has_the_scenes_size_and_clouds(plate):
    assert plate.rgba.shape == (36, 64, 4) and plate.rgba.dtype == np.float32
    assert plate.volume_alpha.shape == (36, 64)
    assert plate.beauty is None  # no terrain
    assert 0 < plate.rgba[..., 3].mean() <= 1


def test_render_is_cloudrenders_plate_bit_for_bit(tmp_path, scene, plate):
    if not CLOUDRENDER:
        pytest.skip("CLOUDS_CLOUDRENDER not set")
    path = tmp_path / "scene.json"
    path.write_text(scene.to_json())
    exr = tmp_path / "plate.exr"
    subprocess.run([CLOUDRENDER, str(path), "-o", str(exr), "-q"], check=True)
    theirs = libclouds.CheckPlate.read(exr).rgba
    assert theirs.shape == plate.rgba.shape
    assert theirs.tobytes() == plate.rgba.tobytes()


def test_layers_are_the_plates_buffers_without_a_copy(scene, textures):
    p = libclouds.render(scene, textures)
    for name in ("rgba", "volume_alpha", "cloud_distance", "samples"):
        a = getattr(p, name)
        assert a.__array_interface__["data"][0] == p._buffer_address(name), name
        assert not a.flags.owndata
    a, b = p.rgba, p.rgba
    assert np.shares_memory(a, b)
    a[0, 0, 0] = 42.0  # one buffer: a write through one view shows in the other
    assert b[0, 0, 0] == 42.0
    # an array keeps the plate alive on its own
    expected = p.volume_alpha.copy()
    alpha = p.volume_alpha
    del p, a, b
    import gc
    gc.collect()
    assert np.array_equal(alpha, expected)


def test_isa_and_threads_change_no_bit(scene, textures, plate):
    scalar = libclouds.render(scene, textures, isa="scalar", threads=1)
    assert scalar.rgba.tobytes() == plate.rgba.tobytes()


def test_radiance_of_the_plates_rays_is_the_plate():
    scene = tiny_scene(downsample=1)
    textures = libclouds.TextureSet(scene)
    plate = libclouds.render(scene, textures)
    q = libclouds.Query(scene, textures)
    py, px = np.mgrid[0:scene.height, 0:scene.width]
    directions, jitter = q.camera_rays(px.ravel().astype(np.int32), py.ravel().astype(np.int32))
    r = q.radiance(directions, jitter, q.frames)
    assert r["rgba"].tobytes() == plate.rgba.reshape(-1, 4).tobytes()
    assert r["volume_alpha"].tobytes() == plate.volume_alpha.ravel().tobytes()
    assert r["cloud_distance"].tobytes() == plate.cloud_distance.ravel().tobytes()


def sample_points(n=257):
    # through the layer (1500..5000 m) and beside it, across the camera's view; 257: a tail lane
    rng = np.random.default_rng(23)
    p = rng.uniform([-8000, 0, -2000], [8000, 7000, 12000], size=(n, 3))
    return p.astype(np.float32)


def test_queries_are_the_cpp_querys(tmp_path, scene, textures):
    if not QUERY_REFERENCE:
        pytest.skip("CLOUDS_QUERY_REFERENCE not set")
    points = sample_points()
    (tmp_path / "scene.json").write_text(scene.to_json())
    points.tofile(tmp_path / "points.f32")
    subprocess.run([QUERY_REFERENCE, str(tmp_path / "scene.json"), str(tmp_path / "points.f32"),
                    str(tmp_path / "out.f32")], check=True)
    theirs = np.fromfile(tmp_path / "out.f32", dtype=np.float32).reshape(9, -1)
    q = libclouds.Query(scene, textures)
    w = q.weather(points)
    seg = q.transmittance(points, np.roll(points, -1, axis=0), steps=64)
    ours = [q.density(points), q.density(points, detail=False), w["coverage"], w["type"], w["precipitation"],
            w["height_fraction"], q.sun_transmittance(points), seg["transmittance"], seg["optical_depth"]]
    for i, values in enumerate(ours):
        assert values.dtype == np.float32 and values.shape == (len(points),)
        assert values.tobytes() == theirs[i].tobytes(), i
    assert (ours[0] > 0).any(), "no point in a cloud: the comparison would prove little"


def test_query_results_are_plausible(scene, textures):
    q = libclouds.Query(scene, textures)
    points = sample_points()
    t = q.transmittance(points, points + np.float32(100), rule="march")
    assert ((t["transmittance"] >= 0) & (t["transmittance"] <= 1)).all()
    sun = q.sun_transmittance(points)
    assert ((sun >= 0) & (sun <= 1)).all()
    assert q.isa in ("scalar", "sse4", "avx2", "avx512")


def test_a_wrong_dtype_or_shape_is_a_clear_error(scene, textures):
    q = libclouds.Query(scene, textures)
    with pytest.raises(TypeError, match="points must be a float32 array"):
        q.density(sample_points().astype(np.float64))
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\), got \(4, 2\)"):
        q.density(np.zeros((4, 2), np.float32))
    with pytest.raises(ValueError, match="C-contiguous"):
        q.density(np.zeros((3, 6), np.float32)[:, ::2])
    with pytest.raises(TypeError, match="px must be an int32 or int64 array"):
        q.camera_rays(np.zeros(2, np.float32), np.zeros(2, np.int32))


def test_a_non_finite_point_is_the_librarys_error(scene, textures):
    q = libclouds.Query(scene, textures)
    points = sample_points(4)
    points[2, 1] = np.nan
    with pytest.raises(libclouds.Error, match=r"y\[2\] is not finite"):
        q.density(points)
    with pytest.raises(libclouds.Error):
        q.transmittance(points, points, steps=0)


def test_scene_errors_carry_the_librarys_message(tmp_path):
    bad = {"clouds": {"stepz": 16}}
    with pytest.raises(libclouds.Error) as from_dict:
        libclouds.Scene.from_dict(bad)
    assert isinstance(from_dict.value, ValueError)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(libclouds.Error) as from_file:
        libclouds.Scene.load(path)
    # the same message but for the source it names
    message = str(from_dict.value)
    assert "clouds.stepz" in message and "<dict>" in message
    assert str(from_file.value) == message.replace("<dict>", str(path))
    if CLOUDRENDER:  # the command line reports the same words
        run = subprocess.run([CLOUDRENDER, str(path), "-o", str(tmp_path / "x.exr")], capture_output=True, text=True)
        assert run.returncode != 0 and str(from_file.value) in run.stderr
    with pytest.raises(libclouds.Error, match="no_such_scene.json"):
        libclouds.Scene.load(tmp_path / "no_such_scene.json")


def test_scene_round_trips_through_a_dict(scene):
    again = libclouds.Scene.from_dict(scene.to_dict())
    assert again.to_json() == scene.to_json()
    assert (again.width, again.height) == (64, 36)


def test_textures_are_the_scenes_bakes(textures):
    assert textures.weather.dtype == np.uint8 and textures.weather.ndim == 3
    assert textures.shape(0).shape == (128, 128, 128)
    assert any("baked" in where for _, where in textures.provenance)
    with pytest.raises(IndexError):
        textures.detail(99)


def test_noise_bakes():
    w = libclouds.bake_weather(size=32, seed=3)
    assert w.shape == (32, 32, 3) and w.dtype == np.float32
    assert np.array_equal(w, libclouds.bake_weather(size=32, seed=3))  # deterministic
    assert not np.array_equal(w, libclouds.bake_weather(size=32, seed=4))
    shape = libclouds.bake_shape(size=16, packed_only=True)
    assert shape["rgba"] is None and shape["packed"].shape == (16, 16, 16)
    assert ((shape["packed"] >= 0) & (shape["packed"] <= 1)).all()
    assert libclouds.bake_blue_noise(size=16).shape == (16, 16)
    assert len(libclouds.weather_random(1)) == 3
    with pytest.raises(libclouds.Error, match="bakeCurl: size must be in"):
        libclouds.bake_curl(size=1)


def test_compare_is_cloudchecks_verdict(plate):
    same = libclouds.compare(plate, plate)
    assert same["verdict"] == "pass" and same["error_map"].shape == (36, 64)
    assert same["error_map"].max() == 0
    off = plate.rgba.copy()
    off[..., :3] += 0.3
    worse = libclouds.compare(plate, off, flip=False)
    assert worse["verdict"] == "fail" and worse["flip_map"] is None
    lenient = libclouds.CheckThresholds()
    lenient.fail = lenient.hard_fail = lenient.warn = lenient.hard_warn = 0.5
    assert libclouds.compare(plate, off, lenient, flip=False)["verdict"] == "pass"
    with pytest.raises(libclouds.Error):
        libclouds.compare(plate, np.zeros((2, 2, 4), np.float32))
