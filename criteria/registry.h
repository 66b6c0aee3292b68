// The criteria registry: every criterion registers itself from its own
// source file with TAILOR_REGISTER_CRITERION (name, one-line description,
// listing rank, factory from the shared CriterionOptions); make_criterion()
// and criterion_names() (criteria/builtin.h) read it. See docs/extending.md.
#pragma once

#include <functional>
#include <memory>

#include "criteria/builtin.h"
#include "framework/core/registry.h"

namespace tailor::criteria {

using CriterionFactory = std::function<std::unique_ptr<Criterion>(const CriterionOptions&)>;
using CriterionRegistry = core::Registry<CriterionFactory>;

}  // namespace tailor::criteria

/// In a criterion's .cpp, at namespace scope:
///   TAILOR_REGISTER_CRITERION(.name = "mine", .description = "what it prefers",
///                             .rank = 100, .make = [](const CriterionOptions& o) {...});
#define TAILOR_REGISTER_CRITERION(...) \
  TAILOR_REGISTER_PLUGIN(::tailor::criteria::CriterionRegistry, __VA_ARGS__)
