// Reading mesh files (OFF, OBJ, PLY, STL) into a PolygonSoup. Readers only
// parse: they keep polygons as they are (no triangulation) and check indices,
// while geometric validation (NaN coordinates, manifoldness, ...) happens
// later. Every failure throws tailor::ReadError with one line
// "<path>: <problem>".
#pragma once

#include <string>

#include "framework/mesh/polygon_soup.h"

namespace tailor::io {

/// Reads a mesh, choosing the format by extension (.off .obj .ply .stl, any
/// case). For other extensions the content is sniffed (OFF header, "ply"
/// magic, ASCII or binary STL, OBJ "v " lines); otherwise throws ReadError
/// "unknown mesh format".
mesh::PolygonSoup read_mesh(const std::string& path);

/// OFF (also COFF, NOFF, STOFF, ... : extra per-vertex values and face colors
/// are ignored). One vertex per line; '#' comments anywhere.
mesh::PolygonSoup read_off(const std::string& path);
/// Wavefront OBJ: `v` and `f` (v, v/vt, v//vn, v/vt/vn; negative relative
/// indices; polygons). Other statements are ignored.
mesh::PolygonSoup read_obj(const std::string& path);
/// PLY in ascii, binary_little_endian or binary_big_endian: vertex x, y, z of
/// any numeric type and the face list `vertex_indices` (or `vertex_index`);
/// other elements and properties are skipped.
mesh::PolygonSoup read_ply(const std::string& path);
/// STL, ASCII or binary (decided by the size rule 84 + 50 n == file size).
/// Corners with exactly equal coordinates are welded into one vertex.
mesh::PolygonSoup read_stl(const std::string& path);

}  // namespace tailor::io
