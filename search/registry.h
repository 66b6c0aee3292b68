// The search-strategy registry: every strategy registers itself from its own
// source file with TAILOR_REGISTER_STRATEGY (name, one-line description,
// listing rank, its options as typed specs, factory from those options
// validated); make_strategy() and strategy_names() (search/search.h) read it,
// and the CLI derives its strategy flags from it. See docs/extending.md.
#pragma once

#include <functional>
#include <memory>

#include "framework/core/registry.h"
#include "search/search.h"

namespace tailor::search {

using StrategyFactory = std::function<std::unique_ptr<SearchStrategy>(const core::PluginOptions&)>;
using StrategyRegistry = core::Registry<StrategyFactory>;

}  // namespace tailor::search

/// In a strategy's .cpp, at namespace scope:
///   TAILOR_REGISTER_STRATEGY(.name = "mine", .description = "what it does",
///                            .rank = 100, .options = {{.key = "k", ...}},
///                            .make = [](const core::PluginOptions& o) {...});
#define TAILOR_REGISTER_STRATEGY(...) \
  TAILOR_REGISTER_PLUGIN(::tailor::search::StrategyRegistry, __VA_ARGS__)
