// Region loops and the homotopic-cycle construction (see homotopic_cycle.h).
#include "framework/pd/homotopic_cycle.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/core/profile.h"
#include "framework/pd/cut_system.h"
#include "framework/pd/wall_paths.h"
#include "framework/topology/topology.h"

namespace tailor::pd {

std::vector<int> label_patches_from_cut(const std::vector<Pants>& pants, const LayeredMesh& lm,
                                        const LoopIdentifier& id) {
  int comps = 0;
  const std::vector<int> face_comp = face_components(lm.level(1), &comps);
  if (comps != static_cast<int>(pants.size()))
    throw AlgorithmError(
        fmt::format("labeling: the cycles cut {} patches, not {}", comps, pants.size()));
  std::vector<std::set<BoundaryRef>> comp_slots(comps);
  for (const auto& l : loops_of_level(lm, 1, id, face_comp)) comp_slots[l.component].insert(l.ref);
  std::map<std::set<BoundaryRef>, int> pants_of_slots;
  for (std::size_t p = 0; p < pants.size(); ++p)
    pants_of_slots[{pants[p].slots.begin(), pants[p].slots.end()}] = static_cast<int>(p);
  std::vector<int> pants_of_comp(comps);
  for (int k = 0; k < comps; ++k) {
    const auto it = pants_of_slots.find(comp_slots[k]);
    if (it == pants_of_slots.end())
      throw AlgorithmError("labeling: a patch matches no recorded pants");
    pants_of_comp[k] = it->second;
  }
  std::vector<int> labels(face_comp.size());
  for (std::size_t f = 0; f < face_comp.size(); ++f) labels[f] = pants_of_comp[face_comp[f]];
  return labels;
}

std::vector<LevelLoop> loops_of_level(const LayeredMesh& lm, int level, const LoopIdentifier& id,
                                      const std::vector<int>& face_comp) {
  const TriangleMesh& m = lm.level(level);
  std::vector<LevelLoop> out;
  for (auto& verts : topology::boundary_loops(m)) {
    LevelLoop l;
    const Index h = m.find_halfedge(verts[0], verts[1]);
    l.component = face_comp[TriangleMesh::face(h)];
    l.ref = id.identify(lm.to_base(level, verts[0]), lm.to_base(level, verts[1]));
    l.vertices = std::move(verts);
    out.push_back(std::move(l));
  }
  return out;
}

namespace {

// Shortest cycle homotopic to w_i o w_j inside the region bounded by
// `region_loops` (level-1 vertex lists), via paper §2.3. Leaves the mesh with
// two levels (refined). Runs on whatever mesh it is given: the public entry
// point below gives it the region alone.
TraceResult trace_in_mesh(LayeredMesh& lm, const std::vector<std::vector<Index>>& region_loops,
                          int i, int j, KernelKind kernel,
                          const std::function<void(const SlicedGraph&)>& on_graph,
                          const ArcGuide* guide, const ArcGuide* cycle_guide) {
  DijkstraBuffers d;
  const int n_loops = static_cast<int>(region_loops.size());
  // The region's faces (shared by levels 1 and 2); refinement stays inside.
  int n_comp = 0;
  const std::vector<int> face_comp = face_components(lm.level(1), &n_comp);
  const int region_comp = [&] {
    const TriangleMesh& m1 = lm.level(1);
    const Index h = m1.find_halfedge(region_loops[0][0], region_loops[0][1]);
    return face_comp[TriangleMesh::face(h)];
  }();
  const int splits_at_start = lm.splits();
  std::vector<Eigen::Vector3d> arc;
  auto refine_region = [&] { refine_boundary_full(lm, face_comp, region_comp); };
  // Level-1 vertex -> index of its region loop.
  std::vector<int> loop_of(lm.level(1).n_vertices(), -1);
  for (int k = 0; k < n_loops; ++k)
    for (Index v : region_loops[k]) loop_of[v] = k;
  auto loop_of_level1 = [&](Index v) {
    return v < static_cast<Index>(loop_of.size()) ? loop_of[v] : -1;
  };
  {
    const TriangleMesh& m1 = lm.level(1);
    auto free1 = [&](Index v) { return !m1.is_boundary_vertex(v); };
    auto target = [&](Index v) { return loop_of_level1(v) == j; };
    std::vector<Index> p1;
    if (guide && !guide->empty()) {
      VertexGuideFactors factor(*guide, m1.positions());  // only where the search reaches
      p1 = shortest_wall_path_by(
          m1, region_loops[i], free1, target,
          [&](Index a, Index b) { return factor.edge(a, b) * lm.weight(1, a, b); }, d);
    } else {
      p1 = shortest_wall_path(lm, 1, region_loops[i], free1, target, d);
    }
    if (p1.empty())
      throw AlgorithmError("homotopic cycle: boundaries are not connected inside the region");
    for (Index v : p1) arc.push_back(m1.position(v));
    lm.push_cut(edges_of(p1, false));
  }
  refine_region();
  // Level-2 loops of the region, each with the set of region loops it contains.
  auto region_level2_loops = [&]() {
    std::vector<std::pair<std::vector<Index>, std::set<int>>> out;
    for (auto& verts : topology::boundary_loops(lm.level(2))) {
      std::set<int> members;
      for (Index v : verts) {
        const int k = loop_of_level1(lm.to_parent(2, v));
        if (k >= 0) members.insert(k);
      }
      if (!members.empty()) out.push_back({std::move(verts), std::move(members)});
    }
    return out;
  };
  // Connect the other boundaries by a tree of shortest paths: one
  // multi-source search from all of them gives each free vertex its nearest
  // boundary (a Voronoi diagram); the cheapest path between two neighbouring
  // cells runs through the edge where they meet, and a minimum spanning tree
  // of those paths connects every boundary (Mehlhorn's Steiner-tree
  // construction). One search instead of one per boundary: at genus 64 the
  // regions have ~130 boundaries. Paths in one cell follow its shortest-path
  // tree, so they merge instead of crossing; the tree is cut open at once
  // and the region refined after.
  {
    auto loops = region_level2_loops();
    if (loops.size() < 2) throw AlgorithmError("homotopic cycle: region lost a boundary");
    if (loops.size() > 2) {
      const int n_l = static_cast<int>(loops.size());
      const TriangleMesh& m2 = lm.level(2);
      const Index n2 = m2.n_vertices();
      int a = -1;
      for (int k = 0; k < n_l && a < 0; ++k)
        if (loops[k].second.count(i)) a = k;
      std::vector<int> cell(n2, -1);
      d.reset(n2);
      for (int k = 0; k < n_l; ++k)
        if (k != a)
          for (Index v : loops[k].first) {
            cell[v] = k;
            d.relax(v, 0.0, mesh::kInvalid);
          }
      struct Bridge {
        double cost;
        int c0, c1;
        Index u, v;
      };
      std::map<std::pair<int, int>, Bridge> bridges;  // cheapest per pair of cells
      for (Index v; (v = d.pop()) != mesh::kInvalid;) {
        d.settle(v);
        const double dv = d.dist(v);
        const bool v_source = d.pred(v) == mesh::kInvalid;
        m2.for_each_neighbor(v, [&](Index u) {
          const double w = lm.weight(2, v, u);
          if (d.settled(u)) {
            // Two boundaries joined by one edge have no free vertex to cut through.
            if (cell[u] < 0 || cell[u] == cell[v] || (v_source && d.pred(u) == mesh::kInvalid))
              return;
            const auto key = std::minmax(cell[u], cell[v]);
            const Bridge b{dv + w + d.dist(u), key.first, key.second, u, v};
            auto [it, inserted] = bridges.try_emplace(key, b);
            if (!inserted && b.cost < it->second.cost) it->second = b;
            return;
          }
          if (!m2.is_boundary_vertex(u) && d.relax(u, dv + w, v)) cell[u] = cell[v];
        });
      }
      std::vector<Bridge> order;
      for (const auto& [key, b] : bridges) order.push_back(b);
      std::stable_sort(order.begin(), order.end(),
                       [](const Bridge& x, const Bridge& y) { return x.cost < y.cost; });
      std::vector<int> parent(n_l);
      for (int k = 0; k < n_l; ++k) parent[k] = k;
      auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      std::vector<std::pair<Index, Index>> tree_edges;
      int joined = 0;
      for (const Bridge& b : order) {
        const int r0 = find(b.c0), r1 = find(b.c1);
        if (r0 == r1) continue;
        parent[r0] = r1;
        ++joined;
        for (Index x : {b.u, b.v})
          for (Index y = x, p; (p = d.pred(y)) != mesh::kInvalid; y = p)
            tree_edges.push_back(std::minmax(y, p));
        tree_edges.push_back(std::minmax(b.u, b.v));
      }
      if (joined != n_l - 2)
        throw AlgorithmError("homotopic cycle: cannot connect the other boundaries");
      std::sort(tree_edges.begin(), tree_edges.end());
      tree_edges.erase(std::unique(tree_edges.begin(), tree_edges.end()), tree_edges.end());
      lm.cut_top(tree_edges);
      refine_region();
    }
  }
  auto loops = region_level2_loops();
  const int a_loop = loops[0].second.count(i) ? 0 : 1;
  const TriangleMesh& m2 = lm.level(2);
  std::vector<char> is_b(m2.n_vertices(), 0);
  for (Index v : loops[1 - a_loop].first) is_b[v] = 1;
  auto free2 = [&](Index v) { return !m2.is_boundary_vertex(v); };
  const std::vector<Index> gamma = shortest_wall_path(
      lm, 2, loops[a_loop].first, free2, [&](Index v) { return is_b[v] != 0; }, d);
  if (gamma.size() < 3) throw AlgorithmError("homotopic cycle: no path across the annulus");
  std::optional<VertexGuideFactors> near_cycle;
  if (cycle_guide && !cycle_guide->empty()) near_cycle.emplace(*cycle_guide, m2.positions());
  const SlicedGraph graph = build_sliced_graph(m2, gamma, free2, [&](Index a, Index b) {
    const double w = lm.weight(2, a, b);
    return near_cycle ? near_cycle->edge(a, b) * w : w;
  });
  if (on_graph) on_graph(graph);
  const AcrossCutResult kr = shortest_across_cut(graph, kernel);
  if (!kr.found || kr.cycle.size() < 3)
    throw AlgorithmError("homotopic cycle: kernel found no cycle");
  TraceResult r;
  for (Index v : kr.cycle) {
    r.cycle.push_back(lm.to_parent(2, v));
    r.cycle_points.push_back(m2.position(v));
  }
  r.length = kr.length;
  r.searches = kr.searches;
  r.settled = kr.settled;
  r.splits = lm.splits() - splits_at_start;
  r.arc = std::move(arc);
  lm.pop();
  return r;
}

std::atomic<bool> trace_regions_separately{true};

}  // namespace

void set_region_tracing(bool on) { trace_regions_separately = on; }
bool region_tracing() { return trace_regions_separately; }

// The region's faces are copied into a mesh of their own (vertices and faces
// renumbered in increasing order, so every search visits them in the same
// order and breaks ties the same way as on the whole mesh), the cycle is
// traced there, and its refinement splits are replayed on `lm` in order (the
// same edges at the same midpoints, so the same new vertices). The cost is
// the region's size, not the mesh's.
TraceResult trace_homotopic_cycle(LayeredMesh& lm,
                                  const std::vector<std::vector<Index>>& region_loops, int i, int j,
                                  KernelKind kernel,
                                  const std::function<void(const SlicedGraph&)>& on_graph,
                                  const ArcGuide* guide, const ArcGuide* cycle_guide) {
  const core::ScopedTimer timer("trace_cycle");
  if (lm.n_levels() != 2) throw AlgorithmError("homotopic cycle: expects a mesh with two levels");
  const TriangleMesh& m1 = lm.level(1);
  std::optional<core::ScopedTimer> copy_timer(std::in_place, "trace_region_copy");
  const Index start = m1.find_halfedge(region_loops.at(0).at(0), region_loops.at(0).at(1));
  if (start == mesh::kInvalid) throw AlgorithmError("homotopic cycle: region loop 0 is not a loop");
  // The region: the faces reachable from the first loop's face across interior edges.
  std::vector<char> in_region(m1.n_faces(), 0);
  std::vector<Index> faces = {TriangleMesh::face(start)}, stack = faces;
  in_region[faces[0]] = 1;
  while (!stack.empty()) {
    const Index f = stack.back();
    stack.pop_back();
    for (int c = 0; c < 3; ++c) {
      const Index o = m1.opposite(3 * f + c);
      if (o == mesh::kInvalid || in_region[TriangleMesh::face(o)]) continue;
      in_region[TriangleMesh::face(o)] = 1;
      faces.push_back(TriangleMesh::face(o));
      stack.push_back(TriangleMesh::face(o));
    }
  }
  // A region of more than a third of the mesh (low genus, the initial
  // decomposition's first steps) is traced in place: there the copy costs
  // more than it saves (measured: BM_AMoveRegion). Both ways give the same
  // cycle and the same splits.
  if (!region_tracing() || 3 * faces.size() > static_cast<std::size_t>(m1.n_faces())) {
    copy_timer.reset();
    return trace_in_mesh(lm, region_loops, i, j, kernel, on_graph, guide, cycle_guide);
  }
  std::sort(faces.begin(), faces.end());
  std::vector<Index> vertices;  // local id -> level-1 id
  vertices.reserve(faces.size() / 2 + 3);
  for (Index f : faces)
    for (Index v : m1.triangle(f)) vertices.push_back(v);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::vector<Index> local(m1.n_vertices(), mesh::kInvalid);
  for (std::size_t k = 0; k < vertices.size(); ++k) local[vertices[k]] = static_cast<Index>(k);
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(vertices.size());
  for (Index v : vertices) positions.push_back(m1.position(v));
  std::vector<std::array<Index, 3>> triangles;
  triangles.reserve(faces.size());
  for (Index f : faces) {
    const auto& t = m1.triangle(f);
    triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
  }
  // The twins are level 1's, renumbered (no pairing of halfedges).
  std::vector<Index> local_face(faces.back() + 1, mesh::kInvalid);
  for (std::size_t k = 0; k < faces.size(); ++k) local_face[faces[k]] = static_cast<Index>(k);
  std::vector<Index> opposite(3 * faces.size(), mesh::kInvalid);
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const Index o = m1.opposite(3 * faces[k] + c);
      if (o != mesh::kInvalid) opposite[3 * k + c] = 3 * local_face[TriangleMesh::face(o)] + o % 3;
    }
  criteria::VertexFields fields = lm.fields().empty_like();
  if (!lm.fields().empty())
    for (Index v : vertices) fields.push_from(lm.fields(), lm.to_base(1, v));
  LayeredMesh region(TriangleMesh(std::move(positions), std::move(triangles), std::move(opposite)),
                     &lm.criterion(), std::move(fields));
  region.push_cut({});  // level 1: the region as it is
  std::vector<std::vector<Index>> loops = region_loops;
  for (auto& l : loops)
    for (Index& v : l) {
      if (local[v] == mesh::kInvalid)
        throw AlgorithmError("homotopic cycle: a loop leaves the region");
      v = local[v];
    }
  copy_timer.reset();
  TraceResult r = trace_in_mesh(region, loops, i, j, kernel, on_graph, guide, cycle_guide);
  const core::ScopedTimer replay_timer("trace_region_replay");
  // Replay the region's splits on the whole mesh, extending both maps.
  std::vector<Index> face_of = std::move(faces);
  // Only splits are replayed (see LayeredMesh::flip_edge).
  if (region.flips() != 0) throw std::logic_error("homotopic cycle: a region copy flipped edges");
  for (Index h : region.split_log()) {
    const Index global_h = 3 * face_of[TriangleMesh::face(h)] + h % 3;
    vertices.push_back(lm.split_edge(global_h, false));
    face_of.push_back(lm.level(1).n_faces() - 2);
    face_of.push_back(lm.level(1).n_faces() - 1);
  }
  for (Index& v : r.cycle) v = vertices[v];
  return r;
}

}  // namespace tailor::pd
