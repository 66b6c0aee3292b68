// Built-in criteria (length, length2) and the registry that builds criteria by name.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/core/criterion.h"

namespace tailor::criteria {

/// Euclidean edge length.
class LengthCriterion final : public Criterion {
 public:
  std::string name() const override { return "length"; }
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, const VertexField&,
                     const VertexField&) const override {
    return (pa - pb).norm();
  }
};

/// Squared edge length (the paper's sigma_l).
class SquaredLengthCriterion final : public Criterion {
 public:
  std::string name() const override { return "length2"; }
  double edge_weight(const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, const VertexField&,
                     const VertexField&) const override {
    return (pa - pb).squaredNorm();
  }
};

/// Builds a built-in criterion by name. \throw InvalidInput for unknown names.
std::unique_ptr<Criterion> make_criterion(const std::string& name);
/// Names of the built-in criteria.
std::vector<std::string> criterion_names();

}  // namespace tailor::criteria
