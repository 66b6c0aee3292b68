// The registry of built-in criteria.
#include "criteria/builtin.h"

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::criteria {

std::vector<std::string> criterion_names() { return {"length", "length2"}; }

std::unique_ptr<Criterion> make_criterion(const std::string& name) {
  if (name == "length") return std::make_unique<LengthCriterion>();
  if (name == "length2") return std::make_unique<SquaredLengthCriterion>();
  throw InvalidInput(fmt::format("unknown criterion '{}' (known: {})", name,
                                 fmt::join(criterion_names(), ", ")));
}

}  // namespace tailor::criteria
