// fuzz_make_seeds OUT: writes the seed corpora of tests/fuzz/corpus/ (OUT/<target>/): small
// valid files of each kind, made by libclouds' own writers, the scene files of the tree, and
// the first bytes of the seed assets (their headers, as the originals have them). The
// corpora in the tree are this program's output; run it again when a format changes.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "clouds/image_io.h"
#include "clouds/scene.h"
#include "io/cache_file.h"
#include "io/tga.h"

namespace fs = std::filesystem;
using namespace clouds;

namespace {

fs::path out;

std::vector<uint8_t> bytesOf(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void put(const std::string& target, const std::string& name, const std::vector<uint8_t>& bytes) {
  fs::create_directories(out / target);
  std::ofstream f(out / target / name, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}
void put(const std::string& target, const std::string& name, const std::string& text) {
  put(target, name, std::vector<uint8_t>(text.begin(), text.end()));
}
// A file a libclouds writer made (at a scratch path), under a prefix (the textures' slot byte).
void putFile(const std::string& target, const std::string& name, const fs::path& made, std::vector<uint8_t> prefix = {}) {
  const std::vector<uint8_t> b = bytesOf(made);
  prefix.insert(prefix.end(), b.begin(), b.end());
  put(target, name, prefix);
}
std::vector<uint8_t> head(const std::string& asset, size_t n) {
  std::vector<uint8_t> b = bytesOf(fs::path(CLOUDS_SEED_ASSETS) / asset);
  b.resize(std::min(n, b.size()));
  return b;
}

Image8 pattern8(int w, int h, int c) {
  Image8 img(w, h, c);
  for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = uint8_t(i * 29 + 7);
  return img;
}
ImageF patternF(int w, int h, int c) {
  ImageF img(w, h, c);
  for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = float(i % 11) / 10.f;
  return img;
}
Volume8 volume8(int n, int c) {
  Volume8 v(n, n, n, c);
  for (size_t i = 0; i < v.texels.size(); ++i) v.texels[i] = uint8_t(i * 13 + 1);
  return v;
}
VolumeF volumeF(int w, int h, int d, int c) {
  VolumeF v(w, h, d, c);
  for (size_t i = 0; i < v.texels.size(); ++i) v.texels[i] = float(i % 7) / 6.f;
  return v;
}

// A TGA with an image-ID field and RLE packets, as other tools write them (encodeTga writes
// neither): 4x2 true colour, one run packet and one raw packet per row.
std::vector<uint8_t> rleTga(int bpp, bool topFirst) {
  std::vector<uint8_t> t(18, 0);
  const std::string id = "written by hand";
  t[0] = uint8_t(id.size());
  t[2] = bpp == 1 ? 11 : 10;
  t[12] = 4, t[14] = 2, t[16] = uint8_t(bpp * 8), t[17] = uint8_t((bpp == 4 ? 8 : 0) | (topFirst ? 0x20 : 0));
  t.insert(t.end(), id.begin(), id.end());
  for (int row = 0; row < 2; ++row) {
    t.push_back(0x81);  // run of 2
    for (int c = 0; c < bpp; ++c) t.push_back(uint8_t(40 * row + c));
    t.push_back(0x01);  // 2 raw pixels
    for (int k = 0; k < 2 * bpp; ++k) t.push_back(uint8_t(200 - k));
  }
  return t;
}

std::vector<uint8_t> withSlot(uint8_t slot, const std::vector<uint8_t>& b) {
  std::vector<uint8_t> s{slot};
  s.insert(s.end(), b.begin(), b.end());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUT\n");
    return 2;
  }
  out = argv[1];
  const fs::path tmp = fs::temp_directory_path() / ("clouds-make-seeds-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const fs::path src(CLOUDS_SOURCE_DIR);

  // ---- scenes: the tree's, the full serialisation, the smallest
  for (const fs::path dir : {src / "scenes", src / "scenes/presets", src / "tests/gpu/scenes"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".json") put("scene", dir.filename().string() + "-" + e.path().filename().string(), bytesOf(e.path()));
  Scene full = defaultScene();
  full.terrain = TerrainParams{};
  full.weather.next_seed = 7;
  full.background.kind = BackgroundKind::Color;
  put("scene", "full.json", sceneToJson(full));
  put("scene", "empty.json", std::string("{}"));

  // ---- TGA images and slice volumes
  put("tga", "rgb.tga", io::encodeTga(pattern8(5, 3, 3), "x"));
  put("tga", "rgba.tga", io::encodeTga(pattern8(3, 2, 4), "x"));
  put("tga", "grey.tga", io::encodeTga(pattern8(4, 4, 1), "x"));
  put("tga", "rle-rgb.tga", rleTga(3, false));
  put("tga", "rle-rgba-top.tga", rleTga(4, true));
  put("tga", "rle-grey.tga", rleTga(1, false));
  writeVolumeTga(tmp / "v.tga", volume8(4, 4));
  putFile("tga", "volume4.tga", tmp / "v.tga");
  // the original's layout: the 21-byte ID field of noiseErosionPacked.bytes, over a 4^3 volume
  {
    std::vector<uint8_t> t = bytesOf(tmp / "v.tga");
    const std::vector<uint8_t> h = head("noiseErosionPacked.bytes", 18 + 21);
    t[0] = h[0];
    t.insert(t.begin() + 18, h.begin() + 18, h.end());
    put("tga", "volume4-with-id.tga", t);
  }
  put("tga", "noiseErosionPacked-head", head("noiseErosionPacked.bytes", 256));
  put("tga", "curlNoise-head", head("curlNoise.tga", 256));

  // ---- EXR plates (cloudcheck) and EXR volumes
  {
    const int w = 4, h = 3;
    auto layer = [&](const std::string& name, std::vector<std::string> ch, ExrPixelType type) {
      ExrLayer l{name, ch, std::vector<float>(size_t(w) * h * ch.size()), type};
      for (size_t i = 0; i < l.pixels.size(); ++i) l.pixels[i] = float(i % 9) / 8.f;
      return l;
    };
    const std::vector<ExrLayer> layers = {layer("", {"R", "G", "B", "A"}, ExrPixelType::Float),
                                          layer("transmittance", {"Y"}, ExrPixelType::Half),
                                          layer("samples", {"Y"}, ExrPixelType::Uint)};
    Scene small = defaultScene();
    small.width = w, small.height = h;
    const Metadata md = {{"libclouds:scene", sceneToJson(small)}};
    for (ExrCompression c : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zip, ExrCompression::Piz}) {
      ExrWriteOptions o;
      o.compression = c;
      writeLayeredExr(tmp / "p.exr", w, h, layers, md, o);
      putFile("exr_plate", std::string("plate-") + exrCompressionName(c) + ".exr", tmp / "p.exr");
    }
    ExrWriteOptions part;
    part.compression = ExrCompression::None;
    part.originX = 2, part.originY = 1, part.displayWidth = 8, part.displayHeight = 6;
    writeLayeredExr(tmp / "p.exr", w, h, {layers[0]}, {}, part);
    putFile("exr_plate", "part.exr", tmp / "p.exr");
  }
  writeVolumeExr(tmp / "v.exr", volumeF(2, 2, 2, 1), {{"what", "seed"}}, {ExrCompression::None});
  putFile("exr_volume", "v2-y.exr", tmp / "v.exr");
  writeVolumeExr(tmp / "v.exr", volumeF(3, 2, 5, 4), {}, {ExrCompression::Zip});
  putFile("exr_volume", "v3x2x5-rgba.exr", tmp / "v.exr");
  writeVolumeExr(tmp / "v.exr", volumeF(4, 4, 4, 2), {}, {ExrCompression::Rle});
  putFile("exr_volume", "v4-ya.exr", tmp / "v.exr");

  // ---- heightmaps: every kind readImageF takes
  put("heightmap", "grey.tga", io::encodeTga(pattern8(4, 3, 1), "x"));
  writeImageExr(tmp / "h.exr", patternF(5, 4, 1));
  putFile("heightmap", "float.exr", tmp / "h.exr");
  writePng(tmp / "h.png", pattern8(4, 4, 1));
  putFile("heightmap", "grey.png", tmp / "h.png");
  put("heightmap", "weather1-head.png", head("weather1.png", 512));
  put("heightmap", "wispyClouds-head.jpg", head("wispyClouds.jpg", 512));

  // ---- texture sets: slot byte (shape, detail, weather, curl, blue_noise, alto) + file
  writeVolumeTga(tmp / "t.tga", volume8(4, 1));
  putFile("textures", "shape-tga", tmp / "t.tga", {0});
  writeVolumeExr(tmp / "t.exr", volumeF(2, 2, 2, 1), {}, {ExrCompression::None});
  putFile("textures", "detail-exr", tmp / "t.exr", {1});
  writePng(tmp / "t.png", pattern8(4, 4, 3));
  putFile("textures", "weather-png", tmp / "t.png", {2});
  put("textures", "curl-tga", withSlot(3, io::encodeTga(pattern8(4, 4, 3), "x")));
  writePng(tmp / "t.png", pattern8(4, 4, 1));
  putFile("textures", "blue-png", tmp / "t.png", {4});
  writeImageExr(tmp / "t.exr", patternF(8, 4, 1));
  putFile("textures", "alto-exr", tmp / "t.exr", {5});
  put("textures", "curlNoise-head", withSlot(3, head("curlNoise.tga", 256)));
  put("textures", "blueNoise-head", withSlot(4, head("blueNoise.png", 256)));

  // ---- texture cache entries of the key the target asks for
  {
    const std::vector<uint8_t> a(4, 9), b(2 * 2 * 2 * 4, 3);
    io::writeCacheEntry(tmp / "e.tex", "fuzz key", {{{2, 2, 1, 1, 1}, a.data()}});
    putFile("cache_entry", "one-grid.tex", tmp / "e.tex");
    io::writeCacheEntry(tmp / "e.tex", "fuzz key", {{{2, 2, 2, 1, 4}, b.data()}, {{1, 1, 1, 4, 1}, a.data()}});
    putFile("cache_entry", "two-grids.tex", tmp / "e.tex");
  }

  // ---- the option parsers: selector byte + text (cli_fuzz.cpp)
  auto cli = [](const std::string& name, uint8_t which, const std::string& text, std::vector<uint8_t> before = {}) {
    std::vector<uint8_t> b{which};
    b.insert(b.end(), before.begin(), before.end());
    b.insert(b.end(), text.begin(), text.end());
    put("cli", name, b);
  };
  cli("range", 0, "1-240x2");
  cli("range-negative", 0, "-5-5");
  cli("range-one", 0, "7");
  cli("pattern", 1, "out/plate.####.exr", {7, 0, 0, 0});
  cli("pattern-negative", 1, "p.###.exr", {0xf9, 0xff, 0xff, 0xff});
  cli("crop", 2, "960,0,1920,1080", {0x7f, 0x07, 0x37, 0x04});
  cli("aovs", 3, "rgba,transmittance,samples");
  cli("aovs-all", 3, "all");
  cli("aovs-none", 3, "none");
  cli("aovs-default", 3, "default,depth");
  cli("compression", 4, "piz");
  cli("isa", 5, "avx512");
  cli("alto-size", 6, "1024x512");

  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
