// Fuzz target: EXR plates as cloudcheck reads them (readCheckPlate: the main RGBA layer and
// the libclouds:scene header), and the layered reader under it (readExrLayers, readExrWindow).
//
// Beyond "no crash":
//  - a plate has the size of the file's data window, and four floats per pixel;
//  - every layer readExrLayers gives has width x height x channels floats;
//  - a plate's scene (from its header) re-serialises to the same scene.
#include <cstdint>
#include <string>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/scene.h"
#include "fuzz_util.h"

using namespace clouds;
using clouds::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = clouds::fuzz::writeScratch("plate.exr", data, size);
  ExrWindow window;
  try {
    window = readExrWindow(path);
  } catch (const Error&) {
    return 0;  // (every reader below reads the header first)
  }
  try {
    const CheckPlate plate = readCheckPlate(path);
    require(plate.width == window.width && plate.height == window.height, "the plate has the data window's size");
    require(plate.rgba.size() == size_t(plate.width) * plate.height * 4, "four floats per pixel");
    if (plate.scene)
      require(sceneToJson(parseScene(sceneToJson(*plate.scene))) == sceneToJson(*plate.scene),
              "the header's scene re-serialises to the same scene");
  } catch (const Error&) {
  }
  try {
    ExrWindow w;
    for (const ExrLayer& layer : readExrLayers(path, &w)) {
      require(w.width == window.width && w.height == window.height, "readExrLayers gives the same window");
      require(!layer.channels.empty() && layer.pixels.size() == size_t(w.width) * w.height * layer.channels.size(),
              "a layer has width x height x channels floats");
    }
  } catch (const Error&) {
  }
  return 0;
}
