// libclouds.TextureSet: a scene's six textures, baked (the built-in defaults) or read from
// its files, shared with every render and query made from it.
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <clouds/textures.h>

#include "bindings.h"

namespace clouds::python {

std::shared_ptr<const TextureSet> texturesOr(const nb::object& textures, const Scene& scene) {
  if (!textures.is_none()) return nb::cast<const Textures&>(textures).set;
  nb::gil_scoped_release release;
  return loadTextures(scene);
}

namespace {
// A texel grid as a read-only array whose owner is the TextureSet object (the set is
// immutable, so a view is safe for as long as it lives).
using ConstBytes = nb::ndarray<nb::numpy, const uint8_t>;
ConstBytes imageView(const Image8& img, nb::handle owner) {
  if (img.channels == 1) return ConstBytes(img.texels.data(), {size_t(img.height), size_t(img.width)}, owner);
  return ConstBytes(img.texels.data(), {size_t(img.height), size_t(img.width), size_t(img.channels)}, owner);
}
ConstBytes volumeView(const std::vector<Volume8>& chain, size_t level, nb::handle owner) {
  if (level >= chain.size())
    throw nb::index_error(("mip level " + std::to_string(level) + " of " + std::to_string(chain.size())).c_str());
  const Volume8& v = chain[level];
  return ConstBytes(v.texels.data(), {size_t(v.depth), size_t(v.height), size_t(v.width)}, owner);
}
}  // namespace

void bindTextures(nb::module_& m) {
  nb::class_<Textures>(m, "TextureSet",
                       "The textures a scene reads: its files, or the built-in bakes for those it leaves "
                       "null (baked once per process and kept in the persistent texture cache).")
      .def(
          "__init__",
          [](Textures* self, const Scene& scene, bool persistentCache, const std::filesystem::path& cacheDir) {
            TextureCacheOptions cache;
            cache.persistent = persistentCache;
            cache.directory = cacheDir;
            std::shared_ptr<const TextureSet> set;
            {
              nb::gil_scoped_release release;
              set = loadTextures(scene, {}, cache);
            }
            new (self) Textures{std::move(set)};
          },
          nb::arg("scene"), nb::arg("persistent_cache") = true, nb::arg("cache_dir") = std::filesystem::path(),
          "Load the scene's textures (clouds::loadTextures); `cache_dir` empty: $CLOUDS_CACHE_DIR, else "
          "the user's cache.")
      .def_prop_ro("provenance", [](const Textures& t) { return t.set->provenance; },
                   "(texture, where it came from) pairs: a baked default's parameters or a file path.")
      // images: (height, width[, channels]) with row 0 the bottom (v = 0), as the shader samples
      .def_prop_ro("weather", [](nb::handle self) { return imageView(nb::cast<const Textures&>(self).set->weather, self); })
      .def_prop_ro("curl", [](nb::handle self) { return imageView(nb::cast<const Textures&>(self).set->curl, self); })
      .def_prop_ro("blue_noise",
                   [](nb::handle self) { return imageView(nb::cast<const Textures&>(self).set->blueNoise, self); })
      .def_prop_ro("alto", [](nb::handle self) { return imageView(nb::cast<const Textures&>(self).set->alto, self); })
      // volumes: (depth, height, width) of a mip level, 0 the finest
      .def(
          "shape",
          [](nb::handle self, size_t level) { return volumeView(nb::cast<const Textures&>(self).set->shape, level, self); },
          nb::arg("level") = 0, "The packed shape volume's mip level, uint8 (depth, height, width).")
      .def(
          "detail",
          [](nb::handle self, size_t level) { return volumeView(nb::cast<const Textures&>(self).set->detail, level, self); },
          nb::arg("level") = 0, "The packed detail volume's mip level, uint8 (depth, height, width).")
      .def_prop_ro("mip_levels", [](const Textures& t) { return t.set->shape.size(); });
}

}  // namespace clouds::python
