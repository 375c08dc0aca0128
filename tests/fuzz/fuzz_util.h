// What the fuzz targets share (docs/FUZZING.md): a broken property reported as a crash, which
// libFuzzer saves as an input to reproduce, and scratch files for the readers that take a path.
//
// A target returns normally when a reader refuses its input with clouds::Error (the contract
// of every reader); anything else a reader throws escapes the target and is a crash too.
#pragma once
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace clouds::fuzz {

/// Aborts naming the property when `ok` is false: libFuzzer keeps the input as a crash.
inline void require(bool ok, std::string_view property) {
  if (ok) return;
  std::fprintf(stderr, "fuzz property broken: %.*s\n", int(property.size()), property.data());
  std::abort();
}

/// This process's scratch folder ($TMPDIR or /tmp, clouds-fuzz-<pid>), removed at exit.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("clouds-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes `size` bytes at `data` to scratchDir()/name (replacing it) and returns its path.
inline std::filesystem::path writeScratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = scratchDir() / name;
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  f.close();
  require(bool(f), "the scratch file is written");
  return p;
}

inline std::filesystem::path writeScratch(const std::string& name, const std::vector<uint8_t>& bytes) {
  return writeScratch(name, bytes.data(), bytes.size());
}

/// `stem` with the extension of the format the bytes start like: .exr, .png or .jpg by their
/// magic numbers, else .tga (which has none). A reader tells formats apart by these (TGA by
/// the extension); named so, a file reaches OpenImageIO's reader of its own format, not the
/// search through every reader that an unknown name starts (tens of milliseconds a file).
inline std::string nameByMagic(const std::string& stem, const uint8_t* data, size_t size) {
  auto starts = [&](std::initializer_list<uint8_t> magic) {
    return size >= magic.size() && std::equal(magic.begin(), magic.end(), data);
  };
  if (starts({0x76, 0x2f, 0x31, 0x01})) return stem + ".exr";
  if (starts({0x89, 'P', 'N', 'G'})) return stem + ".png";
  if (starts({0xff, 0xd8, 0xff})) return stem + ".jpg";
  return stem + ".tga";
}

/// A file's bytes (for comparing what a writer made).
inline std::vector<uint8_t> readScratch(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace clouds::fuzz
