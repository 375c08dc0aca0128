// The faults of a render farm, on cloudrender's output (docs/FARM.md, "Faults"): a process
// killed with SIGKILL while it renders a frame or while it writes one, two processes writing
// the same frame at once, an output directory it cannot write and a full disk. What each may
// leave: whole frames under their final names, the bits of a single-process render, and
// nothing else but a killed writer's own temporary "<frame>.tmp-<pid>-<hex>", which no later run
// reads (cloudfarm --resubmit removes it); a rerun with --skip-existing completes the set.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "common/scratch.h"

#ifdef CLOUDS_CLOUDRENDER

namespace fs = std::filesystem;

namespace {

// Frames whose EXR write takes long enough (3.5 MB on one thread, about 0.3 s) for a signal
// to land inside it, from a render of about 0.1 s.
const std::vector<std::string> kLarge = {"--width", "960", "--height", "540", "--downsample", "4",
                                         "--steps", "16",  "--threads", "1",  "-q"};
// Small frames of a predictable size (no compression: 816,894 bytes), for the full disk.
const std::vector<std::string> kFixedSize = {"--width", "256", "--height", "144", "--steps",
                                             "32",      "--compression", "none", "-q"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// cloudrender started with `args`, its stdout and stderr into `log`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    std::vector<char*> argv = {const_cast<char*>(CLOUDS_CLOUDRENDER)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(CLOUDS_CLOUDRENDER, argv.data());
    _exit(127);
  }
  return pid;
}

/// The exit status, or 128 + the signal that ended it (as a shell reports it).
int waitFor(pid_t pid) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Outcome {
  int status;
  std::string output;
};

Outcome cloudrender(const std::vector<std::string>& args, const fs::path& log) {
  const int status = waitFor(spawn(args, log));
  return {status, slurp(log)};
}

/// The main RGBA and the default AOV layers of a plate, as read back; throws on a file
/// that does not read whole.
std::vector<std::vector<float>> frame(const fs::path& exr) {
  std::vector<std::vector<float>> layers;
  for (const char* layer : {"", "transmittance", "cloud_distance"}) {
    int w = 0, h = 0;
    layers.push_back(clouds::readExrLayer(exr, layer, &w, &h).pixels);
  }
  return layers;
}

bool sameBits(const std::vector<std::vector<float>>& a, const std::vector<std::vector<float>>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].size() != b[i].size() || std::memcmp(a[i].data(), b[i].data(), a[i].size() * sizeof(float)) != 0)
      return false;
  return true;
}

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

/// inotify on one directory: the names created (opened new, or renamed into it) there.
class DirWatch {
 public:
  explicit DirWatch(const fs::path& dir) : fd_(inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {
    if (fd_ < 0 || inotify_add_watch(fd_, dir.c_str(), IN_CREATE | IN_MOVED_TO) < 0)
      throw clouds::Error("inotify on '" + dir.string() + "': " + std::strerror(errno));
  }
  ~DirWatch() { close(fd_); }
  /// The next name created or moved in that contains `part`, waiting at most `timeout`.
  std::optional<std::string> waitFor(const std::string& part, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    alignas(inotify_event) char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (poll(&p, 1, int(std::max<long long>(1, left.count()))) <= 0) continue;
      const ssize_t n = read(fd_, buf, sizeof buf);
      for (ssize_t at = 0; at < n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
        if (e->len && std::string(e->name).find(part) != std::string::npos) return std::string(e->name);
        at += ssize_t(sizeof(inotify_event) + e->len);
      }
    }
    return std::nullopt;
  }

 private:
  int fd_;
};

/// A tmpfs mounted over a directory for one test (needs root, or CAP_SYS_ADMIN).
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& options, unsigned long flags = 0) : dir_(dir) {
    fs::create_directories(dir);
    if (mount("tmpfs", dir.c_str(), "tmpfs", flags, options.c_str()) != 0) error_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (error_.empty()) umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  bool remount(const std::string& options) {
    return mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT, options.c_str()) == 0;
  }

 private:
  fs::path dir_;
  std::string error_;
};

