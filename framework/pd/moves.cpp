// A-moves and S-moves (see moves.h).
#include "framework/pd/moves.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/core/profile.h"
#include "framework/pd/cut_system.h"
#include "framework/pd/homotopic_cycle.h"
#include "framework/pd/pd_graph.h"

namespace tailor::pd {
namespace {

// Level 1 = the base cut along every cycle but `skip`; cycle `skip`'s
// vertices are then free inside the region it separated.
LayeredMesh cut_all_but(const Decomposition& dec, const criteria::Criterion& criterion, int skip) {
  TriangleMesh base = dec.opposite.size() == 3 * dec.triangles.size()
                          ? TriangleMesh(dec.positions.to_vector(), dec.triangles.to_vector(),
                                         dec.opposite.to_vector())
                          : TriangleMesh(dec.positions.to_vector(), dec.triangles.to_vector());
  LayeredMesh lm(std::move(base), &criterion, dec.fields);
  std::vector<std::pair<Index, Index>> edges;
  for (int c = 0; c < static_cast<int>(dec.cycles.size()); ++c) {
    if (c == skip) continue;
    const auto e = edges_of(dec.cycles[c], true);
    edges.insert(edges.end(), e.begin(), e.end());
  }
  lm.push_cut(edges);
  return lm;
}

LoopIdentifier identifier_for(const Decomposition& dec,
                              const std::vector<std::vector<Index>>& cycles, Index n_base) {
  LoopIdentifier id(dec.boundary_loops, n_base);
  for (const auto& c : cycles) id.add_cycle(c);
  return id;
}

// A decomposition with `dec`'s small parts (topology, boundaries, pants,
// costs, timings) and no mesh: what a move's output starts from.
Decomposition small_parts_of(const Decomposition& dec) {
  Decomposition out;
  out.input_vertices = dec.input_vertices;
  out.genus = dec.genus;
  out.boundaries = dec.boundaries;
  out.boundary_loops = dec.boundary_loops;
  out.criterion = dec.criterion;
  out.pants = dec.pants;
  out.cycle_costs = dec.cycle_costs;
  out.timings = dec.timings;
  return out;
}

std::array<BoundaryRef, 2> other_slots(const Pants& p, int slot) {
  std::array<BoundaryRef, 2> out;
  int k = 0;
  for (int s = 0; s < 3; ++s)
    if (s != slot) out[k++] = p.slots[s];
  return out;
}

}  // namespace

std::vector<MoveSpec> available_moves(const Decomposition& dec) {
  const PdGraph g = build_pd_graph(dec.pants, static_cast<int>(dec.cycles.size()), dec.boundaries);
  std::vector<MoveSpec> moves;
  for (int c = 0; c < static_cast<int>(dec.cycles.size()); ++c) {
    if (g.edges[c].is_self_loop()) {
      moves.push_back({MoveType::S, c, 0});
    } else {
      moves.push_back({MoveType::A, c, 0});
      moves.push_back({MoveType::A, c, 1});
    }
  }
  return moves;
}

std::vector<int> label_patches(const Decomposition& dec) {
  const core::ScopedTimer timer("label_patches");
  const TriangleMesh base(dec.positions.to_vector(), dec.triangles.to_vector());
  LayeredMesh lm(base, nullptr);
  std::vector<std::pair<Index, Index>> edges;
  for (const auto& c : dec.cycles) {
    const auto e = edges_of(c, true);
    edges.insert(edges.end(), e.begin(), e.end());
  }
  lm.push_cut(edges);
  return label_patches_from_cut(dec.pants, lm, identifier_for(dec, dec.cycles, base.n_vertices()));
}

namespace {

// The move on `dec`, which is the whole decomposition or (with `only_pants`)
// the sub-decomposition of the pants the move changes: then only those pants'
// faces are labelled (labels are pants indices of `dec`), and the costs are
// left to the caller. `split_log` (optional) receives the refinement splits
// in order (halfedges of dec's mesh and of the faces the splits add).
MoveResult move_on(const Decomposition& dec, const MoveSpec& move,
                   const criteria::Criterion& criterion, KernelKind kernel,
                   const std::vector<int>* only_pants, std::vector<Index>* split_log,
                   const std::vector<std::pair<Index, Index>>* aliases, const ArcGuide* guide,
                   const ArcGuide* cycle_guide) {
  // Loop identification, with the other sides of cycles inside a region.
  auto identifier = [&](const std::vector<std::vector<Index>>& cycles, Index n_base) {
    LoopIdentifier id = identifier_for(dec, cycles, n_base);
    if (aliases)
      for (const auto& [copy, same] : *aliases) id.add_alias(copy, same);
    return id;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const int n_cycles = static_cast<int>(dec.cycles.size());
  if (move.cycle < 0 || move.cycle >= n_cycles)
    throw InvalidInput(fmt::format("move on cycle {}: there are {} cycles", move.cycle, n_cycles));
  const PdGraph graph = build_pd_graph(dec.pants, n_cycles, dec.boundaries);
  const PdGraphEdge edge = graph.edges[move.cycle];
  if (move.type == MoveType::A && edge.is_self_loop())
    throw InvalidInput(
        fmt::format("A-move on cycle {}: it is a self-loop (use an S-move)", move.cycle));
  if (move.type == MoveType::S && !edge.is_self_loop())
    throw InvalidInput(
        fmt::format("S-move on cycle {}: it is not a self-loop (use an A-move)", move.cycle));
  if (move.type == MoveType::A && move.alternative != 0 && move.alternative != 1)
    throw InvalidInput("A-move alternative must be 0 or 1");

  MoveResult result;
  try {
    const int c = move.cycle;
    LayeredMesh lm = cut_all_but(dec, criterion, c);
    std::vector<std::vector<Index>> cycles_without = dec.cycles;
    cycles_without[c].clear();
    const LoopIdentifier id = identifier(cycles_without, lm.base().n_vertices());
    int comps = 0;
    std::vector<int> face_comp = face_components(lm.level(1), &comps);
    std::vector<LevelLoop> loops = loops_of_level(lm, 1, id, face_comp);
    auto loop_of = [&](const BoundaryRef& r) -> const LevelLoop& {
      for (const auto& l : loops)
        if (l.ref == r) return l;
      throw AlgorithmError("move: a region boundary was not found");
    };
    std::vector<Index> new_cycle;  // level-1 ids
    Pants pants_a, pants_b;        // new pants (b unused for S-moves)
    std::array<BoundaryRef, 2> keep_a;
    if (move.type == MoveType::A) {
      const auto G = other_slots(dec.pants[edge.left.pants], edge.left.slot);
      const auto g = other_slots(dec.pants[edge.right.pants], edge.right.slot);
      // Alternative 0: {G1, g1} | {G2, g2}; alternative 1: {G1, g2} | {G2, g1}.
      const BoundaryRef a1 = G[0], a2 = move.alternative == 0 ? g[0] : g[1];
      const BoundaryRef b1 = G[1], b2 = move.alternative == 0 ? g[1] : g[0];
      const int region = loop_of(a1).component;
      refine_boundary_full(lm, face_comp, region);
      const std::vector<std::vector<Index>> region_loops = {
          loop_of(a1).vertices, loop_of(a2).vertices, loop_of(b1).vertices, loop_of(b2).vertices};
      const TraceResult tr =
          trace_homotopic_cycle(lm, region_loops, 0, 1, kernel, {}, guide, cycle_guide);
      new_cycle = tr.cycle;
      result.kernel_settled = tr.settled;
      result.route = tr.arc;
      result.cycle_route = tr.cycle_points;
      pants_a.slots = {a1, a2, BoundaryRef{}};
      pants_b.slots = {b1, b2, BoundaryRef{}};
      keep_a = {a1, a2};
    } else {
      // S-move: slice the (1,1) patch along c; c and the remaining boundary G
      // must be full subcomplexes so that paths have room between them.
      const Pants& p = dec.pants[edge.left.pants];
      int g_slot = 0;
      for (int s = 0; s < 3; ++s)
        if (p.slots[s].cycle != c) g_slot = s;
      const BoundaryRef G = p.slots[g_slot];
      const int region = loop_of(G).component;
      std::vector<int> pos1(lm.level(1).n_vertices(), -1);
      // Level-1 ids of c: c is not cut at level 1, so its vertices keep their base ids.
      const std::vector<Index>& cyc = dec.cycles[c];
      for (std::size_t k = 0; k < cyc.size(); ++k) pos1[cyc[k]] = static_cast<int>(k);
      const int n = static_cast<int>(cyc.size());
      const Index n_known = static_cast<Index>(face_comp.size());
      lm.make_walls_full(
          [&](Index v) { return v < static_cast<Index>(pos1.size()) && pos1[v] >= 0; },
          [&](Index a, Index b) {
            const int pa = pos1[a], pb = pos1[b];
            return pa >= 0 && pb >= 0 && ((pa + 1) % n == pb || (pb + 1) % n == pa);
          },
          [&](Index f) { return f >= n_known || face_comp[f] == region; });
      const TriangleMesh& m1 = lm.level(1);
      std::optional<GuideDistance> near_guide;
      if (cycle_guide && !cycle_guide->empty()) near_guide.emplace(*cycle_guide);
      const SlicedGraph sg = build_sliced_graph(
          m1, cyc, [&](Index v) { return !m1.is_boundary_vertex(v); },
          [&](Index a, Index b) {
            const double w = lm.weight(1, a, b);
            return near_guide ? w * near_guide->factor(0.5 * (m1.position(a) + m1.position(b))) : w;
          },
          /*closed=*/true);
      const AcrossCutResult kr = shortest_across_cut(sg, kernel);
      if (!kr.found || kr.cycle.size() < 3)
        throw AlgorithmError("S-move: no cycle crosses the self-loop");
      new_cycle = kr.cycle;
      result.kernel_settled = kr.settled;
      for (Index v : new_cycle) result.cycle_route.push_back(m1.position(v));
      pants_a.slots = {G, BoundaryRef{}, BoundaryRef{}};
      keep_a = {G, G};
    }
    // The new cycle in base ids replaces cycle c.
    std::vector<Index> base_cycle;
    for (Index v : new_cycle) base_cycle.push_back(lm.to_base(1, v));
    std::vector<std::vector<Index>> new_cycles = dec.cycles;
    new_cycles[c] = base_cycle;
    // Sides of the new cycle: cut it at level 1 and see which side faces a1 (or G).
    lm.cut_top(edges_of(new_cycle, true));
    face_comp = face_components(lm.level(1), &comps);
    const LoopIdentifier id_new = identifier(new_cycles, lm.base().n_vertices());
    loops = loops_of_level(lm, 1, id_new, face_comp);
    int comp_a = -1;
    for (const auto& l : loops)
      if (l.ref == keep_a[0]) comp_a = l.component;
    BoundaryRef side_a, side_b;
    for (const auto& l : loops)
      if (l.ref.cycle == c) {
        if (move.type == MoveType::S) {
          (l.ref.side > 0 ? side_a : side_b) = l.ref;
        } else {
          (l.component == comp_a ? side_a : side_b) = l.ref;
        }
      }
    if (side_a.cycle != c || side_b.cycle != c)
      throw AlgorithmError("move: the new cycle has a side missing");
    // Canonical direction for A-moves: the first new pants lies on the
    // cycle's left (+1), so slot sides are combinatorial and the same on every
    // surface of a joint search. (S-moves are canonical by construction.)
    LoopIdentifier id_final = id_new;
    if (move.type == MoveType::A && side_a.side < 0) {
      std::reverse(new_cycles[c].begin(), new_cycles[c].end());
      id_final = identifier(new_cycles, lm.base().n_vertices());
      side_a.side = +1;
      side_b.side = -1;
    }
    // The small parts of `dec`, the mesh from lm (no copy of dec's mesh).
    Decomposition out = small_parts_of(dec);
    out.positions = lm.base().positions();
    out.triangles = lm.base().triangles();
    out.opposite = lm.base().opposite_table();
    out.fields = lm.fields();
    out.cycles = std::move(new_cycles);
    if (move.type == MoveType::A) {
      pants_a.slots[2] = side_a;
      pants_b.slots[2] = side_b;
      out.pants[edge.left.pants] = pants_a;
      out.pants[edge.right.pants] = pants_b;
    } else {
      pants_a.slots[1] = side_a;
      pants_a.slots[2] = side_b;
      out.pants[edge.left.pants] = pants_a;
    }
    if (split_log) {
      // Only splits are replayed on the whole mesh (see LayeredMesh::flip_edge).
      if (lm.flips() != 0) throw std::logic_error("move: a region that flipped edges is replayed");
      *split_log = lm.split_log();
    }
    if (only_pants) {
      // Level 1 is cut along every cycle of the region: label its patches
      // with the region's pants.
      std::vector<Pants> region_pants;
      for (int p : *only_pants) region_pants.push_back(out.pants[p]);
      std::vector<int> labels = label_patches_from_cut(region_pants, lm, id_final);
      for (int& label : labels) label = (*only_pants)[label];
      out.face_patch = labels;
      result.result = std::move(out);
      result.ok = true;
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
    out.cycle_costs[c] = criterion.cycle_cost(out.positions, out.fields, out.cycles[c]);
    out.total_cost = 0;
    for (double x : out.cycle_costs) out.total_cost += x;
    // Level 1 is now cut along every cycle of `out`: label its patches.
    out.face_patch = label_patches_from_cut(out.pants, lm, id_final);
    out.total_cost += criterion.patch_cost(out.positions, out.triangles, out.face_patch,
                                           static_cast<int>(out.pants.size()));
    result.result = std::move(out);
    result.ok = true;
  } catch (const AlgorithmError& e) {
    result.ok = false;
    result.failure = e.what();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

// The part of `dec` a move on `cycle` reads and writes: the faces of the
// pants on its sides, renumbered in increasing order (so searches break ties
// as on the whole mesh), with the cycles and boundaries that bound them (the
// others become empty, indices are kept) and every pants record.
struct PantsRegion {
  Decomposition sub;
  std::vector<Index> vertex_of;  // local vertex -> dec's
  std::vector<Index> face_of;    // local face -> dec's
  std::vector<int> pants;        // the region's pants (dec's indices)
  /// Local vertices that are the other side of a cycle inside the region:
  /// (copy, the vertex the cycle lists).
  std::vector<std::pair<Index, Index>> aliases;
};

// How cut_along_edges numbers the whole mesh cut along every cycle but
// `skip` (cut_all_but), for the corners of the region's faces: a cycle
// vertex's wedge with the lowest corner keeps the vertex's id, every other
// wedge gets a new id after all vertices, in the order of their lowest
// corners, so n_base + (lowest corner) orders those the same way. Read off
// the fans of the region's cycle vertices, without cutting.
struct CutNumbering {
  std::vector<Index> key;   // per region corner (3 local face + i): its vertex's order key
  std::vector<Index> left;  // per base vertex on a cycle: its corner left of the cycle's next edge
};

CutNumbering cut_numbering(const Decomposition& dec, int skip, const std::vector<Index>& faces,
                           const std::vector<Index>& local_face) {
  const auto& tri = dec.triangles;
  const auto& opp = dec.opposite;
  const Index n_base = static_cast<Index>(dec.positions.size());
  auto tail = [&](Index h) { return tri[h / 3][h % 3]; };
  auto head = [&](Index h) { return tri[h / 3][(h % 3 + 1) % 3]; };
  auto prev = [](Index h) { return h - h % 3 + (h % 3 + 2) % 3; };
  CutNumbering n;
  n.key.resize(3 * faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (int i = 0; i < 3; ++i) n.key[3 * k + i] = tri[faces[k]][i];
  n.left.assign(n_base, mesh::kInvalid);
  // Every cycle vertex (cycles but skip) with its two neighbours on the cycle.
  std::vector<std::pair<Index, Index>> neighbours(n_base, {mesh::kInvalid, mesh::kInvalid});
  for (int c = 0; c < static_cast<int>(dec.cycles.size()); ++c) {
    if (c == skip) continue;
    const auto& cyc = dec.cycles[c];
    const std::size_t len = cyc.size();
    for (std::size_t p = 0; p < len; ++p)
      neighbours[cyc[p]] = {cyc[(p + 1) % len], cyc[(p + len - 1) % len]};
  }
  constexpr Index kNone = std::numeric_limits<Index>::max();
  std::vector<Index> fan;
  std::vector<int> side_of;
  std::vector<char> done(n_base, 0);
  for (Index f : faces)
    for (int i = 0; i < 3; ++i) {
      const Index v = tri[f][i];
      const auto [a, b] = neighbours[v];
      if (a == mesh::kInvalid || done[v]) continue;
      done[v] = 1;
      Index low[2] = {kNone, kNone};
      fan.clear();
      side_of.clear();
      int side = 0;
      const Index start = 3 * f + i;
      Index h = start;
      do {
        fan.push_back(h);
        side_of.push_back(side);
        low[side] = std::min(low[side], h);
        if (head(h) == a) n.left[v] = h;
        const Index y = tail(prev(h));  // the edge (v, y) is crossed next
        h = opp[prev(h)];
        if (y == a || y == b) side = 1 - side;
      } while (h != start && h != mesh::kInvalid);
      const int first = low[0] < low[1] ? 0 : 1;
      for (std::size_t k = 0; k < fan.size(); ++k) {
        const Index lf = local_face[fan[k] / 3];
        if (side_of[k] != first && lf != mesh::kInvalid)
          n.key[3 * lf + fan[k] % 3] = n_base + low[side_of[k]];
      }
    }
  return n;
}

PantsRegion region_of(const Decomposition& dec, const std::vector<int>& pants, int skip) {
  PantsRegion r;
  r.pants = pants;
  std::vector<char> in_pants(dec.pants.size(), 0);
  for (int p : pants) in_pants[p] = 1;
  Index face = 0;
  for (int p : dec.face_patch) {  // a chunk-wise scan (core/cow_array.h)
    if (in_pants[p]) r.face_of.push_back(face);
    ++face;
  }
  // Every corner's vertex as the whole mesh's cut numbers it; local ids in
  // that order (so searches on the region visit vertices as on the whole
  // mesh). A cycle inside the region gets two local vertices per vertex,
  // the region's mesh is cut open along it.
  std::vector<Index> local_face(dec.triangles.size(), mesh::kInvalid);
  for (std::size_t k = 0; k < r.face_of.size(); ++k)
    local_face[r.face_of[k]] = static_cast<Index>(k);
  const CutNumbering numbering = cut_numbering(dec, skip, r.face_of, local_face);
  // Local ids in key order, by a table over the key range (about the
  // vertex count) instead of sorting the corners: O(V), not O(V log V).
  Index max_key = -1;
  for (Index key : numbering.key) max_key = std::max(max_key, key);
  std::vector<Index> local_of_key(max_key + 1, mesh::kInvalid), base_of_key(max_key + 1);
  for (std::size_t k = 0; k < r.face_of.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      const Index key = numbering.key[3 * k + i];
      local_of_key[key] = 0;
      base_of_key[key] = dec.triangles[r.face_of[k]][i];
    }
  for (Index key = 0; key <= max_key; ++key)
    if (local_of_key[key] != mesh::kInvalid) {
      local_of_key[key] = static_cast<Index>(r.vertex_of.size());
      r.vertex_of.push_back(base_of_key[key]);
    }
  auto local_of = [&](Index key) { return local_of_key[key]; };
  r.sub = small_parts_of(dec);
  Decomposition& s = r.sub;
  s.boundary_loops.clear();  // mapped below
  // The region's arrays are built as vectors, then stored once.
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(r.vertex_of.size());
  for (Index v : r.vertex_of) positions.push_back(dec.positions[v]);
  s.positions = positions;
  s.fields = dec.fields.empty_like();
  if (!dec.fields.empty())
    for (Index v : r.vertex_of) s.fields.push_from(dec.fields, v);
  std::vector<std::array<Index, 3>> triangles;
  std::vector<int> face_patch;
  triangles.reserve(r.face_of.size());
  face_patch.reserve(r.face_of.size());
  for (std::size_t k = 0; k < r.face_of.size(); ++k) {
    triangles.push_back({local_of(numbering.key[3 * k]), local_of(numbering.key[3 * k + 1]),
                         local_of(numbering.key[3 * k + 2])});
    face_patch.push_back(dec.face_patch[r.face_of[k]]);
  }
  // Twins renumbered; none across a cycle (they are the cut's boundary).
  std::vector<Index> opposite(3 * r.face_of.size(), mesh::kInvalid);
  for (std::size_t k = 0; k < r.face_of.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const Index o = dec.opposite[3 * r.face_of[k] + c];
      if (o == mesh::kInvalid || local_face[o / 3] == mesh::kInvalid) continue;
      const Index lo = 3 * local_face[o / 3] + o % 3;
      const auto& t = triangles[k];
      const auto& u = triangles[lo / 3];
      if (t[c] == u[(o % 3 + 1) % 3] && t[(c + 1) % 3] == u[o % 3]) opposite[3 * k + c] = lo;
    }
  s.triangles = triangles;
  s.face_patch = face_patch;
  s.opposite = opposite;
  // Cycles in local ids: a cycle inside the region by its left side's
  // vertices (its right side's are aliases), a bounding one by the region's
  // side, cycle `skip` (not cut) as it is; the others are not the region's.
  // Base vertex -> its local vertices (a list through next_local, in local order).
  std::vector<Index> first_local(dec.positions.size(), mesh::kInvalid),
      next_local(r.vertex_of.size(), mesh::kInvalid);
  for (Index k = static_cast<Index>(r.vertex_of.size()) - 1; k >= 0; --k) {
    next_local[k] = first_local[r.vertex_of[k]];
    first_local[r.vertex_of[k]] = k;
  }
  for (int c = 0; c < static_cast<int>(dec.cycles.size()); ++c) {
    const auto& cyc = dec.cycles[c];
    std::vector<Index> out;
    if (!cyc.empty() && first_local[cyc[0]] != mesh::kInvalid) {
      for (Index v : cyc) {
        if (first_local[v] == mesh::kInvalid)
          throw AlgorithmError("move: a cycle leaves its region");
        const Index h_left = c == skip ? mesh::kInvalid : numbering.left[v];
        if (h_left != mesh::kInvalid && local_face[h_left / 3] != mesh::kInvalid) {
          const Index l = local_of(numbering.key[3 * local_face[h_left / 3] + h_left % 3]);
          out.push_back(l);
          for (Index x = first_local[v]; x != mesh::kInvalid; x = next_local[x])
            if (x != l) r.aliases.push_back({x, l});
        } else {
          out.push_back(first_local[v]);
        }
      }
    }
    s.cycles.push_back(std::move(out));
  }
  for (const auto& b : dec.boundary_loops) {
    std::vector<Index> out;
    if (!b.empty() && b[0] <= max_key && local_of_key[b[0]] != mesh::kInvalid)
      for (Index v : b) out.push_back(local_of(v));
    s.boundary_loops.push_back(std::move(out));
  }
  return r;
}

// The region's result put back into the whole decomposition: its splits
// replayed on dec's mesh (same edges, same midpoints, fields averaged the same
// way), its faces' labels and the new cycle mapped back, the costs summed.
MoveResult splice(const Decomposition& dec, const PantsRegion& region, MoveResult local,
                  const std::vector<Index>& split_log, int cycle,
                  const criteria::Criterion& criterion) {
  // The splits go straight into copies of dec's arrays (no mesh with vertex
  // tables: the output needs only the arrays). The region path is taken
  // only with a twin table.
  Decomposition out = small_parts_of(dec);
  out.positions = dec.positions;
  out.triangles = dec.triangles;
  out.opposite = dec.opposite;
  out.fields = dec.fields;
  std::vector<Index> vertex_of = region.vertex_of, face_of = region.face_of;
  for (Index h : split_log) {
    const Index g = 3 * face_of[h / 3] + h % 3;
    // Reads through const references: a write would clone a shared chunk.
    const auto& tri = std::as_const(out.triangles)[g / 3];
    const Index a = tri[g % 3], b = tri[(g % 3 + 1) % 3];
    const Eigen::Vector3d mid =
        0.5 * (std::as_const(out.positions)[a] + std::as_const(out.positions)[b]);
    vertex_of.push_back(
        TriangleMesh::split_edge_arrays(out.positions, out.triangles, out.opposite, g, mid).m);
    if (!out.fields.empty()) out.fields.push_average(a, b);
    face_of.push_back(static_cast<Index>(out.triangles.size()) - 2);
    face_of.push_back(static_cast<Index>(out.triangles.size()) - 1);
  }
  const Decomposition& sub = local.result;
  out.pants = sub.pants;
  out.cycles = dec.cycles;
  out.cycles[cycle].clear();
  for (Index v : sub.cycles[cycle]) out.cycles[cycle].push_back(vertex_of[v]);
  out.face_patch = dec.face_patch;
  out.face_patch.resize(out.triangles.size(), -1);
  // Only labels that change are written (an unchanged chunk stays shared).
  for (std::size_t k = 0; k < face_of.size(); ++k)
    if (std::as_const(out.face_patch)[face_of[k]] != sub.face_patch[k])
      out.face_patch[face_of[k]] = sub.face_patch[k];
  out.cycle_costs[cycle] = criterion.cycle_cost(out.positions, out.fields, out.cycles[cycle]);
  out.total_cost = 0;
  for (double x : out.cycle_costs) out.total_cost += x;
  out.total_cost += criterion.patch_cost(out.positions, out.triangles, out.face_patch,
                                         static_cast<int>(out.pants.size()));
  local.result = std::move(out);
  return local;
}

}  // namespace

MoveResult apply_move(const Decomposition& dec, const MoveSpec& move,
                      const criteria::Criterion& criterion, KernelKind kernel,
                      const ArcGuide* guide, const ArcGuide* cycle_guide) {
  const core::ScopedTimer timer(move.type == MoveType::A ? "a_move" : "s_move");
  const auto t0 = std::chrono::steady_clock::now();
  // The region path needs every face's pants (a decomposition read back
  // without labels takes the whole-mesh path).
  const bool labelled = dec.face_patch.size() == dec.triangles.size() &&
                        std::all_of(dec.face_patch.begin(), dec.face_patch.end(), [&](int p) {
                          return p >= 0 && p < static_cast<int>(dec.pants.size());
                        });
  if (!region_tracing() || !labelled || dec.opposite.size() != 3 * dec.triangles.size() ||
      move.cycle < 0 || move.cycle >= static_cast<int>(dec.cycles.size()))
    return move_on(dec, move, criterion, kernel, nullptr, nullptr, nullptr, guide, cycle_guide);
  const PdGraph graph =
      build_pd_graph(dec.pants, static_cast<int>(dec.cycles.size()), dec.boundaries);
  const PdGraphEdge& edge = graph.edges[move.cycle];
  std::vector<int> pants = {edge.left.pants};
  if (!edge.is_self_loop()) pants.push_back(edge.right.pants);
  // Two pants that are more than a third of the mesh (low genus) are moved
  // in place: there the copy costs more than it saves (BM_AMoveRegion).
  std::size_t region_faces = 0;
  std::vector<char> is_region_pants(dec.pants.size(), 0);
  for (int p : pants) is_region_pants[p] = 1;
  for (int p : dec.face_patch) region_faces += is_region_pants[p];
  if (3 * region_faces > dec.triangles.size())
    return move_on(dec, move, criterion, kernel, nullptr, nullptr, nullptr, guide, cycle_guide);
  const PantsRegion region = region_of(dec, pants, move.cycle);
  std::vector<Index> split_log;
  MoveResult local = move_on(region.sub, move, criterion, kernel, &region.pants, &split_log,
                             &region.aliases, guide, cycle_guide);
  if (!local.ok) {
    local.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return local;
  }
  MoveResult r = splice(dec, region, std::move(local), split_log, move.cycle, criterion);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tailor::pd
