// libclouds.Scene: a scene from a file, a dict or the built-in defaults. A dict goes through
// the library's own JSON parser (as JSON text), so that its errors are the scene file's,
// word for word, with the key path.
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/string.h>

#include <clouds/scene.h>

#include "bindings.h"

namespace clouds::python {

void bindScene(nb::module_& m) {
  nb::class_<Scene>(m, "Scene", "A scene (docs/SCENE.md): camera, sun, clouds, textures, terrain.")
      .def_static("load", &loadScene, nb::arg("path"), "Read and parse a scene file.")
      .def_static(
          "parse",
          [](const std::string& text, const std::string& origin, const std::filesystem::path& baseDir) {
            return parseScene(text, origin, baseDir);
          },
          nb::arg("text"), nb::arg("origin") = "<scene>", nb::arg("base_dir") = std::filesystem::path(),
          "Parse a scene from JSON text; `origin` names it in error messages, relative texture paths "
          "resolve against `base_dir`.")
      .def_static(
          "from_dict",
          [](nb::handle dict, const std::string& origin, const std::filesystem::path& baseDir) {
            const std::string text = nb::cast<std::string>(nb::module_::import_("json").attr("dumps")(dict));
            return parseScene(text, origin, baseDir);
          },
          nb::arg("scene"), nb::arg("origin") = "<dict>", nb::arg("base_dir") = std::filesystem::path(),
          "Parse a scene from a dict of the scene file's keys (missing keys take their defaults).")
      .def_static("default", &defaultScene, "cloudrender's built-in default plate.")
      .def_static("demo", &demoScene, "The original demo's start view, every key at its default.")
      .def("to_json", [](const Scene& s) { return sceneToJson(s); }, "The scene as JSON text, every key written.")
      .def(
          "to_dict",
          [](const Scene& s) { return nb::module_::import_("json").attr("loads")(sceneToJson(s)); },
          "The scene as a dict of the scene file's keys (Scene.from_dict reads it back).")
      .def("validate", [](const Scene& s) { validateScene(s); }, "Check every range; raises naming the key.")
      // the plate's size is what a script changes most (a small preview of a scene)
      .def_rw("width", &Scene::width)
      .def_rw("height", &Scene::height)
      .def_prop_ro("base_dir", [](const Scene& s) { return s.baseDir; })
      .def("__repr__", [](const Scene& s) {
        return "<libclouds.Scene " + std::to_string(s.width) + "x" + std::to_string(s.height) + ">";
      });
}

}  // namespace clouds::python
