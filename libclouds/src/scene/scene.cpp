// Scene files (spec/SCENE.md): defaults, JSON parsing with key-path errors, writing.
//
// Every key of the `clouds` object is listed once, in visitCloudParams(), with its range;
// the parser, the validator and the writer all walk that one list.
#include "clouds/scene.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "clouds/error.h"
#include "scene/json_object.h"
#include "terrain/terrain_params.h"

namespace clouds {

using nlohmann::json;

namespace {

// The turbidities Preetham et al. fitted their model over (render/preetham.h).
constexpr float kMinTurbidity = 2.f, kMaxTurbidity = 10.f;

/// An image path, as opposed to a background keyword: it names a file, so it has an
/// extension or a folder in it.
bool looksLikePath(const std::string& v) {
  return v.find_first_of("./") != std::string::npos;
}

std::string fmtNum(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << v;
  return os.str();
}


// ---- the one list of `clouds` keys -------------------------------------------------------
// V provides: num(name, float&, lo, hi), integer(name, int&, lo, hi), flag(name, bool&),
// color(name, Float3&), vec4(name, array<float,4>&, lo, hi), jitter(name, Jitter&), seed(name, uint32_t&),
// intersection(name, SphereIntersection&), integration(name, Integration&).
template <class V>
void visitCloudParams(CloudParams& c, V& v) {
  // integration first: the range of steps depends on it (SHADER.md's 1..256 for the
  // original's integration; up to kMaxConvergentSteps for references in the convergent one)
  v.integration("integration", c.integration);
  v.integer("steps", c.steps, 1, c.integration == Integration::Convergent ? kMaxConvergentSteps : 256);
  v.flag("adjust_density", c.adjust_density);
  v.flag("allow_in_clouds", c.allow_in_clouds);
  v.integer("downsample", c.downsample, 1, 16);
  v.jitter("jitter", c.jitter);
  v.flag("temporal", c.temporal);
  v.integer("frames", c.frames, 1, 1024);
  v.seed("seed", c.seed);
  v.num("cloud_start_height", c.cloud_start_height, 0, 1e7f);
  v.num("cloud_thickness", c.cloud_thickness, 0.01f, 1e7f);
  v.num("planet_radius", c.planet_radius, 1, 1e9f);
  v.num("scale", c.scale, 0, 1000);
  v.num("detail_scale", c.detail_scale, 0, 1000);
  v.num("low_freq_min", c.low_freq_min, 0, 1);
  v.num("low_freq_max", c.low_freq_max, 0, 1);
  v.num("high_freq_modifier", c.high_freq_modifier, 0, 1);
  v.num("curl_distort_scale", c.curl_distort_scale, 0, 1000);
  v.num("curl_distort_amount", c.curl_distort_amount, 0, 1e5f);
  v.num("weather_scale", c.weather_scale, 1e-6f, 1000);
  v.num("coverage", c.coverage, 0, 2);
  v.num("cloud_sample_multiplier", c.cloud_sample_multiplier, 0, 1000);
  v.num("coverage_high", c.coverage_high, 0, 2);
  v.num("high_coverage_scale", c.high_coverage_scale, 0, 1000);
  v.num("high_clouds_scale", c.high_clouds_scale, 0, 1000);
  v.color("cloud_base_color", c.cloud_base_color);
  v.color("cloud_top_color", c.cloud_top_color);
  v.num("ambient_light_factor", c.ambient_light_factor, 0, 1000);
  v.num("sun_light_factor", c.sun_light_factor, 0, 1000);
  v.color("high_sun_color", c.high_sun_color);
  v.color("low_sun_color", c.low_sun_color);
  v.num("hg_g_forward", c.hg_g_forward, -1, 1);
  v.num("hg_g_backward", c.hg_g_backward, -1, 1);
  v.num("light_step_length", c.light_step_length, 0, 1e5f);
  v.num("light_cone_radius", c.light_cone_radius, 0, 1000);
  v.flag("random_unit_sphere", c.random_unit_sphere);
  v.num("density", c.density, 0, 1e7f);
  v.flag("slow_lighting", c.slow_lighting);
  v.num("global_multiplier", c.global_multiplier, -1e4f, 1e4f);
  v.num("wind_speed", c.wind_speed, -1e5f, 1e5f);
  v.num("wind_direction", c.wind_direction, -1e5f, 1e5f);
  v.num("coverage_wind_speed", c.coverage_wind_speed, -1e5f, 1e5f);
  v.num("coverage_wind_direction", c.coverage_wind_direction, -1e5f, 1e5f);
  v.num("high_clouds_wind_speed", c.high_clouds_wind_speed, -1e5f, 1e5f);
  v.num("high_clouds_wind_direction", c.high_clouds_wind_direction, -1e5f, 1e5f);
  v.vec4("gradient_low", c.gradient_low, 0, 1);
  v.vec4("gradient_med", c.gradient_med, 0, 1);
  v.vec4("gradient_high", c.gradient_high, 0, 1);
  v.flag("debug_no_low_freq", c.debug_no_low_freq);
  v.flag("debug_no_high_freq", c.debug_no_high_freq);
  v.flag("debug_no_curl", c.debug_no_curl);
  v.intersection("sphere_intersection", c.sphere_intersection);
  v.flag("big_steps", c.big_steps);
  v.num("early_termination", c.early_termination, 0, 1);
  v.num("light_cutoff", c.light_cutoff, 0, 1);
}

const char* jitterName(Jitter j) {
  switch (j) {
    case Jitter::Off: return "off";
    case Jitter::White: return "white";
    default: return "blue";
  }
}

// ---- reading -----------------------------------------------------------------------------
class Reader : public JsonObjectReader {
 public:
  using JsonObjectReader::JsonObjectReader;