class Faults : public clouds::testing::ScratchDir {
 protected:
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  fs::path log(const std::string& name) const { return dir_ / (name + ".log"); }

  /// Every file in `dir` is a whole frame with the reference's bits under its final name,
  /// or the temporary of the killed process `killed`, which must not read as a frame.
  void expectOnlyWholeFrames(const fs::path& dir, const fs::path& refDir, pid_t killed) {
    const std::string temporaryMark = ".tmp-" + std::to_string(killed) + "-";
    for (const std::string& name : names(dir)) {
      if (name.find(temporaryMark) != std::string::npos) {
        EXPECT_ANY_THROW(frame(dir / name)) << name << " is a temporary: a killed write is never whole";
        continue;
      }
      ASSERT_TRUE(fs::exists(refDir / name)) << "unexpected file " << name;
      std::vector<std::vector<float>> got;
      ASSERT_NO_THROW(got = frame(dir / name)) << name << " does not read whole";
      EXPECT_TRUE(sameBits(got, frame(refDir / name))) << name << " is not the single-process frame";
    }
  }
};

// Killed while writing frame 2 (its temporary just created): frame 1 whole, no frame 2 under
// its name, the temporary left; the rerun renders 2 and 3 and ignores the temporary.
TEST_F(Faults, KilledWhileWritingLeavesNoPartialFrame) {
  const auto args = kLarge + std::vector<std::string>{"--range", "1-3"};
  ASSERT_EQ(cloudrender(args + std::vector<std::string>{"-o", at("ref/p.#.exr")}, log("ref")).status, 0);
  fs::create_directories(path("out"));
  DirWatch watch(path("out"));
  const pid_t pid = spawn(args + std::vector<std::string>{"-o", at("out/p.#.exr")}, log("killed"));
  const auto temporary = watch.waitFor("p.2.exr.tmp-", std::chrono::seconds(60));
  kill(pid, SIGKILL);
  ASSERT_EQ(waitFor(pid), 128 + SIGKILL) << slurp(log("killed"));
  ASSERT_TRUE(temporary) << "frame 2's write never started";
  // the kill came inside the write: the temporary is there and the final name is not
  EXPECT_TRUE(fs::exists(path("out") / *temporary)) << "the write of frame 2 finished before the kill";
  EXPECT_FALSE(fs::exists(path("out/p.2.exr")));
  EXPECT_FALSE(fs::exists(path("out/p.3.exr")));
  EXPECT_TRUE(fs::exists(path("out/p.1.exr")));
  expectOnlyWholeFrames(path("out"), path("ref"), pid);

  const auto before = fs::last_write_time(path("out/p.1.exr"));
  const Outcome rerun =
      cloudrender(args + std::vector<std::string>{"--skip-existing", "-o", at("out/p.#.exr")}, log("rerun"));
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("2 frames of 1-3 rendered, 1 skipped"), std::string::npos) << rerun.output;
  EXPECT_EQ(fs::last_write_time(path("out/p.1.exr")), before);
  for (const char* name : {"p.1.exr", "p.2.exr", "p.3.exr"}) EXPECT_TRUE(fs::exists(path("out") / name)) << name;
  expectOnlyWholeFrames(path("out"), path("ref"), pid);
  // the rerun is another process: its own temporaries are gone, the killed one's is the only extra
  EXPECT_LE(names(path("out")).size(), 4u);
}

