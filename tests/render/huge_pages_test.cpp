// The per-render buffers' huge-page hint (render/huge_pages.h): the buffers behave as plain
// arrays, the hint takes effect where the kernel's THP mode allows it, and freeing returns
// the pages (a process rendering plate after plate must not grow).
#include "render/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

namespace clouds {
namespace {

std::string thpMode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto a = s.find('['), b = s.find(']');
  return a == std::string::npos || b == std::string::npos ? "" : s.substr(a + 1, b - a - 1);
}

/// The smaps field `key` of the mapping that contains p ("" when not found).
std::string smapsField(const void* p, const std::string& key) {
  std::ifstream f("/proc/self/smaps");
  std::string line;
  bool inside = false;
  const uintptr_t a = uintptr_t(p);
  while (std::getline(f, line)) {
    uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= a && a < hi;
      continue;
    }
    if (inside && line.rfind(key + ":", 0) == 0) return line.substr(key.size() + 1);
  }
  return "";
}

/// kB of this process's resident set.
long rssKb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

TEST(HugePages, BufferHoldsWhatIsWritten) {
  for (size_t n : {size_t(0), size_t(1), size_t(1000), size_t(3) << 20}) {
    HugeFloatBuffer b(n);
    ASSERT_EQ(b.size(), n);
    for (size_t i = 0; i < n; ++i) b.data()[i] = float(i % 977);
    for (size_t i = 0; i < n; i += 4099) EXPECT_EQ(b[i], float(i % 977)) << n;
  }
}

// From 1 MiB up a buffer starts on a 2 MiB boundary, so that all of it can be huge pages
// (a plain mapping of the cloud image's 2 MiB layers got none).
TEST(HugePages, LargeBuffersStartOnAHugePageBoundary) {
  for (size_t n : {size_t(960) * 540, size_t(960) * 540 * 4, (size_t(1) << 18) + 1, size_t(3) << 20}) {
    HugeFloatBuffer b(n);
    EXPECT_EQ(uintptr_t(b.data()) % (size_t(2) << 20), 0u) << n << " floats";
    b.data()[0] = 1.f;
    b.data()[n - 1] = 2.f;  // the last element is inside the mapping
    EXPECT_EQ(b[n - 1], 2.f);
  }
}

TEST(HugePages, ResizeZeroFillsLikeVector) {
  std::vector<float> v{1.f, 2.f};
  resizeOnHugePages(v, size_t(4) << 20);
  ASSERT_EQ(v.size(), size_t(4) << 20);
  EXPECT_EQ(v[0], 1.f);
  EXPECT_EQ(v[1], 2.f);
  for (size_t i = 2; i < v.size(); i += 1021) ASSERT_EQ(v[i], 0.f) << i;
  resizeOnHugePages(v, 3);  // shrinking keeps the prefix, as std::vector does
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1], 2.f);
}

TEST(HugePages, LargeBufferIsAdvised) {
  const std::string mode = thpMode();
  if (mode != "madvise" && mode != "always") GTEST_SKIP() << "transparent huge pages are '" << mode << "'";
  HugeFloatBuffer b(size_t(16) << 20);  // 64 MiB
  for (size_t i = 0; i < b.size(); i += 1024) b.data()[i] = 1.f;
  // "hg": the mapping carries MADV_HUGEPAGE (whether the kernel had 2 MiB pages free to
  // back it right now is its business; AnonHugePages says how many it gave)
  const std::string flags = smapsField(b.data() + b.size() / 2, "VmFlags");
  EXPECT_NE((" " + flags + " ").find(" hg "), std::string::npos) << "VmFlags:" << flags;
  std::vector<float> v;
  resizeOnHugePages(v, size_t(16) << 20);
  const std::string vflags = smapsField(v.data() + v.size() / 2, "VmFlags");
  EXPECT_NE((" " + vflags + " ").find(" hg "), std::string::npos) << "VmFlags:" << vflags;
  RecordProperty("AnonHugePages", smapsField(b.data(), "AnonHugePages"));
}

TEST(HugePages, FreedBuffersLeaveTheResidentSet) {
  // the same sizes as a 1080p plate's cloud image, allocated, written and freed 12 times
  HugeFloatBuffer warm(size_t(960) * 540 * 4);
  const long before = rssKb();
  for (int k = 0; k < 12; ++k) {
    HugeFloatBuffer a(size_t(960) * 540 * 4), b(size_t(960) * 540), c(size_t(960) * 540);
    for (HugeFloatBuffer* x : {&a, &b, &c})
      for (size_t i = 0; i < x->size(); i += 512) x->data()[i] = float(k);
  }
  const long after = rssKb();
  ASSERT_GT(before, 0);
  EXPECT_LT(after - before, 16 * 1024) << "RSS grew from " << before << " to " << after << " kB";
}

}  // namespace
}  // namespace clouds