  float number(const std::string& key, const json& j, float lo, float hi) const {
    std::string range = "a number in [" + fmtNum(lo) + ", " + fmtNum(hi) + "]";
    if (!j.is_number()) fail(key, range, j);
    double d = j.get<double>();
    if (!std::isfinite(d) || d < lo || d > hi) fail(key, range, j);
    return float(d);
  }
  void num(const std::string& key, float& out, float lo, float hi) {
    if (auto* j = find(key)) out = number(key, *j, lo, hi);
  }
  void integer(const std::string& key, int& out, int lo, int hi) {
    auto* j = find(key);
    if (!j) return;
    std::string what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!j->is_number_integer() && !(j->is_number_float() && std::floor(j->get<double>()) == j->get<double>()))
      fail(key, what, *j);
    double d = j->get<double>();
    if (d < lo || d > hi) fail(key, what, *j);
    out = int(d);
  }
  void seed(const std::string& key, uint32_t& out) {
    if (auto* j = find(key)) out = seedValue(key, *j);
  }
  uint32_t seedValue(const std::string& key, const json& j) const {
    if (!j.is_number_integer() || j.get<int64_t>() < 0 || j.get<int64_t>() > 0xffffffffLL)
      fail(key, "an integer in [0, 4294967295]", j);
    return uint32_t(j.get<int64_t>());
  }
  void flag(const std::string& key, bool& out) {
    auto* j = find(key);
    if (!j) return;
    if (!j->is_boolean()) fail(key, "true or false", *j);
    out = j->get<bool>();
  }
  template <size_t N>
  void array(const std::string& key, std::array<float, N>& out, float lo, float hi) {
    auto* j = find(key);
    if (!j) return;
    std::string what = "an array of " + std::to_string(N) + " numbers in [" + fmtNum(lo) + ", " + fmtNum(hi) + "]";
    if (!j->is_array() || j->size() != N) fail(key, what, *j);
    for (size_t i = 0; i < N; ++i) {
      const json& e = (*j)[i];
      if (!e.is_number() || !std::isfinite(e.get<double>()) || e.get<double>() < lo || e.get<double>() > hi)
        fail(key, what, *j);
      out[i] = e.get<float>();
    }
  }
  void color(const std::string& key, Float3& out) { array(key, out, 0, 1000); }
  void vec4(const std::string& key, std::array<float, 4>& out, float lo, float hi) { array(key, out, lo, hi); }
  void jitter(const std::string& key, Jitter& out) {
    auto* j = find(key);
    if (!j) return;
    std::string s = j->is_string() ? j->get<std::string>() : "";
    if (s == "off") out = Jitter::Off;
    else if (s == "white") out = Jitter::White;
    else if (s == "blue") out = Jitter::Blue;
    else fail(key, "one of \"off\", \"white\", \"blue\"", *j);
  }
  void intersection(const std::string& key, SphereIntersection& out) {
    auto* j = find(key);
    if (!j) return;
    std::string v = j->is_string() ? j->get<std::string>() : "";
    if (v == "robust") out = SphereIntersection::Robust;
    else if (v == "gpu-float") out = SphereIntersection::GpuFloat;
    else fail(key, "one of \"robust\", \"gpu-float\"", *j);
  }
  void integration(const std::string& key, Integration& out) {
    auto* j = find(key);
    if (!j) return;
    std::string v = j->is_string() ? j->get<std::string>() : "";
    if (v == "reference") out = Integration::Reference;
    else if (v == "convergent") out = Integration::Convergent;
    else fail(key, "one of \"reference\", \"convergent\"", *j);
  }
  /// A nested object (or absent): returns a reader over it, or nullopt.
  std::optional<Reader> object(const std::string& key) {
    auto* j = find(key);
    if (!j) return std::nullopt;
    if (!j->is_object()) fail(key, "an object", *j);
    return Reader(*j, keyPath(key));
  }
  /// A path string or null (-> empty).
  void pathOrNull(const std::string& key, std::string& out) {
    auto* j = find(key);
    if (!j || j->is_null()) return;
    if (!j->is_string() || j->get<std::string>().empty()) fail(key, "a file path or null", *j);
    out = j->get<std::string>();
  }

};

// ---- validation of an in-memory scene (same ranges) ------------------------------------------
class Checker {
 public:
  explicit Checker(std::string path) : path_(std::move(path)) {}
  void check(const std::string& key, bool ok, const std::string& what, double got) const {
    if (!ok) throw Error(path_ + "." + key + ": expected " + what + ", got " + fmtNum(got));
  }
  void num(const std::string& key, float& v, float lo, float hi) {
    check(key, std::isfinite(v) && v >= lo && v <= hi, "a number in [" + fmtNum(lo) + ", " + fmtNum(hi) + "]", v);
  }
  void integer(const std::string& key, int& v, int lo, int hi) {
    check(key, v >= lo && v <= hi, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v);
  }
  void flag(const std::string&, bool&) {}
  void seed(const std::string&, uint32_t&) {}
  void jitter(const std::string&, Jitter&) {}
  void intersection(const std::string&, SphereIntersection&) {}
  void integration(const std::string&, Integration&) {}
  void color(const std::string& key, Float3& c) {
    for (float v : c) check(key, std::isfinite(v) && v >= 0 && v <= 1000, "colour components in [0, 1000]", v);
  }
  void vec4(const std::string& key, std::array<float, 4>& g, float lo, float hi) {
    for (float v : g) check(key, std::isfinite(v) && v >= lo && v <= hi, "components in [0, 1]", v);
  }

