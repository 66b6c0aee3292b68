// Initial pants decomposition (see initial_decomposition.h).
//
// Work happens on a LayeredMesh: level 0 is the input (refined as needed),
// level 1 the input cut along all cycles so far, so every region boundary is
// an honest mesh boundary; level 2 is the current region cut further along
// the connecting paths of §2.3 (an annulus). After each cut the new boundary
// is made a full subcomplex by edge splits (DESIGN.md §4), so interior
// vertices always span a copy of the region and traced cycles stay disjoint.
#include "framework/pd/initial_decomposition.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "framework/core/error.h"
#include "framework/pd/homotopic_cycle.h"
#include "framework/pd/wall_paths.h"
#include "framework/pd/wall_refinement.h"
#include "framework/topology/topology.h"

namespace tailor::pd {

Pairing parse_pairing(const std::string& name) {
  if (name == "order") return Pairing::Order;
  if (name == "nearest") return Pairing::Nearest;
  if (name == "cheapest") return Pairing::Cheapest;
  throw InvalidInput(fmt::format("unknown pairing '{}' (known: order, nearest, cheapest)", name));
}

bool InitialDecompositionOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (cut_system.roots < 0) return fail("cut-system roots must be >= 0 (0 = all vertices)");
  if (pairing_candidates < 0) return fail("pairing candidates must be >= 0 (0 = all pairs)");
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Distances between region boundaries (first-hit connecting-path costs) for
// choosing candidate pairs.
std::vector<std::pair<int, int>> candidate_pairs(const LayeredMesh& lm,
                                                 const std::vector<std::vector<Index>>& loops,
                                                 int k) {
  const int n = static_cast<int>(loops.size());
  std::vector<std::pair<int, int>> pairs;
  if (k <= 0 || k >= n - 1) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) pairs.push_back({a, b});
    return pairs;
  }
  const TriangleMesh& m = lm.level(1);
  std::vector<int> loop_of(m.n_vertices(), -1);
  for (int a = 0; a < n; ++a)
    for (Index v : loops[a]) loop_of[v] = a;
  std::set<std::pair<int, int>> chosen;
  DijkstraBuffers d;
  for (int a = 0; a < n; ++a) {
    // One multi-source search from loop a; record the first hit of each other loop.
    d.reset(m.n_vertices());
    for (Index v : loops[a]) d.relax(v, 0.0, mesh::kInvalid);
    std::vector<std::pair<double, int>> hits;
    std::vector<char> hit(n, 0);
    hit[a] = 1;
    for (Index v; (v = d.pop()) != mesh::kInvalid && static_cast<int>(hits.size()) < k;) {
      d.settle(v);
      const int lv = loop_of[v];
      if (lv >= 0 && lv != a) {
        if (!hit[lv]) {
          hit[lv] = 1;
          hits.push_back({d.dist(v), lv});
        }
        continue;
      }
      if (lv == a || !m.is_boundary_vertex(v)) {
        const double dv = d.dist(v);
        m.for_each_neighbor(v, [&](Index u) {
          if (!d.settled(u) && (loop_of[u] >= 0 || !m.is_boundary_vertex(u)))
            d.relax(u, dv + lm.weight(1, v, u), v);
        });
      }
    }
    for (const auto& [dist, b] : hits) chosen.insert({std::min(a, b), std::max(a, b)});
  }
  pairs.assign(chosen.begin(), chosen.end());
  return pairs;
}

