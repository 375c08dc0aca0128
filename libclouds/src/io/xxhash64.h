// XXH64 (Yann Collet's xxHash, 64-bit variant, as its specification xxhash_spec.md
// defines it): the checksum of the persistent cache's entries. It runs at several GB/s, so
// checking a few MiB of texels costs about a millisecond, against the hundreds a bake
// costs; a CRC would be as safe against a torn or flipped file and several times slower
// without the CPU's CRC instructions.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace clouds::io {

/// XXH64 of bytes [data, data + size) with `seed`; the reference values of the
/// specification hold (e.g. xxh64("", 0, 0) = 0xEF46DB3751D8E999).
uint64_t xxh64(const void* data, size_t size, uint64_t seed = 0);

inline uint64_t xxh64(std::string_view s, uint64_t seed = 0) { return xxh64(s.data(), s.size(), seed); }

}  // namespace clouds::io
