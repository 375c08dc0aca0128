// Kernel views of a TextureSet: the wrap modes of SHADER.md section 2's table.
#include "render/texture_views.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "clouds/error.h"

namespace clouds {

namespace {

/// A copy of texels with 4 zero bytes after them (a 32-bit gather at the last texel stays in
/// bounds). The copy is made later, by fillPadded(): only its size is set here.
const uint8_t* padded(const std::vector<uint8_t>& texels, PaddedTextures& storage,
                      std::vector<const std::vector<uint8_t>*>& sources) {
  storage.emplace_back();
  storage.back().reserve(texels.size() + 4);
  sources.push_back(&texels);
  return storage.back().data();
}

kernel::VolumeView volumeView(const std::vector<Volume8>& chain, const char* name, PaddedTextures& storage,
                              std::vector<const std::vector<uint8_t>*>& sources) {
  if (chain.empty() || int(chain.size()) > kernel::VolumeView::kMaxLevels)
    throw Error(std::string("texture set: ") + name + " has no usable mip chain");
  kernel::VolumeView v;
  v.levelCount = int(chain.size());
  for (int l = 0; l < v.levelCount; ++l) {
    int shift = 0;
    while ((1 << shift) < chain[l].width) ++shift;
    v.levels[l] = {padded(chain[l].texels, storage, sources), chain[l].width, shift};
  }
  return v;
}

kernel::Texture2DView view2D(const Image8& img, kernel::Wrap wrap, int channels, const char* name,
                             PaddedTextures& storage, std::vector<const std::vector<uint8_t>*>& sources) {
  if (img.empty() || img.channels < channels)
    throw Error(std::string("texture set: ") + name + " is empty or lacks channels");
  return {padded(img.texels, storage, sources), img.width, img.height, img.channels, wrap};
}

}  // namespace

kernel::ShaderTextures makeShaderTextures(const TextureSet& t, PaddedTextures& storage) {
  storage.clear();
  storage.reserve(2 * kernel::VolumeView::kMaxLevels + 4);  // the views point into it: no reallocation
  std::vector<const std::vector<uint8_t>*> sources;
  kernel::ShaderTextures s;
  s.shape = volumeView(t.shape, "shape", storage, sources);
  s.detail = volumeView(t.detail, "detail", storage, sources);
  s.weather = view2D(t.weather, kernel::Wrap::Mirror, 3, "weather", storage, sources);
  s.curl = view2D(t.curl, kernel::Wrap::Repeat, 3, "curl", storage, sources);
  s.blueNoise = view2D(t.blueNoise, kernel::Wrap::Repeat, 1, "blue_noise", storage, sources);
  s.alto = view2D(t.alto, kernel::Wrap::Repeat, 1, "alto", storage, sources);
  // the copies in parallel (a few MiB: about a millisecond on one thread, which is 2-3% of
  // a 16-thread plate); resize() within the reserved capacity keeps the views' pointers
  tbb::parallel_for(size_t(0), sources.size(), [&](size_t k) {
    std::vector<uint8_t>& copy = storage[k];
    copy.resize(sources[k]->size() + 4, uint8_t(0));
    std::copy(sources[k]->begin(), sources[k]->end(), copy.begin());
  });
  return s;
}

}  // namespace clouds
