// The foldover-free untangling of the map smoothing (foldover_free.h,
// smoothing.h) where the answer is known: the energy of an isometric image,
// of its mirror and of a collapsed one; a grid mapped onto a bent copy of
// itself with a block of images mirrored (a fold cluster that no single-vertex
// move undoes) comes out with no flipped triangle and its boundary in place;
// an exact map is left as it is; images go back to given points where that
// keeps the map fold-free, and not where it would fold it.
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "framework/map/foldover_free.h"
#include "framework/map/map_metrics.h"
#include "framework/map/smoothing.h"
#include "framework/map/surface_normals.h"
#include "framework/map/triangle_locator.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {
namespace {

TEST(FoldoverEnergy, IsometryMirrorAndCollapse) {
  const Eigen::Vector3d e1(1, 0, 0), e2(0, 1, 0), n(0, 0, 1);
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const double eps = 1e-6;
  // Isometric: |J|^2 = 2, det = 1, so the term is area * 2 (area 1/2).
  EXPECT_NEAR(foldover_energy<double>(o, e1, e2, e1, e2, n, 1.0, eps), 1.0, 1e-9);
  // Scaled by 2 with scale 1/2: the same.
  EXPECT_NEAR(foldover_energy<double>(o, 2 * e1, 2 * e2, e1, e2, n, 0.5, eps), 1.0, 1e-9);
  // The mirror image (det = -1) costs far more, and so does a collapse.
  EXPECT_GT(foldover_energy<double>(o, e2, e1, e1, e2, n, 1.0, eps), 1e6);
  EXPECT_GT(foldover_energy<double>(o, 1e-3 * e1, 1e-3 * e2, e1, e2, n, 1.0, eps), 100);
  // Smooth through det = 0 for eps > 0: finite at a degenerate image.
  EXPECT_TRUE(std::isfinite(foldover_energy<double>(o, e1, 2 * e1, e1, e2, n, 1.0, 1e-2)));
}

// An n x n vertex grid on [0, 1]^2, bent (z = 0.3 sin(pi x)) when asked.
mesh::TriangleMesh grid(int n, bool bent) {
  std::vector<Eigen::Vector3d> p;
  std::vector<std::array<Index, 3>> t;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = i / (n - 1.0), y = j / (n - 1.0);
      p.emplace_back(x, y, bent ? 0.3 * std::sin(M_PI * x) : 0.0);
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const Index a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      t.push_back({a, b, d});
      t.push_back({a, d, c});
    }
  return mesh::TriangleMesh(p, t);
}

// The source grid (flat, or bent as the target) mapped vertex by vertex onto
// the bent grid.
struct GridMap {
  explicit GridMap(bool flat_source) : source(grid(16, !flat_source)) {
    for (const auto& x : image) face.push_back(locator.closest(x).at.face);
  }
  mesh::TriangleMesh source, target = grid(16, true);
  TriangleLocator locator{target.positions(), target.triangles()};
  SurfaceNormals normals{target.positions(), target.triangles()};
  std::vector<Eigen::Vector3d> image = target.positions();
  std::vector<Index> face;

  int flipped() const {
    return map_metrics(source.positions(), source.triangles(), image, face, target.positions(),
                       target.triangles())
        .flipped;
  }
  SmoothingStats smooth(const SmoothingOptions& options) {
    std::vector<char> movable(source.n_vertices(), 1);
    return smooth_map(source, movable, image, face, locator, normals,
                      mesh::mean_edge_length(target), 1.0, options);
  }
};

