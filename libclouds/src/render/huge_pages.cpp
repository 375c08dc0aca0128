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
HugeFloatBuffer::HugeFloatBuffer(size_t n) : size_(n) {
  const size_t bytes = std::max<size_t>(1, n) * sizeof(float);
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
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
