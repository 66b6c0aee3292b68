// Gauss-Seidel sweeps of tangent-plane harmonic averages with a flip check.
#include "framework/map/smoothing.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace tailor::map {

nlohmann::json SmoothingStats::to_json() const {
  return {{"sweeps", sweeps},
          {"moves", moves},
          {"rejected_moves", rejected},
          {"last_max_move_in_edges", last_max_move},
          {"candidates", candidates}};
}

std::vector<char> movable_band(const mesh::TriangleMesh& m, const std::vector<Index>& seeds,
                               const std::vector<char>& fixed, int band) {
  std::vector<int> ring(m.n_vertices(), -1);
  std::vector<Index> frontier;
  for (Index v : seeds)
    if (ring[v] < 0) ring[v] = 0, frontier.push_back(v);
  for (int r = 1; r <= band; ++r) {
    std::vector<Index> next;
    for (Index v : frontier)
      m.for_each_neighbor(v, [&](Index u) {
        if (ring[u] < 0) ring[u] = r, next.push_back(u);
      });
    frontier = std::move(next);
  }
  std::vector<char> movable(m.n_vertices(), 0);
  for (Index v = 0; v < m.n_vertices(); ++v) movable[v] = ring[v] >= 0 && !fixed[v];
  return movable;
}

namespace {

// Cotangent weight of edge {v, u} (the angles opposite it), clamped at zero.
double edge_weight(const mesh::TriangleMesh& m, Index v, Index u) {
  double w = 0;
  auto cot_opposite = [&](Index h) {
    const Index c = m.tail(mesh::TriangleMesh::prev(h));
    const Eigen::Vector3d a = m.position(m.tail(h)) - m.position(c);
    const Eigen::Vector3d b = m.position(m.head(h)) - m.position(c);
    const double s = a.cross(b).norm();
    return s > 0 ? a.dot(b) / s : 0.0;
  };
  const Index h = m.find_edge(v, u);
  if (h == mesh::kInvalid) return 0;
  w += cot_opposite(h);
  if (const Index o = m.opposite(h); o != mesh::kInvalid) w += cot_opposite(o);
  return std::max(0.5 * w, 0.0);
}

}  // namespace

SmoothingStats smooth_map(const mesh::TriangleMesh& m, const std::vector<char>& movable,
                          std::vector<Eigen::Vector3d>& image, std::vector<Index>& image_face,
                          const TriangleLocator& target,
                          const std::vector<Eigen::Vector3d>& target_normals,
                          double target_mean_edge, const SmoothingOptions& options) {
  SmoothingStats stats;
  std::vector<Index> candidates;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (movable[v] && image[v].allFinite()) candidates.push_back(v);
  stats.candidates = static_cast<int>(candidates.size());
  // One-ring faces of every vertex (faces are counter-clockwise).
  std::vector<std::vector<Index>> faces_at(m.n_vertices());
  for (Index v : candidates) {
    const Index start = m.vertex_halfedge(v);
    if (start == mesh::kInvalid) continue;
    Index h = start;
    do {
      faces_at[v].push_back(mesh::TriangleMesh::face(h));
      h = m.rotate_ccw(h);
    } while (h != mesh::kInvalid && h != start);
  }
  std::vector<Index> neighbours;
  std::vector<double> weights;
  for (int sweep = 0; sweep < options.iterations; ++sweep) {
    double max_move = 0;
    for (Index v : candidates) {
      const Eigen::Vector3d x = image[v];
      const Eigen::Vector3d n = target_normals[image_face[v]];
      if (n.squaredNorm() == 0) continue;
      // Tangent frame at the image.
      const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      auto chart = [&](Index u) {
        const Eigen::Vector3d d = image[u] - x;
        return Eigen::Vector2d(d.dot(t1), d.dot(t2));
      };
      neighbours.clear();
      weights.clear();
      bool complete = true;
      m.for_each_neighbor(v, [&](Index u) {
        if (!image[u].allFinite()) complete = false;
        neighbours.push_back(u);
        weights.push_back(edge_weight(m, v, u));
      });
      if (!complete || neighbours.empty()) continue;
      double sum = 0;
      for (double w : weights) sum += w;
      if (!(sum > 0)) std::fill(weights.begin(), weights.end(), 1.0), sum = weights.size();
      Eigen::Vector2d target_uv = Eigen::Vector2d::Zero();
      for (std::size_t i = 0; i < neighbours.size(); ++i)
        target_uv += weights[i] * chart(neighbours[i]);
      target_uv /= sum;
      // Flip check in the chart.
      bool ok = true;
      for (Index f : faces_at[v]) {
        const auto& t = m.triangle(f);
        int c = 0;
        while (t[c] != v) ++c;
        const Eigen::Vector2d p = chart(t[(c + 1) % 3]) - target_uv;
        const Eigen::Vector2d q = chart(t[(c + 2) % 3]) - target_uv;
        if (!(p.x() * q.y() - p.y() * q.x() > 0)) {
          ok = false;
          break;
        }
      }
      if (!ok) {
        ++stats.rejected;
        continue;
      }
      const LocatedPoint moved =
          target.closest(Eigen::Vector3d(x + target_uv.x() * t1 + target_uv.y() * t2));
      max_move = std::max(max_move, (moved.point - x).norm());
      image[v] = moved.point;
      image_face[v] = moved.at.face;
      ++stats.moves;
    }
    stats.sweeps = sweep + 1;
    stats.last_max_move = target_mean_edge > 0 ? max_move / target_mean_edge : 0;
    if (stats.last_max_move < options.tolerance) break;
  }
  return stats;
}

}  // namespace tailor::map
