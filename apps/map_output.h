// Writing a cross-surface map's outputs (see cmd_map.cpp), each file
// atomically: the per-vertex map in HDF5, the two remeshings as PLY and the
// metrics as JSON (metrics.json last).
#pragma once

#include <array>
#include <string>

#include "framework/map/cross_map.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::apps {

struct MapOutputNames {
  std::string a, b;            // the surfaces' names (input stems, made distinct)
  std::string map_file;        // map_<a>_to_<b>.h5
  std::string a_on_b, b_on_a;  // <a>_on_<b>.ply, <b>_on_<a>.ply
};
MapOutputNames map_output_names(const std::string& input_a, const std::string& input_b);

/// One surface of a map: its input file and the mesh whose vertices are
/// mapped (the input's, or its refinement: the input's vertices first).
struct MappedSurface {
  std::string input;
  const mesh::TriangleMesh* mesh = nullptr;
  mesh::Index input_vertices = 0;
  std::string mesh_file;  // where a refined mesh is written; empty = the input
};

/// Writes the map files into `dir` (which exists), and each refined mesh.
void write_map_outputs(const std::string& dir, const MapOutputNames& names,
                       const std::array<MappedSurface, 2>& surfaces, const map::CrossMap& result,
                       const map::CrossMapOptions& options, double seconds);

}  // namespace tailor::apps