// The pair whose new cycle is estimated cheapest: a cycle around w_i, w_j and
// their connecting path costs about |w_i| + |w_j| + 2 d(w_i, w_j). One
// multi-source search from all boundaries labels every vertex with its
// nearest boundary (a Voronoi diagram); neighbouring labels are the
// candidates. Merging by this estimate behaves like Huffman coding: small
// nearby boundaries are joined first and clusters stay balanced, which keeps
// later cycles from nesting tightly around each other (each nesting level
// needs a ring of vertices, and refinement to make one).
std::pair<int, int> nearest_pair(const LayeredMesh& lm,
                                 const std::vector<std::vector<Index>>& loops) {
  const TriangleMesh& m = lm.level(1);
  const int n = static_cast<int>(loops.size());
  std::vector<int> label(m.n_vertices(), -1);
  std::vector<double> loop_length(n, 0.0);
  DijkstraBuffers d;
  d.reset(m.n_vertices());
  for (int a = 0; a < n; ++a)
    for (std::size_t k = 0; k < loops[a].size(); ++k) {
      const Index v = loops[a][k];
      label[v] = a;
      d.relax(v, 0.0, mesh::kInvalid);
      loop_length[a] += lm.weight(1, v, loops[a][(k + 1) % loops[a].size()]);
    }
  std::map<std::pair<int, int>, double> connect;  // cheapest connecting path per label pair
  for (Index v; (v = d.pop()) != mesh::kInvalid;) {
    d.settle(v);
    const double dv = d.dist(v);
    m.for_each_neighbor(v, [&](Index u) {
      const double w = lm.weight(1, v, u);
      if (d.settled(u) && label[u] >= 0 && label[u] != label[v]) {
        const std::pair<int, int> p = std::minmax(label[u], label[v]);
        const double c = dv + w + d.dist(u);
        auto [it, inserted] = connect.try_emplace(p, c);
        if (!inserted && c < it->second) it->second = c;
      }
      if (!d.settled(u) && !m.is_boundary_vertex(u) && d.relax(u, dv + w, v)) label[u] = label[v];
    });
  }
  double best = DijkstraBuffers::kInf;
  std::pair<int, int> best_pair{0, 1};
  for (const auto& [p, c] : connect) {
    const double score = loop_length[p.first] + loop_length[p.second] + 2 * c;
    if (score < best) {
      best = score;
      best_pair = p;
    }
  }
  return best_pair;
}

}  // namespace

struct InitialDecomposer::Impl {
  const criteria::Criterion& criterion;
  InitialDecompositionOptions options;
  topology::SurfaceType type;
  Decomposition dec;
  LayeredMesh lm;
  LoopIdentifier ident;
  std::vector<BoundaryRef> W;
  std::vector<std::vector<Eigen::Vector3d>> arcs;           // per Algorithm 1 step
  std::vector<std::vector<Eigen::Vector3d>> traced_cycles;  // per Algorithm 1 step
  std::int64_t searches = 0, settled = 0;
  enum class Phase { Created, CutSystem, Pants, Finished } phase = Phase::Created;

  Impl(const mesh::TriangleMesh& input, const criteria::Criterion& c,
       const InitialDecompositionOptions& o, const topology::Topology& topo)
      : criterion(c),
        options(o),
        type(topo.type),
        lm(input, &c, c.vertex_fields(input)),
        ident(topo.boundary_loops, input.n_vertices()) {}

  void progress(const std::string& s) const {
    if (options.progress) options.progress(s);
  }
};

InitialDecomposer::InitialDecomposer(const mesh::TriangleMesh& input,
                                     const criteria::Criterion& criterion,
                                     const InitialDecompositionOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  const topology::Topology topo = topology::compute_topology(input);
  if (!topo.type.admits_pants_decomposition()) throw InvalidInput(topo.type.why_no_decomposition());
  impl_ = std::make_unique<Impl>(input, criterion, options, topo);
  Decomposition& dec = impl_->dec;
  dec.genus = topo.type.genus;
  dec.boundaries = topo.type.boundaries;
  dec.boundary_loops = topo.boundary_loops;
  dec.input_vertices = input.n_vertices();
  dec.criterion = criterion.name();
}

InitialDecomposer::~InitialDecomposer() = default;

int InitialDecomposer::genus() const { return impl_->type.genus; }
int InitialDecomposer::boundaries() const { return impl_->type.boundaries; }
const std::vector<Eigen::Vector3d>& InitialDecomposer::positions() const {
  return impl_->lm.base().positions();
}
const std::vector<std::vector<Index>>& InitialDecomposer::boundary_loops() const {
  return impl_->dec.boundary_loops;
}
const std::vector<std::vector<Index>>& InitialDecomposer::cut_loops() const {
  return impl_->ident.cycles();
}

