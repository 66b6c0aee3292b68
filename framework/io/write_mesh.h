// Writing triangle meshes (OFF, OBJ, PLY with optional per-face labels and
// colors) and closed polylines (OBJ `l` lines). Doubles are written with the
// shortest representation that reads back exactly. All writers are atomic
// (see atomic_file.h) and throw std::runtime_error("cannot write <path>: ...")
// on failure, including inconsistent input (indices out of range, label or
// color arrays of the wrong length).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::io {

void write_off(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::array<mesh::Index, 3>>& triangles);

void write_obj(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::array<mesh::Index, 3>>& triangles);

/// Per-vertex attributes for write_ply: colour channels (red, green, blue,
/// alpha) are written as uchar (rounded, clamped to 0..255), others as float.
struct PlyVertexAttributes {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // per attribute, one value per vertex
};

/// PLY with double x, y, z and `list uchar int vertex_indices`; optionally an
/// `int label` and `uchar red, green, blue` per face, and vertex attributes.
/// Binary data is in the host byte order, which the header declares; or ascii.
void write_ply(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::array<mesh::Index, 3>>& triangles,
               const std::vector<int>* face_labels = nullptr,
               const std::vector<std::array<std::uint8_t, 3>>* face_colors = nullptr,
               bool binary = true, const PlyVertexAttributes* vertex_attributes = nullptr);

/// Closed polylines as OBJ: only the vertices the loops use (renumbered in
/// order of first use) and one `l` line per loop with its first vertex
/// repeated at the end.
void write_polylines_obj(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<std::vector<mesh::Index>>& closed_loops);

}  // namespace tailor::io
