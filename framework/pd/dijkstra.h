// Reusable Dijkstra buffers: distance/predecessor arrays validated by a
// generation stamp, so starting a new search costs O(1), not O(n).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::pd {

using mesh::Index;

class DijkstraBuffers {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// Starts a new search over node ids < n.
  void reset(std::size_t n) {
    if (stamp_.size() < n) {
      stamp_.resize(n, 0);
      dist_.resize(n);
      pred_.resize(n);
      settled_.resize(n, 0);
    }
    if (++generation_ == 0) {  // wrapped: clear once
      std::fill(stamp_.begin(), stamp_.end(), 0);
      std::fill(settled_.begin(), settled_.end(), 0);
      generation_ = 1;
    }
    heap_.clear();  // keeps capacity
    n_settled = 0;
  }
  double dist(Index v) const { return stamp_[v] == generation_ ? dist_[v] : kInf; }
  Index pred(Index v) const { return stamp_[v] == generation_ ? pred_[v] : mesh::kInvalid; }
  bool settled(Index v) const { return settled_[v] == generation_; }
  void settle(Index v) {
    settled_[v] = generation_;
    ++n_settled;
  }
  /// Lowers v's label to d via p; returns true if it improved.
  bool relax(Index v, double d, Index p) {
    if (stamp_[v] == generation_ && dist_[v] <= d) return false;
    stamp_[v] = generation_;
    dist_[v] = d;
    pred_[v] = p;
    heap_.push_back({d, v});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
    return true;
  }
  /// Pops the next unsettled node, or kInvalid when the heap runs dry.
  Index pop() {
    while (!heap_.empty()) {
      const Entry e = heap_.front();
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
      heap_.pop_back();
      if (settled(e.second) || e.first > dist_[e.second]) continue;
      return e.second;
    }
    return mesh::kInvalid;
  }
  std::int64_t n_settled = 0;

 private:
  struct Entry {
    double first;
    Index second;
    bool operator>(const Entry& o) const {
      return first > o.first || (first == o.first && second > o.second);
    }
  };
  std::vector<std::uint32_t> stamp_, settled_;
  std::vector<double> dist_;
  std::vector<Index> pred_;
  std::uint32_t generation_ = 0;
  std::vector<Entry> heap_;
};

}  // namespace tailor::pd
