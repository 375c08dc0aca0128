// The kernel layouts kept with a loaded texture set (render/prepared_textures.h): they are
// the layouts a render would make, a copy of the set (which the caller may change) gets none,
// and the changed copy renders what it holds, not what the original held.
#include "render/prepared_textures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "kernel/uniforms.h"
#include "render/plan.h"
#include "render/seed_scene.h"

namespace clouds {
namespace {

bool sameBytes(const uint8_t* a, const uint8_t* b, size_t n) { return std::memcmp(a, b, n) == 0; }

TEST(PreparedTextures, LoadedSetsKeepTheLayoutsARenderWouldMake) {
  const Scene s = test::smallDefaultScene(40, 24, 16);
  auto loaded = loadTextures(s);
  const PreparedTextures* p = preparedTextures(*loaded);
  ASSERT_NE(p, nullptr);
  const TextureSet copy = *loaded;
  EXPECT_EQ(preparedTextures(copy), nullptr);  // a copy is laid out per render
  PaddedTextures storage;
  const kernel::ShaderTextures fresh = makeShaderTextures(copy, storage);
  const kernel::ShaderTextures kept = makeShaderTextures(*loaded, storage);
  ASSERT_EQ(kept.shape.levelCount, fresh.shape.levelCount);
  for (int l = 0; l < fresh.shape.levelCount; ++l) {
    const int n = fresh.shape.levels[l].size;
    EXPECT_EQ(kept.shape.levels[l].size, n);
    EXPECT_TRUE(sameBytes(kept.shape.levels[l].texels, fresh.shape.levels[l].texels, volumeRowsSize(n))) << "level " << l;
  }
  const auto& fw = fresh.weather;
  EXPECT_TRUE(sameBytes(kept.weather.texels, fw.texels, size_t(fw.width) * fw.height * fw.channels + 4));
  // the plan's coverage grid from the kept cells is the one built from the map
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  std::vector<uint8_t> a, b;
  const kernel::MarchPlan fromKept = makeMarchPlan(u, *loaded, a), fromCopy = makeMarchPlan(u, copy, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(fromKept.coverageGrid.width, fromCopy.coverageGrid.width);
  EXPECT_EQ(fromKept.coverageGrid.rowShift, fromCopy.coverageGrid.rowShift);
  EXPECT_EQ(fromKept.coverageGrid.cells, a.data());
  // and the plates agree
  const Plate x = renderPlate(s, *loaded), y = renderPlate(s, copy);
  EXPECT_TRUE(test::sameBits(x.rgba, y.rgba));
  EXPECT_TRUE(test::sameBits(x.samples, y.samples));
}

TEST(PreparedTextures, AChangedCopyRendersWhatItHolds) {
  const Scene s = test::smallDefaultScene(40, 24, 16);
  auto loaded = loadTextures(s);
  TextureSet empty = *loaded;
  for (size_t i = 0; i < empty.weather.texels.size(); i += 3) empty.weather.texels[i] = 0;  // no coverage anywhere
  const Plate clouds = renderPlate(s, *loaded), none = renderPlate(s, empty);
  float most = 0, mostEmpty = 0;
  for (size_t i = 0; i < clouds.volumeAlpha.size(); ++i)
    most = std::max(most, clouds.volumeAlpha[i]), mostEmpty = std::max(mostEmpty, none.volumeAlpha[i]);
  EXPECT_GT(most, 0.1f);
  EXPECT_EQ(mostEmpty, 0.f);
}

TEST(PreparedTextures, AFreedSetLeavesTheRegistry) {
  // (else a set built later at the same address would be taken for it, and read freed layouts)
  const Scene s = test::smallDefaultScene(8, 8, 8);
  const size_t before = preparedTextureSets();
  {
    auto a = loadTextures(s), b = loadTextures(s);
    EXPECT_EQ(preparedTextureSets(), before + 2);
  }
  EXPECT_EQ(preparedTextureSets(), before);
}

}  // namespace
}  // namespace clouds
