// The minima-rule criterion (paper section 3.1): cuts are cheap along
// concave regions, i.e. where the minimal principal curvature is strongly
// negative. Field and weight formulas below and in docs/criteria.md.
#pragma once

#include <string>
#include <vector>

#include "criteria/builtin.h"
#include "framework/core/criterion.h"

namespace tailor::criteria {

struct MinimaField {
  /// Per vertex, in [floor, 1): r = clamp(1 / (1 + exp(-z)), floor, 1) with
  /// z = (k_min - mean) / stddev.
  std::vector<double> r;
  /// Mean and (population) standard deviation of k_min over all vertices,
  /// 1/(mesh length unit). When stddev is 0 (or tiny against the
  /// curvature's magnitude), z = 0 and r = 1/2 everywhere.
  double mean = 0, stddev = 0;
};

/// Normalizes minimal curvatures into the minima-rule field (formula at
/// MinimaField::r). \pre 0 < floor <= 1.
MinimaField minima_field(const std::vector<double>& k_min, double floor);

/// The `minima` criterion itself is FieldCriterion with exponents (1, 0),
/// declared in criteria/combined.h.

}  // namespace tailor::criteria
