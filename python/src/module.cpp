// The extension module libclouds._core; the package's __init__.py re-exports it.
#include <clouds/error.h>

#include "bindings.h"

NB_MODULE(_core, m) {
  namespace nb = nanobind;
  using namespace clouds::python;
  m.doc() = "libclouds: volumetric cloud plates, queries, noise bakes and plate checks";
  // clouds::Error is bad input (a file, a scene key, an argument): a ValueError to Python,
  // with the library's own message, which names the file or key.
  nb::exception<clouds::Error>(m, "Error", PyExc_ValueError);
  bindScene(m);
  bindTextures(m);
  bindRender(m);
  bindQuery(m);
  bindNoise(m);
  bindCheck(m);
}
