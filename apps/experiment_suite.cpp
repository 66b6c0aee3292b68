// Suite reading, checking and expansion into jobs (see experiment_suite.h).
#include "apps/experiment_suite.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "criteria/builtin.h"
#include "criteria/registry.h"
#include "framework/core/error.h"
#include "framework/generate/genus_surface.h"
#include "framework/io/json_file.h"
#include "framework/io/write_mesh.h"
#include "search/registry.h"
#include "search/search.h"
#include "search/sha256.h"

namespace tailor::apps {

namespace fs = std::filesystem;

namespace {

// A suite's problems: every one counted, the first kShownProblems kept (a
// suite of 10^6 bad generated models is 11 lines, not 10^6). A problem said
// in the same words as the one before or as one shown (e.g. one bad value
// in a model list that expands to several models) is said once.
constexpr std::size_t kShownProblems = 10;
class Problems {
 public:
  void push_back(std::string p) {
    if (p == last_ || std::find(shown_.begin(), shown_.end(), p) != shown_.end()) return;
    last_ = p;
    if (shown_.size() < kShownProblems) shown_.push_back(std::move(p));
    ++count_;
  }
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  const std::vector<std::string>& shown() const { return shown_; }

 private:
  std::vector<std::string> shown_;
  std::string last_;
  std::size_t count_ = 0;
};

// a x b, saturating at UINT64_MAX (a grid's product may overflow).
std::uint64_t times(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  return a > std::numeric_limits<std::uint64_t>::max() / b
             ? std::numeric_limits<std::uint64_t>::max()
             : a * b;
}
std::uint64_t plus(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

// The number of combinations of a {key: value or [values]} object's lists
// (only the keys counted by `counted`), without forming them.
template <class Counted>
std::uint64_t product_size(const nlohmann::json& g, Counted counted) {
  std::uint64_t n = 1;
  for (const auto& [k, v] : g.items())
    if (counted(k)) n = times(n, v.is_array() ? v.size() : 1);
  return n;
}

struct KeyInfo {
  std::string flag;
  enum Kind { Name, Integer, Number } kind;
  std::vector<std::string> names;  // allowed values for Name
  bool map_only = false;           // a `tailor map` option
  bool multi_only = false;         // a `consistent` / `map` option
  // A plugin's own option: "criterion" or "search", and the plugins that
  // declare it (a job passes it only when its plugin is one of them).
  std::string plugin_kind;
  std::vector<std::string> owners;
};

const std::vector<std::string>& commands() {
  static const std::vector<std::string> c = {"decompose", "consistent", "map"};
  return c;
}

// The plugins' own options (criteria, strategies) as suite keys, derived from
// their registrations; `owner` records which plugins declare each one.
template <class Registry>
void add_plugin_keys(std::map<std::string, KeyInfo>& k, const Registry& registry,
                     const std::string& kind) {
  for (const auto& shared : registry.shared_options()) {
    const core::OptionSpec& s = shared.spec;
    KeyInfo info{s.flag(), KeyInfo::Number, {}};
    if (s.kind == core::OptionSpec::Kind::Integer) info.kind = KeyInfo::Integer;
    if (s.kind == core::OptionSpec::Kind::Name) {
      info.kind = KeyInfo::Name;
      info.names = s.choices;
    }
    if (s.kind == core::OptionSpec::Kind::Numbers) continue;  // not a suite key (yet)
    info.plugin_kind = kind;
    info.owners = shared.owners;
    k[s.key] = info;
  }
}

const std::map<std::string, KeyInfo>& keys() {
  static const std::map<std::string, KeyInfo> k = [] {
    std::map<std::string, KeyInfo> k = {
        {"criterion", {"--criterion", KeyInfo::Name, criteria::criterion_names()}},
        {"search", {"--search", KeyInfo::Name, search::strategy_names()}},
        {"kernel", {"--kernel", KeyInfo::Name, {"fast", "reference"}}},
        {"pairing", {"--pairing", KeyInfo::Name, {"nearest", "order", "cheapest"}}},
        {"pairing_candidates", {"--pairing-candidates", KeyInfo::Integer, {}}},
        {"cut_roots", {"--cut-roots", KeyInfo::Integer, {}}},
        {"max_steps", {"--max-steps", KeyInfo::Integer, {}}},
        {"time_limit", {"--time-limit", KeyInfo::Number, {}}},
        {"incremental", {"--incremental", KeyInfo::Name, {"on", "off"}}},
        {"loop_transfer",
         {"--loop-transfer", KeyInfo::Name, {"auto", "always", "never"}, false, true}},
        {"arc_guide", {"--arc-guide", KeyInfo::Name, {"auto", "always", "never"}, false, true}},
        {"match_resolution", {"--match-resolution", KeyInfo::Name, {"on", "off"}, false, true}},
        {"hexagon", {"--hexagon", KeyInfo::Name, {"regular", "arc-length", "optimized"}, true}},
        {"hexagon_sides", {"--hexagon-sides", KeyInfo::Name, {"curved", "straight"}, true}},
        {"interior",
         {"--interior", KeyInfo::Name, {"auto", "harmonic", "symmetric-dirichlet"}, true}},
        {"hexagon_iterations", {"--hexagon-iterations", KeyInfo::Integer, {}, true}},
        {"composed_iterations", {"--composed-iterations", KeyInfo::Integer, {}, true}},
        {"curve_anchor", {"--curve-anchor", KeyInfo::Name, {"alignment", "seams"}, true}},
        {"seams", {"--seams", KeyInfo::Name, {"auto", "surface", "shortest", "disk"}, true}},
        {"smooth_iterations", {"--smooth-iterations", KeyInfo::Integer, {}, true}},
        {"smooth_band", {"--smooth-band", KeyInfo::Integer, {}, true}},
        {"untangle_rounds", {"--untangle-rounds", KeyInfo::Integer, {}, true}},
        {"map_mesh", {"--map-mesh", KeyInfo::Name, {"auto", "input"}, true}},
    };
    add_plugin_keys(k, criteria::CriterionRegistry::instance(), "criterion");
    add_plugin_keys(k, search::StrategyRegistry::instance(), "search");
    return k;
  }();
  return k;
}

std::string value_string(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// "" when v is a valid value of key, else the problem.
std::string check_value(const std::string& key, const nlohmann::json& v) {
  const KeyInfo& info = keys().at(key);
  switch (info.kind) {
    case KeyInfo::Name:
      if (!v.is_string())
        return fmt::format("'{}' values are names, got {}", key, io::json_excerpt(v));
      if (std::find(info.names.begin(), info.names.end(), v.get<std::string>()) ==
          info.names.end()) {
        std::string all;
        for (const auto& n : info.names) all += (all.empty() ? "" : ", ") + n;
        return fmt::format("unknown {} '{}' (choose {})", key, v.get<std::string>(), all);
      }
      return "";
    case KeyInfo::Integer:
      // Passed on as an option that takes an int: no value beyond its range.
      try {
        io::json_int(v, 0, std::numeric_limits<int>::max(), fmt::format("'{}' values", key));
      } catch (const InvalidInput& e) {
        return e.what();
      }
      return "";
    case KeyInfo::Number:
      if (!v.is_number() || !(v.get<double>() >= 0))
        return fmt::format("'{}' values are numbers >= 0, got {}", key, io::json_excerpt(v));
      return "";
  }
  return "";
}

// Mesh files of a models entry: a file, a folder (its mesh files) or a glob
// of file names ('*' and '?') in one folder.
std::vector<fs::path> expand_models(const fs::path& base, const std::string& entry,
                                    Problems& problems) {
  const fs::path p = fs::path(entry).is_absolute() ? fs::path(entry) : base / entry;
  auto is_mesh = [](const fs::path& f) {
    std::string e = f.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), ::tolower);
    return e == ".off" || e == ".obj" || e == ".ply" || e == ".stl";
  };
  std::vector<fs::path> out;
  const std::string name = p.filename().string();
  if (name.find_first_of("*?") != std::string::npos) {
    auto match = [](const std::string& pattern, const std::string& s) {
      // '*' any run, '?' one character.
      std::vector<std::vector<char>> dp(pattern.size() + 1, std::vector<char>(s.size() + 1, 0));
      dp[0][0] = 1;
      for (std::size_t i = 1; i <= pattern.size(); ++i) {
        if (pattern[i - 1] == '*') dp[i][0] = dp[i - 1][0];
        for (std::size_t j = 1; j <= s.size(); ++j)
          dp[i][j] =
              pattern[i - 1] == '*'
                  ? (dp[i - 1][j] || dp[i][j - 1])
                  : ((pattern[i - 1] == '?' || pattern[i - 1] == s[j - 1]) && dp[i - 1][j - 1]);
      }
      return dp[pattern.size()][s.size()] != 0;
    };
    if (fs::is_directory(p.parent_path()))
      for (const auto& e : fs::directory_iterator(p.parent_path()))
        if (e.is_regular_file() && match(name, e.path().filename().string()))
          out.push_back(e.path());
  } else if (fs::is_directory(p)) {
    for (const auto& e : fs::directory_iterator(p))
      if (e.is_regular_file() && is_mesh(e.path())) out.push_back(e.path());
  } else if (fs::is_regular_file(p)) {
    out.push_back(p);
  }
  if (out.empty()) problems.push_back(fmt::format("models: '{}' names no mesh file", entry));
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<std::string>& generator_keys() {
  static const std::vector<std::string> k = {"genus", "vertices", "bend", "taper", "major_radius"};
  return k;
}

bool is_generate_entry(const nlohmann::json& entry) {
  return entry.is_object() && entry.size() == 1 && entry.contains("generate") &&
         entry["generate"].is_object();
}

// The number of surfaces a generated-models entry names (0 for a malformed
// one), counted without forming them.
std::uint64_t generated_count(const nlohmann::json& entry) {
  if (!is_generate_entry(entry)) return 0;
  return product_size(entry["generate"], [](const std::string& k) {
    return std::find(generator_keys().begin(), generator_keys().end(), k) != generator_keys().end();
  });
}

// A generated-models entry {"generate": {"genus": G or [..], "vertices": N or
// [..], "bend": B or [..], "taper": T or [..], "major_radius": R or [..]}}:
// the product of its lists.
std::vector<nlohmann::json> expand_generated(const nlohmann::json& entry, Problems& problems) {
  std::vector<nlohmann::json> out;
  if (!is_generate_entry(entry)) {
    problems.push_back(fmt::format(
        "models: {} is neither a path nor {{\"generate\": {{genus, vertices, bend, taper, "
        "major_radius}}}}",
        io::json_excerpt(entry)));
    return out;
  }
  const std::vector<std::string>& known = generator_keys();
  std::vector<nlohmann::json> product = {nlohmann::json::object()};
  for (const auto& [k, v] : entry["generate"].items()) {
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      problems.push_back(
          fmt::format("models: generate: unknown key '{}' (known: genus, vertices, bend, taper, "
                      "major_radius)",
                      k));
      continue;
    }
    const nlohmann::json values = v.is_array() ? v : nlohmann::json::array({v});
    std::vector<nlohmann::json> next;
    for (const auto& partial : product)
      for (const auto& x : values) {
        if (!x.is_number()) {
          problems.push_back(fmt::format("models: generate: '{}' values are numbers, got {}", k,
                                         io::json_excerpt(x)));
          continue;
        }
        nlohmann::json c = partial;
        c[k] = x;
        next.push_back(c);
      }
    product = std::move(next);
  }
  for (auto& c : product) {
    generate::GenusSurfaceOptions g;
    if (!c.contains("genus") || !c.contains("vertices")) {
      problems.push_back(fmt::format("models: generate: {} needs integer 'genus' and 'vertices'",
                                     io::json_excerpt(c)));
      continue;
    }
    try {
      // Exact integers in range (4294967299 is not genus 3).
      g.genus =
          io::json_int(c["genus"], 0, std::numeric_limits<int>::max(), "models: generate: 'genus'");
      g.target_vertices =
          io::json_integer(c["vertices"], 0, std::numeric_limits<std::int64_t>::max(),
                           "models: generate: 'vertices'");
    } catch (const InvalidInput& e) {
      problems.push_back(e.what());
      continue;
    }
    g.bend_degrees = c.value("bend", 0.0);
    g.taper = c.value("taper", 0.0);
    g.major_radius = c.value("major_radius", 3.0);
    std::string why;
    if (!g.is_valid(&why)) {
      problems.push_back(fmt::format("models: generate: {}: {}", io::json_excerpt(c), why));
      continue;
    }
    out.push_back(c);
  }
  return out;
}

std::string generated_file_name(const nlohmann::json& g) {
  std::string name =
      fmt::format("genus{}_v{}", g["genus"].get<int>(), g["vertices"].get<long long>());
  if (g.value("bend", 0.0) != 0) name += fmt::format("_bend{}", g["bend"].get<double>());
  if (g.value("taper", 0.0) != 0) name += fmt::format("_taper{}", g["taper"].get<double>());
  if (g.value("major_radius", 3.0) != 3.0)
    name += fmt::format("_R{}", g["major_radius"].get<double>());
  return name + ".ply";
}

// V x max(1, genus) from an OFF or PLY header (genus from the Euler
// characteristic of a closed surface, V - F/2 = 2 - 2g), else the file size.
double estimate_cost(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  long long v = -1, f = -1;
  std::string line;
  if (ext == ".off") {
    while (std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (line.rfind("OFF", 0) == 0) line = line.substr(3);
      if (std::sscanf(line.c_str(), "%lld %lld", &v, &f) == 2) break;
      if (line.find_first_not_of(" \t\r") != std::string::npos) break;
    }
  } else if (ext == ".ply") {
    for (int i = 0; i < 200 && std::getline(in, line) && line.rfind("end_header", 0) != 0; ++i) {
      long long n = 0;
      if (std::sscanf(line.c_str(), "element vertex %lld", &n) == 1) v = n;
      if (std::sscanf(line.c_str(), "element face %lld", &n) == 1) f = n;
    }
  }
  if (v > 0 && f > 0) {
    const double genus = std::max(1.0, (2.0 - (static_cast<double>(v) - f / 2.0)) / 2.0);
    return static_cast<double>(v) * genus;
  }
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  return ec ? 0.0 : static_cast<double>(size) / 40;  // ~40 bytes per vertex of text
}

}  // namespace

void prepare_models(ExperimentSuite& suite, const std::string& dir) {
  const fs::path models = fs::path(dir) / "models";
  for (ExperimentJob& job : suite.jobs)
    for (JobInput& in : job.inputs) {
      if (in.generate.is_null()) continue;
      const fs::path file = models / in.generated_name;
      in.path = fs::absolute(file).string();
      if (fs::exists(file)) continue;
      fs::create_directories(models);
      generate::GenusSurfaceOptions g{
          .genus = in.generate["genus"].get<int>(),
          .target_vertices = in.generate["vertices"].get<std::int64_t>(),
          .bend_degrees = in.generate.value("bend", 0.0),
          .taper = in.generate.value("taper", 0.0),
          .major_radius = in.generate.value("major_radius", 3.0)};
      const generate::GeneratedSurface surface = generate::generate_genus_surface(g);
      io::write_ply(file.string(), surface.positions, surface.triangles);  // atomic
    }
}

const std::vector<std::string>& experiment_config_keys() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> out;
    for (const auto& [key, info] : keys()) out.push_back(key);
    return out;
  }();
  return k;
}

