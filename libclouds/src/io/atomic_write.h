// Crash-safe output: every writer of libclouds writes a temporary file beside the target
// and renames it over the target, so a reader never sees a half-written file and a failed
// write leaves nothing behind (a rename within one directory is atomic on POSIX).
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

namespace clouds::io {

/// The temporary a write of `target` goes through, in its directory: "<target>.tmp-<pid>-<16 hex
/// digits>", unique to each call (two writers of one target never share it, even with one pid).
std::filesystem::path temporaryPathFor(const std::filesystem::path& target);

/// The temporary of one atomic write of `target`, for a writer that produces the file over
/// time (a plate written band by band while it renders): the destination is checked when it
/// is made, commit() renames the temporary over the target, and a file never committed (an
/// exception, an abandoned write) is removed when this is destroyed.
class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }
  /// Renames the temporary to the target; on failure removes it and throws clouds::Error.
  void commit();
  /// Removes the temporary now (what the destructor does for an uncommitted file).
  void discard();

 private:
  std::filesystem::path target_, temporary_;
  bool open_ = true;
};

/// Calls writeTemp(temporary) to write the whole file, then renames the temporary to target.
/// On any failure (no such directory, a file where the directory should be, a writer that
/// throws, a failed rename) the temporary is removed and clouds::Error naming target is thrown.
void atomicWrite(const std::filesystem::path& target,
                 const std::function<void(const std::filesystem::path& temporary)>& writeTemp);

/// atomicWrite of a byte buffer.
void atomicWriteBytes(const std::filesystem::path& target, const std::vector<uint8_t>& bytes);

}  // namespace clouds::io
