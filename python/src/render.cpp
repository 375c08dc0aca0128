// libclouds.render and libclouds.Plate: a plate rendered into C++ buffers that numpy then
// views in place. Each layer's array owns a share of the plate through a capsule, so an
// array outlives the Plate object and nothing is copied.
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <clouds/renderer.h>

#include "bindings.h"

namespace clouds::python {

namespace {

/// What Python holds of a render: the plate (shared with its layers' arrays) and its scene
/// (what the EXR's header and the preview need).
struct PyPlate {
  std::shared_ptr<Plate> plate;
  Scene scene;
};

using FloatArray = nb::ndarray<nb::numpy, float>;

// A layer of `channels` floats per pixel as (height, width[, channels]); None when the plate
// does not have it (the terrain's layers without a terrain).
nb::object layer(const PyPlate& p, std::vector<float> Plate::*member, size_t channels) {
  std::vector<float>& values = (*p.plate).*member;
  if (values.empty()) return nb::none();
  auto* share = new std::shared_ptr<Plate>(p.plate);
  nb::capsule owner(share, [](void* s) noexcept { delete static_cast<std::shared_ptr<Plate>*>(s); });
  const size_t h = size_t(p.plate->height), w = size_t(p.plate->width);
  FloatArray a = channels == 1 ? FloatArray(values.data(), {h, w}, owner) : FloatArray(values.data(), {h, w, channels}, owner);
  return nb::cast(a, nb::rv_policy::reference);
}

std::vector<float> Plate::*layerMember(const std::string& name) {
  if (name == "rgba") return &Plate::rgba;
  if (name == "volume_alpha") return &Plate::volumeAlpha;
  if (name == "cloud_distance") return &Plate::cloudDistance;
  if (name == "samples") return &Plate::samples;
  if (name == "beauty") return &Plate::beauty;
  if (name == "depth") return &Plate::depth;
  if (name == "cloud_shadow") return &Plate::cloudShadow;
  throw nb::value_error(("no plate layer '" + name + "'").c_str());
}

}  // namespace

void bindRender(nb::module_& m) {
  nb::class_<PyPlate>(m, "Plate",
                      "A rendered plate. Its layers are float32 arrays over the render's own buffers "
                      "(row 0 = top, premultiplied RGBA as the shader computes it).")
      .def_prop_ro("width", [](const PyPlate& p) { return p.plate->width; })
      .def_prop_ro("height", [](const PyPlate& p) { return p.plate->height; })
      .def_prop_ro("scene", [](const PyPlate& p) { return p.scene; })
      .def_prop_ro("rgba", [](const PyPlate& p) { return layer(p, &Plate::rgba, 4); }, "(height, width, 4)")
      .def_prop_ro("volume_alpha", [](const PyPlate& p) { return layer(p, &Plate::volumeAlpha, 1); })
      .def_prop_ro("cloud_distance", [](const PyPlate& p) { return layer(p, &Plate::cloudDistance, 1); }, "metres")
      .def_prop_ro("samples", [](const PyPlate& p) { return layer(p, &Plate::samples, 1); })
      .def_prop_ro("beauty", [](const PyPlate& p) { return layer(p, &Plate::beauty, 4); }, "with a terrain only")
      .def_prop_ro("depth", [](const PyPlate& p) { return layer(p, &Plate::depth, 1); }, "with a terrain only")
      .def_prop_ro("cloud_shadow", [](const PyPlate& p) { return layer(p, &Plate::cloudShadow, 1); })
      .def_prop_ro("kernel", [](const PyPlate& p) { return p.plate->kernel; })
      .def_prop_ro("render_seconds", [](const PyPlate& p) { return p.plate->renderSeconds; })
      .def_prop_ro("density_samples", [](const PyPlate& p) { return p.plate->densitySamples; })
      // the address of a layer's C++ buffer, which a zero-copy array's data pointer equals
      .def("_buffer_address", [](const PyPlate& p, const std::string& name) {
        return reinterpret_cast<uintptr_t>(((*p.plate).*layerMember(name)).data());
      })
      .def(
          "preview",
          [](const PyPlate& p) {
            Image8 img = compositePreview(p.scene, *p.plate);
            // row 0 = top, as the plate's layers (an Image8's row 0 is the bottom)
            const size_t row = size_t(img.width) * img.channels;
            std::vector<uint8_t> top(img.texels.size());
            for (int y = 0; y < img.height; ++y)
              std::copy_n(img.texels.begin() + ptrdiff_t(row * (img.height - 1 - y)), row, top.begin() + ptrdiff_t(row * y));
            return ownedArray(std::move(top), {size_t(img.height), size_t(img.width), size_t(img.channels)});
          },
          "The plate over the scene's background, uint8 (height, width, 3 or 4), row 0 = top.")
      .def(
          "write_exr",
          [](const PyPlate& p, const std::filesystem::path& path, const std::string& layers,
             const std::string& compression) {
            PlateExrOptions options;
            options.layers = parsePlateLayers(layers);
            options.compression = parseExrCompression(compression);
            nb::gil_scoped_release release;
            writePlateExr(path, p.scene, *p.plate, options);
          },
          nb::arg("path"), nb::arg("layers") = "default", nb::arg("compression") = "rle",
          "Write the layered EXR cloudrender writes (docs/TOOLS.md), atomically.")
      .def("__repr__", [](const PyPlate& p) {
        return "<libclouds.Plate " + std::to_string(p.plate->width) + "x" + std::to_string(p.plate->height) + ", " +
               p.plate->kernel + ">";
      });

  m.def(
      "render",
      [](const Scene& scene, nb::object textures, const std::string& isa, int threads, const std::string& projection,
         std::optional<std::tuple<int, int, int, int>> crop, std::optional<AnyArrayStrided> rays) {
        RenderOptions options;
        options.isa = parseIsa(isa);
        options.threads = threads;
        options.projection = parseProjection(projection);
        if (crop) std::tie(options.crop.x0, options.crop.y0, options.crop.x1, options.crop.y1) = *crop;
        if (rays) {
          // one direction per cloud-image pixel; the library checks the count against the scene
          const size_t count = rays->ndim() == 0 ? 0 : rays->size();
          options.rays = std::span<const float>(floatsOf(*rays, count, "rays"), count);
        }
        std::shared_ptr<const TextureSet> set = texturesOr(textures, scene);
        auto plate = std::make_shared<Plate>();
        {
          nb::gil_scoped_release release;
          renderPlate(scene, *set, *plate, options);
        }
        return PyPlate{std::move(plate), scene};
      },
      nb::arg("scene"), nb::arg("textures") = nb::none(), nb::kw_only(), nb::arg("isa") = "auto",
      nb::arg("threads") = 0, nb::arg("projection") = "pinhole", nb::arg("crop") = nb::none(),
      nb::arg("rays") = nb::none(),
      "Render the scene's plate (textures: a TextureSet, or None for the scene's own). isa and threads "
      "change no bit; projection is pinhole, latlong or cubemap; crop is (x0, y0, x1, y1) of plate "
      "pixels; rays, float32 (N, 3), a unit direction per cloud-image pixel, row-major.");
}

}  // namespace clouds::python