// Killed while rendering frame 2 (frame 1 just renamed into place): frame 1 whole, nothing else.
TEST_F(Faults, KilledWhileRenderingLeavesTheFramesBefore) {
  const auto args = kLarge + std::vector<std::string>{"--range", "1-3"};
  ASSERT_EQ(cloudrender(args + std::vector<std::string>{"-o", at("ref/p.#.exr")}, log("ref")).status, 0);
  fs::create_directories(path("out"));
  DirWatch watch(path("out"));
  const pid_t pid = spawn(args + std::vector<std::string>{"-o", at("out/p.#.exr")}, log("killed"));
  const auto first = watch.waitFor("p.1.exr", std::chrono::seconds(60));
  // p.1.exr.tmp-* is created first; wait for the rename onto the final name itself
  std::optional<std::string> renamed = first;
  while (renamed && *renamed != "p.1.exr") renamed = watch.waitFor("p.1.exr", std::chrono::seconds(60));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGKILL);
  ASSERT_EQ(waitFor(pid), 128 + SIGKILL) << slurp(log("killed"));
  ASSERT_TRUE(renamed) << "frame 1 never appeared";
  EXPECT_FALSE(fs::exists(path("out/p.2.exr")));
  expectOnlyWholeFrames(path("out"), path("ref"), pid);
  const Outcome rerun =
      cloudrender(args + std::vector<std::string>{"--skip-existing", "-o", at("out/p.#.exr")}, log("rerun"));
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("2 frames of 1-3 rendered, 1 skipped"), std::string::npos) << rerun.output;
  expectOnlyWholeFrames(path("out"), path("ref"), pid);
  EXPECT_EQ(names(path("out")).count("p.3.exr"), 1u);
}

// Three processes writing the same frame at once, twice over, while a reader opens it again
// and again: every read is the whole frame, and one file is left with the reference's bits.
TEST_F(Faults, ConcurrentWritersLeaveOneWholeFrame) {
  ASSERT_EQ(cloudrender(kLarge + std::vector<std::string>{"-o", at("ref/same.exr")}, log("ref")).status, 0);
  const auto reference = frame(path("ref/same.exr"));
  fs::create_directories(path("out"));
  const fs::path target = path("out/same.exr");
  std::atomic<bool> stop{false};
  std::atomic<int> reads{0}, broken{0}, wrong{0};
  size_t mostTemporaries = 0;
  std::thread reader([&] {
    while (!stop) {
      size_t temporaries = 0;
      for (const auto& name : names(path("out"))) temporaries += name.find(".tmp-") != std::string::npos;
      mostTemporaries = std::max(mostTemporaries, temporaries);
      if (!fs::exists(target)) continue;  // once there, a rename over it keeps the name
      try {
        int w = 0, h = 0;  // the main layer only: more reads while the writes go on
        const auto rgba = clouds::readExrLayer(target, "", &w, &h).pixels;
        wrong += rgba.size() != reference[0].size() ||
                 std::memcmp(rgba.data(), reference[0].data(), rgba.size() * sizeof(float)) != 0;
        ++reads;
      } catch (const std::exception&) {
        ++broken;
      }
    }
  });
  for (int round = 0; round < 2; ++round) {
    std::vector<pid_t> writers;
    for (int w = 0; w < 3; ++w)
      writers.push_back(spawn(kLarge + std::vector<std::string>{"-o", target.string()},
                              log("writer" + std::to_string(round) + std::to_string(w))));
    for (size_t w = 0; w < writers.size(); ++w)
      EXPECT_EQ(waitFor(writers[w]), 0) << slurp(log("writer" + std::to_string(round) + std::to_string(w)));
  }
  stop = true;
  reader.join();
  EXPECT_EQ(broken, 0) << "a reader saw a frame that did not read whole";
  EXPECT_EQ(wrong, 0) << "a reader saw other bits than the frame's";
  EXPECT_GT(reads, 0);
  EXPECT_EQ(names(path("out")), (std::set<std::string>{"same.exr"}));
  EXPECT_TRUE(sameBits(frame(target), reference));
  // how much the writes overlapped (not a condition: the scheduler decides)
  RecordProperty("most_temporaries_at_once", int(mostTemporaries));
  std::printf("[          ] %d whole reads; up to %zu writes in flight at once\n", reads.load(), mostTemporaries);
}

