// libclouds.compare and libclouds.CheckPlate: cloudcheck's metrics (clouds/check.h) over a
// reference and a candidate plate, from EXR files, renders or numpy arrays. The report is
// cloudcheck's JSON report as a dict, with its error and FLIP maps as arrays.
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <clouds/check.h>

#include "bindings.h"

namespace clouds::python {

namespace {

using ConstFloats = nb::ndarray<nb::numpy, const float>;

CheckPlate plateOfArray(const AnyArrayStrided& rgba, const std::optional<Scene>& scene) {
  if (rgba.ndim() != 3 || rgba.shape(2) != 4)
    throw nb::value_error("rgba must have shape (height, width, 4): premultiplied RGBA, row 0 = top");
  CheckPlate p;
  p.height = int(rgba.shape(0));
  p.width = int(rgba.shape(1));
  const size_t n = size_t(p.width) * size_t(p.height) * 4;
  const float* v = floatsOf(rgba, n, "rgba");
  p.rgba.assign(v, v + n);  // CheckPlate owns its pixels
  if (scene) p.scene = *scene, p.camera = scene->camera;
  return p;
}

}  // namespace

void bindCheck(nb::module_& m) {
  nb::class_<CheckThresholds>(m, "CheckThresholds", "cloudcheck's idiff-style thresholds (docs/CLOUDCHECK.md).")
      .def(nb::init<>())
      .def_rw("warn", &CheckThresholds::warn)
      .def_rw("warn_percent", &CheckThresholds::warnPercent)
      .def_rw("hard_warn", &CheckThresholds::hardWarn)
      .def_rw("fail", &CheckThresholds::fail)
      .def_rw("fail_percent", &CheckThresholds::failPercent)
      .def_rw("hard_fail", &CheckThresholds::hardFail)
      .def_rw("bias_warn", &CheckThresholds::biasWarn)
      .def_rw("bias_fail", &CheckThresholds::biasFail);

  nb::class_<CheckPlate>(m, "CheckPlate", "A plate as cloudcheck compares it: premultiplied RGBA, row 0 = top.")
      .def(
          "__init__",
          [](CheckPlate* self, const AnyArrayStrided& rgba, std::optional<Scene> scene) {
            new (self) CheckPlate(plateOfArray(rgba, scene));
          },
          nb::arg("rgba"), nb::arg("scene") = nb::none(),
          "From a float32 (height, width, 4) array (copied); `scene`, when known, gives the camera (horizon rays).")
      .def_static("read", &readCheckPlate, nb::arg("path"), "The main RGBA layer of an EXR plate, with its scene header.")
      .def_static(
          "render",
          [](const Scene& scene, int members) {
            nb::gil_scoped_release release;
            if (members == 0) return renderCheckPlate(scene);
            EnsembleOptions ensemble;
            ensemble.members = members;
            return renderCheckReference(scene, ensemble);
          },
          nb::arg("scene"), nb::arg("members") = 0,
          "The scene's reference plate; members > 0 also measures its allowance with that many perturbed renders.")
      .def_prop_ro("width", [](const CheckPlate& p) { return p.width; })
      .def_prop_ro("height", [](const CheckPlate& p) { return p.height; })
      .def_prop_ro("rgba", [](nb::handle self) {
        const CheckPlate& p = nb::cast<const CheckPlate&>(self);
        return ConstFloats(p.rgba.data(), {size_t(p.height), size_t(p.width), 4}, self);
      })
      .def_prop_ro("allowance", [](nb::handle self) -> nb::object {
        const CheckPlate& p = nb::cast<const CheckPlate&>(self);
        if (p.allowance.empty()) return nb::none();
        return nb::cast(ConstFloats(p.allowance.data(), {size_t(p.height), size_t(p.width)}, self));
      })
      .def_prop_ro("scene", [](const CheckPlate& p) { return p.scene; });

  m.def(
      "_compare",
      [](const CheckPlate& reference, const CheckPlate& candidate, std::optional<CheckThresholds> thresholds,
         bool flip) {
        CheckOptions options;
        if (thresholds) options.thresholds = *thresholds;
        options.flip = flip;
        CheckReport report;
        {
          nb::gil_scoped_release release;
          report = comparePlates(reference, candidate, options);
        }
        const size_t h = size_t(report.height), w = size_t(report.width);
        nb::dict d = nb::cast<nb::dict>(nb::module_::import_("json").attr("loads")(checkReportJson(report)));
        d["error_map"] = ownedArray(std::move(report.errorMap), {h, w});
        d["flip_map"] = report.flipMap.empty() ? nb::none() : nb::cast(ownedArray(std::move(report.flipMap), {h, w}));
        return d;
      },
      nb::arg("reference"), nb::arg("candidate"), nb::arg("thresholds") = nb::none(), nb::arg("flip") = true);
}

}  // namespace clouds::python
