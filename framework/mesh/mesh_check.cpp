// Validation of raw mesh input (see mesh_check.h). Works on sorted edge keys
// and union-find instead of hash maps so that it stays linear-ish and fast on
// million-face inputs.
#include "framework/mesh/mesh_check.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include <Eigen/Geometry>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/core/profile.h"
#include "framework/io/read_mesh.h"

namespace tailor::mesh {
namespace {

struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

constexpr int kMaxReported = 1;  // errors of one kind listed individually

}  // namespace

std::string MeshCheckResult::first_error() const {
  return errors.empty() ? "" : errors.front().message;
}

MeshCheckResult check_mesh(const PolygonSoup& soup, const MeshCheckOptions& options) {
  MeshCheckResult r;
  const std::string src = soup.source.empty() ? std::string("mesh") : soup.source;
  r.input_vertices = static_cast<std::int64_t>(soup.points.size());
  r.input_faces = static_cast<std::int64_t>(soup.n_faces());
  auto error = [&](const std::string& kind, const std::string& msg) {
    r.errors.push_back({kind, fmt::format("{}: {}", src, msg)});
  };
  auto warning = [&](const std::string& kind, const std::string& msg) {
    r.warnings.push_back({kind, fmt::format("{}: {}", src, msg)});
  };
  if (soup.n_faces() == 0) {
    error("empty", "empty mesh: no faces");
    return r;
  }
  const std::int64_t nin = r.input_vertices;
  if (nin > std::numeric_limits<Index>::max() / 2 || soup.face_vertices.size() > std::size_t(1)
                                                                                     << 31) {
    error("too_large", "mesh too large for 32-bit indices");
    return r;
  }

  // Index range, polygon size, repeated vertices; fan triangulation.
  std::vector<std::array<Index, 3>> tris;
  tris.reserve(soup.face_vertices.size());
  int n_repeated = 0;
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    const std::int64_t b = soup.face_offsets[f], e = soup.face_offsets[f + 1];
    if (e - b < 3) {
      error("degenerate_face",
            fmt::format("face {} has {} vertices (at least 3 needed)", f, e - b));
      return r;
    }
    for (std::int64_t i = b; i < e; ++i) {
      const std::int64_t v = soup.face_vertices[i];
      if (v < 0 || v >= nin) {
        error("index_out_of_range",
              fmt::format("face {} has vertex index {}, but there are {} vertices (valid: 0..{})",
                          f, v, nin, nin - 1));
        return r;
      }
    }
    bool repeated = false;
    for (std::int64_t i = b; i < e && !repeated; ++i)
      for (std::int64_t j = i + 1; j < e; ++j)
        if (soup.face_vertices[i] == soup.face_vertices[j]) {
          if (n_repeated++ < kMaxReported)
            error("repeated_vertex",
                  fmt::format("face {} uses vertex {} twice", f, soup.face_vertices[i]));
          repeated = true;
          break;
        }
    if (repeated) continue;
    for (std::int64_t i = b + 1; i + 1 < e; ++i)
      tris.push_back({static_cast<Index>(soup.face_vertices[b]),
                      static_cast<Index>(soup.face_vertices[i]),
                      static_cast<Index>(soup.face_vertices[i + 1])});
  }
  if (n_repeated > kMaxReported)
    r.errors.back().message += fmt::format(" ({} faces with repeated vertices in all)", n_repeated);

  // Components by shared vertices (computed on the input indices).
  {
    UnionFind uf(nin);
    std::vector<char> used(nin, 0);
    for (const auto& t : tris) {
      uf.unite(t[0], t[1]);
      uf.unite(t[1], t[2]);
      for (Index v : t) used[v] = 1;
    }
    std::vector<Index> faces_in(nin, 0);
    for (const auto& t : tris) ++faces_in[uf.find(t[0])];
    std::vector<Index> roots;
    for (Index v = 0; v < nin; ++v)
      if (used[v] && uf.find(v) == v) roots.push_back(v);
    r.components = static_cast<int>(roots.size());
    if (roots.size() > 1) {
      if (options.keep_largest_component && r.errors.empty()) {
        Index best = roots[0];
        for (Index root : roots)
          if (faces_in[root] > faces_in[best]) best = root;
        PolygonSoup kept;
        kept.source = soup.source;
        kept.points = soup.points;
        for (const auto& t : tris)
          if (uf.find(t[0]) == best) {
            const std::int64_t ids[3] = {t[0], t[1], t[2]};
            kept.add_face(ids, 3);
          }
        MeshCheckOptions inner = options;
        inner.keep_largest_component = false;
        MeshCheckResult k = check_mesh(kept, inner);
        k.input_vertices = r.input_vertices;
        k.input_faces = r.input_faces;
        k.components = r.components;
        k.warnings.insert(k.warnings.begin(),
                          {"components_dropped",
                           fmt::format("{}: kept the largest of {} connected components ({} of {} "
                                       "triangles)",
                                       src, roots.size(), faces_in[best], tris.size())});
        return k;
      }
      error("several_components",
            fmt::format("{} connected components (use --largest-component to keep the largest)",
                        roots.size()));
    }
  }

