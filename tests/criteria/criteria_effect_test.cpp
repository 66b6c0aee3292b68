// The criteria move cycles where the paper says they should (§3.1),
// measured on real models: minima-rule cycles run through more concave
// regions (lower mean minimal principal curvature along the cycles) than
// length cycles; symmetry cycles run nearer the symmetry plane.
#include <cmath>

#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "criteria/curvature.h"
#include "criteria/symmetry.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/initial_decomposition.h"
#include "search/search.h"
#include "test_support.h"

namespace tailor::criteria {
namespace {

// Initial decomposition plus greedy search under the named criterion.
pd::Decomposition decompose(const mesh::TriangleMesh& m, const std::string& name,
                            const CriterionOptions& o = {}) {
  const auto criterion = make_criterion(name, o);
  const pd::Decomposition initial = pd::initial_decomposition(m, *criterion);
  return search::make_strategy("greedy")->run(initial, *criterion, {}, nullptr).best_surface();
}

// Mean of a per-input-vertex value over the cycles' vertices (vertices added
// by refinement have no value of their own and are skipped).
double mean_over_cycles(const pd::Decomposition& d, const std::vector<double>& value) {
  double sum = 0;
  long n = 0;
  for (const auto& c : d.cycles)
    for (pd::Index v : c)
      if (v < static_cast<pd::Index>(value.size())) {
        sum += value[v];
        ++n;
      }
  return n ? sum / n : 0;
}

TEST(CriteriaEffect, MinimaCyclesAreMoreConcave) {
  const auto dir = tailor::testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  for (const char* name : {"fertility.off", "hand_868_holes2.off"}) {
    SCOPED_TRACE(name);
    const mesh::TriangleMesh m = mesh::load_mesh((*dir / name).string());
    const PrincipalCurvatures k = principal_curvatures(m);
    const double along_length = mean_over_cycles(decompose(m, "length"), k.k_min);
    const double along_minima = mean_over_cycles(decompose(m, "minima"), k.k_min);
    std::cout << name << ": mean k_min along cycles: length " << along_length << ", minima "
              << along_minima << "\n";
    EXPECT_LT(along_minima, along_length);
  }
}

TEST(CriteriaEffect, SymmetryCyclesAreNearerThePlane) {
  const auto dir = tailor::testing::shared_models_dir();
  if (!dir) GTEST_SKIP() << "../shared/models not found";
  for (const char* name : {"fertility.off", "eight.off"}) {
    SCOPED_TRACE(name);
    const mesh::TriangleMesh m = mesh::load_mesh((*dir / name).string());
    const SymmetryPlane plane = estimate_symmetry_plane(m);
    std::vector<double> distance(m.n_vertices());
    for (pd::Index v = 0; v < m.n_vertices(); ++v)
      distance[v] = std::abs((m.position(v) - plane.point).dot(plane.normal));
    CriterionOptions o;
    o.symmetry_plane = std::array<double, 6>{plane.point.x(),  plane.point.y(),  plane.point.z(),
                                             plane.normal.x(), plane.normal.y(), plane.normal.z()};
    const double along_length = mean_over_cycles(decompose(m, "length"), distance);
    const double along_symmetry = mean_over_cycles(decompose(m, "symmetry", o), distance);
    std::cout << name << ": mean distance to the plane along cycles: length " << along_length
              << ", symmetry " << along_symmetry << "\n";
    EXPECT_LT(along_symmetry, along_length);
  }
}

}  // namespace
}  // namespace tailor::criteria
