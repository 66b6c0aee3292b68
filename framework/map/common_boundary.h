// Gives two corresponding hexagons the same boundary points. Each hexagon's
// boundary vertices sit on the common domain's sides at their fractions
// along the side (arc length on A, the curve maps on B); with curved sides
// the two boundary polygons, inscribed in the same curves through different
// points, enclose slightly different regions, and the composed map is then
// not a bijection near the sides. Here every fraction of one hexagon's side
// that the other lacks is inserted into the other (a boundary edge split),
// and every boundary vertex of both gets its fraction in side_fraction, so
// both flattenings have the very same boundary polygon: two embeddings of one
// domain, whatever the layout.
#pragma once

#include "framework/map/hexagon.h"

namespace tailor::map {

/// Per side, the fractions of its vertices (side_fraction where set, else
/// the arc length along the side), from 0 at corner k to 1 at corner k + 1.
std::array<std::vector<double>, 6> side_fractions(const HexagonPatch& hex);

/// Inserts into each hexagon the side points of the other (new vertices have
/// to_dec and pants_vertex kInvalid) and sets side_fraction on every boundary
/// vertex of both. \pre a.labels == b.labels. Returns the number of inserted
/// vertices (both hexagons together).
int share_boundary_points(HexagonPatch& a, HexagonPatch& b);

}  // namespace tailor::map
