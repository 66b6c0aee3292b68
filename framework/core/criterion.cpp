// Default cost of a cycle under a criterion: the sum of its edge weights.
#include "framework/core/criterion.h"

namespace tailor::criteria {

double Criterion::cycle_cost(const std::vector<Eigen::Vector3d>& p, const VertexFields& fields,
                             const std::vector<Index>& cycle) const {
  double cost = 0;
  for (std::size_t i = 0; i < cycle.size(); ++i)
    cost += weight(p, fields, cycle[i], cycle[(i + 1) % cycle.size()]);
  return cost;
}

}  // namespace tailor::criteria
