// Writing a mesh in the format its file name asks for.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::apps {

/// Writes .off, .obj or .ply (binary); \throw InvalidInput for other extensions.
void write_mesh_by_extension(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                             const std::vector<std::array<mesh::Index, 3>>& triangles);

}  // namespace tailor::apps