/// cloudrender started as pid 1 of a new PID namespace, as in a container; -1 where this
/// process may not make one (needs root or CAP_SYS_ADMIN).
pid_t spawnAsPidOne(const std::vector<std::string>& args, const fs::path& log) {
  int ready[2];
  if (pipe(ready) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    close(ready[0]);
    const char ok = unshare(CLONE_NEWPID) == 0 ? 1 : 0;
    if (write(ready[1], &ok, 1) != 1 || !ok) _exit(126);
    close(ready[1]);
    const pid_t inner = spawn(args, log);  // the namespace's first process
    _exit(inner < 0 ? 127 : waitFor(inner));
  }
  close(ready[1]);
  char ok = 0;
  const bool made = read(ready[0], &ok, 1) == 1 && ok;
  close(ready[0]);
  if (!made) {
    waitFor(pid);
    return -1;
  }
  return pid;
}

// Two writers of one frame whose pids are the same: two containers, or two hosts on one shared
// file system. Were their temporaries "<frame>.tmp-<pid>", they would be one file: both write into it, the
// first rename moves it while the second still writes (into the final name), and the second
// rename fails. Measured: 2 of 6 rounds left a frame that does not read ("incorrect header
// check"), and every round one writer exit 1. The temporary's name is now unique per writer
// (pid, then 64 bits from the host's name, a random seed and a counter: io/atomic_write.cpp).
TEST_F(Faults, WritersWithTheSamePidLeaveOneWholeFrame) {
  ASSERT_EQ(cloudrender(kLarge + std::vector<std::string>{"-o", at("ref/same.exr")}, log("ref")).status, 0);
  const auto reference = frame(path("ref/same.exr"));
  fs::create_directories(path("out"));
  for (int round = 0; round < 6; ++round) {
    fs::remove(path("out/same.exr"));
    std::vector<pid_t> writers;
    for (int w = 0; w < 2; ++w) {
      writers.push_back(spawnAsPidOne(kLarge + std::vector<std::string>{"-o", at("out/same.exr")},
                                      log("writer" + std::to_string(w))));
      if (writers.back() < 0) GTEST_SKIP() << "cannot make a PID namespace here (needs root)";
    }
    for (int w = 0; w < 2; ++w)
      EXPECT_EQ(waitFor(writers[size_t(w)]), 0) << "round " << round << ": " << slurp(log("writer" + std::to_string(w)));
    std::vector<std::vector<float>> got;
    ASSERT_NO_THROW(got = frame(path("out/same.exr"))) << "round " << round << ": the frame does not read whole";
    EXPECT_TRUE(sameBits(got, reference)) << "round " << round;
    EXPECT_EQ(names(path("out")), (std::set<std::string>{"same.exr"})) << "round " << round;
  }
}

