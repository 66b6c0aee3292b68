// Validation of raw mesh input: turns a PolygonSoup into a manifold,
// consistently oriented TriangleMesh, or says exactly what is wrong.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "framework/mesh/polygon_soup.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::mesh {

struct MeshCheckOptions {
  /// Keep only the connected component with the most faces instead of
  /// rejecting a mesh with several components.
  bool keep_largest_component = false;
  /// Flip faces to a consistent orientation instead of rejecting a
  /// consistently orientable mesh whose faces disagree.
  bool reorient = false;
};

struct MeshProblem {
  std::string kind;     // stable key, e.g. "non_manifold_edge", "nan_coordinate"
  std::string message;  // one line for the user
};

struct MeshCheckResult {
  /// Set when no error was found.
  std::optional<TriangleMesh> mesh;
  std::vector<MeshProblem> errors;
  std::vector<MeshProblem> warnings;
  /// Counts of the input as read (before triangulation / removals).
  std::int64_t input_vertices = 0;
  std::int64_t input_faces = 0;
  /// Number of connected components of the input (by shared vertices).
  int components = 0;
  /// For each vertex of `mesh`, its index in the input soup.
  std::vector<Index> input_vertex_of;

  bool ok() const { return mesh.has_value(); }
  /// The first error's message prefixed by the source, or "" when ok.
  std::string first_error() const;
};

/// Checks a soup and builds the mesh: index range, NaN/inf coordinates,
/// repeated vertices in a face, non-manifold edges and vertices, orientation
/// and orientability, connected components; warns about zero-area faces,
/// duplicate positions and unreferenced vertices (which are dropped).
/// Polygons are fan-triangulated.
MeshCheckResult check_mesh(const PolygonSoup& soup, const MeshCheckOptions& options = {});

/// Reads a file and checks it. \throw ReadError when the file cannot be read,
/// InvalidInput (with the first problem) when it is unusable.
TriangleMesh load_mesh(const std::string& path, const MeshCheckOptions& options = {},
                       std::vector<MeshProblem>* warnings = nullptr);

}  // namespace tailor::mesh
