// Writing a cross-surface map's outputs (see cmd_map.cpp), each file
// atomically: the per-vertex map in HDF5, the two remeshings as PLY and the
// metrics as JSON (metrics.json last).
#pragma once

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

/// Writes the map files into `dir` (which exists).
void write_map_outputs(const std::string& dir, const MapOutputNames& names,
                       const std::string& input_a, const std::string& input_b,
                       const mesh::TriangleMesh& a, const mesh::TriangleMesh& b,
                       const map::CrossMap& result, const map::CrossMapOptions& options,
                       double seconds);

}  // namespace tailor::apps