// A directory that cannot be written: exit 1, a message naming the file and why, no file.
TEST_F(Faults, UnwritableDirectoryIsAClearErrorAndLeavesNothing) {
  const fs::path ro = path("ro");
  std::optional<Tmpfs> mountedReadOnly;
  if (geteuid() == 0) {
    // root writes into a mode-0555 directory: a read-only mount is what stops it
    mountedReadOnly.emplace(ro, "size=64k", MS_RDONLY);
    if (!mountedReadOnly->mounted()) GTEST_SKIP() << "root without CAP_SYS_ADMIN: cannot mount a read-only tmpfs ("
                                                  << mountedReadOnly->error() << ")";
  } else {
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const std::string why = geteuid() == 0 ? "Read-only file system" : "Permission denied";
  const auto small = std::vector<std::string>{"--width", "64", "--height", "36", "--steps", "32", "-q"};
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  std::ofstream(path("plain-file")) << "a file where a directory should be";
  for (const Case& c : {
           Case{{"-o", at("ro/p.exr")}, "cannot write '" + at("ro/p.exr") + "'"},
           Case{{"--range", "1-2", "-o", at("ro/p.#.exr")}, "cannot write '" + at("ro/p.1.exr") + "'"},
           Case{{"-o", at("ok/p.exr"), "--preview", at("ro/p.png")}, "cannot write '" + at("ro/p.png") + "'"},
           Case{{"-o", at("ro/sub/p.exr")}, "cannot create output directory '" + at("ro/sub") + "'"},
           Case{{"-o", at("plain-file/p.exr")}, "cannot create output directory '" + at("plain-file") + "'"},
       }) {
    const Outcome r = cloudrender(small + c.args, log("unwritable"));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    if (c.message.rfind("cannot write", 0) == 0) EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
    EXPECT_TRUE(names(ro).empty());
    // all or nothing: the plate of a preview that failed is removed too
    if (fs::exists(path("ok"))) EXPECT_TRUE(names(path("ok")).empty()) << "the EXR of a failed preview is left";
  }
  if (!mountedReadOnly) fs::permissions(ro, fs::perms::owner_all);
}

// A full disk: the frame that does not fit fails with the system's words and leaves nothing,
// the frames before it stay whole, and once there is room --skip-existing completes the set.
TEST_F(Faults, FullDiskIsAClearErrorAndLeavesNoPartialFrame) {
  const Outcome ref = cloudrender(
      kFixedSize + std::vector<std::string>{"--range", "1-3", "-o", at("ref/p.#.exr"), "--preview", at("ref/p.#.png")},
      log("ref"));
  ASSERT_EQ(ref.status, 0) << ref.output;
  const uintmax_t frameBytes = fs::file_size(path("ref/p.1.exr"));
  const uintmax_t pngBytes = fs::file_size(path("ref/p.1.png"));
  const uintmax_t page = 4096, pages = (frameBytes + page - 1) / page;

  // no room for one frame
  {
    Tmpfs disk(path("tiny"), "size=64k");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a small tmpfs to fill (needs root): " << disk.error();
    const Outcome r = cloudrender(kFixedSize + std::vector<std::string>{"-o", at("tiny/p.exr")}, log("tiny"));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write '" + at("tiny/p.exr") + "'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    EXPECT_TRUE(names(path("tiny")).empty());
  }
  // room for the plate but not its preview: neither is left
  {
    ASSERT_GT(pngBytes, 2 * page) << "the preview must not fit in the two pages left";
    Tmpfs disk(path("nopreview"), "size=" + std::to_string((pages + 2) * page));
    ASSERT_TRUE(disk.mounted()) << disk.error();
    const Outcome r = cloudrender(
        kFixedSize + std::vector<std::string>{"-o", at("nopreview/p.exr"), "--preview", at("nopreview/p.png")},
        log("nopreview"));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write '" + at("nopreview/p.png") + "'"), std::string::npos) << r.output;
    EXPECT_TRUE(names(path("nopreview")).empty());
  }
  // room for two frames of three
  Tmpfs disk(path("disk"), "size=" + std::to_string(pages * page * 5 / 2));
  ASSERT_TRUE(disk.mounted()) << disk.error();
  const auto range = kFixedSize + std::vector<std::string>{"--range", "1-3", "-o", at("disk/p.#.exr")};
  const Outcome r = cloudrender(range, log("disk"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("cannot write '" + at("disk/p.3.exr") + "'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(names(path("disk")), (std::set<std::string>{"p.1.exr", "p.2.exr"}));
  expectOnlyWholeFrames(path("disk"), path("ref"), 0);

  ASSERT_TRUE(disk.remount("size=" + std::to_string(pages * page * 4))) << std::strerror(errno);
  const Outcome rerun = cloudrender(range + std::vector<std::string>{"--skip-existing"}, log("disk-rerun"));
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_EQ(names(path("disk")), (std::set<std::string>{"p.1.exr", "p.2.exr", "p.3.exr"}));
  expectOnlyWholeFrames(path("disk"), path("ref"), 0);
}

}  // namespace

#endif  // CLOUDS_CLOUDRENDER
