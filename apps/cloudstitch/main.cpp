// cloudstitch: paste the parts of one frame (cloudrender --crop, each an EXR whose data window
// is its box of the frame's display window) into the whole frame, every layer bit for bit.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "clouds/error.h"
#include "clouds/image_io.h"

namespace {

struct Part {
  std::string path;
  clouds::ExrWindow window;
  std::vector<clouds::ExrLayer> layers;
  clouds::Metadata metadata;
};

std::string describeLayers(const std::vector<clouds::ExrLayer>& layers) {
  std::string s;
  for (const clouds::ExrLayer& l : layers) {
    s += (s.empty() ? "" : " ") + (l.name.empty() ? std::string("(main)") : l.name) + ":";
    for (const std::string& c : l.channels) s += c;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cloudstitch: paste the parts of a frame (cloudrender --crop) into the whole frame"};
  std::string outPath;
  std::vector<std::string> partPaths;
  bool quiet = false;
  std::string compression = clouds::exrCompressionName(clouds::ExrWriteOptions{}.compression);
  app.add_option("-o,--output", outPath, "the whole frame (OpenEXR)")->required();
  app.add_option("--compression", compression, "the frame's EXR compression (as cloudrender's --compression)")
      ->capture_default_str();
  app.add_option("parts", partPaths, "the parts: EXRs whose data windows tile one display window")->required();
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.footer("Every pixel of the display window must lie in exactly one part, and the parts must have the same\n"
             "layers, channels and pixel types; the frame keeps them and the first part's header. Exit 1 on any\n"
             "bad input, naming the file, with no output file.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    (void)clouds::parseExrCompression(compression);  // a bad name fails before anything is read
    std::vector<Part> parts;
    for (const std::string& p : partPaths) {
      Part part{p, {}, {}, {}};
      part.layers = clouds::readExrLayers(p, &part.window, &part.metadata);
      parts.push_back(std::move(part));
    }
    const Part& first = parts.front();
    const int W = first.window.displayWidth, H = first.window.displayHeight;
    std::vector<clouds::ExrLayer> frame = first.layers;
    for (clouds::ExrLayer& l : frame) l.pixels.assign(size_t(W) * H * l.channels.size(), 0.f);
    std::vector<int> owner(size_t(W) * H, -1);
    for (size_t k = 0; k < parts.size(); ++k) {
      const Part& p = parts[k];
      if (p.window.displayWidth != W || p.window.displayHeight != H)
        throw clouds::Error("'" + p.path + "' is a part of a " + std::to_string(p.window.displayWidth) + "x" +
                            std::to_string(p.window.displayHeight) + " frame, '" + first.path + "' of a " +
                            std::to_string(W) + "x" + std::to_string(H) + " one");
      bool sameLayers = p.layers.size() == first.layers.size();
      for (size_t i = 0; sameLayers && i < p.layers.size(); ++i)
        sameLayers = p.layers[i].name == first.layers[i].name && p.layers[i].channels == first.layers[i].channels &&
                     p.layers[i].type == first.layers[i].type;
      if (!sameLayers)
        throw clouds::Error("'" + p.path + "' has the layers " + describeLayers(p.layers) + ", '" + first.path + "' " +
                            describeLayers(first.layers));
      for (int y = 0; y < p.window.height; ++y)
        for (int x = 0; x < p.window.width; ++x) {
          const size_t at = size_t(p.window.y0 + y) * W + (p.window.x0 + x);
          if (owner[at] >= 0)
            throw clouds::Error("'" + p.path + "' and '" + parts[size_t(owner[at])].path + "' both hold pixel (" +
                                std::to_string(p.window.x0 + x) + ", " + std::to_string(p.window.y0 + y) + ")");
          owner[at] = int(k);
          const size_t from = size_t(y) * p.window.width + x;
          for (size_t i = 0; i < frame.size(); ++i) {
            const size_t nc = frame[i].channels.size();
            std::copy_n(p.layers[i].pixels.data() + from * nc, nc, frame[i].pixels.data() + at * nc);
          }
        }
    }
    for (size_t at = 0; at < owner.size(); ++at)
      if (owner[at] < 0)
        throw clouds::Error("no part holds pixel (" + std::to_string(at % size_t(W)) + ", " + std::to_string(at / size_t(W)) +
                            ") of the " + std::to_string(W) + "x" + std::to_string(H) + " frame");
    clouds::ExrWriteOptions w;
    w.compression = clouds::parseExrCompression(compression);
    clouds::writeLayeredExr(outPath, W, H, frame, first.metadata, w);
    if (!quiet) std::printf("cloudstitch: %zu parts -> %dx%d, %zu layers -> %s\n", parts.size(), W, H, frame.size(), outPath.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cloudstitch: error: %s\n", e.what());
    return 1;
  }
}
