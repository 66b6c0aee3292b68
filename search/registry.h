// The search-strategy registry: every strategy registers itself from its own
// source file with TAILOR_REGISTER_STRATEGY (name, one-line description,
// listing rank, factory); make_strategy() and strategy_names()
// (search/search.h) read it. See docs/extending.md.
#pragma once

#include <functional>
#include <memory>

#include "framework/core/registry.h"
#include "search/search.h"

namespace tailor::search {

using StrategyFactory = std::function<std::unique_ptr<SearchStrategy>()>;
using StrategyRegistry = core::Registry<StrategyFactory>;

}  // namespace tailor::search

/// In a strategy's .cpp, at namespace scope:
///   TAILOR_REGISTER_STRATEGY(.name = "mine", .description = "what it does",
///                            .rank = 100, .make = [] { return std::make_unique<Mine>(); });
#define TAILOR_REGISTER_STRATEGY(...) \
  TAILOR_REGISTER_PLUGIN(::tailor::search::StrategyRegistry, __VA_ARGS__)
