// Consistent initial decompositions of several surfaces and the joint
// search over them (paper §4): the correspondence is right where the answer
// is known (a surface against a rigidly moved and rescaled copy), the
// decompositions share their PD-graph by construction, a joint search keeps
// them consistent and valid, never raises the summed cost (greedy), beam is
// no worse than greedy, results do not depend on the thread count, and a
// written correspondence reproduces the run.
#include <limits>
#include <map>
#include <random>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/loop_matching.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/mesh/polyline.h"
#include "framework/pd/validate.h"
#include "pd/pd_test_support.h"
#include "search/search.h"
#include "test_support.h"

namespace tailor::consistent {
namespace {

using testing::generated_surface;

// A generated surface bent so that it has no symmetry (the generator's chain
// of tori is mirror-symmetric, which would make the alignment ambiguous).
mesh::TriangleMesh asymmetric_surface(int genus, std::int64_t vertices) {
  const mesh::TriangleMesh m = generated_surface(genus, vertices);
  std::vector<Eigen::Vector3d> p = m.positions();
  for (Eigen::Vector3d& x : p)
    x = Eigen::Vector3d(x.x() + 0.08 * x.y() * x.y(), 1.3 * x.y() + 0.05 * x.x() * x.x(),
                        x.z() * (1.0 + 0.15 * x.x()) + 0.1 * x.y());
  return mesh::TriangleMesh(std::move(p), m.triangles());
}

Similarity random_similarity(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Similarity s;
  s.rotation = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
  s.scale = 2.7;
  s.translation = Eigen::Vector3d(3.0, -1.5, 0.25);
  return s;
}

mesh::TriangleMesh moved(const mesh::TriangleMesh& m, const Similarity& s) {
  std::vector<Eigen::Vector3d> p = m.positions();
  for (Eigen::Vector3d& x : p) x = s.apply(x);
  return mesh::TriangleMesh(std::move(p), m.triangles());
}

std::vector<Eigen::Vector3d> loop_points(const pd::Decomposition& d, int cycle,
                                         const Similarity& map = {}) {
  std::vector<Eigen::Vector3d> out;
  for (mesh::Index v : d.cycles[cycle]) out.push_back(map.apply(d.positions[v]));
  return out;
}

void expect_valid(const pd::Decomposition& d) {
  const pd::ValidationReport r = pd::validate_decomposition(
      mesh::TriangleMesh(d.positions.to_vector(), d.triangles.to_vector()), d.cycles, &d.pants,
      &d.boundary_loops);
  EXPECT_TRUE(r.valid) << r.reason;
}

// Every cut loop of surface k, mapped back by the known transform, lies on
// surface 0's loop i and winds the same way.
void expect_loops_recovered(const ConsistentResult& r, int k, const Similarity& truth_k_to_0,
                            double radius, double tolerance) {
  const int g = r.decompositions[0].genus;
  for (int i = 0; i < g; ++i) {
    SCOPED_TRACE("cut loop " + std::to_string(i));
    const auto a = loop_points(r.decompositions[0], i);
    const auto b = loop_points(r.decompositions[k], i, truth_k_to_0);
    EXPECT_LT((loop_centroid(a) - loop_centroid(b)).norm(), tolerance * radius);
    const Eigen::Vector3d va = loop_vector_area(a), vb = loop_vector_area(b);
    EXPECT_GT(va.dot(vb) / (va.norm() * vb.norm()), 0.9) << "same orientation";
  }
}

TEST(Consistent, RigidlyMovedCopyMatchesEveryLoopWithItsOrientation) {
  const mesh::TriangleMesh a = asymmetric_surface(3, 3000);
  const Similarity s = random_similarity(7);
  const mesh::TriangleMesh b = moved(a, s);
  criteria::LengthCriterion length;
  for (LoopTransfer t : {LoopTransfer::Auto, LoopTransfer::Always, LoopTransfer::Never}) {
    SCOPED_TRACE(to_string(t));
    ConsistentOptions o;
    o.loop_transfer = t;
    const ConsistentResult r = consistent_initial_decomposition({&a, &b}, length, o);
    ASSERT_EQ(r.decompositions.size(), 2u);
    EXPECT_EQ(r.correspondence.mode, "automatic");
    EXPECT_EQ(r.decompositions[0].pants, r.decompositions[1].pants);
    for (const auto& d : r.decompositions) expect_valid(d);
    double radius = 0;
    for (const auto& p : a.positions()) radius = std::max(radius, p.norm());
    // Own loops are the same loops; a transferred loop follows its guide
    // (the same loop, carried over) closely but may take a parallel path.
    expect_loops_recovered(r, 1, s.inverse(), radius, t == LoopTransfer::Always ? 0.03 : 1e-6);
    // Every cycle, not only the cut loops, is the moved copy of its counterpart
    // (a transferred loop may take another of several equally short paths).
    if (t == LoopTransfer::Always) continue;
    for (std::size_t c = 0; c < r.decompositions[0].cycles.size(); ++c)
      EXPECT_NEAR(r.decompositions[1].cycle_costs[c], s.scale * r.decompositions[0].cycle_costs[c],
                  1e-6 * r.decompositions[1].cycle_costs[c])
          << "cycle " << c;
  }
}

TEST(Consistent, LandmarksDecideASymmetricSurface) {
  // The generated chain of tori is symmetric: principal axes and Chamfer
  // distance cannot tell a copy from its symmetric images. Landmarks can.
  const mesh::TriangleMesh a = generated_surface(3, 3000);
  const Similarity s = random_similarity(13);
  const mesh::TriangleMesh b = moved(a, s);
  ConsistentOptions o;
  Correspondence c;
  c.mode = "automatic";
  std::vector<SurgeryPoint> pts;  // b is a moved copy: the same vertex ids correspond
  for (Index v : {Index(7), Index(900), Index(1800), Index(2600)}) pts.push_back({.vertex = v});
  c.landmarks = {pts, pts};
  o.correspondence = Correspondence::from_json(c.to_json({"a", "b"}));
  ASSERT_EQ(o.correspondence->landmarks.size(), 2u);
  o.loop_transfer = LoopTransfer::Always;  // follow surface 0's loops under the landmark alignment
  criteria::LengthCriterion length;
  const ConsistentResult r = consistent_initial_decomposition({&a, &b}, length, o);
  EXPECT_EQ(r.correspondence.surfaces[1].alignment, "landmarks");
  EXPECT_LT(r.correspondence.surfaces[1].chamfer, 1e-9) << "landmark residual";
  double radius = 0;
  for (const auto& p : a.positions()) radius = std::max(radius, p.norm());
  const Similarity& found = r.correspondence.surfaces[1].to_first;
  for (Index v = 0; v < a.n_vertices(); v += 97)
    EXPECT_LT((found.apply(b.position(v)) - a.position(v)).norm(), 1e-9 * radius);
  expect_loops_recovered(r, 1, s.inverse(), radius, 0.03);
  // Too few or mismatched landmarks are rejected.
  nlohmann::json bad = c.to_json({"a", "b"});
  bad["landmarks"][1].erase(0);
  EXPECT_THROW(Correspondence::from_json(bad), InvalidInput);
}

TEST(Consistent, RemeshedCopyMatchesLoopsOnTheSameHandles) {
  const mesh::TriangleMesh a = asymmetric_surface(3, 3000);
  const Similarity s = random_similarity(11);
  const mesh::TriangleMesh b = moved(asymmetric_surface(3, 7000), s);
  criteria::LengthCriterion length;
  const ConsistentResult r = consistent_initial_decomposition({&a, &b}, length, {});
  EXPECT_EQ(r.decompositions[0].pants, r.decompositions[1].pants);
  double radius = 0;
  for (const auto& p : a.positions()) radius = std::max(radius, p.norm());
  expect_loops_recovered(r, 1, s.inverse(), radius, 0.1);
}

TEST(Consistent, RealRemeshedPairMatchesItsLoops) {
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  const mesh::TriangleMesh a = mesh::load_mesh((*dir / "fertility.off").string());
  const mesh::TriangleMesh b = mesh::load_mesh((*dir / "fertility_10k.off").string());
  criteria::LengthCriterion length;
  const ConsistentResult r = consistent_initial_decomposition({&a, &b}, length, {});
  const SurfaceCorrespondence& s = r.correspondence.surfaces[1];
  EXPECT_LT(s.chamfer, 0.01);
  for (std::size_t i = 0; i < s.loop_distance.size(); ++i) {
    EXPECT_LT(s.loop_distance[i], 0.2) << "loop " << i;
    EXPECT_GT(s.loop_agreement[i], 0.8) << "loop " << i;
  }
}

// Midpoint subdivision (every face into four): the same surface, finer.
mesh::TriangleMesh subdivided(const mesh::TriangleMesh& m) {
  std::vector<Eigen::Vector3d> p = m.positions();
  std::map<std::pair<mesh::Index, mesh::Index>, mesh::Index> mid;
  auto at = [&](mesh::Index a, mesh::Index b) {
    const auto key = std::minmax(a, b);
    const auto [it, fresh] = mid.try_emplace(key, static_cast<mesh::Index>(p.size()));
    if (fresh) p.push_back(0.5 * (p[a] + p[b]));
    return it->second;
  };
  std::vector<std::array<mesh::Index, 3>> t;
  for (const auto& f : m.triangles()) {
    const mesh::Index ab = at(f[0], f[1]), bc = at(f[1], f[2]), ca = at(f[2], f[0]);
    t.push_back({f[0], ab, ca});
    t.push_back({ab, f[1], bc});
    t.push_back({ca, bc, f[2]});
    t.push_back({ab, bc, ca});
  }
  return mesh::TriangleMesh(std::move(p), std::move(t));
}

TEST(Consistent, ThinLoopIsTracedOnASubdividedCopyWithBoundaries) {
  // hand_868_holes2 (genus 1, 4 boundaries) against its own 1-to-16
  // subdivision. Surface 0's cut loop runs there and back through a thin
  // handle, so its vector area has no direction, and every tube around it
  // holds the handle's short meridian: the transferred loop used to be that
  // meridian (4.9 long against 94), a loop of another class. The guide's own
  // trace is taken instead: the loop lies on surface 0's.
  const auto dir = testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  const mesh::TriangleMesh a = mesh::load_mesh((*dir / "hand_868_holes2.off").string());
  const mesh::TriangleMesh b = subdivided(subdivided(a));
  criteria::LengthCriterion length;
  const ConsistentResult r = consistent_initial_decomposition({&a, &b}, length, {});
  ASSERT_EQ(r.decompositions.size(), 2u);
  for (const auto& d : r.decompositions) expect_valid(d);
  for (int i = 0; i < r.decompositions[0].genus; ++i) {
    SCOPED_TRACE("cut loop " + std::to_string(i));
    const auto la = loop_points(r.decompositions[0], i), lb = loop_points(r.decompositions[1], i);
    const double len_a = mesh::closed_polyline_length(la), len_b = mesh::closed_polyline_length(lb);
    EXPECT_NEAR(len_b / len_a, 1.0, 0.2);
    // Every vertex of B's loop near A's loop (the same frame: B is A subdivided).
    double worst = 0;
    for (const Eigen::Vector3d& q : lb) {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& p : la) best = std::min(best, (p - q).norm());
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 0.05 * len_a);
  }
}

std::vector<const mesh::TriangleMesh*> ptrs(const std::vector<mesh::TriangleMesh>& ms) {
  std::vector<const mesh::TriangleMesh*> out;
  for (const auto& m : ms) out.push_back(&m);
  return out;
}

struct Recorder : search::SearchObserver {
  std::vector<search::SearchStep> steps;
  void on_step(const search::SearchStep& s) override { steps.push_back(s); }
};

TEST(Consistent, ThreeSurfacesSearchedTogetherStayConsistent) {
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(asymmetric_surface(3, 2500));
  ms.push_back(moved(asymmetric_surface(3, 2500), random_similarity(3)));
  ms.push_back(moved(asymmetric_surface(3, 4000), random_similarity(5)));
  criteria::LengthCriterion length;
  const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), length, {});
  ASSERT_EQ(init.decompositions.size(), 3u);
  const search::SearchState start = search::make_state(init.decompositions);
  EXPECT_EQ(start.n_surfaces(), 3);

  Recorder greedy_rec;
  const search::SearchResult greedy =
      search::make_strategy("greedy")->run(start, length, {.max_steps = 6}, &greedy_rec);
  ASSERT_FALSE(greedy_rec.steps.empty());
  for (std::size_t i = 0; i < greedy_rec.steps.size(); ++i) {
    const search::SearchState& st = *greedy_rec.steps[i].state;
    ASSERT_EQ(st.n_surfaces(), 3);
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      expect_valid(st.surface(k));
      EXPECT_EQ(st.surface(k).pants, st.surface(0).pants) << "step " << i << " surface " << k;
      sum += st.surface(k).total_cost;
    }
    EXPECT_NEAR(st.total_cost, sum, 1e-9 * sum);
    if (i > 0) {
      EXPECT_LT(st.total_cost, greedy_rec.steps[i - 1].state->total_cost);
    }
  }
  const search::SearchResult beam =
      search::make_strategy("beam", {{"beam_width", 2}, {"beam_depth", 3}})
          ->run(start, length, {.max_steps = 6}, nullptr);
  EXPECT_LE(beam.best.total_cost, greedy.best.total_cost * (1 + 1e-12));
}