  // Drop unreferenced vertices; remap.
  std::vector<Index> new_id(nin, kInvalid);
  for (const auto& t : tris)
    for (Index v : t) new_id[v] = 0;
  std::vector<Eigen::Vector3d> positions;
  for (Index v = 0; v < nin; ++v)
    if (new_id[v] == 0) {
      new_id[v] = static_cast<Index>(positions.size());
      positions.emplace_back(soup.points[v][0], soup.points[v][1], soup.points[v][2]);
      r.input_vertex_of.push_back(v);
    }
  if (static_cast<std::int64_t>(positions.size()) < nin)
    warning("unreferenced_vertices",
            fmt::format("{} vertices are used by no face and were dropped",
                        nin - static_cast<std::int64_t>(positions.size())));
  for (auto& t : tris)
    for (Index& v : t) v = new_id[v];
  const Index nv = static_cast<Index>(positions.size());
  const Index nf = static_cast<Index>(tris.size());

  // NaN / inf coordinates.
  {
    int bad = 0;
    Index first = kInvalid;
    for (Index v = 0; v < nv; ++v)
      if (!positions[v].allFinite()) {
        if (bad++ == 0) first = v;
      }
    if (bad)
      error("nan_coordinate",
            fmt::format("vertex {} has a NaN or infinite coordinate ({} such vertices)",
                        r.input_vertex_of[first], bad));
    // Finite but extreme coordinates: squared lengths and areas (used by the
    // criteria) overflow to infinity or underflow to zero, so no cycle cost
    // would mean anything. Refuse them here, so that `info` and `decompose` agree.
    if (!bad && nv > 0) {
      Eigen::Vector3d lo = positions[0], hi = positions[0];
      for (Index v = 1; v < nv; ++v) {
        lo = lo.cwiseMin(positions[v]);
        hi = hi.cwiseMax(positions[v]);
      }
      const double extent = (hi - lo).cwiseAbs().maxCoeff();
      const double largest = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
      if (largest > 1e150)
        error("huge_coordinates",
              fmt::format("coordinates up to {:.3g} in magnitude: squared edge lengths and areas "
                          "would overflow; rescale the mesh (|x| <= 1e150)",
                          largest));
      else if (extent > 0 && extent < 1e-150)
        error("tiny_extent",
              fmt::format("the mesh spans only {:.3g}: squared edge lengths and areas would "
                          "underflow to 0; rescale the mesh",
                          extent));
    }
  }

