// One side of a two-thread meet-in-the-middle search: a multi-source
// Dijkstra run by its owner thread whose settled labels another thread may
// read while it runs. A node's distance, predecessor and source are written
// before its settled stamp is published (release), and never after, so a
// reader that sees the stamp (acquire) reads final values. Everything else
// is private to the owner.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::pd {

using mesh::Index;

class SharedSearch {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// Starts a new search over node ids < n. Call it (and seed the sources)
  /// before the threads that run and read the search start.
  void reset(std::size_t n) {
    if (dist_.size() < n) {
      dist_.resize(n);
      pred_.resize(n);
      source_.resize(n);
      labelled_.resize(n, 0);
      settled_ = std::vector<std::uint32_t>(n, 0);
    }
    if (++generation_ == 0) {
      std::fill(labelled_.begin(), labelled_.end(), 0);
      for (auto& s : settled_)
        std::atomic_ref<std::uint32_t>(s).store(0, std::memory_order_relaxed);
      generation_ = 1;
    }
    heap_.clear();
    order_.clear();
  }
  /// Offers node v the label d via p, from source number `source` (owner only).
  void relax(Index v, double d, Index p, int source) {
    if (labelled_[v] == generation_ && dist_[v] <= d) return;
    labelled_[v] = generation_;
    dist_[v] = d;
    pred_[v] = p;
    source_[v] = source;
    heap_.push_back({d, v});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
  }
  /// The next key of the queue, stale entries dropped; infinity when empty (owner only).
  double top_key() {
    while (!heap_.empty()) {
      const Entry& e = heap_.front();
      if (!is_settled(e.node) && e.key <= dist_[e.node]) return e.key;
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
      heap_.pop_back();
    }
    return kInf;
  }
  /// Settles and returns the top node. \pre top_key() < infinity (owner only).
  Index settle_top() {
    const Index v = heap_.front().node;
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
    heap_.pop_back();
    std::atomic_ref<std::uint32_t>(settled_[v]).store(generation_, std::memory_order_release);
    order_.push_back(v);
    return v;
  }

  /// Whether v is settled; safe from any thread.
  bool is_settled(Index v) const {
    return std::atomic_ref<std::uint32_t>(settled_[v]).load(std::memory_order_acquire) ==
           generation_;
  }
  // Final values of a settled node (any thread, after is_settled(v)).
  double dist(Index v) const { return dist_[v]; }
  Index pred(Index v) const { return pred_[v]; }
  int source(Index v) const { return source_[v]; }
  /// Settled nodes in the order they were settled (owner, or after the search).
  const std::vector<Index>& order() const { return order_; }

 private:
  struct Entry {
    double key;
    Index node;
    bool operator>(const Entry& o) const { return key > o.key || (key == o.key && node > o.node); }
  };
  // What the other thread reads sits on its own cache lines, apart from the
  // queue and order the owner changes on every step (false sharing there
  // made the pair slower than one thread).
  alignas(64) std::vector<double> dist_;
  std::vector<Index> pred_;
  std::vector<int> source_;
  mutable std::vector<std::uint32_t> settled_;  // read through atomic_ref
  std::uint32_t generation_ = 0;
  alignas(64) std::vector<std::uint32_t> labelled_;
  std::vector<Entry> heap_;
  std::vector<Index> order_;
};

}  // namespace tailor::pd