// Incremental search on a joint state (a move is reused only when it is
// reusable on every surface: the pants are the same on all) is the same
// search as full re-evaluation, with surface weights too.
TEST(Consistent, JointIncrementalSearchIsTheSameSearch) {
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(asymmetric_surface(4, 3000));
  ms.push_back(moved(asymmetric_surface(4, 3500), random_similarity(4)));
  criteria::LengthCriterion length;
  const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), length, {});
  const search::SearchState start = search::make_state(init.decompositions, {1.0, 2.5});
  for (const char* strategy : {"greedy", "beam"}) {
    SCOPED_TRACE(strategy);
    search::SearchOptions o{.surface_weights = {1.0, 2.5}};
    const nlohmann::json own = std::string(strategy) == "beam"
                                   ? nlohmann::json{{"beam_width", 2}, {"beam_depth", 4}}
                                   : nlohmann::json::object();
    Recorder full_rec, inc_rec;
    o.incremental = false;
    const search::SearchResult full =
        search::make_strategy(strategy, own)->run(start, length, o, &full_rec);
    o.incremental = true;
    const search::SearchResult inc =
        search::make_strategy(strategy, own)->run(start, length, o, &inc_rec);
    EXPECT_EQ(full.reused, 0);
    if (full.accepted_steps > 1) {
      EXPECT_GT(inc.reused, 0);
    }
    ASSERT_EQ(full_rec.steps.size(), inc_rec.steps.size());
    for (std::size_t i = 0; i < full_rec.steps.size(); ++i) {
      EXPECT_EQ(full_rec.steps[i].move.cycle, inc_rec.steps[i].move.cycle) << "step " << i;
      EXPECT_NEAR(full_rec.steps[i].state->total_cost, inc_rec.steps[i].state->total_cost,
                  1e-9 * full_rec.steps[i].state->total_cost);
    }
    for (int k = 0; k < 2; ++k) EXPECT_EQ(full.best_surface(k).cycles, inc.best_surface(k).cycles);
  }
}