TEST(Untangling, UnfoldsAMirroredBlockOfImagesOnABentTarget) {
  GridMap map(true);
  // Mirror the images of a 6 x 6 block (columns 4..9, rows 5..10) about the
  // block's middle column: every triangle inside turns over, and so do the
  // ones along its sides.
  const int n = 16;
  for (int j = 5; j <= 10; ++j)
    for (int i = 4; i <= 9; ++i) {
      const LocatedPoint p = map.locator.closest(map.target.position(j * n + (13 - i)));
      map.image[j * n + i] = p.point;
      map.face[j * n + i] = p.at.face;
    }
  const std::vector<Eigen::Vector3d> start = map.image;
  const std::vector<Index> start_face = map.face;
  const int folded = map.flipped();
  ASSERT_GT(folded, 40);

  SmoothingOptions options;
  options.iterations = 1;  // one relaxation sweep, then the untangling
  const SmoothingStats stats = map.smooth(options);
  EXPECT_EQ(map.flipped(), 0);
  EXPECT_EQ(stats.flipped_after, 0);
  EXPECT_GT(stats.energy_rounds, 0) << "the single-vertex untangling alone should not suffice";
  for (Index v = 0; v < map.source.n_vertices(); ++v)
    if (map.source.is_boundary_vertex(v)) {
      EXPECT_EQ(map.image[v], start[v]) << "boundary vertex " << v << " moved";
    }

  // Without the energy stage the folds stay.
  map.image = start;
  map.face = start_face;
  options.untangle_rounds = 0;
  const SmoothingStats without = map.smooth(options);
  EXPECT_GT(without.flipped_after, 0);
  EXPECT_EQ(map.flipped(), without.flipped_after);
}

TEST(Untangling, LeavesAnExactMapAsItIs) {
  GridMap map(false);
  const std::vector<Eigen::Vector3d> start = map.image;
  SmoothingOptions options;
  const SmoothingStats stats = map.smooth(options);
  EXPECT_EQ(stats.flipped_before_energy, 0);
  EXPECT_EQ(stats.energy_rounds, 0);
  for (Index v = 0; v < map.source.n_vertices(); ++v)
    EXPECT_LT((map.image[v] - start[v]).norm(), 1e-12);
}

TEST(Untangling, ImagesGoHomeWhereThatKeepsTheMapFoldFree) {
  // The identity map of the bent grid with interior images pushed along x by
  // a third of an edge: the exact images as candidates bring them all back.
  GridMap map(false);
  const std::vector<Eigen::Vector3d> exact = map.image;
  const std::vector<Index> exact_face = map.face;
  std::vector<std::optional<LocatedPoint>> home(map.source.n_vertices());
  for (Index v = 0; v < map.source.n_vertices(); ++v) {
    home[v] = LocatedPoint{{exact_face[v], Eigen::Vector3d::Zero()}, exact[v], 0};
    if (map.source.is_boundary_vertex(v)) continue;
    const LocatedPoint p =
        map.locator.closest(Eigen::Vector3d(exact[v] + Eigen::Vector3d(0.02, 0, 0)));
    map.image[v] = p.point;
    map.face[v] = p.at.face;
  }
  ASSERT_EQ(map.flipped(), 0);
  // Every move is 0.02 long: all are longer than 0.01, none than 0.03.
  const std::vector<Eigen::Vector3d> pushed = map.image;
  const std::vector<Index> pushed_face = map.face;
  long long_moves = 0;
  const long moved = move_where_fold_free(map.source, home, map.image, map.face, map.locator,
                                          map.normals, 1.0, 4.0, 3, 0.01, &long_moves);
  EXPECT_GT(moved, 0);
  EXPECT_EQ(long_moves, moved);
  std::vector<Eigen::Vector3d> again = pushed;
  std::vector<Index> again_face = pushed_face;
  long longer = 0;
  EXPECT_EQ(move_where_fold_free(map.source, home, again, again_face, map.locator, map.normals, 1.0,
                                 4.0, 3, 0.03, &longer),
            moved);
  EXPECT_EQ(longer, 0);
  for (Index v = 0; v < map.source.n_vertices(); ++v)
    EXPECT_LT((map.image[v] - exact[v]).norm(), 1e-12) << v;
  // A candidate that would fold the map is refused: one vertex sent across
  // its neighbours.
  const int n = 16;
  const Index v = 7 * n + 7;
  home.assign(map.source.n_vertices(), std::nullopt);
  const LocatedPoint across = map.locator.closest(map.target.position(7 * n + 10));
  home[v] = across;
  EXPECT_EQ(move_where_fold_free(map.source, home, map.image, map.face, map.locator, map.normals,
                                 1.0, 1e9, 1),
            0);
  EXPECT_EQ(map.image[v], exact[v]);
  EXPECT_EQ(map.flipped(), 0);
}

}  // namespace
}  // namespace tailor::map
