// Writing a mesh in the format its file name asks for (see mesh_output.h).
#include "apps/mesh_output.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/io/write_mesh.h"

namespace tailor::apps {

void write_mesh_by_extension(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                             const std::vector<std::array<mesh::Index, 3>>& triangles) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".off")
    io::write_off(path, positions, triangles);
  else if (ext == ".obj")
    io::write_obj(path, positions, triangles);
  else if (ext == ".ply")
    io::write_ply(path, positions, triangles);
  else
    throw InvalidInput(
        fmt::format("{}: unknown output format '{}' (use .off, .obj or .ply)", path, ext));
}

}  // namespace tailor::apps