// Mean distance from a's points to b's nearest.
double mean_distance_to(const std::vector<Eigen::Vector3d>& a,
                        const std::vector<Eigen::Vector3d>& b) {
  double sum = 0;
  for (const Eigen::Vector3d& p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : b) best = std::min(best, (p - q).norm());
    sum += best;
  }
  return a.empty() ? 0 : sum / static_cast<double>(a.size());
}

// The minima rule makes the meridians next to the chain's neck cheapest on
// both of its sides; each surface's own S-moves put two resolutions' on
// opposite sides (1.26 apart, 1.3 minor radii), the guided ones together.
TEST(Consistent, GuidedJointSearchKeepsCorrespondingCyclesTogether) {
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(generated_surface(2, 1500));
  ms.push_back(generated_surface(2, 2500));
  const std::unique_ptr<criteria::Criterion> minima = criteria::make_criterion("minima");
  const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), *minima, {});
  ASSERT_TRUE(init.guide_frames.at(1).has_value()) << "aligned well: arc-guided";
  EXPECT_FALSE(init.guide_frames.at(0).has_value());
  search::SearchOptions o;
  o.move_guide = move_guides(init);
  const search::SearchResult r = search::make_strategy("greedy")->run(
      search::make_state(init.decompositions), *minima, o, nullptr);
  EXPECT_GT(r.accepted_steps, 1) << "the search moved";
  const pd::Decomposition &a = r.best_surface(0), &b = r.best_surface(1);
  for (std::size_t c = 0; c < a.cycles.size(); ++c) {
    SCOPED_TRACE("cycle " + std::to_string(c));
    EXPECT_LT(
        mean_distance_to(loop_points(a, static_cast<int>(c)), loop_points(b, static_cast<int>(c))),
        0.6);
  }
  expect_valid(a);
  expect_valid(b);
}

