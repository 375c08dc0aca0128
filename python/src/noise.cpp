// libclouds.bake_*: the texture bakers of clouds/noise.h (SHADER.md 2), float texels in
// [0, 1] moved into numpy without a copy. Images are (height, width[, channels]) with row 0
// the bottom (v = 0); volumes (depth, height, width[, channels]); one channel drops its axis.
#include <nanobind/stl/string.h>

#include <clouds/noise.h>

#include "bindings.h"

namespace clouds::python {

namespace {

nb::ndarray<nb::numpy, float> imageArray(ImageF&& img) {
  const size_t h = size_t(img.height), w = size_t(img.width), c = size_t(img.channels);
  if (c == 1) return ownedArray(std::move(img.texels), {h, w});
  return ownedArray(std::move(img.texels), {h, w, c});
}

nb::object volumeArray(VolumeF&& v) {
  if (v.empty()) return nb::none();
  const size_t d = size_t(v.depth), h = size_t(v.height), w = size_t(v.width), c = size_t(v.channels);
  if (c == 1) return nb::cast(ownedArray(std::move(v.texels), {d, h, w}));
  return nb::cast(ownedArray(std::move(v.texels), {d, h, w, c}));
}

}  // namespace

void bindNoise(nb::module_& m) {
  m.def(
      "bake_shape",
      [](int size, uint32_t seed, int perlinFrequency, int perlinOctaves, int worleyBase, bool packedOnly) {
        ShapeBakeOptions o{size, seed, perlinFrequency, perlinOctaves, worleyBase, packedOnly};
        ShapeVolumes v;
        {
          nb::gil_scoped_release release;
          v = bakeShape(o);
        }
        nb::dict d;
        d["rgba"] = volumeArray(std::move(v.rgba));
        d["packed"] = volumeArray(std::move(v.packed));
        return d;
      },
      nb::arg("size") = 128, nb::arg("seed") = 0, nb::arg("perlin_frequency") = 8, nb::arg("perlin_octaves") = 3,
      nb::arg("worley_base") = 4, nb::arg("packed_only") = false,
      "The base-shape volume (SHADER.md 2.1): {'rgba': (s, s, s, 4) or None with packed_only, 'packed': (s, s, s)}.");
  m.def(
      "bake_detail",
      [](int size, uint32_t seed) {
        DetailVolumes v;
        {
          nb::gil_scoped_release release;
          v = bakeDetail({size, seed});
        }
        nb::dict d;
        d["rgb"] = volumeArray(std::move(v.rgb));
        d["packed"] = volumeArray(std::move(v.packed));
        return d;
      },
      nb::arg("size") = 32, nb::arg("seed") = 0, "The detail volume (SHADER.md 2.1): {'rgb': (s, s, s, 3), 'packed': (s, s, s)}.");
  m.def(
      "bake_weather",
      [](int size, uint32_t seed) {
        ImageF img;
        {
          nb::gil_scoped_release release;
          img = bakeWeather({size, seed});
        }
        return imageArray(std::move(img));
      },
      nb::arg("size") = 512, nb::arg("seed") = 1, "The weather map (SHADER.md 2.2): coverage, type, precipitation, (s, s, 3).");
  m.def(
      "bake_curl", [](int size, uint32_t seed) { return imageArray(bakeCurl(size, seed)); }, nb::arg("size") = 128,
      nb::arg("seed") = 0, "The curl field, rgb = curl * 0.5 + 0.5, (s, s, 3).");
  m.def(
      "bake_blue_noise",
      [](int size, uint32_t seed) {
        ImageF img;
        {
          nb::gil_scoped_release release;
          img = bakeBlueNoise(size, seed);
        }
        return imageArray(std::move(img));
      },
      nb::arg("size") = 128, nb::arg("seed") = 0, "Blue noise (void and cluster), uniform over [0, 1), (s, s).");
  m.def(
      "bake_alto", [](int width, int height, uint32_t seed) { return imageArray(bakeAlto(width, height, seed)); },
      nb::arg("width") = 1024, nb::arg("height") = 512, nb::arg("seed") = 0,
      "Tileable high-altitude (cirrus) streaks, (height, width).");
  m.def(
      "weather_random",
      [](uint32_t seed) {
        const WeatherRandom r = weatherRandom(seed);
        return nb::make_tuple(r.x, r.y, r.z);
      },
      nb::arg("seed"), "The random triple R of SHADER.md 2.2 for a weather seed.");
}

}  // namespace clouds::python
