// The raw result of reading a mesh file: points and polygons with unchecked
// indices. Readers produce it; validation turns it into a TriangleMesh.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tailor::mesh {

struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  /// Polygon f has the indices face_vertices[face_offsets[f] .. face_offsets[f+1]).
  /// Indices are 0-based and unchecked (may be out of range or negative).
  std::vector<std::int64_t> face_offsets{0};
  std::vector<std::int64_t> face_vertices;
  /// Which file this came from (used in error messages).
  std::string source;
  /// Per-vertex scalar attributes some formats carry (PLY: red, green, blue,
  /// alpha, u, v, s, t, texture_u, texture_v), in file order: one value per point.
  std::vector<std::string> vertex_property_names;
  std::vector<std::vector<double>> vertex_properties;
  /// The attribute called `name`, or nullptr.
  const std::vector<double>* vertex_property(const std::string& name) const {
    for (std::size_t i = 0; i < vertex_property_names.size(); ++i)
      if (vertex_property_names[i] == name) return &vertex_properties[i];
    return nullptr;
  }

  std::size_t n_faces() const { return face_offsets.size() - 1; }
  void add_face(const std::int64_t* begin, std::size_t count) {
    face_vertices.insert(face_vertices.end(), begin, begin + count);
    face_offsets.push_back(static_cast<std::int64_t>(face_vertices.size()));
  }
};

}  // namespace tailor::mesh