// Algorithm 1's cycle on an arc-guided surface is the cheap one of its class
// near surface 0's: the minima criterion's middle meridian of a genus-3 chain
// is about as cheap beside either neck, and the bent, tapered copy's sat
// beside the other one (5.0 apart after alignment) when only the connecting
// paths were guided.
TEST(Consistent, GuidedCyclesStayBesideTheirPartnersOnABentCopy) {
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(generated_surface(3, 3000));
  auto bent = generate::generate_genus_surface(
      {.genus = 3, .target_vertices = 4500, .bend_degrees = 60, .taper = 0.2});
  ms.push_back(mesh::TriangleMesh(std::move(bent.positions), std::move(bent.triangles)));
  const std::unique_ptr<criteria::Criterion> minima = criteria::make_criterion("minima");
  const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), *minima, {});
  ASSERT_TRUE(init.guide_frames.at(1).has_value()) << "aligned well: arc-guided";
  const Similarity to_0 = init.correspondence.surfaces[1].to_first;
  const pd::Decomposition &a = init.decompositions[0], &b = init.decompositions[1];
  for (std::size_t c = 0; c < a.cycles.size(); ++c) {
    SCOPED_TRACE("cycle " + std::to_string(c));
    EXPECT_LT(mean_distance_to(loop_points(a, static_cast<int>(c)),
                               loop_points(b, static_cast<int>(c), to_0)),
              1.5);
  }
}