  // Edges: sort halfedges by undirected key.
  const Index nh = 3 * nf;
  auto tail = [&](Index h) { return tris[h / 3][h % 3]; };
  auto head = [&](Index h) { return tris[h / 3][(h % 3 + 1) % 3]; };
  std::vector<std::pair<std::uint64_t, Index>> keys(nh);
  for (Index h = 0; h < nh; ++h) {
    const std::uint64_t a = std::min(tail(h), head(h)), b = std::max(tail(h), head(h));
    keys[h] = {(a << 32) | b, h};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Index> twin(nh, kInvalid);
  int n_nonmanifold = 0;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j].first == keys[i].first) ++j;
    if (j - i == 2) {
      twin[keys[i].second] = keys[i + 1].second;
      twin[keys[i + 1].second] = keys[i].second;
    } else if (j - i > 2) {
      if (n_nonmanifold++ < kMaxReported) {
        const Index h = keys[i].second;
        error("non_manifold_edge",
              fmt::format("non-manifold edge ({}, {}) is shared by {} faces",
                          r.input_vertex_of[tail(h)], r.input_vertex_of[head(h)], j - i));
      }
    }
    i = j;
  }
  if (n_nonmanifold > kMaxReported)
    r.errors.back().message += fmt::format(" ({} non-manifold edges in all)", n_nonmanifold);

  // Orientation: BFS over faces across manifold edges. flip[f] says whether f
  // must be reversed to agree with the first face of its component.
  std::vector<signed char> flip(nf, -1);
  bool non_orientable = false, inconsistent = false;
  for (Index f0 = 0; f0 < nf && !non_orientable; ++f0) {
    if (flip[f0] >= 0) continue;
    flip[f0] = 0;
    std::queue<Index> queue;
    queue.push(f0);
    while (!queue.empty() && !non_orientable) {
      const Index f = queue.front();
      queue.pop();
      for (int i = 0; i < 3; ++i) {
        const Index h = 3 * f + i, g = twin[h];
        if (g == kInvalid) continue;
        const bool same_direction = tail(h) == tail(g);
        if (same_direction) inconsistent = true;
        const signed char want = static_cast<signed char>(flip[f] ^ (same_direction ? 1 : 0));
        const Index fg = g / 3;
        if (flip[fg] < 0) {
          flip[fg] = want;
          queue.push(fg);
        } else if (flip[fg] != want) {
          non_orientable = true;
          error("non_orientable",
                fmt::format("non-orientable surface (orientation conflict at edge ({}, {}))",
                            r.input_vertex_of[tail(h)], r.input_vertex_of[head(h)]));
          break;
        }
      }
    }
  }
  if (!non_orientable && inconsistent && !options.reorient)
    error("inconsistent_orientation",
          "faces are not consistently oriented (the surface is orientable: use --reorient to fix)");

  // Non-manifold vertices: corners around a vertex joined across manifold
  // edges must form one fan. Runs before any reorientation, because the twin
  // table refers to the triangles' current corner order.
  if (n_nonmanifold == 0) {
    auto corner_of = [&](Index f, Index v) -> Index {
      for (int i = 0; i < 3; ++i)
        if (tris[f][i] == v) return 3 * f + i;
      return kInvalid;
    };
    UnionFind uf(nh);
    for (Index h = 0; h < nh; ++h) {
      const Index g = twin[h];
      if (g == kInvalid || g < h) continue;
      const Index a = tail(h), b = head(h);
      uf.unite(corner_of(h / 3, a), corner_of(g / 3, a));
      uf.unite(corner_of(h / 3, b), corner_of(g / 3, b));
    }
    std::vector<Index> root_of_vertex(nv, kInvalid);
    int bad = 0;
    Index first = kInvalid;
    for (Index c = 0; c < nh; ++c) {
      const Index v = tris[c / 3][c % 3];
      const Index root = uf.find(c);
      if (root_of_vertex[v] == kInvalid) {
        root_of_vertex[v] = root;
      } else if (root_of_vertex[v] != root && root_of_vertex[v] != -2) {
        if (bad++ == 0) first = v;
        root_of_vertex[v] = -2;
      }
    }
    if (bad)
      error("non_manifold_vertex",
            fmt::format("non-manifold vertex {} (its faces form several fans; {} such vertices)",
                        r.input_vertex_of[first], bad));
  }

  if (!non_orientable && inconsistent && options.reorient) {
    int flipped = 0;
    for (Index f = 0; f < nf; ++f)
      if (flip[f] == 1) {
        std::swap(tris[f][1], tris[f][2]);
        ++flipped;
      }
    warning("reoriented", fmt::format("flipped {} faces to a consistent orientation", flipped));
  }

  // Warnings: zero-area faces, duplicate positions.
  {
    int zero = 0;
    Index first = kInvalid;
    for (Index f = 0; f < nf; ++f) {
      const auto& t = tris[f];
      const Eigen::Vector3d e1 = positions[t[1]] - positions[t[0]];
      const Eigen::Vector3d e2 = positions[t[2]] - positions[t[0]];
      const double area2 = e1.cross(e2).norm();
      const double scale = e1.squaredNorm() + e2.squaredNorm();
      if (!(area2 > 1e-12 * scale)) {
        if (zero++ == 0) first = f;
      }
    }
    if (zero)
      warning("zero_area_faces",
              fmt::format("{} zero-area (degenerate) triangles, the first is triangle {}", zero,
                          first));
    std::vector<Index> order(nv);
    std::iota(order.begin(), order.end(), 0);
    auto less = [&](Index a, Index b) {
      const auto &p = positions[a], &q = positions[b];
      return std::tie(p[0], p[1], p[2]) < std::tie(q[0], q[1], q[2]);
    };
    std::sort(order.begin(), order.end(), less);
    int dups = 0;
    for (Index i = 1; i < nv; ++i)
      if (positions[order[i]] == positions[order[i - 1]]) ++dups;
    if (dups)
      warning("duplicate_positions",
              fmt::format("{} vertices share their position with another vertex", dups));
  }

  if (r.errors.empty()) r.mesh.emplace(std::move(positions), std::move(tris));
  return r;
}

TriangleMesh load_mesh(const std::string& path, const MeshCheckOptions& options,
                       std::vector<MeshProblem>* warnings) {
  PolygonSoup soup = [&] {
    const core::ScopedTimer timer("read_file");
    return io::read_mesh(path);
  }();
  const core::ScopedTimer timer("checks");
  MeshCheckResult r = check_mesh(soup, options);
  if (warnings) *warnings = r.warnings;
  if (!r.ok()) throw InvalidInput(r.first_error());
  return std::move(*r.mesh);
}

}  // namespace tailor::mesh
