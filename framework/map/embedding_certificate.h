// A certificate that a flattening of a disk is an embedding onto its domain
// (issue: "a certificate of bijectivity in every output"). A flattening whose
// triangles are all counter-clockwise and whose boundary runs once around a
// simple closed curve is an embedding (a local homeomorphism of degree one),
// so its triangles cover the region inside the boundary exactly once: the
// summed unsigned area equals the signed area, which equals the area the
// boundary encloses. `overlap` is the relative excess of the unsigned area
// over the enclosed one (0 for an embedding; > 0 where triangles fold or the
// boundary winds twice). Two such embeddings of one domain compose into a
// bijection of the two half-patches.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "framework/mesh/triangle_mesh.h"

namespace tailor::map {

struct EmbeddingCertificate {
  double signed_area = 0, unsigned_area = 0;
  /// The area enclosed by the boundary polygon (counted once), 0 if it is
  /// not a simple polygon.
  double enclosed_area = 0;
  int folded = 0;                // triangles with signed area <= 0
  bool boundary_simple = false;  // the boundary polygon does not cross itself
  /// (unsigned - enclosed) / enclosed (1 when the boundary is not simple).
  double overlap = 1;
  bool embedding(double tolerance = 1e-9) const {
    return folded == 0 && boundary_simple && overlap <= tolerance;
  }
  nlohmann::json to_json() const;
};

/// \param boundary the boundary loop's vertices in order (counter-clockwise).
EmbeddingCertificate certify_embedding(const std::vector<std::array<mesh::Index, 3>>& triangles,
                                       const std::vector<Eigen::Vector2d>& uv,
                                       const std::vector<mesh::Index>& boundary);
inline EmbeddingCertificate certify_embedding(const mesh::TriangleMesh& mesh,
                                              const std::vector<Eigen::Vector2d>& uv,
                                              const std::vector<mesh::Index>& boundary) {
  return certify_embedding(mesh.triangles(), uv, boundary);
}

/// True when the closed polygon does not cross itself (non-adjacent edges
/// disjoint, adjacent ones meeting only at their shared vertex).
bool is_simple_polygon(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace tailor::map
