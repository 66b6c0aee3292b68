// Shared options of `decompose` and `consistent` (see run_options.h).
#include "apps/run_options.h"

#include <algorithm>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <omp.h>

#include "criteria/registry.h"
#include "framework/core/error.h"
#include "framework/io/json_file.h"
#include "search/registry.h"

namespace tailor::apps {

namespace {

// One flag per option key of a registry's plugins (shared by the plugins
// that declare it), with help from the spec.
template <class Registry>
void add_plugin_flags(CLI::App* sub, RunOptions& o, const Registry& registry, const char* kind) {
  for (const auto& shared : registry.shared_options()) {
    const core::OptionSpec& s = shared.spec;
    std::string owners;
    for (const auto& n : shared.owners) owners += (owners.empty() ? "" : ", ") + n;
    const std::string def = s.default_value.is_null()
                                ? "unset"
                                : (s.default_value.is_string() ? s.default_value.get<std::string>()
                                                               : s.default_value.dump());
    const char* type = s.kind == core::OptionSpec::Kind::Integer   ? "INT"
                       : s.kind == core::OptionSpec::Kind::Number  ? "FLOAT"
                       : s.kind == core::OptionSpec::Kind::Numbers ? "FLOAT,..."
                                                                   : "NAME";
    sub->add_option(s.flag(), o.plugin_flags[s.key],
                    fmt::format("{} ({} {}; {}, default {})", s.description, kind, owners,
                                s.kind_text(), def))
        ->type_name(type);
  }
}

// The options `name` declares: from `base` (a file's object; keys of other
// plugins of the registry are dropped, unknown ones refused), then the flags.
template <class Registry>
nlohmann::json plugin_options(const RunOptions& o, const CLI::App& app, const Registry& registry,
                              const std::string& kind, const std::string& name,
                              const nlohmann::json& base) {
  const auto* entry = &registry.get(name, kind);
  const auto shared = registry.shared_options();
  auto declared = [&](const std::string& key) {
    return std::any_of(entry->options.begin(), entry->options.end(),
                       [&](const core::OptionSpec& s) { return s.key == key; });
  };
  nlohmann::json given = nlohmann::json::object();
  for (const auto& item : base.items()) {
    const std::string key = item.key();  // a named copy: the lambdas below capture it
    const nlohmann::json& value = item.value();
    if (declared(key)) {
      given[key] = value;
    } else if (std::none_of(shared.begin(), shared.end(),
                            [&](const auto& x) { return x.spec.key == key; })) {
      std::string known;
      for (const auto& x : shared) known += (known.empty() ? "" : ", ") + x.spec.key;
      throw InvalidInput(fmt::format("{} options: unknown key '{}' (known: {})", kind, key, known));
    }
  }
  for (const auto& x : shared) {
    const core::OptionSpec& s = x.spec;
    if (app.count(s.flag()) == 0) continue;
    const nlohmann::json value = s.parse(o.plugin_flags.at(s.key));  // a bad value is an error
    if (!declared(s.key)) {
      std::string owners;
      for (const auto& n : x.owners) owners += (owners.empty() ? "" : ", ") + n;
      if (!o.quiet)
        std::cerr << "warning: " << s.flag() << " is not an option of " << kind << " '" << name
                  << "' (it is of " << owners << "); ignored\n";
      continue;
    }
    given[s.key] = value;
  }
  // Validated, with the defaults filled in (what the run records).
  return core::PluginOptions(fmt::format("{} '{}'", kind, name), entry->options, given).to_json();
}

}  // namespace

void add_run_options(CLI::App* sub, RunOptions& o) {
  // Choices, help and the plugins' own flags come from the registries
  // (criteria/registry.h, search/registry.h).
  sub->add_option("--criterion", o.criterion,
                  "Criterion: " + criteria::CriterionRegistry::instance().help())
      ->capture_default_str();
  sub->add_option("--criterion-config", o.criterion_config,
                  "JSON file with criterion options (any criterion's keys; the chosen one's are "
                  "used); flags override it");
  add_plugin_flags(sub, o, criteria::CriterionRegistry::instance(), "criterion");
  sub->add_option("--search", o.search,
                  "Search strategy: " + search::StrategyRegistry::instance().help())
      ->capture_default_str();
  auto& so = o.search_options;
  sub->add_option("--max-steps", so.max_steps,
                  "Accepted moves of a chain at most (greedy, lookahead, beam's tail)")
      ->capture_default_str();
  sub->add_option("--time-limit", so.time_limit, "Seconds of search at most (0 = no limit)")
      ->capture_default_str();
  add_plugin_flags(sub, o, search::StrategyRegistry::instance(), "search");
  sub->add_option("--incremental", o.incremental,
                  "Incremental search: on (moves whose pants the last move left unchanged keep "
                  "their result) | off (every move evaluated from every state; the same search, "
                  "slower)")
      ->capture_default_str();
  sub->add_option("--log", o.log_path, "Trajectory log (HDF5); default DIR/trajectory.h5");
  sub->add_flag("--no-log", o.no_log, "Do not write a trajectory log");
  sub->add_flag("--profile", o.profile,
                "Also write DIR/profile.h5: one row per kernel call (graph nodes, cut points, "
                "searches, settled nodes, route, seconds); the per-phase counters are always in "
                "decomposition.json and the log");
  sub->add_option("--kernel", o.kernel, "Shortest-path-across-a-cut kernel: fast | reference")
      ->capture_default_str();
  sub->add_option("--pairing", o.pairing,
                  "Which two boundaries Algorithm 1 joins next: nearest (smallest estimated new "
                  "cycle, balanced) | order (fixed order) | "
                  "cheapest (the pair whose new cycle is cheapest)")
      ->capture_default_str();
  sub->add_option("--pairing-candidates", o.pairing_candidates,
                  "With --pairing cheapest: nearest boundaries tried per boundary (0 = all pairs)")
      ->capture_default_str();
  sub->add_option("--cut-roots", o.cut_roots,
                  "Tree-cotree roots per cut-system cycle still to find, for up to 24 cycles per "
                  "round (0 = all vertices: exact shortest, one cycle per round, slow)")
      ->capture_default_str();
  sub->add_option("--surgery", o.surgery_file,
                  "JSON surgery points (vertex ids or xyz) and pairs: punch holes, pair them "
                  "(paper 2.5); or auto:N, N holes in all: landmarks (--landmarks) first, the "
                  "rest at geodesic extremities (tips), matched across surfaces after "
                  "alignment; see docs/consistent.md");
  sub->add_flag("--largest-component", o.largest_component,
                "Keep only the largest connected component");
  sub->add_flag("--reorient", o.reorient, "Fix inconsistent face orientation");
  sub->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_flag("-q,--quiet", o.quiet, "No progress output");
}

nlohmann::json criterion_options(const RunOptions& o, const CLI::App& app) {
  nlohmann::json base = nlohmann::json::object();
  if (!o.criterion_config.empty()) {
    base = io::read_json_file(o.criterion_config, "criterion configuration");
    if (!base.is_object())
      throw InvalidInput(fmt::format("{}: criterion options must be a JSON object, got {}",
                                     o.criterion_config, io::json_excerpt(base)));
  }
  return plugin_options(o, app, criteria::CriterionRegistry::instance(), "criterion", o.criterion,
                        base);
}

nlohmann::json strategy_options(const RunOptions& o, const CLI::App& app) {
  return plugin_options(o, app, search::StrategyRegistry::instance(), "search", o.search,
                        nlohmann::json::object());
}

bool parse_on_off(const std::string& value, const std::string& flag) {
  if (value != "on" && value != "off")
    throw InvalidInput(fmt::format("{} must be on or off, not '{}'", flag, value));
  return value == "on";
}

search::SearchOptions search_options(const RunOptions& o) {
  search::SearchOptions s = o.search_options;
  s.kernel = pd::parse_kernel(o.kernel);
  s.incremental = parse_on_off(o.incremental, "--incremental");
  std::string why;
  if (!s.is_valid(&why)) throw InvalidInput(why);
  return s;
}

pd::InitialDecompositionOptions initial_options(const RunOptions& o) {
  pd::InitialDecompositionOptions opts;
  opts.kernel = pd::parse_kernel(o.kernel);
  opts.pairing = pd::parse_pairing(o.pairing);
  opts.pairing_candidates = o.pairing_candidates;
  opts.cut_system.roots = o.cut_roots;
  std::string why;
  if (!opts.is_valid(&why)) throw InvalidInput(why);
  return opts;
}

nlohmann::json run_config(const RunOptions& o, const criteria::Criterion& criterion,
                          const nlohmann::json& criterion_options,
                          const nlohmann::json& strategy_options,
                          const search::SearchOptions& sopts) {
  return {{"criterion", o.criterion},
          {"criterion_options", criterion_options},
          {"criterion_config",
           io::parse_json(criterion.config_json(), "the criterion's configuration")},
          {"search", o.search},
          {"search_options", strategy_options},
          {"max_steps", sopts.max_steps},
          {"time_limit", sopts.time_limit},
          {"incremental", sopts.incremental},
          {"kernel", o.kernel},
          {"pairing", o.pairing},
          {"pairing_candidates", o.pairing_candidates},
          {"cut_roots", o.cut_roots},
          {"threads", o.threads},
          {"surgery", o.surgery_file},
          {"largest_component", o.largest_component},
          {"reorient", o.reorient}};
}

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads <= 0) return nullptr;
  omp_set_num_threads(threads);  // the data-parallel (OpenMP) loops follow --threads too
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               threads);
}

}  // namespace tailor::apps
