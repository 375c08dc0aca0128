// Loading the OpenImageIO plugin (oiio_plugin.h) on first use.
#include "io/oiio_plugin.h"

#include <dlfcn.h>

#include <string>

#include "clouds/error.h"

namespace clouds::io {

namespace {

/// The directory of the shared object holding this function (libclouds.so), "" if unknown.
std::filesystem::path ownDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&ownDirectory), &info) == 0 || !info.dli_fname) return {};
  return std::filesystem::path(info.dli_fname).parent_path();
}

/// Beside libclouds.so: where the build tree and an installed prefix have it.
std::filesystem::path besidePath() { return ownDirectory() / kOiioPluginFile; }

const OiioPlugin& load() {
  // beside libclouds.so, else wherever the dynamic loader finds it
  const std::filesystem::path beside = besidePath();
  std::string tried = beside.string();
  void* module = dlopen(beside.c_str(), RTLD_NOW | RTLD_LOCAL);
  std::string why = module ? "" : dlerror();
  if (!module) {
    module = dlopen(kOiioPluginFile, RTLD_NOW | RTLD_LOCAL);
    if (!module) why += std::string("; ") + dlerror();
    tried += std::string(", then ") + kOiioPluginFile + " on the library search path";
  }
  if (!module)
    throw Error("cannot load the OpenImageIO plugin (needed for image formats other than EXR and TGA); tried " +
                tried + ": " + why);
  using Entry = const OiioPlugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(module, kOiioPluginSymbol));
  const OiioPlugin* plugin = entry ? entry() : nullptr;
  if (!plugin || plugin->version != OiioPlugin::kVersion)
    throw Error(std::string("the OpenImageIO plugin ") + kOiioPluginFile +
                " is not this libclouds' (no matching " + kOiioPluginSymbol + " entry point)");
  return *plugin;  // never unloaded: its functions may be called until the process ends
}

}  // namespace

const OiioPlugin& oiioPlugin() {
  static const OiioPlugin& plugin = load();  // a failed load throws, and the next call tries again
  return plugin;
}

void checkOiioPlugin() {
  std::error_code ec;
  if (std::filesystem::is_regular_file(besidePath(), ec)) return;  // loads when first used
  (void)oiioPlugin();  // elsewhere: only loading it tells
}

}  // namespace clouds::io
