// Work buffers lent out from a process-wide pool, so the kernels, which run
// thousands of times per decomposition, reuse their O(n) arrays instead of
// allocating and clearing them on every call. A lease is exclusive to its
// holder, which keeps this safe under nested TBB parallelism (a
// thread_local buffer is not: a waiting task's thread may run another task).
// At most kMaxIdle items of each type are kept, each as large as the largest
// graph it served (about 20-32 bytes per node).
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "framework/pd/dijkstra.h"

namespace tailor::pd {

template <class T>
class Pooled {
 public:
  Pooled() {
    {
      std::lock_guard<std::mutex> lock(mutex());
      if (!idle().empty()) {
        item_ = std::move(idle().back());
        idle().pop_back();
      }
    }
    if (!item_) item_ = std::make_unique<T>();
  }
  ~Pooled() {
    if (!item_) return;  // moved from
    std::lock_guard<std::mutex> lock(mutex());
    if (idle().size() < kMaxIdle) idle().push_back(std::move(item_));
  }
  Pooled(Pooled&&) noexcept = default;
  Pooled& operator=(Pooled&&) noexcept = default;
  Pooled(const Pooled&) = delete;
  Pooled& operator=(const Pooled&) = delete;

  T& operator*() { return *item_; }
  T* operator->() { return item_.get(); }
  const T& operator*() const { return *item_; }
  const T* operator->() const { return item_.get(); }

 private:
  static constexpr std::size_t kMaxIdle = 16;  // more idle items are freed
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::vector<std::unique_ptr<T>>& idle() {
    static std::vector<std::unique_ptr<T>> v;
    return v;
  }
  std::unique_ptr<T> item_;
};

using DijkstraLease = Pooled<DijkstraBuffers>;

}  // namespace tailor::pd
