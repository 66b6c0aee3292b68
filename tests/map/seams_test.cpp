// Tests of the seams that slice a pants into two hexagons (map/seams.h): the
// harmonic functions they are steered by, on surfaces with known answers.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "criteria/builtin.h"
#include "framework/core/error.h"
#include "framework/map/hexagon.h"
#include "framework/map/map_metrics.h"
#include "framework/map/pants_patch.h"
#include "framework/map/seams.h"
#include "framework/pd/initial_decomposition.h"
#include "pd/pd_test_support.h"

namespace tailor::map {
namespace {

constexpr double kPi = std::numbers::pi;

// A planar annulus 1 <= r <= 2 on a polar grid: rings x sectors vertices,
// vertex (i, j) at radius 1 + i / (rings - 1), angle 2 pi j / sectors.
struct Annulus {
  mesh::TriangleMesh mesh;
  int rings = 0, sectors = 0;
  Index at(int i, int j) const { return i * sectors + (j % sectors); }
};

Annulus annulus(int rings, int sectors) {
  Annulus a;
  a.rings = rings;
  a.sectors = sectors;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double r = 1.0 + static_cast<double>(i) / (rings - 1);
      const double t = 2 * kPi * j / sectors;
      p.emplace_back(r * std::cos(t), r * std::sin(t), 0.0);
    }
  std::vector<std::array<Index, 3>> t;
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < sectors; ++j) {  // counter-clockwise seen from +z
      t.push_back({a.at(i, j), a.at(i, j + 1), a.at(i + 1, j + 1)});
      t.push_back({a.at(i, j), a.at(i + 1, j + 1), a.at(i + 1, j)});
    }
  a.mesh = mesh::TriangleMesh(std::move(p), std::move(t));
  return a;
}

TEST(AcrossSeamHarmonic, IsTheAngleOnAnAnnulusCutAlongARay) {
  // Cut along the ray at angle 0 (from the inner to the outer circle), the
  // harmonic function with values 0 and 1 on the banks and no flux through
  // the circles is the angle / 2 pi, measured from the bank it is 0 on.
  const Annulus a = annulus(9, 96);
  std::vector<Index> ray;
  for (int i = 0; i < a.rings; ++i) ray.push_back(a.at(i, 0));
  const std::vector<double> phi = across_seam_harmonic(a.mesh, ray);
  ASSERT_EQ(phi.size(), static_cast<std::size_t>(a.mesh.n_vertices()));
  // Which bank is 0 depends on the ray's direction: find out at one vertex.
  const bool ccw_from_zero = phi[a.at(4, 1)] < 0.5;
  double worst = 0;
  for (int i = 0; i < a.rings; ++i)
    for (int j = 1; j < a.sectors; ++j) {
      const double angle = static_cast<double>(j) / a.sectors;
      const double expected = ccw_from_zero ? angle : 1.0 - angle;
      worst = std::max(worst, std::abs(phi[a.at(i, j)] - expected));
    }
  // The grid's diagonals all lean one way, so the discrete solution is the
  // angle only up to a discretization error (9e-4 here).
  EXPECT_LT(worst, 3e-3);
  for (int i = 0; i < a.rings; ++i) EXPECT_EQ(phi[a.at(i, 0)], 0.0) << "the seam's own vertices";

  // The banks' offsets: exactly the corners at the ray on its right bank.
  const std::vector<double> offset = right_bank_offsets(a.mesh, ray);
  int right = 0;
  for (Index f = 0; f < a.mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (offset[3 * f + c] != 0) {
        ++right;
        EXPECT_EQ(a.mesh.triangle(f)[c] % a.sectors, 0) << "an offset corner off the ray";
      }
  EXPECT_GT(right, 0);
  EXPECT_THROW(across_seam_harmonic(a.mesh, {a.at(0, 0), a.at(2, 0)}), AlgorithmError)
      << "not a path of edges";
}

TEST(StreamFunction, IsTheAngleWhereTheFlowIsRadial) {
  // An annulus's flow from the inner to the outer circle is radial, its
  // stream function the angle. With a short cut as `third` (a slit along
  // the ray at angle pi, where the stream function is 1/2), the level 1/2
  // is that ray, and the values jump by 1 across the cut at angle 0.
  const Annulus a = annulus(9, 96);
  std::vector<Index> cut, slit;
  for (int i = 0; i < a.rings; ++i) cut.push_back(a.at(i, 0));
  // Fixing the ray at pi to 0 pins the function's constant; the stream
  // function is then the angle / 2 pi - 1/2 on one branch.
  for (int i = 0; i < a.rings; ++i) slit.push_back(a.at(i, a.sectors / 2));
  const std::vector<double> psi = stream_function(a.mesh, cut, slit);
  double worst = 0;
  const bool ccw = psi[a.at(4, a.sectors / 2 + 1)] > 0;
  for (int i = 0; i < a.rings; ++i)
    for (int j = 1; j < a.sectors; ++j) {
      const double angle = static_cast<double>(j) / a.sectors - 0.5;
      worst = std::max(worst, std::abs(psi[a.at(i, j)] - (ccw ? angle : -angle)));
    }
  EXPECT_LT(worst, 3e-3);
}

TEST(FreeSeams, CutAMirrorSymmetricPantsIntoItsTwoMirrorHalves) {
  // The generated chain of tori is symmetric under z -> -z, and so is each
  // end torus's pants (two copies of a meridian and the neck, all cut by the
  // plane z = 0). The seams must lie in that plane, and the two hexagons be
  // mirror images. Plain shortest seams do not: on the outer side of the
  // tube the shortest path leaves the plane for one flank (15K against 5K
  // faces on the Table 1 chain).
  const mesh::TriangleMesh m = testing::generated_surface(2, 8000);
  criteria::LengthCriterion length;
  const pd::Decomposition dec = pd::initial_decomposition(m, length);
  const mesh::TriangleMesh dm(dec.positions.to_vector(), dec.triangles.to_vector());
  const CurveSet curves = decomposition_curves(dec, dm);
  std::vector<PantsPatch> pants = extract_pants(dec, dm, curves);
  ASSERT_EQ(pants.size(), 2u);
  double minor = 0;  // the tube's radius: the chain's half thickness
  for (Index v = 0; v < dm.n_vertices(); ++v) minor = std::max(minor, std::abs(dm.position(v).z()));
  for (PantsPatch& p : pants) {
    SCOPED_TRACE("pants " + std::to_string(p.pants));
    split_boundary_chords(p);
    const Seams seams = free_seams(p);
    for (int s = 0; s < 3; ++s)
      for (Index v : seams[s])
        EXPECT_LT(std::abs(p.mesh.position(v).z()), 0.05 * minor)
            << "seam " << s << " off the plane";
    const std::array<HexagonPatch, 2> halves = slice_pants(p, seams);
    const double a0 = surface_area(halves[0].mesh.positions(), halves[0].mesh.triangles());
    const double a1 = surface_area(halves[1].mesh.positions(), halves[1].mesh.triangles());
    EXPECT_NEAR(a0 / a1, 1.0, 0.02) << "the halves are mirror images";
  }
}

}  // namespace
}  // namespace tailor::map
