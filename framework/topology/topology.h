// Topological invariants of a triangle mesh: counts, Euler characteristic,
// boundary loops, genus, and whether a pants decomposition exists.
#pragma once

#include <string>
#include <vector>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::topology {

using mesh::Index;

/// Boundary loops of the mesh, each as its vertices in the order of the
/// boundary halfedges (the surface lies to the left), starting from the
/// smallest vertex id; loops are sorted by their first vertex.
std::vector<std::vector<Index>> boundary_loops(const mesh::TriangleMesh& mesh);

struct SurfaceType {
  int genus = 0;
  int boundaries = 0;
  /// Every orientable surface except sphere, disk, annulus and torus.
  bool admits_pants_decomposition() const { return 2 * genus + boundaries - 2 >= 1; }
  int n_cycles() const { return 3 * genus + boundaries - 3; }
  int n_pants() const { return 2 * genus + boundaries - 2; }
  /// "sphere", "disk", "annulus", "torus", or "(g, b) surface".
  std::string name() const;
  /// Why no decomposition exists (empty when one does).
  std::string why_no_decomposition() const;
};

struct Topology {
  Index vertices = 0, edges = 0, faces = 0;
  int euler_characteristic = 0;
  int components = 1;
  std::vector<std::vector<Index>> boundary_loops;
  std::vector<double> boundary_lengths;
  SurfaceType type;
};

/// \pre mesh is connected (as built by mesh::check_mesh).
Topology compute_topology(const mesh::TriangleMesh& mesh);

}  // namespace tailor::topology
