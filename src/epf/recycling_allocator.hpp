#pragma once
// Allocator for the EPF's large per-call buffers. A video loop filters frame
// after frame with the same sizes; fresh multi-megabyte allocations each
// time come back from the kernel as new pages (page faults, zeroing), which
// cost more than the filter's arithmetic on small frames. Freed blocks are
// kept on a per-thread list and handed out again.

#include <algorithm>
#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace aploop::epf::detail {

class BlockCache {
 public:
  static BlockCache& local() {
    thread_local BlockCache cache;
    return cache;
  }
  void* take(std::size_t bytes) {
    // Best fit among cached blocks that are at least as large, but not
    // wastefully larger (at most twice).
    auto best = free_.end();
    for (auto it = free_.begin(); it != free_.end(); ++it) {
      if (it->bytes >= bytes && it->bytes <= 2 * bytes &&
          (best == free_.end() || it->bytes < best->bytes))
        best = it;
    }
    if (best != free_.end()) {
      const Block b = *best;
      free_.erase(best);
      live_.push_back(b);
      return b.ptr;
    }
    void* p = ::operator new(bytes);
    live_.push_back({p, bytes});
    return p;
  }
  void give(void* p) {
    auto it = std::find_if(live_.begin(), live_.end(), [p](const Block& b) { return b.ptr == p; });
    if (it == live_.end()) {  // allocated by another thread's cache
      ::operator delete(p);
      return;
    }
    free_.push_back(*it);
    live_.erase(it);
    if (free_.size() > kMaxCached) {
      ::operator delete(free_.front().ptr);
      free_.erase(free_.begin());
    }
  }
  ~BlockCache() {
    for (const auto& b : free_) ::operator delete(b.ptr);
  }

 private:
  struct Block {
    void* ptr;
    std::size_t bytes;
  };
  static constexpr std::size_t kMaxCached = 48;
  std::vector<Block> free_;
  std::vector<Block> live_;
};

template <class T>
struct RecyclingAllocator {
  using value_type = T;
  RecyclingAllocator() = default;
  template <class U>
  explicit RecyclingAllocator(const RecyclingAllocator<U>& /*other*/) {}
  T* allocate(std::size_t n) { return static_cast<T*>(BlockCache::local().take(n * sizeof(T))); }
  void deallocate(T* p, std::size_t /*n*/) { BlockCache::local().give(p); }
  /// Default-initialises (no zero fill): every buffer is written in full
  /// before it is read; Plane(n, value) still fills explicitly.
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  friend bool operator==(const RecyclingAllocator&, const RecyclingAllocator&) { return true; }
};

}  // namespace aploop::epf::detail
