// Huge-page hints for per-render buffers (render/huge_pages.h).
#include "render/huge_pages.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <new>

namespace clouds {

namespace {
constexpr size_t kHugePage = size_t(2) << 20;
}

void adviseHugePages(void* p, size_t bytes) {
  if (bytes < kHugePage) return;
  const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t b = (uintptr_t(p) + page - 1) & ~(page - 1), e = (uintptr_t(p) + bytes) & ~(page - 1);
  if (e > b) (void)madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);  // a hint: failure is fine
}

// Mapped directly rather than from the heap: glibc serves blocks below its (growing) mmap
// threshold from the heap, where freed huge pages stay resident, and a process rendering
// plate after plate grew by 40 MiB every few renders.
//
// From 1 MiB up the mapping starts on a 2 MiB boundary and is a whole number of huge pages
// long: a plain mmap starts anywhere, and only the whole 2 MiB frames inside it can be huge,
// so the 1080p cloud image (one 7.9 MiB and three 2 MiB buffers) got 3 huge pages and 3,600
// small ones. Unmapping those small pages was a serial millisecond at the end of every
// render (1.0 -> 0.1 ms on the 2-core VM), 3 % of a 16-thread plate. The rounding adds at
// most one huge page per buffer, and only where its tail is written.
HugeFloatBuffer::HugeFloatBuffer(size_t n) : size_(n) {
  size_t bytes = std::max<size_t>(1, n) * sizeof(float);
  void* p = nullptr;
  if (bytes >= kHugePage / 2) {
    bytes = (bytes + kHugePage - 1) & ~(kHugePage - 1);
    void* raw = mmap(nullptr, bytes + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    // keep the aligned [a, a + bytes) of the over-sized mapping, return the ends
    const uintptr_t r = uintptr_t(raw), a = (r + kHugePage - 1) & ~(kHugePage - 1);
    if (a > r) munmap(raw, a - r);
    if (r + kHugePage > a) munmap(reinterpret_cast<void*>(a + bytes), r + kHugePage - a);
    p = reinterpret_cast<void*>(a);
  } else {
    p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
  }
  adviseHugePages(p, bytes);
  data_ = std::unique_ptr<float[], Unmap>(static_cast<float*>(p), Unmap{bytes});
}

void HugeFloatBuffer::Unmap::operator()(float* p) const { munmap(p, bytes); }

void resizeOnHugePages(std::vector<float>& v, size_t n) {
  if (v.capacity() < n) {
    v.reserve(n);
    adviseHugePages(v.data(), n * sizeof(float));
  }
  v.resize(n);
}

}  // namespace clouds
