// Labels and queues of a bidirectional Dijkstra search. Both directions'
// labels of a node sit side by side, so the check "has the other direction
// reached this node" that every relaxation makes costs no extra cache miss;
// a generation stamp makes starting a new search O(1).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::pd {

using mesh::Index;

class BidirectionalBuffers {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr int kForward = 0, kBackward = 1;

  /// Starts a new search over node ids < n.
  void reset(std::size_t n) {
    if (labels_.size() < n) labels_.resize(n);
    // Stamps are 2 * generation (labelled) or 2 * generation + 1 (settled).
    if (++generation_ >= (1u << 31)) {
      for (auto& l : labels_) l.stamp[0] = l.stamp[1] = 0;
      generation_ = 1;
    }
    for (auto& h : heap_) h.clear();
    n_settled = 0;
  }
  double dist(int side, Index v) const {
    const Label& l = labels_[v];
    return (l.stamp[side] >> 1) == generation_ ? l.dist[side] : kInf;
  }
  Index pred(int side, Index v) const {
    const Label& l = labels_[v];
    return (l.stamp[side] >> 1) == generation_ ? l.pred[side] : mesh::kInvalid;
  }
  bool settled(int side, Index v) const { return labels_[v].stamp[side] == 2 * generation_ + 1; }
  /// Lowers v's label on `side` to d via p (if that improves it).
  void relax(int side, Index v, double d, Index p) {
    Label& l = labels_[v];
    if ((l.stamp[side] >> 1) == generation_ && l.dist[side] <= d) return;
    l.stamp[side] = 2 * generation_;
    l.dist[side] = d;
    l.pred[side] = p;
    heap_[side].push_back({d, v});
    std::push_heap(heap_[side].begin(), heap_[side].end(), std::greater<Entry>());
  }
  /// The smallest key of `side`'s queue after dropping stale entries
  /// (infinity when the queue is empty).
  double top_key(int side) {
    auto& h = heap_[side];
    while (!h.empty()) {
      const Entry& e = h.front();
      const Label& l = labels_[e.node];
      if (l.stamp[side] != 2 * generation_ + 1 && e.key <= l.dist[side]) return e.key;
      std::pop_heap(h.begin(), h.end(), std::greater<Entry>());
      h.pop_back();
    }
    return kInf;
  }
  /// Pops and settles the top node of `side`. \pre top_key(side) < infinity.
  Index settle_top(int side) {
    auto& h = heap_[side];
    const Index v = h.front().node;
    std::pop_heap(h.begin(), h.end(), std::greater<Entry>());
    h.pop_back();
    labels_[v].stamp[side] = 2 * generation_ + 1;
    ++n_settled;
    return v;
  }
  std::size_t queued(int side) const { return heap_[side].size(); }
  std::int64_t n_settled = 0;

 private:
  struct Label {
    double dist[2];
    Index pred[2];
    std::uint32_t stamp[2] = {0, 0};
  };
  struct Entry {
    double key;
    Index node;
    bool operator>(const Entry& o) const { return key > o.key || (key == o.key && node > o.node); }
  };
  std::vector<Label> labels_;
  std::vector<Entry> heap_[2];
  std::uint32_t generation_ = 0;
};

}  // namespace tailor::pd