std::string JobInput::name() const {
  return generate.is_null() ? fs::path(path).filename().string() : generated_name;
}

std::string ExperimentJob::label() const {
  std::string out;
  for (const auto& in : inputs) {
    if (!out.empty()) out += '+';
    out += in.name();
  }
  return out;
}

double ExperimentJob::cost_estimate() const {
  double c = 0;
  for (const auto& in : inputs) c += in.cost_estimate;
  return c;
}

std::vector<std::string> ExperimentJob::arguments() const {
  std::vector<std::string> args;
  for (const auto& [key, value] : config.items()) {
    const KeyInfo& info = keys().at(key);
    if (!info.plugin_kind.empty()) {
      // A grid may cross e.g. beam_width with every strategy: only beam gets it.
      const std::string plugin =
          config.contains(info.plugin_kind)
              ? config.at(info.plugin_kind).get<std::string>()
              : (info.plugin_kind == "criterion" ? std::string("length") : std::string("greedy"));
      if (std::find(info.owners.begin(), info.owners.end(), plugin) == info.owners.end()) continue;
    }
    args.push_back(info.flag);
    args.push_back(value_string(value));
  }
  return args;
}

ExperimentSuite read_suite(const std::string& path, int max_jobs) {
  const nlohmann::json j = io::read_json_file(path, "experiment suite");
  Problems problems;
  ExperimentSuite suite;
  suite.path = fs::absolute(path).string();
  const fs::path base = fs::absolute(path).parent_path();
  if (!j.is_object()) throw InvalidInput(fmt::format("{}: a suite is a JSON object", path));
  static const std::set<std::string> top = {"name",    "command", "models",   "grid",   "jobs",
                                            "threads", "repeats", "max_jobs", "comment"};
  for (const auto& [k, v] : j.items())
    if (!top.count(k))
      problems.push_back(
          fmt::format("unknown key '{}' (a suite has name, command, models, grid, jobs, "
                      "threads, repeats, max_jobs, comment)",
                      k));
  if (j.contains("command")) {
    if (!j["command"].is_string() || std::find(commands().begin(), commands().end(),
                                               j["command"].get<std::string>()) == commands().end())
      problems.push_back(fmt::format("'command' is decompose, consistent or map, not {}",
                                     io::json_excerpt(j["command"])));
    else
      suite.command = j["command"].get<std::string>();
  }
  const bool multi = suite.command != "decompose";
  suite.name = fs::path(path).stem().string();
  if (j.contains("name")) {
    if (j["name"].is_string())
      suite.name = j["name"].get<std::string>();
    else
      problems.push_back(fmt::format("'name' is a string, got {}", io::json_excerpt(j["name"])));
  }
  // Exact integers in range, never truncated (4294967297 is not 1).
  auto integer_key = [&](const char* key, int lo, int hi, int fallback) {
    if (!j.contains(key)) return fallback;
    try {
      return io::json_int(j[key], lo, hi, fmt::format("'{}'", key));
    } catch (const InvalidInput& e) {
      problems.push_back(e.what());
      return fallback;
    }
  };
  suite.threads = integer_key("threads", 0, std::numeric_limits<int>::max(), 1);
  const int repeats = integer_key("repeats", 1, 1000, 1);
  if (max_jobs < 0 || max_jobs > kMaxSuiteJobsCeiling)
    throw InvalidInput(
        fmt::format("--max-jobs must be in 1..{}, not {}", kMaxSuiteJobsCeiling, max_jobs));
  // The limit itself must be sound before the count is checked against it.
  int suite_max_jobs = kMaxSuiteJobs;
  if (j.contains("max_jobs")) {
    try {
      suite_max_jobs = io::json_int(j["max_jobs"], 1, kMaxSuiteJobsCeiling, "'max_jobs'");
    } catch (const InvalidInput& e) {
      throw InvalidInput(fmt::format("{}: {}", path, e.what()));
    }
  }
  if (max_jobs == 0) max_jobs = suite_max_jobs;  // --max-jobs wins

  // The job count is checked before anything is formed (a grid of 10^9
  // configurations is three lists of 1000 values): configurations x repeats
  // first, then with every models entry as it is expanded.
  const nlohmann::json grids = !j.contains("grid")    ? nlohmann::json::array()
                               : j["grid"].is_array() ? j["grid"]
                                                      : nlohmann::json::array({j["grid"]});
  std::uint64_t config_count = 0;
  for (const auto& g : grids)
    if (g.is_object())
      config_count = plus(
          config_count, product_size(g, [](const std::string& k) { return keys().count(k) > 0; }));
  if (j.contains("jobs") && j["jobs"].is_array())
    config_count = plus(config_count, j["jobs"].size());
  config_count = std::max<std::uint64_t>(config_count, 1);  // none: the defaults
  std::uint64_t model_count = 0;
  auto check_job_count = [&] {
    const std::uint64_t models = std::max<std::uint64_t>(model_count, 1);
    const std::uint64_t n = times(times(models, config_count), repeats);
    if (n <= static_cast<std::uint64_t>(max_jobs)) return;
    throw InvalidInput(fmt::format(
        "{}: the suite makes {}{} jobs ({}{} model{} x {} configuration{} x {} repeat{}), more "
        "than the limit of {}; raise it with \"max_jobs\": N in the suite or --max-jobs N (at "
        "most {})",
        path, n == std::numeric_limits<std::uint64_t>::max() ? "more than " : "at least ", n,
        models, model_count > 1 ? " or more" : "", models == 1 ? "" : "s", config_count,
        config_count == 1 ? "" : "s", repeats, repeats == 1 ? "" : "s", max_jobs,
        kMaxSuiteJobsCeiling));
  };
  check_job_count();

  // Models: for decompose, files, folders, globs and generated entries; for
  // consistent and map, tuples of files or generated entries (one each).
  std::vector<std::vector<JobInput>> tuples;
  auto file_input = [&](const fs::path& f) {
    JobInput in;
    in.path = fs::absolute(f).string();
    in.sha256 = search::sha256_of_file(f.string());
    in.cost_estimate = estimate_cost(f);
    return in;
  };
  auto generated_input = [&](const nlohmann::json& g) {
    JobInput in;
    in.generate = g;
    in.generated_name = generated_file_name(g);
    in.sha256 = search::sha256_hex("tailor-generate " + g.dump());
    in.cost_estimate = g["vertices"].get<double>() * std::max(1.0, g["genus"].get<double>());
    return in;
  };
  if (!j.contains("models") || !j["models"].is_array() || j["models"].empty()) {
    problems.push_back(multi ? "'models' must be a non-empty list of tuples [A, B, ...] of files "
                               "or {\"generate\": {...}}"
                             : "'models' must be a non-empty list of files, folders, globs or "
                               "{\"generate\": {...}}");
  } else if (!multi) {
    for (const auto& m : j["models"]) {
      if (m.is_object()) {
        model_count = plus(model_count, generated_count(m));
        check_job_count();
        for (const auto& g : expand_generated(m, problems)) tuples.push_back({generated_input(g)});
        continue;
      }
      if (!m.is_string()) {
        problems.push_back(fmt::format("models: {} is not a path", io::json_excerpt(m)));
        continue;
      }
      const std::vector<fs::path> files = expand_models(base, m.get<std::string>(), problems);
      model_count = plus(model_count, files.size());
      check_job_count();
      for (const auto& f : files) tuples.push_back({file_input(f)});
    }
  } else {
    for (const auto& t : j["models"]) {
      ++model_count;
      check_job_count();
      const std::size_t need = suite.command == "map" ? 2 : 0;
      if (!t.is_array() || t.size() < 2 || (need && t.size() != need)) {
        problems.push_back(fmt::format("models: {} is not a tuple of {} models ({} suite)",
                                       io::json_excerpt(t), need ? "2" : "2 or more",
                                       suite.command));
        continue;
      }
      std::vector<JobInput> tuple;
      for (const auto& m : t) {
        if (m.is_object()) {
          if (generated_count(m) > 1) {  // counted, never formed
            problems.push_back(
                fmt::format("models: {}: a tuple's generated model takes one value per key",
                            io::json_excerpt(m)));
            continue;
          }
          const auto g = expand_generated(m, problems);
          if (g.size() == 1) tuple.push_back(generated_input(g[0]));
        } else if (!m.is_string()) {
          problems.push_back(fmt::format("models: {} is not a path", io::json_excerpt(m)));
        } else {
          const fs::path p = fs::path(m.get<std::string>()).is_absolute()
                                 ? fs::path(m.get<std::string>())
                                 : base / m.get<std::string>();
          if (fs::is_regular_file(p))
            tuple.push_back(file_input(p));
          else
            problems.push_back(fmt::format("models: '{}' is not a file (tuples name files)",
                                           m.get<std::string>()));
        }
      }
      if (tuple.size() == t.size()) tuples.push_back(std::move(tuple));
    }
  }

  // Configurations: the grid's product, plus the explicit list.
  std::vector<nlohmann::json> configs;
  auto check_config = [&](const nlohmann::json& c, const std::string& where) {
    for (const auto& [k, v] : c.items()) {
      const bool allowed = keys().count(k) && !(keys().at(k).map_only && suite.command != "map") &&
                           !(keys().at(k).multi_only && !multi);
      if (!allowed) {
        std::string all;
        for (const auto& [key, info] : keys())
          if (!(info.map_only && suite.command != "map") && !(info.multi_only && !multi))
            all += (all.empty() ? "" : ", ") + key;
        problems.push_back(fmt::format("{}: unknown key '{}' for a {} suite (known: {})", where, k,
                                       suite.command, all));
        continue;
      }
      for (const auto& x : v.is_array() ? v : nlohmann::json::array({v}))
        if (const std::string p = check_value(k, x); !p.empty())
          problems.push_back(fmt::format("{}: {}", where, p));
    }
  };
  // "grid": one {key: [values]} object, or a list of them (their union).
  for (std::size_t gi = 0; gi < grids.size(); ++gi) {
    const nlohmann::json& g = grids[gi];
    const std::string where = grids.size() > 1 ? fmt::format("grid[{}]", gi) : "grid";
    if (!g.is_object()) {
      problems.push_back(fmt::format("'{}' must be an object of key: [values]", where));
    } else {
      check_config(g, where);
      std::vector<nlohmann::json> product = {nlohmann::json::object()};
      for (const auto& [k, v] : g.items()) {
        if (!keys().count(k)) continue;
        const nlohmann::json values = v.is_array() ? v : nlohmann::json::array({v});
        if (values.empty()) problems.push_back(fmt::format("{}: '{}' has no values", where, k));
        std::vector<nlohmann::json> next;
        for (const auto& partial : product)
          for (const auto& x : values) {
            nlohmann::json c = partial;
            c[k] = x;
            next.push_back(c);
          }
        product = std::move(next);
      }
      for (auto& c : product) configs.push_back(std::move(c));
    }
  }
  if (j.contains("jobs")) {
    if (!j["jobs"].is_array()) {
      problems.push_back("'jobs' must be a list of configurations");
    } else {
      int i = 0;
      for (const auto& c : j["jobs"]) {
        const std::string where = fmt::format("jobs[{}]", i++);
        if (!c.is_object()) {
          problems.push_back(where + ": not an object");
          continue;
        }
        for (const auto& [k, v] : c.items())
          if (v.is_array()) problems.push_back(fmt::format("{}: '{}' takes one value", where, k));
        check_config(c, where);
        configs.push_back(c);
      }
    }
  }
  if (configs.empty()) configs.push_back(nlohmann::json::object());  // the defaults

  if (!problems.empty()) {
    const std::vector<std::string>& shown = problems.shown();
    std::string message = fmt::format("{}: {}", path, shown[0]);
    for (std::size_t i = 1; i < shown.size(); ++i)
      message += fmt::format("\nerror: {}: {}", path, shown[i]);
    if (problems.size() > shown.size())
      message += fmt::format("\nerror: {}: ... and {} more problem{}", path,
                             problems.size() - shown.size(),
                             problems.size() - shown.size() == 1 ? "" : "s");
    throw InvalidInput(message);
  }
  std::set<std::string> ids;
  for (auto& tuple : tuples) {
    ExperimentJob proto;
    proto.command = suite.command;
    proto.inputs = std::move(tuple);
    if (proto.inputs.size() == 1) {
      proto.model_sha256 = proto.inputs[0].sha256;
    } else {
      std::string joined = proto.command;
      for (const auto& in : proto.inputs) joined += "\n" + in.sha256;
      proto.model_sha256 = search::sha256_hex(joined);
    }
    for (const auto& c : configs)
      for (int r = 0; r < repeats; ++r) {
        ExperimentJob job = proto;
        job.config = c;
        job.repeat = r;
        job.id = search::sha256_hex(job.model_sha256 + "\n" + c.dump() + "\n" + std::to_string(r))
                     .substr(0, 12);
        if (ids.insert(job.id).second) suite.jobs.push_back(std::move(job));
      }
  }
  return suite;
}

}  // namespace tailor::apps
