// Fuzz target: scene JSON (parseScene, with the terrain object and the presets' partial
// scenes merged over the defaults) and validateScene.
//
// Beyond "no crash", for every text the parser accepts:
//  - validateScene accepts the scene (the parser checks no less than the validator);
//  - sceneToJson's text parses back to the same scene (the same text again);
//  - every key is merged over its default: the full text with any one key or object left
//    out parses to the scene with that key's default (or is refused, for the keys whose
//    range depends on another: steps on integration, low_freq_min <= low_freq_max).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "clouds/error.h"
#include "clouds/scene.h"
#include "fuzz_util.h"

namespace {

using nlohmann::json;
using namespace clouds;

// Every key path of `j` below the root ("clouds", "clouds.steps", ...), objects and leaves.
void keyPaths(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end(); ++it) {
    out.push_back(at / it.key());
    keyPaths(*it, at / it.key(), out);
  }
}

// The value every key takes when left out: the demo scene's, and the terrain's defaults
// where a terrain object is given.
const json& defaults() {
  static const json d = [] {
    Scene s = demoScene();
    s.terrain = TerrainParams{};
    return json::parse(sceneToJson(s));
  }();
  return d;
}

uint64_t hashOf(const uint8_t* data, size_t size) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scene scene;
  try {
    scene = parseScene(text, "fuzz.json");
  } catch (const Error&) {
    return 0;
  }
  try {
    validateScene(scene);
  } catch (const Error& e) {
    clouds::fuzz::require(false, std::string("validateScene accepts what parseScene accepted: ") + e.what());
  }

  // re-serialised, the same scene
  const std::string once = sceneToJson(scene);
  Scene back;
  try {
    back = parseScene(once, "sceneToJson");
  } catch (const Error& e) {
    clouds::fuzz::require(false, std::string("sceneToJson's text parses: ") + e.what());
  }
  clouds::fuzz::require(sceneToJson(back) == once, "sceneToJson's text parses to the same scene");

  // one key (chosen by the input) left out takes its default
  const json full = json::parse(once);
  std::vector<json::json_pointer> paths;
  keyPaths(full, json::json_pointer(), paths);
  const json::json_pointer gone = paths[hashOf(data, size) % paths.size()];
  json partial = full;
  partial[gone.parent_pointer()].erase(gone.back());
  Scene merged;
  try {
    merged = parseScene(partial.dump(), "partial");
  } catch (const Error&) {
    const std::string key = gone.to_string();
    clouds::fuzz::require(key == "/clouds/integration" || key == "/clouds/low_freq_min" || key == "/clouds/low_freq_max",
                          "a scene with one key left out parses, but for keys whose range depends on another: " + key);
    return 0;
  }
  json expected = full;
  expected[gone] = gone.to_string() == "/terrain" ? json(nullptr) : defaults()[gone];  // no terrain by default
  clouds::fuzz::require(json::parse(sceneToJson(merged)) == expected,
                        "a key left out takes its default: " + gone.to_string());
  return 0;
}
