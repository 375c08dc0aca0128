// Where a file a scene names lies: every such path (textures, heightmap, background image)
// is resolved the same way, relative ones against the scene's folder (Scene::baseDir).
#pragma once
#include <filesystem>
#include <string>

namespace clouds {

/// `path` as given where it is absolute or the scene has no folder, else baseDir / path.
inline std::filesystem::path resolveScenePath(const std::filesystem::path& baseDir, const std::string& path) {
  std::filesystem::path p(path);
  return p.is_relative() && !baseDir.empty() ? baseDir / p : p;
}

}  // namespace clouds
