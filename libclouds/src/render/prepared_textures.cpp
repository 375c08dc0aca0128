// Texture sets with their kernel layouts kept beside them (render/prepared_textures.h).
#include "render/prepared_textures.h"

#include <mutex>
#include <unordered_map>

#include "render/plan.h"

namespace clouds {

namespace {

/// Which sets have layouts, by address. Never destroyed: a set a caller holds in a static
/// may outlive every other static of the library.
struct Registry {
  std::mutex mutex;
  std::unordered_map<const TextureSet*, const PreparedTextures*> sets;
};
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

/// A set and its layouts in one allocation; the set's address leaves the registry before
/// either is destroyed.
struct PreparedSet {
  TextureSet set;
  PreparedTextures prepared;
  ~PreparedSet() {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.sets.erase(&set);
  }
};

}  // namespace

std::shared_ptr<const TextureSet> withPreparedTextures(TextureSet&& set) {
  auto owner = std::make_shared<PreparedSet>();
  owner->set = std::move(set);
  // (not registered yet: these two lay the set out themselves)
  owner->prepared.views = makeShaderTextures(owner->set, owner->prepared.storage);
  owner->prepared.coverageMax = buildCoverageGrid(owner->set.weather, kCoverageGridShift, owner->prepared.coverageCells);
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.sets[&owner->set] = &owner->prepared;
  }
  return std::shared_ptr<const TextureSet>(owner, &owner->set);
}

const PreparedTextures* preparedTextures(const TextureSet& t) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.sets.find(&t);
  return it == r.sets.end() ? nullptr : it->second;
}

size_t preparedTextureSets() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.sets.size();
}

}  // namespace clouds