const std::vector<std::vector<Index>>& InitialDecomposer::compute_cut_system() {
  Impl& m = *impl_;
  if (m.phase != Impl::Phase::Created)
    throw std::logic_error("InitialDecomposer: the cut system is computed once, first");
  const auto t0 = Clock::now();
  const InitialDecompositionOptions& options = m.options;
  if (options.loops_given || !options.given_loops.empty() || m.type.genus == 0) {
    if (m.type.genus > 0 && options.given_loops.empty())
      throw InvalidInput(fmt::format(
          "the cut loops are given, but there are none (the surface has genus {} and needs {})",
          m.type.genus, m.type.genus));
    if (m.type.genus > 0) {
      apply_given_cut_system(m.lm, m.type.genus, m.type.boundaries, options.given_loops);
      for (const auto& c : options.given_loops) m.ident.add_cycle(c);
    } else {
      if (!options.given_loops.empty())
        throw InvalidInput("--loops: a genus-0 surface needs no loops");
      m.lm.push_cut({});
      refine_boundary_full(m.lm);
    }
  } else {
    m.progress(fmt::format("cut system: {} non-separating cycles", m.type.genus));
    for (const auto& c : pd::compute_cut_system(m.lm, m.type.genus, options.cut_system))
      m.ident.add_cycle(c);
  }
  m.dec.timings.push_back({"cut_system", seconds_since(t0)});
  m.phase = Impl::Phase::CutSystem;
  return m.ident.cycles();
}

void InitialDecomposer::reorder_initial_boundaries(const std::vector<int>& loop_order,
                                                   const std::vector<bool>& reverse,
                                                   const std::vector<int>& boundary_order) {
  Impl& m = *impl_;
  if (m.phase != Impl::Phase::CutSystem)
    throw std::logic_error("InitialDecomposer: reorder after the cut system, before Algorithm 1");
  auto is_permutation = [](const std::vector<int>& p, int n) {
    if (static_cast<int>(p.size()) != n) return false;
    std::vector<char> seen(n, 0);
    for (int x : p) {
      if (x < 0 || x >= n || seen[x]) return false;
      seen[x] = 1;
    }
    return true;
  };
  const int g = m.type.genus, b = m.type.boundaries;
  if (!is_permutation(loop_order, g) || static_cast<int>(reverse.size()) != g)
    throw InvalidInput(fmt::format("the loop order must be a permutation of the {} cut loops", g));
  if (!is_permutation(boundary_order, b))
    throw InvalidInput(
        fmt::format("the boundary order must be a permutation of the {} boundary loops", b));
  const std::vector<std::vector<Index>> old_cycles = m.ident.cycles();
  std::vector<std::vector<Index>> loops;
  for (int i = 0; i < b; ++i) loops.push_back(m.dec.boundary_loops[boundary_order[i]]);
  m.dec.boundary_loops = loops;
  LoopIdentifier ident(m.dec.boundary_loops, m.lm.base().n_vertices());
  for (int i = 0; i < g; ++i) {
    std::vector<Index> c = old_cycles[loop_order[i]];
    if (reverse[i]) std::reverse(c.begin(), c.end());
    ident.add_cycle(c);
  }
  m.ident = std::move(ident);
}

const std::vector<std::vector<Eigen::Vector3d>>& InitialDecomposer::arcs() const {
  return impl_->arcs;
}

const std::vector<std::vector<Eigen::Vector3d>>& InitialDecomposer::traced_cycles() const {
  return impl_->traced_cycles;
}

