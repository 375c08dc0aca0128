// The texels a GPU port uploads, as files any engine reads (clouds/gpu_port.h).
#include <nlohmann/json.hpp>

#include "clouds/error.h"
#include "clouds/gpu_port.h"
#include "clouds/image_io.h"
#include "io/atomic_write.h"

namespace clouds {

void writePortTextures(const std::filesystem::path& dir, const TextureSet& t) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw Error("--dump-textures: cannot create the directory '" + dir.string() + "'");
  nlohmann::ordered_json manifest;
  manifest["format"] = "libclouds-port-textures/1";
  manifest["note"] = "8-bit UNORM texels exactly as the reference samples them; TGA rows bottom first (v = 0)";
  auto volume = [&](const char* name, const std::vector<Volume8>& chain) {
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (size_t l = 0; l < chain.size(); ++l) {
      const std::string file = std::string(name) + ".mip" + std::to_string(l) + ".tga";
      writeVolumeTga(dir / file, chain[l]);
      levels.push_back({{"file", file}, {"size", chain[l].width}});
    }
    manifest[name] = {{"kind", "volume, TGA slices side by side (z), 1 channel replicated in rgb"},
                      {"wrap", "repeat"},
                      {"filter", "bilinear within a level, nearest level floor(lod + 0.5)"},
                      {"levels", levels}};
  };
  auto image = [&](const char* name, const Image8& img, const char* wrap) {
    const std::string file = std::string(name) + ".tga";
    writeTga(dir / file, img);
    manifest[name] = {{"file", file},     {"width", img.width}, {"height", img.height},
                      {"channels", img.channels}, {"wrap", wrap}, {"filter", "bilinear, no mips"}};
  };
  volume("shape", t.shape);
  volume("detail", t.detail);
  image("weather", t.weather, "mirrored repeat");
  image("curl", t.curl, "repeat");
  image("blue_noise", t.blueNoise, "repeat");
  image("alto", t.alto, "repeat");
  nlohmann::ordered_json from = nlohmann::ordered_json::object();
  for (const auto& [what, where] : t.provenance) from[what] = where;
  manifest["provenance"] = from;
  const std::string text = manifest.dump(2) + "\n";
  io::atomicWriteBytes(dir / "textures.json", std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace clouds
