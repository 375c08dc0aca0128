// Temporary-then-rename writes (atomic_write.h).
#include "io/atomic_write.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <random>
#include <cstdio>
#include <cstring>
#include <string>

#include "clouds/error.h"
#include "io/io_util.h"

namespace clouds::io {

namespace fs = std::filesystem;

fs::path temporaryPathFor(const fs::path& target) {
  // Unique per writer, not only per process: two writers of one frame can share a pid (two
  // containers, two hosts on one shared file system) and would then write into one file. The
  // pid stays first, so that a tool can tell whose temporary it is; then 64 random bits mixed
  // with a per-process counter and the host's name.
  static std::atomic<uint64_t> counter{0};
  static const uint64_t salt = [] {
    std::random_device rd;
    uint64_t s = (uint64_t(rd()) << 32) ^ rd();
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    for (const char* c = host; *c; ++c) s = (s ^ uint8_t(*c)) * 0x100000001b3ull;  // FNV-1a step
    return s;
  }();
  uint64_t x = salt + 0x9e3779b97f4a7c15ull * (++counter);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;  // splitmix64's finaliser
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  char tail[24];
  std::snprintf(tail, sizeof tail, "-%016llx", static_cast<unsigned long long>(x));
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(::getpid()) + tail;
  return tmp;
}

namespace {

// Checked before anything is created so that the message says what is wrong in words,
// not in the errno of whichever library opened the temporary.
void checkDestination(const fs::path& target) {
  std::error_code ec;
  if (target.empty() || target.filename().empty()) fail("cannot write", target, "not a file path");
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) fail("cannot write", target, "directory '" + dir.string() + "' does not exist");
  if (!fs::is_directory(st)) fail("cannot write", target, "'" + dir.string() + "' is not a directory");
  if (fs::is_directory(target, ec)) fail("cannot write", target, "is a directory");
}

}  // namespace

AtomicFile::AtomicFile(const fs::path& target) : target_(target) {
  checkDestination(target);
  temporary_ = temporaryPathFor(target);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (!open_) return;
  open_ = false;
  std::error_code ec;
  fs::remove(temporary_, ec);
}

void AtomicFile::commit() {
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec) {
    const std::string why = ec.message();
    discard();
    fail("cannot write", target_, "rename of the temporary file failed: " + why);
  }
  open_ = false;
}

void atomicWrite(const fs::path& target, const std::function<void(const fs::path&)>& writeTemp) {
  AtomicFile file(target);
  try {
    writeTemp(file.temporary());
  } catch (const std::exception& e) {
    file.discard();
    fail("cannot write", target, e.what());
  }
  file.commit();
}

void atomicWriteBytes(const fs::path& target, const std::vector<uint8_t>& bytes) {
  atomicWrite(target, [&](const fs::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw Error(std::strerror(errno));
    const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int writeErrno = errno;
    // fclose flushes: a full disk shows up here, not in fwrite.
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !closed) throw Error(std::strerror(wrote ? errno : writeErrno));
  });
}

}  // namespace clouds::io
