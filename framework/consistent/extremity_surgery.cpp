// Farthest-point geodesic extremities, matched across surfaces by an optimal
// assignment after alignment (see extremity_surgery.h).
#include "framework/consistent/extremity_surgery.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <queue>

#include <fmt/format.h>

#include "framework/consistent/assignment.h"
#include "framework/core/error.h"

namespace tailor::consistent {

namespace {

// Dijkstra over the edge graph from every source at once, lowering `dist`.
void lower_distances(const mesh::TriangleMesh& m, Index source, std::vector<double>& dist) {
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one.
    const double d = queue.top().first;
    const Index v = queue.top().second;
    queue.pop();
    if (d > dist[v]) continue;
    m.for_each_neighbor(v, [&](Index u) {
      const double du = d + (m.position(u) - m.position(v)).norm();
      if (du < dist[u]) dist[u] = du, queue.push({du, u});
    });
  }
}

Index farthest(const std::vector<double>& dist) {
  Index best = 0;
  for (Index v = 0; v < static_cast<Index>(dist.size()); ++v)
    if (std::isfinite(dist[v]) && dist[v] > dist[best]) best = v;
  return best;
}

}  // namespace

std::vector<Index> geodesic_extremities(const mesh::TriangleMesh& m, int n) {
  std::vector<Index> out;
  if (m.n_vertices() == 0 || n <= 0) return out;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : m.positions()) centroid += p;
  centroid /= static_cast<double>(m.n_vertices());
  Index centre = 0;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if ((m.position(v) - centroid).squaredNorm() < (m.position(centre) - centroid).squaredNorm())
      centre = v;
  std::vector<double> dist(m.n_vertices(), std::numeric_limits<double>::infinity());
  lower_distances(m, centre, dist);
  Index next = farthest(dist);
  // From here on the distance to the samples taken so far.
  std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(out.size()) < std::min<Index>(n, m.n_vertices())) {
    out.push_back(next);
    lower_distances(m, next, dist);
    next = farthest(dist);
    if (dist[next] == 0) break;  // every vertex taken
  }
  return out;
}

std::vector<SurgeryPlan> extremity_surgery_plans(
    const std::vector<const mesh::TriangleMesh*>& meshes, int n,
    const AlignmentOptions& alignment) {
  if (n < 1) throw InvalidInput(fmt::format("auto surgery needs at least 1 point, not {}", n));
  std::vector<SurgeryPlan> plans(meshes.size());
  const std::vector<Index> first = geodesic_extremities(*meshes[0], n);
  for (Index v : first) plans[0].points.push_back({.vertex = v});
  for (std::size_t k = 1; k < meshes.size(); ++k) {
    const Similarity to_first = align_surfaces(*meshes[0], *meshes[k], alignment).b_to_a;
    const std::vector<Index> own = geodesic_extremities(*meshes[k], 2 * n);
    Eigen::MatrixXd cost(first.size(), own.size());
    for (std::size_t i = 0; i < first.size(); ++i)
      for (std::size_t j = 0; j < own.size(); ++j)
        cost(i, j) =
            (to_first.apply(meshes[k]->position(own[j])) - meshes[0]->position(first[i])).norm();
    const std::vector<int> column = optimal_assignment(cost);
    for (std::size_t i = 0; i < first.size(); ++i) {
      if (column[i] < 0)
        throw InvalidInput(fmt::format("auto surgery: surface {} has too few vertices", k));
      plans[k].points.push_back({.vertex = own[column[i]]});
    }
  }
  return plans;
}

int parse_auto_surgery(const std::string& spec) {
  if (!spec.starts_with("auto:")) return 0;
  const std::string count = spec.substr(5);
  int n = 0;
  const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
  if (ec != std::errc() || end != count.data() + count.size() || n < 1 || n > 64)
    throw InvalidInput(fmt::format(
        "--surgery {}: auto:N takes a point count N in 1..64 (or give a surgery JSON file)", spec));
  return n;
}

}  // namespace tailor::consistent