 private:
  std::string path_;
};

// ---- writing -----------------------------------------------------------------------------
struct Writer {
  json& out;
  void num(const std::string& k, float& v, float, float) { out[k] = v; }
  void integer(const std::string& k, int& v, int, int) { out[k] = v; }
  void flag(const std::string& k, bool& v) { out[k] = v; }
  void seed(const std::string& k, uint32_t& v) { out[k] = v; }
  void jitter(const std::string& k, Jitter& v) { out[k] = jitterName(v); }
  void integration(const std::string& k, Integration& v) {
    out[k] = v == Integration::Convergent ? "convergent" : "reference";
  }
  void intersection(const std::string& k, SphereIntersection& v) {
    out[k] = v == SphereIntersection::GpuFloat ? "gpu-float" : "robust";
  }
  void color(const std::string& k, Float3& v) { out[k] = v; }
  void vec4(const std::string& k, std::array<float, 4>& v, float, float) { out[k] = v; }
};

// The limits of scene.h, checked on the text before nlohmann::json sees it: the size, and the
// nesting depth of arrays and objects outside strings (the parser's own depth is not
// bounded, and errors that describe a value recurse through it).
void checkSceneText(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxSceneBytes)
    throw Error(origin + ": " + std::to_string(text.size()) + " bytes of JSON, more than a scene may have (" +
                std::to_string(kMaxSceneBytes) + ")");
  int depth = 0;
  bool inString = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxSceneDepth)
        throw Error(origin + ": JSON nested deeper than " + std::to_string(kMaxSceneDepth) + " levels (at byte " +
                    std::to_string(i) + ")");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace

Scene demoScene() { return Scene{}; }

Scene defaultScene() {
  Scene s;
  // A sky of cumulus, as the demo's default view shows: the camera pitched up 30 degrees,
  // across the scattered cells of weather seed 41 at 1.8 times the demo's weather frequency
  // (smaller, more numerous clouds than its seed 1, a sparse sky of a few wide banks).
  s.camera.rotation_deg = {-30.f, 77.9f, 0.f};
  s.weather.seed = 41;
  s.clouds.weather_scale = 0.18f;
  // The demo's steady state: its temporal anti-aliasing converges the blue-noise jitter, so
  // the plate averages 8 jittered frames (RMSE 0.0052 against 64 frames, about one 8-bit
  // step; 1 frame: 0.017). scenes/presets/single-frame.json keeps the shader's single frame.
  s.clouds.frames = 8;
  return s;
}