// Loops that cannot follow surface 0's fail with a TracingError, before the
// joint search (so `tailor map` does not trace them again with other
// weights): a genus-10 chain against a copy bent by 135 degrees and tapered
// by 30 %, whose first loop finds no non-separating cycle along its guide.
TEST(Consistent, LoopsThatCannotBeTracedThrowATracingError) {
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(generated_surface(10, 3000));
  auto bent = generate::generate_genus_surface(
      {.genus = 10, .target_vertices = 4500, .bend_degrees = 135, .taper = 0.3});
  ms.push_back(mesh::TriangleMesh(std::move(bent.positions), std::move(bent.triangles)));
  criteria::LengthCriterion length;
  ConsistentOptions options;
  options.loop_transfer = LoopTransfer::Always;
  try {
    consistent_initial_decomposition(ptrs(ms), length, options);
    ADD_FAILURE() << "traced";
  } catch (const TracingError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot trace loops along surface 0's"), std::string::npos)
        << e.what();
  }
  // With the surface's own loops (the default) the same pair decomposes.
  EXPECT_NO_THROW(consistent_initial_decomposition(ptrs(ms), length, {}));
}

TEST(Consistent, JointSearchIsThreadIndependentAndWeighted) {
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(asymmetric_surface(3, 2500));
  ms.push_back(moved(asymmetric_surface(3, 3500), random_similarity(9)));
  criteria::LengthCriterion length;
  search::SearchResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), length, {});
    one = search::make_strategy("greedy")->run(search::make_state(init.decompositions), length,
                                               {.max_steps = 4}, nullptr);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), length, {});
    two = search::make_strategy("greedy")->run(search::make_state(init.decompositions), length,
                                               {.max_steps = 4}, nullptr);
  }
  for (int k = 0; k < 2; ++k) EXPECT_EQ(one.best_surface(k).cycles, two.best_surface(k).cycles);
  EXPECT_EQ(one.best.total_cost, two.best.total_cost);
  // Weights scale each surface's share of the summed cost.
  const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), length, {});
  const search::SearchState w = search::make_state(init.decompositions, {1.0, 3.0});
  EXPECT_NEAR(w.total_cost,
              init.decompositions[0].total_cost + 3.0 * init.decompositions[1].total_cost, 1e-9);
  EXPECT_THROW(search::make_state(init.decompositions, {1.0}), InvalidInput);
  EXPECT_THROW(search::make_state(init.decompositions, {1.0, -2.0}), InvalidInput);
}

