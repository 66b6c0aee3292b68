// Embedding certificate of a flattening (see embedding_certificate.h).
#include "framework/map/embedding_certificate.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <nlohmann/json.hpp>

namespace tailor::map {

nlohmann::json EmbeddingCertificate::to_json() const {
  return {{"signed_area", signed_area},         {"unsigned_area", unsigned_area},
          {"enclosed_area", enclosed_area},     {"folded", folded},
          {"boundary_simple", boundary_simple}, {"overlap", overlap}};
}

namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& w) {
  return u.x() * w.y() - u.y() * w.x();
}

// Orientation of c relative to the line a -> b: -1, 0, 1.
int orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double x = cross(b - a, c - a);
  return x > 0 ? 1 : x < 0 ? -1 : 0;
}

bool on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

}  // namespace

bool is_simple_polygon(const std::vector<Eigen::Vector2d>& p) {
  const std::size_t n = p.size();
  if (n < 3) return false;
  // Edges sorted by their smallest x: only edges whose x-ranges overlap are
  // tested (a sweep; boundaries of a few thousand vertices stay fast).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto lo = [&](std::size_t i) { return std::min(p[i].x(), p[(i + 1) % n].x()); };
  auto hi = [&](std::size_t i) { return std::max(p[i].x(), p[(i + 1) % n].x()); };
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return lo(i) < lo(j); });
  for (std::size_t x = 0; x < n; ++x) {
    const std::size_t i = order[x];
    for (std::size_t y = x + 1; y < n && lo(order[y]) <= hi(i); ++y) {
      const std::size_t j = order[y];
      const bool adjacent = (i + 1) % n == j || (j + 1) % n == i;
      const Eigen::Vector2d &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
      if (adjacent) {
        // They share one vertex; they overlap only if collinear and folding back.
        const Eigen::Vector2d shared = (i + 1) % n == j ? b : a;
        const Eigen::Vector2d u = ((i + 1) % n == j ? a : b) - shared;
        const Eigen::Vector2d w = ((i + 1) % n == j ? d : c) - shared;
        if (cross(u, w) == 0 && u.dot(w) > 0) return false;
        continue;
      }
      if (segments_meet(a, b, c, d)) return false;
    }
  }
  return true;
}

EmbeddingCertificate certify_embedding(const std::vector<std::array<mesh::Index, 3>>& triangles,
                                       const std::vector<Eigen::Vector2d>& uv,
                                       const std::vector<mesh::Index>& boundary) {
  EmbeddingCertificate c;
  for (const auto& t : triangles) {
    const double a = 0.5 * cross(uv[t[1]] - uv[t[0]], uv[t[2]] - uv[t[0]]);
    c.signed_area += a;
    c.unsigned_area += std::abs(a);
    if (!(a > 0)) ++c.folded;
  }
  std::vector<Eigen::Vector2d> polygon;
  polygon.reserve(boundary.size());
  for (mesh::Index v : boundary) polygon.push_back(uv[v]);
  c.boundary_simple = is_simple_polygon(polygon);
  if (c.boundary_simple) {
    double s = 0;
    for (std::size_t i = 0; i < polygon.size(); ++i)
      s += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
    c.enclosed_area = 0.5 * s;
  }
  c.overlap = c.boundary_simple && c.enclosed_area > 0
                  ? std::max(0.0, (c.unsigned_area - c.enclosed_area) / c.enclosed_area)
                  : 1.0;
  return c;
}

}  // namespace tailor::map