void validateScene(const Scene& sIn) {
  Scene s = sIn;
  Checker top("");
  auto chk = [](const std::string& key, bool ok, const std::string& what, double got) {
    if (!ok) throw Error(key + ": expected " + what + ", got " + fmtNum(got));
  };
  chk("image.width", s.width >= 1 && s.width <= 16384, "an integer in [1, 16384]", s.width);
  chk("image.height", s.height >= 1 && s.height <= 16384, "an integer in [1, 16384]", s.height);
  chk("camera.fov_deg", std::isfinite(s.camera.fov_deg) && s.camera.fov_deg > 0 && s.camera.fov_deg < 180,
      "a number in (0, 180)", s.camera.fov_deg);
  chk("camera.far_plane", std::isfinite(s.camera.far_plane) && s.camera.far_plane > 0 && s.camera.far_plane <= 1e9f,
      "a number in (0, 1e9]", s.camera.far_plane);
  for (float v : s.camera.position) chk("camera.position", std::isfinite(v) && std::fabs(v) <= 1e9f, "finite numbers", v);
  for (float v : s.camera.rotation_deg) chk("camera.rotation_deg", std::isfinite(v), "finite numbers", v);
  chk("sun.elevation_deg", s.sun.elevation_deg >= -90 && s.sun.elevation_deg <= 90, "a number in [-90, 90]", s.sun.elevation_deg);
  chk("sun.azimuth_deg", std::isfinite(s.sun.azimuth_deg), "a finite number", s.sun.azimuth_deg);
  chk("time_s", std::isfinite(s.time_s), "a finite number", s.time_s);
  chk("weather.blend", s.weather.blend >= 0 && s.weather.blend <= 1, "a number in [0, 1]", s.weather.blend);
  chk("sky.turbidity", s.sky.turbidity >= kMinTurbidity && s.sky.turbidity <= kMaxTurbidity,
      "a number in [" + fmtNum(kMinTurbidity) + ", " + fmtNum(kMaxTurbidity) + "]", s.sky.turbidity);
  if (s.background.kind == BackgroundKind::Image && s.background.image.empty())
    throw Error("background: expected an image path, got an empty one");
  Checker c("clouds");
  visitCloudParams(s.clouds, c);
  if (s.terrain) validateTerrainParams(*s.terrain, "terrain");
}

