// A pants sliced along its three seams is two topological hexagons (paper
// §5.1, Fig. 12): each has the six corners where seams meet boundaries and
// six sides, alternately a boundary arc and a seam. Corners are labelled by
// seam and end (2 s + e: seam s, end e = 0 on slot s, 1 on slot s + 1), so
// the hexagons of corresponding pants on two surfaces are matched by their
// label sequences and their corners correspond one to one.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/map/pants_patch.h"
#include "framework/map/seams.h"

namespace tailor::map {

struct HexagonPatch : Patch {
  /// Corners counter-clockwise (the patch on the left), starting at label 0.
  std::array<Index, 6> corners{};
  std::array<int, 6> labels{};
  /// Side k: its vertices from corner k to corner k + 1, both included.
  std::array<std::vector<Index>, 6> sides;
  /// Per vertex: its vertex in the pants patch (kInvalid if added here).
  std::vector<Index> pants_vertex;
  /// Per boundary vertex, optionally: its position along its side as a
  /// fraction (0 at corner k, 1 at corner k + 1). Where unset (NaN or empty)
  /// the side's own arc length decides. Surface B's boundary arcs use it to
  /// follow the curve maps, so that both pants at a cycle agree.
  std::vector<double> side_fraction;
  std::array<double, 6> side_lengths() const;
};

/// Cuts the pants along the seams. \throw AlgorithmError unless this gives
/// two disks with six corners each.
std::array<HexagonPatch, 2> slice_pants(const PantsPatch& pants, const Seams& seams);

/// Corner layouts on the plane (counter-clockwise, on the unit circle).
enum class HexagonLayout { Regular, ArcLength, Optimized };
HexagonLayout parse_hexagon_layout(const std::string& name);  // \throw InvalidInput
std::string to_string(HexagonLayout layout);
inline constexpr std::array<HexagonLayout, 3> kAllHexagonLayouts = {
    HexagonLayout::Regular, HexagonLayout::ArcLength, HexagonLayout::Optimized};

using Corners = std::array<Eigen::Vector2d, 6>;
/// Regular hexagon inscribed in the unit circle.
Corners regular_corners();
/// The paper's rule: central angles proportional to the side lengths, here
/// the mean of the two surfaces' length fractions.
Corners arc_length_corners(const std::array<double, 6>& lengths_a,
                           const std::array<double, 6>& lengths_b);
/// True when the hexagon's sides do not cross and it turns counter-clockwise.
bool is_simple_ccw(const Corners& corners);

/// A hexagon whose sides may bow: side k is the quadratic Bezier curve from
/// corner k through control point k to corner k + 1, a point at parameter s
/// being (1-s)^2 C_k + 2 s (1-s) P_k + s^2 C_k+1 (straight, with s its arc
/// length fraction, when P_k is the side's midpoint). Still linear in all
/// twelve points, so the flattening basis has twelve columns.
struct HexagonShape {
  Corners corners{};
  Corners controls{};
};
/// Straight sides: every control point at its side's midpoint.
HexagonShape straight_shape(const Corners& corners);
/// The closed outline, `samples` points per side (corner k first).
std::vector<Eigen::Vector2d> outline(const HexagonShape& shape, int samples = 16);
/// True when the sampled outline does not cross itself and turns counter-clockwise.
bool is_simple_ccw(const HexagonShape& shape);

}  // namespace tailor::map