// The cycle matching term (SearchOptions::cycle_matching): corresponding
// cycles' costs, surface 1's scaled by the surfaces' initial cycle totals,
// are charged beyond 25 % of their mean, on top of the summed costs.
double matching_term(const std::vector<double>& a, const std::vector<double>& b, double scale) {
  double m = 0;
  for (std::size_t c = 0; c < a.size(); ++c) {
    const double y = b[c] / scale;
    m += std::max(0.0, std::abs(y - a[c]) - 0.25 * 0.5 * (a[c] + y));
  }
  return m;
}

double cycle_total(const pd::Decomposition& d) {
  double t = 0;
  for (double c : d.cycle_costs) t += c;
  return t;
}

TEST(Consistent, CycleMatchingChargesCorrespondingCyclesOfOtherProportions) {
  // A genus-3 chain and a copy stretched 3x along its length: the cycles
  // around the chain grow, those around the handles' arms do not.
  std::vector<mesh::TriangleMesh> ms;
  ms.push_back(asymmetric_surface(3, 3000));
  std::vector<Eigen::Vector3d> p = ms[0].positions();
  for (Eigen::Vector3d& x : p) x.x() *= 3;
  ms.push_back(mesh::TriangleMesh(std::move(p), ms[0].triangles()));
  criteria::LengthCriterion length;
  const ConsistentResult init = consistent_initial_decomposition(ptrs(ms), length, {});
  const pd::Decomposition &a = init.decompositions[0], &b = init.decompositions[1];
  const double scale = cycle_total(b) / cycle_total(a);
  const double initial_term = matching_term(a.cycle_costs, b.cycle_costs, scale);
  ASSERT_GT(initial_term, 0);  // the stretch changes the proportions
  // Step 0's total is the summed cost plus the term.
  const search::SearchResult none =
      search::make_strategy("greedy")->run(search::make_state(init.decompositions), length,
                                           {.max_steps = 0, .cycle_matching = 1}, nullptr);
  EXPECT_NEAR(none.best.total_cost, a.total_cost + b.total_cost + initial_term, 1e-9);
  // The search with the term ends with corresponding cycles closer in
  // proportion than the search without it.
  auto final_term = [&](const search::SearchResult& r) {
    return matching_term(r.best_surface(0).cycle_costs, r.best_surface(1).cycle_costs, scale);
  };
  const search::SearchResult plain = search::make_strategy("greedy")->run(
      search::make_state(init.decompositions), length, {.max_steps = 20}, nullptr);
  const search::SearchResult matched =
      search::make_strategy("greedy")->run(search::make_state(init.decompositions), length,
                                           {.max_steps = 20, .cycle_matching = 1}, nullptr);
  EXPECT_LE(final_term(matched), final_term(plain));
  EXPECT_NEAR(
      matched.best.total_cost,
      matched.best_surface(0).total_cost + matched.best_surface(1).total_cost + final_term(matched),
      1e-9);
  // A scaled copy has the same proportions: the term is 0 and changes nothing.
  std::vector<mesh::TriangleMesh> same;
  same.push_back(ms[0]);
  same.push_back(moved(ms[0], {.rotation = Eigen::Matrix3d::Identity(), .scale = 2.0}));
  const ConsistentResult init2 = consistent_initial_decomposition(ptrs(same), length, {});
  const search::SearchResult off = search::make_strategy("greedy")->run(
      search::make_state(init2.decompositions), length, {.max_steps = 20}, nullptr);
  const search::SearchResult on =
      search::make_strategy("greedy")->run(search::make_state(init2.decompositions), length,
                                           {.max_steps = 20, .cycle_matching = 1}, nullptr);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(off.best_surface(k).cycles, on.best_surface(k).cycles);
  search::SearchOptions bad;
  bad.cycle_matching = -1;
  EXPECT_FALSE(bad.is_valid(nullptr));
}

