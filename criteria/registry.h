// The criteria registry: every criterion registers itself from its own
// source file with TAILOR_REGISTER_CRITERION (name, one-line description,
// listing rank, its options as typed specs, factory from those options
// validated); make_criterion() and criterion_names() (criteria/builtin.h)
// read it, and the CLI derives its criterion flags from it. See
// docs/extending.md.
#pragma once

#include <functional>
#include <memory>

#include "criteria/builtin.h"
#include "framework/core/registry.h"

namespace tailor::criteria {

using CriterionFactory = std::function<std::unique_ptr<Criterion>(const core::PluginOptions&)>;
using CriterionRegistry = core::Registry<CriterionFactory>;

}  // namespace tailor::criteria

/// In a criterion's .cpp, at namespace scope:
///   TAILOR_REGISTER_CRITERION(.name = "mine", .description = "what it prefers",
///                             .rank = 100, .options = {{.key = "k", ...}},
///                             .make = [](const core::PluginOptions& o) {...});
#define TAILOR_REGISTER_CRITERION(...) \
  TAILOR_REGISTER_PLUGIN(::tailor::criteria::CriterionRegistry, __VA_ARGS__)