std::vector<std::pair<int, int>> InitialDecomposer::cut_pants(
    const std::vector<std::pair<int, int>>& replay, bool complete,
    const std::vector<ArcGuide>* guides, const std::vector<ArcGuide>* cycle_guides) {
  Impl& m = *impl_;
  if (m.phase == Impl::Phase::Created) compute_cut_system();
  if (m.phase != Impl::Phase::CutSystem)
    throw std::logic_error("InitialDecomposer: Algorithm 1 runs once, after the cut system");
  const InitialDecompositionOptions& options = m.options;
  LayeredMesh& lm = m.lm;
  LoopIdentifier& ident = m.ident;
  Decomposition& dec = m.dec;
  // Algorithm 1: boundaries W in a fixed order: both sides of each cut
  // cycle, then the original boundaries.
  auto t1 = Clock::now();
  std::vector<BoundaryRef>& W = m.W;
  W.clear();
  for (int c = 0; c < m.type.genus; ++c) {
    W.push_back({c, +1, -1});
    W.push_back({c, -1, -1});
  }
  for (int b = 0; b < m.type.boundaries; ++b) W.push_back({-1, 0, b});
  const int n_steps = static_cast<int>(W.size()) - 3;
  if (complete ? !replay.empty() && static_cast<int>(replay.size()) != n_steps
               : static_cast<int>(replay.size()) > n_steps)
    throw InvalidInput(fmt::format("a pairing sequence of {} steps for a surface that needs {}",
                                   replay.size(), n_steps));
  std::vector<std::pair<int, int>> used;
  for (int step = 0; static_cast<int>(W.size()) > 3; ++step) {
    int comps = 0;
    const std::vector<int> face_comp = face_components(lm.level(1), &comps);
    const std::vector<LevelLoop> all = loops_of_level(lm, 1, ident, face_comp);
    std::vector<std::vector<Index>> region_loops;
    for (const BoundaryRef& w : W) {
      const auto it =
          std::find_if(all.begin(), all.end(), [&](const LevelLoop& l) { return l.ref == w; });
      if (it == all.end())
        throw AlgorithmError("initial decomposition: a region boundary was lost");
      region_loops.push_back(it->vertices);
    }
    int bi = 0, bj = 1;
    TraceResult tr;
    const ArcGuide* guide =
        guides && step < static_cast<int>(guides->size()) ? &(*guides)[step] : nullptr;
    const ArcGuide* cycle_guide = cycle_guides && step < static_cast<int>(cycle_guides->size())
                                      ? &(*cycle_guides)[step]
                                      : nullptr;
    if (step < static_cast<int>(replay.size())) {
      std::tie(bi, bj) = replay[step];
      if (bi < 0 || bj <= bi || bj >= static_cast<int>(W.size()))
        throw InvalidInput(
            fmt::format("pairing step {}: ({}, {}) is not a pair of the {} boundaries", step, bi,
                        bj, W.size()));
      tr = trace_homotopic_cycle(lm, region_loops, bi, bj, options.kernel, options.on_sliced_graph,
                                 guide, cycle_guide);
    } else if (options.pairing == Pairing::Order) {
      tr = trace_homotopic_cycle(lm, region_loops, 0, 1, options.kernel, options.on_sliced_graph,
                                 guide, cycle_guide);
    } else if (options.pairing == Pairing::Nearest) {
      std::tie(bi, bj) = nearest_pair(lm, region_loops);
      tr = trace_homotopic_cycle(lm, region_loops, bi, bj, options.kernel, options.on_sliced_graph,
                                 guide, cycle_guide);
    } else {
      const auto pairs = candidate_pairs(lm, region_loops, options.pairing_candidates);
      std::mutex mutex;
      double best = DijkstraBuffers::kInf;
      std::size_t best_k = pairs.size();
      std::unique_ptr<LayeredMesh> best_mesh;
      TraceResult best_tr;
      tbb::parallel_for(std::size_t(0), pairs.size(), [&](std::size_t k) {
        auto copy = std::make_unique<LayeredMesh>(lm);
        TraceResult r = trace_homotopic_cycle(*copy, region_loops, pairs[k].first, pairs[k].second,
                                              options.kernel, options.on_sliced_graph);
        std::lock_guard<std::mutex> lock(mutex);
        if (r.length < best || (r.length == best && k < best_k)) {
          best = r.length;
          best_k = k;
          best_mesh = std::move(copy);
          best_tr = std::move(r);
        }
      });
      bi = pairs[best_k].first;
      bj = pairs[best_k].second;
      lm = std::move(*best_mesh);
      tr = std::move(best_tr);
    }
    used.push_back({bi, bj});
    m.arcs.push_back(tr.arc);
    m.traced_cycles.push_back(tr.cycle_points);
    m.searches += tr.searches;
    m.settled += tr.settled;
    // Cut along the new cycle and make its two sides full subcomplexes.
    std::vector<Index> base_cycle;
    for (Index v : tr.cycle) base_cycle.push_back(lm.to_base(1, v));
    lm.cut_top(edges_of(tr.cycle, true));
    const int c = static_cast<int>(ident.cycles().size());
    ident.add_cycle(base_cycle);
    // Which side of the new cycle faces the pants (the side of w_i)?
    const std::vector<int> comp_after = face_components(lm.level(1), &comps);
    const std::vector<LevelLoop> after = loops_of_level(lm, 1, ident, comp_after);
    int pants_comp = -1, region_comp = -1;
    for (const auto& l : after)
      if (l.ref == W[bi]) pants_comp = l.component;
    BoundaryRef pants_side, region_side;
    for (const auto& l : after)
      if (l.ref.cycle == c) {
        if (l.component == pants_comp) {
          pants_side = l.ref;
        } else {
          region_side = l.ref;
          region_comp = l.component;
        }
      }
    if (pants_side.cycle != c || region_side.cycle != c)
      throw AlgorithmError("initial decomposition: the new cycle does not separate a pants");
    // Canonical direction: the new pants lies on the cycle's left (+1) side,
    // so slot sides are combinatorial and correspond across surfaces.
    if (pants_side.side < 0) {
      ident.reverse_cycle(c);
      pants_side.side = +1;
      region_side.side = -1;
    }
    // Only the remaining region needs room for further cycles; the pants is done.
    const int splits_before = lm.splits();
    if (W.size() > 4) refine_walls_sparse(lm, comp_after, region_comp);
    const int cycle_splits = lm.splits() - splits_before;
    dec.pants.push_back({{W[bi], W[bj], pants_side}});
    W.erase(W.begin() + bj);
    W.erase(W.begin() + bi);
    W.push_back(region_side);
    m.progress(fmt::format(
        "pants {}/{}: cycle {} ({} vertices, cost {:.6g}; refinement: {} splits for "
        "paths, {} for the cycle)",
        step + 1, n_steps + 1, c, base_cycle.size(), tr.length, tr.splits, cycle_splits));
  }
  dec.pants.push_back({{W[0], W[1], W[2]}});
  dec.timings.push_back({"pants_cycles", seconds_since(t1)});
  m.phase = Impl::Phase::Pants;
  return used;
}

