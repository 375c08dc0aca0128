// What the targets whose inputs reach OpenImageIO need (heightmap, textures); included once.
//
// Leaks: OpenImageIO's PNG and JPEG readers leak on their error paths (libpng and libjpeg
// leave them by longjmp, past the destructors of the strings that hold the message: 31 bytes
// a damaged file), which no caller can free. LeakSanitizer ignores leaks allocated inside
// OpenImageIO; it needs the full allocation stack to see them there (the fast unwinder stops
// at the first library built without frame pointers), which costs these targets ~40 % of
// their speed. Every leak of libclouds' own allocations is still reported.
//
// Start-up: the plugin and the ~260 libraries OpenImageIO brings take seconds to load under
// the sanitizers, longer than one input may take (-timeout); they are loaded before the
// first input, by reading a small PNG.
#pragma once
#include "clouds/image_io.h"
#include "fuzz_util.h"

extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:libOpenImageIO.so\n"; }

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const auto png = clouds::fuzz::scratchDir() / "load-plugin.png";
  clouds::writePng(png, clouds::Image8(1, 1, 1));
  (void)clouds::readImage8(png);
  return 0;
}
