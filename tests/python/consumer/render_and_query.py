"""An outside program using the installed libclouds wheel as a user would (ctest's
python.wheel installs it into a scratch folder and runs this there):
    render_and_query.py SITE_DIR
Renders a tiny plate, writes its EXR and reads it back, asks the queries for the plate's own
rays and checks that they return its pixels, bakes a weather map and compares two plates."""
import pathlib
import sys
import tempfile

import numpy as np

import libclouds

site = pathlib.Path(sys.argv[1]).resolve()
where = pathlib.Path(libclouds.__file__).resolve()
assert site in where.parents, f"libclouds imported from {where}, not the installed {site}"

scene = libclouds.Scene.from_dict({"image": {"width": 32, "height": 18}, "clouds": {"steps": 16, "downsample": 1}})
textures = libclouds.TextureSet(scene)
plate = libclouds.render(scene, textures)
with tempfile.TemporaryDirectory() as tmp:
    exr = pathlib.Path(tmp) / "plate.exr"
    plate.write_exr(exr)
    read_back = libclouds.CheckPlate.read(exr).rgba
same_exr = read_back.tobytes() == plate.rgba.tobytes()

query = libclouds.Query(scene, textures)
py, px = np.mgrid[0:scene.height, 0:scene.width]
directions, jitter = query.camera_rays(px.ravel(), py.ravel())
radiance = query.radiance(directions, jitter, query.frames)
plate_bits = radiance["rgba"].tobytes() == plate.rgba.reshape(-1, 4).tobytes()
points = (directions * np.float32(8000)).astype(np.float32)
points[:, 1] = 2500
density = query.density(points)

weather = libclouds.bake_weather(size=64)
verdict = libclouds.compare(plate, plate)["verdict"]
try:
    query.density(points.astype(np.float64))
    refused = False
except TypeError:
    refused = True

print(f"consumer: {plate.width}x{plate.height} ({plate.kernel}), mean alpha {plate.rgba[..., 3].mean():.4f}, "
      f"EXR round trip {'ok' if same_exr else 'DIFFERS'}, radiance {'is' if plate_bits else 'DIFFERS FROM'} "
      f"the plate, mean density {density.mean():.4f} at 2500 m, weather {weather.shape}, self-check {verdict}")
sys.exit(0 if same_exr and plate_bits and density.min() >= 0 and verdict == "pass" and refused else 1)