Scene parseScene(const std::string& text, const std::string& origin, const std::filesystem::path& baseDir) {
  checkSceneText(text, origin);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number past double (1e400)
    throw Error(origin + ": malformed JSON: " + e.what());
  }
  Scene s;
  s.baseDir = baseDir;
  try {
    if (!root.is_object()) throw Error("(top level): expected an object, got " + describeJson(root));
    Reader r(root, "");
    if (auto* f = r.find("format")) {
      if (!f->is_string() || f->get<std::string>() != "libclouds-scene/1")
        r.fail("format", "\"libclouds-scene/1\"", *f);
    }
    if (auto img = r.object("image")) {
      img->integer("width", s.width, 1, 16384);
      img->integer("height", s.height, 1, 16384);
      img->rejectUnknown();
    }
    if (auto cam = r.object("camera")) {
      cam->array("position", s.camera.position, -1e9f, 1e9f);
      cam->array("rotation_deg", s.camera.rotation_deg, -1e6f, 1e6f);
      cam->num("fov_deg", s.camera.fov_deg, 0.01f, 179.f);
      cam->num("far_plane", s.camera.far_plane, 1e-3f, 1e9f);
      cam->rejectUnknown();
    }
    if (auto sun = r.object("sun")) {
      sun->num("elevation_deg", s.sun.elevation_deg, -90, 90);
      sun->num("azimuth_deg", s.sun.azimuth_deg, -1e6f, 1e6f);
      sun->rejectUnknown();
    }
    r.num("time_s", s.time_s, -1e9f, 1e9f);
    if (auto tex = r.object("textures")) {
      tex->pathOrNull("shape", s.textures.shape);
      tex->pathOrNull("detail", s.textures.detail);
      tex->pathOrNull("weather", s.textures.weather);
      tex->pathOrNull("curl", s.textures.curl);
      tex->pathOrNull("blue_noise", s.textures.blue_noise);
      tex->pathOrNull("alto", s.textures.alto);
      tex->rejectUnknown();
    }
    if (auto w = r.object("weather")) {
      w->seed("seed", s.weather.seed);
      if (auto* n = w->find("next_seed"); n && !n->is_null()) s.weather.next_seed = w->seedValue("next_seed", *n);
      w->num("blend", s.weather.blend, 0, 1);
      w->rejectUnknown();
    }
    if (auto cl = r.object("clouds")) {
      visitCloudParams(s.clouds, *cl);
      cl->rejectUnknown();
    }
    if (auto* t = r.find("terrain"); t && !t->is_null()) s.terrain = parseTerrainParams(*t, "terrain");
    if (auto* b = r.find("background")) {
      const char* what = "\"sky\", \"gradient\", \"none\", an [r, g, b] colour or an image path";
      const std::string v = b->is_string() ? b->get<std::string>() : "";
      if (v == "sky") s.background.kind = BackgroundKind::Sky;
      else if (v == "gradient") s.background.kind = BackgroundKind::Gradient;
      else if (v == "none") s.background.kind = BackgroundKind::None;
      else if (looksLikePath(v)) {
        s.background.kind = BackgroundKind::Image;
        s.background.image = v;
      } else if (b->is_array()) {
        r.array("background", s.background.color, 0, 1000);
        s.background.kind = BackgroundKind::Color;
      } else {
        // a bare word is a misspelt keyword, not a file: say so now, not at the preview
        r.fail("background", std::string(what) + " (a path names a file: it has a '.' or a '/')", *b);
      }
    }
    if (auto sky = r.object("sky")) {
      sky->num("turbidity", s.sky.turbidity, kMinTurbidity, kMaxTurbidity);
      sky->rejectUnknown();
    }
    r.rejectUnknown();
    if (s.clouds.low_freq_min > s.clouds.low_freq_max)
      throw Error("clouds.low_freq_min: expected a number <= clouds.low_freq_max (" +
                  fmtNum(s.clouds.low_freq_max) + "), got " + fmtNum(s.clouds.low_freq_min));
  } catch (const Error& e) {
    throw Error(origin + ": " + e.what());
  }
  return s;
}

Scene loadScene(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open scene file '" + path.string() + "'");
  // one byte past the limit at most: a huge file (or a device that never ends) is not read whole
  std::string text(kMaxSceneBytes + 1, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  if (in.bad()) throw Error("cannot read scene file '" + path.string() + "'");
  text.resize(size_t(in.gcount()));
  return parseScene(text, path.string(), path.parent_path());
}

std::string sceneToJson(const Scene& sIn) {
  Scene s = sIn;
  json j;
  j["format"] = "libclouds-scene/1";
  j["image"] = {{"width", s.width}, {"height", s.height}};
  j["camera"] = {{"position", s.camera.position}, {"rotation_deg", s.camera.rotation_deg},
                 {"fov_deg", s.camera.fov_deg}, {"far_plane", s.camera.far_plane}};
  j["sun"] = {{"elevation_deg", s.sun.elevation_deg}, {"azimuth_deg", s.sun.azimuth_deg}};
  j["time_s"] = s.time_s;
  auto pathJ = [](const std::string& p) { return p.empty() ? json(nullptr) : json(p); };
  j["textures"] = {{"shape", pathJ(s.textures.shape)}, {"detail", pathJ(s.textures.detail)},
                   {"weather", pathJ(s.textures.weather)}, {"curl", pathJ(s.textures.curl)},
                   {"blue_noise", pathJ(s.textures.blue_noise)}, {"alto", pathJ(s.textures.alto)}};
  j["weather"] = {{"seed", s.weather.seed},
                  {"next_seed", s.weather.next_seed ? json(*s.weather.next_seed) : json(nullptr)},
                  {"blend", s.weather.blend}};
  json c = json::object();
  Writer w{c};
  visitCloudParams(s.clouds, w);
  j["clouds"] = c;
  j["terrain"] = s.terrain ? terrainToJson(*s.terrain) : json(nullptr);
  j["sky"] = {{"turbidity", s.sky.turbidity}};
  switch (s.background.kind) {
    case BackgroundKind::Sky: j["background"] = "sky"; break;
    case BackgroundKind::Gradient: j["background"] = "gradient"; break;
    case BackgroundKind::None: j["background"] = "none"; break;
    case BackgroundKind::Color: j["background"] = s.background.color; break;
    case BackgroundKind::Image: j["background"] = s.background.image; break;
  }
  return j.dump(2);
}

}  // namespace clouds