Decomposition InitialDecomposer::finish(InitialDecompositionStats* stats) {
  Impl& m = *impl_;
  if (m.phase != Impl::Phase::Pants)
    throw std::logic_error("InitialDecomposer: finish() after Algorithm 1, once");
  Decomposition& dec = m.dec;
  LayeredMesh& lm = m.lm;
  // Outputs: the refined mesh, cycles and costs, and the patch of every face.
  auto t2 = Clock::now();
  dec.positions = lm.base().positions();
  dec.triangles = lm.base().triangles();
  dec.fields = lm.fields();
  dec.opposite = lm.base().opposite_table();
  dec.cycles = m.ident.cycles();
  dec.total_cost = 0;
  for (const auto& cyc : dec.cycles) {
    dec.cycle_costs.push_back(m.criterion.cycle_cost(dec.positions, dec.fields, cyc));
    dec.total_cost += dec.cycle_costs.back();
  }
  dec.face_patch = label_patches_from_cut(dec.pants, lm, m.ident);
  dec.total_cost += m.criterion.patch_cost(dec.positions, dec.triangles, dec.face_patch,
                                           static_cast<int>(dec.pants.size()));
  dec.timings.push_back({"labeling", seconds_since(t2)});
  if (stats) {
    stats->kernel_searches = m.searches;
    stats->kernel_settled = m.settled;
    stats->refinement_splits = lm.splits();
  }
  m.phase = Impl::Phase::Finished;
  return std::move(dec);
}

Decomposition initial_decomposition(const mesh::TriangleMesh& input,
                                    const criteria::Criterion& criterion,
                                    const InitialDecompositionOptions& options,
                                    InitialDecompositionStats* stats) {
  InitialDecomposer d(input, criterion, options);
  d.compute_cut_system();
  d.cut_pants();
  return d.finish(stats);
}

}  // namespace tailor::pd