TEST(Consistent, WrittenCorrespondenceReproducesTheDecompositions) {
  const mesh::TriangleMesh a = asymmetric_surface(2, 2500);
  const mesh::TriangleMesh b = moved(asymmetric_surface(2, 3500), random_similarity(2));
  criteria::LengthCriterion length;
  const ConsistentResult first = consistent_initial_decomposition({&a, &b}, length, {});
  const nlohmann::json j = first.correspondence.to_json({"a", "b"});
  ConsistentOptions o;
  o.correspondence = Correspondence::from_json(nlohmann::json::parse(j.dump()));
  const ConsistentResult again = consistent_initial_decomposition({&a, &b}, length, o);
  EXPECT_EQ(again.correspondence.mode, "given");
  EXPECT_EQ(again.correspondence.pairing, first.correspondence.pairing);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(again.decompositions[k].cycles, first.decompositions[k].cycles) << "surface " << k;
    EXPECT_EQ(again.decompositions[k].pants, first.decompositions[k].pants);
  }
}

TEST(Consistent, BadInputsAreRejectedWithOneLine) {
  const mesh::TriangleMesh g2 = generated_surface(2, 1500), g3 = generated_surface(3, 1500);
  criteria::LengthCriterion length;
  try {
    consistent_initial_decomposition({&g2, &g3}, length, {});
    ADD_FAILURE() << "no error for different genus";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("surgery"), std::string::npos) << e.what();
  }
  EXPECT_THROW(consistent_initial_decomposition({&g2}, length, {}), InvalidInput);
  const mesh::TriangleMesh torus = generated_surface(1, 1500);
  EXPECT_THROW(consistent_initial_decomposition({&torus, &torus}, length, {}), InvalidInput);
  ConsistentOptions o;
  o.given_loops = {{{0, 1, 2}}, {}};
  EXPECT_THROW(consistent_initial_decomposition({&g2, &g2}, length, o), InvalidInput);
  ConsistentOptions c;
  c.correspondence = Correspondence{};
  EXPECT_THROW(consistent_initial_decomposition({&g2, &g2}, length, c), InvalidInput);
  EXPECT_THROW(Correspondence::from_json(nlohmann::json::array()), InvalidInput);
  EXPECT_THROW(parse_loop_transfer("sometimes"), InvalidInput);
}

}  // namespace
}  // namespace tailor::consistent
