// The OpenImageIO plugin: what libclouds asks of OpenImageIO, loaded on first use.
//
// Why a plugin: OpenImageIO brings ~260 shared libraries (OpenVDB, GDAL, FFmpeg, ...)
// whose loading and static initialisers cost ~125 MiB of resident memory (25 MiB of it
// OpenImageIO's string table, 26 MiB OpenVDB's pages) and ~0.2 s before main() runs. A
// render needs none of it unless it reads a format other than EXR and TGA (which
// libclouds decodes itself; it also encodes the PNGs it writes), so libclouds does not
// link it: the module libclouds_oiio.so, installed beside libclouds.so, does, and
// oiioPlugin() dlopens it the first time a PNG, JPEG, ... is read.
#pragma once
#include <filesystem>

#include "clouds/image.h"
#include "clouds/image_io.h"

namespace clouds::io {

/// The plugin's entry points. Each throws clouds::Error naming the file on failure; both
/// sides are built by this project, so C++ types and exceptions cross the boundary.
struct OiioPlugin {
  static constexpr int kVersion = 2;  // 2: no writePng (io/png.h encodes PNG)
  int version = kVersion;  ///< must equal kVersion (a stale module from another build is refused)
  /// The first subimage, row 0 = bottom, 8-bit (float files quantised as quantizeNearest).
  Image8 (*readImage8)(const std::filesystem::path& path) = nullptr;
  /// The first subimage as float (8-bit files as byte / 255 exactly), row 0 = bottom.
  ImageF (*readImageF)(const std::filesystem::path& path) = nullptr;
  /// The file's string attributes.
  Metadata (*readMetadata)(const std::filesystem::path& path) = nullptr;
};

/// The name of the module's one exported function, `const OiioPlugin* clouds_oiio_plugin()`.
inline constexpr const char* kOiioPluginSymbol = "clouds_oiio_plugin";
/// The module's file name (looked for beside libclouds.so, then on the loader's search path).
inline constexpr const char* kOiioPluginFile = "libclouds_oiio.so";

/// The loaded plugin (thread-safe, loaded once); throws clouds::Error saying where it was
/// looked for and why it could not be loaded.
const OiioPlugin& oiioPlugin();

/// Throws like oiioPlugin() when the plugin cannot be loaded, without loading it (and its
/// ~125 MiB) where the module is found beside libclouds.so: for a check before long work.
void checkOiioPlugin();

}  // namespace clouds::io
