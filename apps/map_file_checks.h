// Checked reading of a cross-surface map's files (the .h5 and metrics.json
// that `tailor map` writes) for its readers (view, morph, validate): every
// dataset has one row per source vertex, every face index lies on the target
// mesh (or is -1: unmapped), every coordinate is finite, and the metrics are
// numbers, so a tampered or stale file is refused with one line instead of
// being indexed out of range, drawn from NaN or shown as markup.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/io/hdf5_file.h"

namespace tailor::apps {

/// One direction of a map (group "a_to_b" or "b_to_a"): per source vertex the
/// target face (-1: unmapped), barycentric coordinates and position.
struct MapDirection {
  std::vector<std::int32_t> face;
  std::vector<double> barycentric;  // 3 per vertex
  std::vector<double> position;     // 3 per vertex
};

/// "" when every face index is -1 or in 0..target_faces-1, else the first
/// bad one ("vertex 17 has face 123456, outside -1..5311").
std::string map_face_problem(const std::vector<std::int32_t>& face, std::int64_t target_faces);

/// "" when every value of `xyz` (3 per vertex) is finite, else the first
/// that is not ("vertex 4 has the value nan ..."). With `face` given, the
/// values of unmapped vertices (face -1) are not checked.
std::string map_value_problem(const std::vector<double>& xyz,
                              const std::vector<std::int32_t>& face);

/// The map file schema this tailor writes and the oldest it reads.
inline constexpr const char* kMapSchema = "tailor-map";
inline constexpr std::int64_t kMapSchemaVersion = 2, kOldestMapSchemaVersion = 1;

/// The counts of the two mapped meshes, in the file's order (a, then b).
struct MapMeshCounts {
  std::int64_t vertices_a = 0, faces_a = 0, vertices_b = 0, faces_b = 0;
};

/// Checks the root attributes of the map file at `path`: "schema" is
/// kMapSchema, "schema_version" an integer in kOldestMapSchemaVersion ..
/// kMapSchemaVersion, and "vertices_a", "vertices_b", "faces_a", "faces_b"
/// (each where the file records it; the vertex counts always) equal the
/// meshes' counts. Every reader calls it before reading a dataset.
/// \throw ReadError "<path>: ..." (one line) on the first mismatch.
void check_map_header(const io::H5Reader& h5, const std::string& path, const MapMeshCounts& meshes);

/// Reads `group` of the map file at `path`, checked against the meshes:
/// source_vertices rows in each dataset (3 columns for barycentric and
/// position), face indices as map_face_problem, and finite positions (of
/// every vertex) and barycentric coordinates (of mapped vertices): NaN or inf
/// is refused. With `with_barycentric` false that dataset is not read (nor
/// checked).
/// \throw ReadError "<path>: <group>/...: <problem> (the meshes changed since the map was made?)".
MapDirection read_map_direction(const io::H5Reader& h5, const std::string& path,
                                const std::string& group, std::int64_t source_vertices,
                                std::int64_t target_faces, bool with_barycentric = true);

/// Whether every value under each direction's "metrics" (and its
/// "round_trip_mean") of a map's metrics.json is a number (or null, for a
/// value that was not finite): a string there is refused. `why` names the
/// first offending key.
bool metrics_are_numeric(const nlohmann::json& metrics, std::string* why);

}  // namespace tailor::apps
