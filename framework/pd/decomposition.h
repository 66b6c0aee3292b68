// A pants decomposition of a (refined) mesh: its cycles, costs, the pants
// with their three ordered boundary slots, and the patch of every face.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framework/core/cow_array.h"
#include "framework/core/criterion.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::pd {

using mesh::Index;

/// One boundary slot of a pants: a side of a cycle, or an original boundary.
struct BoundaryRef {
  int cycle = -1;     // index into Decomposition::cycles, or -1
  int side = 0;       // +1: the pants lies left of the cycle's direction, -1: right
  int boundary = -1;  // index of an original boundary loop, or -1
  bool is_cycle() const { return cycle >= 0; }
  bool operator==(const BoundaryRef&) const = default;
  auto operator<=>(const BoundaryRef&) const = default;
};

struct Pants {
  std::array<BoundaryRef, 3> slots;
  bool operator==(const Pants&) const = default;
};

struct Decomposition {
  // The mesh the cycles index into: the input, possibly refined (appended vertices).
  // The mesh arrays are copy-on-write chunks (core/cow_array.h): a search
  // state shares with its parent the chunks its move left unchanged.
  core::CowArray<Eigen::Vector3d> positions;
  core::CowArray<std::array<Index, 3>> triangles;
  /// The criterion's per-vertex fields for every position (empty if none).
  criteria::VertexFields fields;  // the criterion's per-vertex fields (may be empty)
  Index input_vertices = 0;       // vertices of the input; the rest were added by refinement
  int genus = 0;
  int boundaries = 0;
  std::vector<std::vector<Index>> boundary_loops;  // original boundaries, base ids
  std::vector<std::vector<Index>> cycles;          // closed loops, first vertex not repeated
  std::vector<double> cycle_costs;
  double total_cost = 0;
  std::string criterion;
  std::vector<Pants> pants;
  core::CowArray<int> face_patch;  // pants index of every face
  /// Cached twin table of (positions, triangles) so moves can rebuild the
  /// mesh without re-pairing halfedges; empty = not cached.
  core::CowArray<Index> opposite;
  std::vector<std::pair<std::string, double>> timings;  // seconds per phase

  Index refined_vertices() const { return static_cast<Index>(positions.size()) - input_vertices; }
};

}  // namespace tailor::pd
