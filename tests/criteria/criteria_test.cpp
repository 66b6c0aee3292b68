// Tests of the geometric criteria (minima rule, symmetry, combined), the
// symmetry-plane estimate and the registry with its options.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "criteria/builtin.h"
#include "criteria/combined.h"
#include "criteria/minima.h"
#include "criteria/symmetry.h"
#include "framework/core/error.h"
#include "pd/pd_test_support.h"

namespace tailor::criteria {
namespace {

using mesh::Index;
using mesh::TriangleMesh;

// Each undirected edge once.
template <class F>
void for_each_edge(const TriangleMesh& m, F&& f) {
  for (Index h = 0; h < m.n_halfedges(); ++h)
    if (m.is_boundary_halfedge(h) || m.tail(h) < m.head(h)) f(m.tail(h), m.head(h));
}

Eigen::Vector3d bbox_center(const TriangleMesh& m) {
  Eigen::Vector3d lo = m.position(0), hi = lo;
  for (const auto& p : m.positions()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

double angle_degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 /
         std::numbers::pi;
}

TEST(Criteria, DefaultOptionsAreValid) {
  EXPECT_TRUE(CriterionOptions{}.is_valid(nullptr));
  EXPECT_TRUE(SymmetryEstimateOptions{}.is_valid(nullptr));
}

TEST(Criteria, RegistryKnowsAllNamesAndKeepsTheOldCallForm) {
  // The built-ins first, in their rank order (plugins such as the tests'
  // examples, rank 100, come after them).
  const std::vector<std::string> names = criterion_names();
  ASSERT_GE(names.size(), 5u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 5),
            (std::vector<std::string>{"length", "length2", "minima", "symmetry", "combined"}));
  for (const std::string& n : names) EXPECT_EQ(make_criterion(n)->name(), n);
  const std::string plain = "length";
  EXPECT_EQ(make_criterion(plain)->name(), "length");
  LengthCriterion length;
  EXPECT_EQ(length.edge_weight({0, 0, 0}, {3, 4, 0}, {}, {}), 5.0);
}

TEST(Criteria, RegistryErrorsAreInvalidInput) {
  EXPECT_THROW(make_criterion("curvy"), InvalidInput);
  try {
    make_criterion("curvy");
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("curvy"), std::string::npos);
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  EXPECT_THROW(
      make_criterion("symmetry",
                     CriterionOptions{.symmetry_plane = std::array<double, 6>{1, 2, 3, 0, 0, 0}}),
      InvalidInput);
  EXPECT_THROW(make_criterion("combined", CriterionOptions{.alpha_m = -1}), InvalidInput);
  EXPECT_THROW(make_criterion("combined", CriterionOptions{.alpha_s = -0.5}), InvalidInput);
  EXPECT_THROW(make_criterion("minima", CriterionOptions{.field_floor = 0}), InvalidInput);
  EXPECT_THROW(make_criterion("minima", CriterionOptions{.field_floor = 1.5}), InvalidInput);
  EXPECT_THROW(make_criterion("combined", CriterionOptions{.alpha_m = std::nan("")}), InvalidInput);
  EXPECT_THROW(make_criterion("combined", CriterionOptions{.alpha_m = 200, .field_floor = 1e-6}),
               InvalidInput);
  EXPECT_THROW(make_criterion("length", CriterionOptions{.alpha_m = -1}),
               InvalidInput);  // options always checked
  EXPECT_THROW(SymmetryCriterion({.symmetry_plane = std::array<double, 6>{}}), InvalidInput);
  std::string why;
  EXPECT_FALSE(
      (CriterionOptions{.symmetry_plane = std::array<double, 6>{0, 0, 0, 0, 0, 0}}.is_valid(&why)));
  EXPECT_NE(why.find("normal"), std::string::npos);
}

TEST(Criteria, OptionsJsonRoundTrip) {
  const CriterionOptions a{.alpha_m = 2.5,
                           .alpha_s = 0,
                           .symmetry_plane = std::array<double, 6>{1, 2, 3, 0, 0, 2},
                           .field_floor = 0.1};
  const CriterionOptions b = CriterionOptions::from_json(nlohmann::json::parse(a.to_json().dump()));
  EXPECT_EQ(b.alpha_m, a.alpha_m);
  EXPECT_EQ(b.alpha_s, a.alpha_s);
  EXPECT_EQ(b.field_floor, a.field_floor);
  ASSERT_TRUE(b.symmetry_plane.has_value());
  EXPECT_EQ(*b.symmetry_plane, *a.symmetry_plane);
  EXPECT_EQ(b.to_json(), a.to_json());

  const CriterionOptions d = CriterionOptions::from_json(CriterionOptions{}.to_json());
  EXPECT_FALSE(d.symmetry_plane.has_value());
  EXPECT_EQ(d.to_json(), CriterionOptions{}.to_json());
  // Missing keys keep defaults.
  const CriterionOptions e =
      CriterionOptions::from_json(nlohmann::json::parse(R"({"alpha_s": 3})"));
  EXPECT_EQ(e.alpha_s, 3);
  EXPECT_EQ(e.alpha_m, 1);
  EXPECT_EQ(e.field_floor, 0.05);

  for (const char* bad :
       {R"({"alpha": 1})", R"({"alpha_m": "x"})", R"({"symmetry_plane": [1, 2, 3]})",
        R"({"symmetry_plane": [1, 2, 3, 4, 5, "6"]})", R"([1])"})
    EXPECT_THROW(CriterionOptions::from_json(nlohmann::json::parse(bad)), InvalidInput) << bad;
}

TEST(Criteria, WeightsPositiveAndFiniteOnEveryEdge) {
  const std::vector<TriangleMesh> meshes = {
      testing::generated_surface(3, 3000), testing::sphere(3),
      testing::with_holes(testing::generated_surface(2, 2000), 2)};
  for (const TriangleMesh& m : meshes) {
    for (const std::string& name : criterion_names()) {
      const auto c = make_criterion(name, CriterionOptions{.alpha_m = 2, .alpha_s = 1.5});
      const VertexFields fields = c->vertex_fields(m);
      ASSERT_TRUE(fields.empty() || fields.size() == std::size_t(m.n_vertices())) << name;
      // The criterion's own layout: field_count() values per vertex.
      if (!fields.empty()) {
        EXPECT_EQ(fields.count(), c->field_count()) << name;
      }
      for (double x : fields.values()) ASSERT_TRUE(x >= 0.05 && x <= 1) << name << " field " << x;
      Index edges = 0;
      for_each_edge(m, [&](Index a, Index b) {
        const double w = c->weight(m.positions(), fields, a, b);
        ASSERT_TRUE(w > 0 && std::isfinite(w)) << name << " edge " << a << "-" << b << ": " << w;
        // The built-ins' field factors are at most 1 (the examples of
        // tests/extending are other weights).
        if (name != "length2" && name.rfind("example-", 0) != 0) {
          ASSERT_LE(w, m.edge_length(a, b) * (1 + 1e-12)) << name;
        }
        ++edges;
      });
      EXPECT_EQ(edges, m.n_edges());
      // Missing fields still give positive weights.
      EXPECT_GT(c->weight(m.positions(), {}, m.triangle(0)[0], m.triangle(0)[1]), 0) << name;
    }
  }
}

TEST(Criteria, MinimaFieldLowerOnInnerEquator) {
  // The genus-1 generator is a plain torus, R = 3, r = 1, axis z, centred at 0:
  // inner equator k_min = -1/2 (saddle), outer k_min = +1/4.
  const TriangleMesh m = testing::generated_surface(1, 4000);
  const MinimaCriterion c;
  const VertexFields f = c.vertex_fields(m);
  ASSERT_EQ(f.count(), 1);  // minima: {r}
  double inner_max = 0, outer_min = 1;
  int n_inner = 0, n_outer = 0;
  for (Index v = 0; v < m.n_vertices(); ++v) {
    const Eigen::Vector3d& p = m.position(v);
    if (std::abs(p.z()) > 0.15) continue;
    const double rho = std::hypot(p.x(), p.y());
    if (rho < 2.05) {
      inner_max = std::max(inner_max, f[v][0]);
      ++n_inner;
    } else if (rho > 3.95) {
      outer_min = std::min(outer_min, f[v][0]);
      ++n_outer;
    }
  }
  ASSERT_GT(n_inner, 10);
  ASSERT_GT(n_outer, 10);
  EXPECT_LT(inner_max, 0.25);
  EXPECT_GT(outer_min, 0.6);
  // Hence a cut around the tube is cheaper at the inner equator.
  const auto config = nlohmann::json::parse(c.config_json());
  EXPECT_EQ(config["name"], "minima");
  EXPECT_LT(config["curvature"]["stddev"].get<double>(), 1.0);
  EXPECT_GT(config["curvature"]["stddev"].get<double>(), 0.1);
}

TEST(Criteria, MinimaFieldOfConstantCurvatureIsUniform) {
  const MinimaField f = minima_field({0.5, 0.5, 0.5}, 0.05);
  for (double r : f.r) EXPECT_EQ(r, 0.5);
  EXPECT_TRUE(minima_field({}, 0.05).r.empty());
}

// Issue 31: a normal whose plain norm overflows (1e308, 1e308, 0) or
// underflows (1e-320, 0, 0) normalised to zero (every distance 0) or was refused;
// it is normalised without overflow (a zero normal stays refused, above).
TEST(Criteria, SymmetryPlaneNormalsOfExtremeSizeKeepTheirDirection) {
  const TriangleMesh m = testing::generated_surface(3, 3000);
  const Eigen::Vector3d c = bbox_center(m);
  const SymmetryCriterion plain(
      {.symmetry_plane = std::array<double, 6>{c.x(), c.y(), c.z(), 1, 1, 0}});
  for (const auto& normal :
       {std::array<double, 3>{1e308, 1e308, 0}, std::array<double, 3>{-1e308, -1e308, 0},
        std::array<double, 3>{1e-320, 1e-320, 0}}) {
    const CriterionOptions o{.symmetry_plane = std::array<double, 6>{c.x(), c.y(), c.z(), normal[0],
                                                                     normal[1], normal[2]}};
    std::string why;
    ASSERT_TRUE(o.is_valid(&why)) << why;
    const VertexFields f = SymmetryCriterion(o).vertex_fields(m), g = plain.vertex_fields(m);
    for (Index v = 0; v < m.n_vertices(); v += 97) EXPECT_NEAR(f[v][0], g[v][0], 1e-12) << v;
  }
}

TEST(Criteria, SymmetryFieldZeroOnPlaneOneFarAway) {
  const TriangleMesh m = testing::generated_surface(3, 3000);
  const Eigen::Vector3d c = bbox_center(m);
  const SymmetryCriterion crit(
      {.symmetry_plane = std::array<double, 6>{c.x(), c.y(), c.z(), -2, 0, 0}});
  const VertexFields f = crit.vertex_fields(m);
  ASSERT_EQ(f.count(), 1);  // symmetry: {d}
  double x_max = 0;
  for (const auto& p : m.positions()) x_max = std::max(x_max, std::abs(p.x() - c.x()));
  for (Index v = 0; v < m.n_vertices(); ++v) {
    const double dx = std::abs(m.position(v).x() - c.x());
    const double d = f[v][0];
    EXPECT_NEAR(d, std::max(0.05, dx / x_max), 1e-12);
    if (dx < 0.02 * x_max) {
      EXPECT_LE(d, 0.05 + 1e-12);
    }
    if (dx > 0.98 * x_max) {
      EXPECT_GT(d, 0.97);
    }
  }
  // An edge crossing the plane is cheaper than an equally long one far away.
  // (symmetry's layout: {d})
  const std::array<double, 1> on_plane{0.05}, away{1.0};
  const double near = crit.edge_weight({0, 0, 0}, {1, 0, 0}, on_plane, on_plane);
  const double far = crit.edge_weight({0, 0, 0}, {1, 0, 0}, away, away);
  EXPECT_NEAR(near, 0.05, 1e-12);
  EXPECT_NEAR(far, 1.0, 1e-12);
  const auto config = nlohmann::json::parse(crit.config_json());
  EXPECT_EQ(config["plane"]["source"], "given");
  EXPECT_NEAR(config["plane"]["normal"][0].get<double>(), -1, 1e-12);
}

// The generated chain of tori is symmetric about the planes through its
// centre normal to x (mirror of the chain), y and z (each torus and tube).
void expect_true_symmetry_plane(const TriangleMesh& m, const SymmetryPlane& plane,
                                const Eigen::Matrix3d& frame, const Eigen::Vector3d& centre) {
  double best = 180;
  for (int i = 0; i < 3; ++i) best = std::min(best, angle_degrees(plane.normal, frame.col(i)));
  EXPECT_LT(best, 2.0);
  EXPECT_NEAR(std::abs((plane.point - centre).dot(plane.normal)), 0, 0.02);
  EXPECT_LT(plane.mirror_score, 0.005);
  EXPECT_LT(mirror_score(m, plane.point, plane.normal), 0.005);
}

TEST(Criteria, EstimatedPlaneIsATrueSymmetryPlane) {
  for (int genus : {2, 3}) {
    const TriangleMesh m = testing::generated_surface(genus, 3000);
    const SymmetryPlane plane = estimate_symmetry_plane(m);
    EXPECT_TRUE(plane.estimated);
    expect_true_symmetry_plane(m, plane, Eigen::Matrix3d::Identity(), bbox_center(m));
    // Ties between exact symmetries go to the largest axis: the chain's mirror.
    EXPECT_LT(angle_degrees(plane.normal, Eigen::Vector3d::UnitX()), 2.0) << "genus " << genus;
    // A plane that is no symmetry scores far worse.
    const Eigen::Vector3d tilted = Eigen::Vector3d(1, 1, 0).normalized();
    EXPECT_GT(mirror_score(m, bbox_center(m), tilted), 0.05);
  }
}

TEST(Criteria, EstimatedPlaneFollowsARigidMotion) {
  const TriangleMesh base = testing::generated_surface(2, 3000);
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
  const Eigen::Vector3d shift(5, -3, 2);
  std::vector<Eigen::Vector3d> p = base.positions();
  for (auto& q : p) q = rot * q + shift;
  const TriangleMesh m(p, base.triangles());
  const SymmetryPlane plane = estimate_symmetry_plane(m);
  expect_true_symmetry_plane(m, plane, rot, rot * bbox_center(base) + shift);
  EXPECT_LT(angle_degrees(plane.normal, rot.col(0)), 2.0);
}

TEST(Criteria, GivenAndEstimatedPlanesAgree) {
  const TriangleMesh m = testing::generated_surface(3, 3000);
  const Eigen::Vector3d c = bbox_center(m);
  const SymmetryCriterion given(
      {.symmetry_plane = std::array<double, 6>{c.x(), c.y(), c.z(), 1, 0, 0}});
  const SymmetryCriterion estimated;
  EXPECT_TRUE(
      nlohmann::json::parse(estimated.config_json())["plane"].is_null());  // not yet estimated
  const auto fg = given.vertex_fields(m), fe = estimated.vertex_fields(m);
  ASSERT_EQ(fg.size(), fe.size());
  for (std::size_t v = 0; v < fg.size(); ++v) EXPECT_NEAR(fg[v][0], fe[v][0], 0.02);
  const auto config = nlohmann::json::parse(estimated.config_json());
  EXPECT_EQ(config["name"], "symmetry");
  EXPECT_EQ(config["plane"]["source"], "estimated");
  EXPECT_TRUE(config["options"]["symmetry_plane"].is_null());
  const Eigen::Vector3d n(config["plane"]["normal"][0].get<double>(),
                          config["plane"]["normal"][1].get<double>(),
                          config["plane"]["normal"][2].get<double>());
  EXPECT_LT(angle_degrees(n, Eigen::Vector3d::UnitX()), 2.0);
  EXPECT_GT(n.x(), 0);  // canonical sign
}

TEST(Criteria, CombinedReducesToItsTerms) {
  const TriangleMesh m = testing::generated_surface(2, 2000);
  const Eigen::Vector3d c = bbox_center(m);
  const std::array<double, 6> plane{c.x(), c.y(), c.z(), 1, 0, 0};
  const LengthCriterion length;
  const CombinedCriterion none({.alpha_m = 0, .alpha_s = 0});
  const CombinedCriterion minima_only({.alpha_m = 1, .alpha_s = 0});
  const CombinedCriterion symmetry_only({.alpha_m = 0, .alpha_s = 1, .symmetry_plane = plane});
  const CombinedCriterion both({.alpha_m = 2, .alpha_s = 0.5, .symmetry_plane = plane});
  const MinimaCriterion minima;
  const SymmetryCriterion symmetry({.symmetry_plane = plane});
  EXPECT_EQ(none.field_count(), 0);
  EXPECT_EQ(both.field_count(), 2);  // combined: {r, d}
  EXPECT_EQ(both.vertex_fields(m).count(), 2);
  const auto f0 = none.vertex_fields(m), fm = minima_only.vertex_fields(m),
             fs = symmetry_only.vertex_fields(m), fb = both.vertex_fields(m),
             gm = minima.vertex_fields(m), gs = symmetry.vertex_fields(m);
  for_each_edge(m, [&](Index a, Index b) {
    const double l = length.weight(m.positions(), {}, a, b);
    EXPECT_EQ(none.weight(m.positions(), f0, a, b), l);
    EXPECT_DOUBLE_EQ(minima_only.weight(m.positions(), fm, a, b),
                     minima.weight(m.positions(), gm, a, b));
    EXPECT_DOUBLE_EQ(symmetry_only.weight(m.positions(), fs, a, b),
                     symmetry.weight(m.positions(), gs, a, b));
    const double rm = 0.5 * (gm[a][0] + gm[b][0]);
    const double ds = 0.5 * (gs[a][0] + gs[b][0]);
    EXPECT_NEAR(both.weight(m.positions(), fb, a, b), l * rm * rm * std::sqrt(ds), 1e-12 * l);
  });
  EXPECT_TRUE(nlohmann::json::parse(none.config_json())["plane"].is_null());
  const auto config = nlohmann::json::parse(both.config_json());
  EXPECT_EQ(config["options"]["alpha_m"], 2);
  EXPECT_EQ(config["plane"]["source"], "given");
}

}  // namespace
}  // namespace tailor::criteria
