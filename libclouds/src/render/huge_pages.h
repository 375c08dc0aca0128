// Large per-render buffers on transparent huge pages, where the kernel offers them.
//
// A 1080p plate writes ~75 MiB once (the cloud image and the plate's layers): with 4 KiB
// pages that is ~18,000 page faults per render, each a trip through the kernel's
// memory-cgroup accounting. madvise(MADV_HUGEPAGE) makes them a few dozen 2 MiB faults
// (3,000 faults per plate remain, elsewhere): 1.4 ms of the 33 ms a one-thread plate spends
// outside the kernels on the 2-core VM. Only a hint: where THP is "never" or madvise fails
// the pages are ordinary ones, and no value depends on it.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

namespace clouds {

/// Ask for huge pages on the whole pages of [p, p + bytes) (a no-op below 2 MiB).
void adviseHugePages(void* p, size_t bytes);

/// An uninitialised float array of its own pages, advised for huge pages (the tile kernel
/// writes every element, so it is never zero-filled).
class HugeFloatBuffer {
 public:
  explicit HugeFloatBuffer(size_t n);
  float* data() { return data_.get(); }
  const float* data() const { return data_.get(); }
  const float& operator[](size_t i) const { return data_[i]; }
  size_t size() const { return size_; }

 private:
  struct Unmap {
    size_t bytes;
    void operator()(float* p) const;
  };
  std::unique_ptr<float[], Unmap> data_;
  size_t size_ = 0;
};

/// v.resize(n) (zero-filled, as std::vector does), its storage advised first.
void resizeOnHugePages(std::vector<float>& v, size_t n);

}  // namespace clouds
