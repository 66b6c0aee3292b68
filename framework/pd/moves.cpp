// A-moves and S-moves (see moves.h).
#include "framework/pd/moves.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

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
                          ? TriangleMesh(dec.positions, dec.triangles, dec.opposite)
                          : TriangleMesh(dec.positions, dec.triangles);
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
  const TriangleMesh base(dec.positions, dec.triangles);
  LayeredMesh lm(base, nullptr);
  std::vector<std::pair<Index, Index>> edges;
  for (const auto& c : dec.cycles) {
    const auto e = edges_of(c, true);
    edges.insert(edges.end(), e.begin(), e.end());
  }
  lm.push_cut(edges);
  return label_patches_from_cut(dec.pants, lm, identifier_for(dec, dec.cycles, base.n_vertices()));
}

MoveResult apply_move(const Decomposition& dec, const MoveSpec& move,
                      const criteria::Criterion& criterion, KernelKind kernel) {
  const core::ScopedTimer timer(move.type == MoveType::A ? "a_move" : "s_move");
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
    const LoopIdentifier id = identifier_for(dec, cycles_without, lm.base().n_vertices());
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
      const TraceResult tr = trace_homotopic_cycle(lm, region_loops, 0, 1, kernel);
      new_cycle = tr.cycle;
      result.kernel_settled = tr.settled;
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
      const SlicedGraph sg = build_sliced_graph(
          m1, cyc, [&](Index v) { return !m1.is_boundary_vertex(v); },
          [&](Index a, Index b) { return lm.weight(1, a, b); }, /*closed=*/true);
      const AcrossCutResult kr = shortest_across_cut(sg, kernel);
      if (!kr.found || kr.cycle.size() < 3)
        throw AlgorithmError("S-move: no cycle crosses the self-loop");
      new_cycle = kr.cycle;
      result.kernel_settled = kr.settled;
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
    const LoopIdentifier id_new = identifier_for(dec, new_cycles, lm.base().n_vertices());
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
      id_final = identifier_for(dec, new_cycles, lm.base().n_vertices());
      side_a.side = +1;
      side_b.side = -1;
    }
    Decomposition out;  // the small parts of `dec`, the mesh from lm (no copy of dec's mesh)
    out.input_vertices = dec.input_vertices;
    out.genus = dec.genus;
    out.boundaries = dec.boundaries;
    out.boundary_loops = dec.boundary_loops;
    out.criterion = dec.criterion;
    out.pants = dec.pants;
    out.cycle_costs = dec.cycle_costs;
    out.timings = dec.timings;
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

}  // namespace tailor::pd
