// cloudrender --dump-textures / writePortTextures: the files a port that cannot link libclouds
// uploads hold exactly the texels the reference samples.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/gpu_port.h"
#include "clouds/renderer.h"
#include "clouds/textures.h"
#include "common/scratch.h"
#include "render/seed_scene.h"

using namespace clouds;
namespace fs = std::filesystem;

namespace {

class PortTextures : public clouds::testing::ScratchDir {};

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_F(PortTextures, DumpedFilesRenderTheSameBits) {
  Scene s = test::seedAssetScene(48, 27, 32);
  s.clouds.downsample = 2;
  auto textures = loadTextures(s);
  writePortTextures(dir_, *textures);
  // the manifest names every file, and each volume's whole chain
  std::ifstream in(dir_ / "textures.json");
  const auto m = nlohmann::json::parse(in);
  EXPECT_EQ(m["format"], "libclouds-port-textures/1");
  EXPECT_EQ(m["shape"]["levels"].size(), textures->shape.size());
  EXPECT_EQ(m["detail"]["levels"].size(), textures->detail.size());
  EXPECT_EQ(m["weather"]["wrap"], "mirrored repeat");
  EXPECT_EQ(m["weather"]["width"], textures->weather.width);
  for (const char* t : {"weather", "curl", "blue_noise", "alto"}) EXPECT_TRUE(fs::exists(dir_ / m[t]["file"].get<std::string>())) << t;
  // every mip level as the reference builds it
  const Volume8 mip1 = readVolume8(dir_ / m["shape"]["levels"][1]["file"].get<std::string>());
  ASSERT_EQ(mip1.width, textures->shape[1].width);
  for (size_t i = 0; i < size_t(mip1.width) * mip1.height * mip1.depth; ++i)
    ASSERT_EQ(mip1.texels[i * size_t(mip1.channels)], textures->shape[1].texels[i]) << "texel " << i;
  // a scene that reads the dumped files renders the reference's bits
  Scene fromFiles = s;
  fromFiles.baseDir = dir_;
  fromFiles.textures.shape = "shape.mip0.tga";
  fromFiles.textures.detail = "detail.mip0.tga";
  fromFiles.textures.weather = "weather.tga";
  fromFiles.textures.curl = "curl.tga";
  fromFiles.textures.blue_noise = "blue_noise.tga";
  fromFiles.textures.alto = "alto.tga";
  const Plate a = renderPlate(s, *textures), b = renderPlate(fromFiles, *loadTextures(fromFiles));
  EXPECT_TRUE(sameBits(a.rgba, b.rgba));
  EXPECT_TRUE(sameBits(a.samples, b.samples));
}

TEST_F(PortTextures, UnwritableDirectoryIsAnError) {
  const fs::path file = dir_ / "a-file";
  std::ofstream(file) << "x";
  auto textures = loadTextures(test::seedAssetScene(8, 4, 8));
  try {
    writePortTextures(file / "sub", *textures);
    ADD_FAILURE() << "wrote into a path under a file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a-file"), std::string::npos) << e.what();
  }
}
