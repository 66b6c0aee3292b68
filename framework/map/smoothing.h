// Global smoothing of a cross-surface map (paper §5.3): vertices near the
// cycles, where the per-pants maps meet, are moved to the harmonic average of
// their neighbours' images, measured in a local flattening of the target
// around the image (its tangent plane), and projected back onto the target.
// A move is kept only if no triangle of the vertex's one-ring is flipped
// afterwards (its image chord facing against the target's normals) and the
// one-ring's symmetric Dirichlet energy goes down (the paper keeps every
// fold-free move; this also leaves an exact map exact), so vertices may
// migrate across cycles without folding the map. Then an
// untangling pass moves the corners of any flipped triangle (and their
// neighbours) by the same averages, keeping a move when it removes flips;
// the clusters left are untangled by the foldover-free energy
// (foldover_free.h). move_where_fold_free() brings images to given points
// (where the other direction sends them home) where that folds nothing.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/map/surface_normals.h"
#include "framework/map/triangle_locator.h"

namespace tailor::map {

struct SmoothingOptions {
  int iterations = 20;  // sweeps; 0 = no smoothing
  int band = 2;         // rings around the cycles that move (0 = cycle vertices only, as the paper)
  double tolerance = 1e-3;   // stop when no image moves more than this times the mean target edge
  int untangle_rounds = 60;  // per phase, of the foldover-free energy around flips left (0 = off)
  int untangle_iterations = 200;  // L-BFGS iterations per round
  /// Passes at most that bring each direction's images back to where the
  /// other direction sends them home (where fold-free), after both are
  /// smoothed; they stop early once a pass moves fewer than 0.1 % of the
  /// vertices by over 0.05 target edges. Each pass brings the two directions
  /// closer to inverses: 3holes / genus3 round trips 1.33 / 1.73 % after 2
  /// passes, 1.18 / 1.67 % after 8.
  int consistency_passes = 8;
};

struct SmoothingStats {
  int sweeps = 0;
  long moves = 0;
  long rejected = 0;         // moves that would have flipped a triangle
  double last_max_move = 0;  // in mean target edge lengths
  int candidates = 0;
  int flipped_before_untangling = 0;  // image triangles flipped after the relaxation
  int untangle_sweeps = 0;
  long untangle_moves = 0;
  int flipped_before_energy = 0;  // flipped after that, before the energy untangling
  int energy_rounds = 0;
  long energy_moves = 0;
  int flipped_after = 0;
  long consistency_moves = 0;      // images brought back home (see consistency_passes)
  int consistency_passes_run = 0;  // passes run (at most SmoothingOptions::consistency_passes)
  nlohmann::json to_json() const;
};

/// \param source the mesh whose vertices are mapped
/// \param movable which vertices may move (see movable_band())
/// \param image per source vertex: its position on the target (updated)
/// \param image_face per source vertex: its face in `target` (updated)
/// \param target locator over the target's triangles, `target_normals` its
///        normals (the flip test of map_metrics())
/// \param target_scale sqrt(source area / target area): distortion is measured
///        with the target scaled to the source's size
/// \param pinned (optional) vertices that never move, the untangling's either
///        (surgery centres and landmarks, which sit on their partners)
SmoothingStats smooth_map(const mesh::TriangleMesh& source, const std::vector<char>& movable,
                          std::vector<Eigen::Vector3d>& image, std::vector<Index>& image_face,
                          const TriangleLocator& target, const SurfaceNormals& target_normals,
                          double target_mean_edge, double target_scale,
                          const SmoothingOptions& options,
                          const std::vector<char>* pinned = nullptr);

/// Moves the image of every vertex that has a candidate (the point of the
/// target where the other direction's map sends it back to itself) there,
/// when that adds no flipped triangle to its one-ring and raises the
/// one-ring's symmetric Dirichlet energy at most `max_energy_ratio` times;
/// `sweeps` Gauss-Seidel sweeps. Boundary vertices stay. Returns the moves,
/// and adds to `*long_moves` (when not null) those longer than `long_move`.
long move_where_fold_free(const mesh::TriangleMesh& source,
                          const std::vector<std::optional<LocatedPoint>>& candidate,
                          std::vector<Eigen::Vector3d>& image, std::vector<Index>& image_face,
                          const TriangleLocator& target, const SurfaceNormals& target_normals,
                          double target_scale, double max_energy_ratio, int sweeps,
                          double long_move = 0, long* long_moves = nullptr);

/// The vertices within `band` rings of the given seed vertices, minus the
/// `fixed` ones (original boundaries, which must stay on the boundary).
std::vector<char> movable_band(const mesh::TriangleMesh& mesh, const std::vector<Index>& seeds,
                               const std::vector<char>& fixed, int band);

}  // namespace tailor::map
