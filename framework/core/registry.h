// A registry of named plugins (criteria, search strategies): each one
// registers itself from its own source file with a name, a one-line
// description, a rank that orders the listing, its options (typed specs with
// defaults, framework/core/plugin_options.h) and a factory that receives
// them validated. The CLI's
// choices, help text and error messages, the experiment suites' checks and
// the cross-evaluation read the registry, so adding a plugin is one new file
// (see docs/extending.md). Registration runs during static initialization
// (the core library is linked whole, so no registering file is dropped);
// lookups come after main() starts.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/plugin_options.h"

namespace tailor::core {

template <class Factory>
class Registry {
 public:
  struct Entry {
    std::string name;                 // as the CLI and logs spell it
    std::string description;          // one line, for --help
    int rank = 100;                   // listing order (then by name); built-ins use 0..99
    std::vector<OptionSpec> options;  // what the factory reads; may be empty
    Factory make;
  };

  /// An option key with every plugin that declares it (for shared CLI flags).
  struct SharedOption {
    OptionSpec spec;                  // the first declaration's
    std::vector<std::string> owners;  // plugins declaring this key, in listing order
  };

  static Registry& instance() {
    static Registry registry;
    return registry;
  }

  /// Adds a plugin. \throw std::logic_error on an empty or duplicate name.
  bool add(Entry entry) {
    if (entry.name.empty()) throw std::logic_error("a plugin needs a name");
    if (find(entry.name))
      throw std::logic_error("two plugins are registered as '" + entry.name + "'");
    // Plugins may share an option key (one CLI flag) only with the same kind.
    for (const OptionSpec& s : entry.options)
      for (const Entry& e : entries_)
        for (const OptionSpec& t : e.options)
          if (s.key == t.key && (s.kind != t.kind || s.count != t.count))
            throw std::logic_error("option '" + s.key + "' of '" + entry.name +
                                   "' has another kind in '" + e.name + "'");
    entries_.push_back(std::move(entry));
    std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
      return a.rank != b.rank ? a.rank < b.rank : a.name < b.name;
    });
    return true;
  }

  /// The plugin called `name`. \throw InvalidInput naming `kind` and the
  /// known names (one line) when there is none.
  const Entry& get(std::string_view name, std::string_view kind) const {
    if (const Entry* e = find(name)) return *e;
    throw InvalidInput("unknown " + std::string(kind) + " '" + std::string(name) +
                       "' (known: " + joined_names() + ")");
  }

  /// The plugin called `name`, or null.
  const Entry* find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

  const std::vector<Entry>& entries() const { return entries_; }

  /// Every option key of every plugin, in listing order of first appearance.
  std::vector<SharedOption> shared_options() const {
    std::vector<SharedOption> out;
    for (const Entry& e : entries_)
      for (const OptionSpec& s : e.options) {
        auto it = std::find_if(out.begin(), out.end(),
                               [&](const SharedOption& o) { return o.spec.key == s.key; });
        if (it == out.end()) {
          out.push_back({s, {e.name}});
        } else {
          it->owners.push_back(e.name);
        }
      }
    return out;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.push_back(e.name);
    return out;
  }

  /// "a, b, c" (for error messages).
  std::string joined_names() const { return joined(", ", false); }

  /// "a (what a does) | b (what b does)" (for --help).
  std::string help() const { return joined(" | ", true); }

 private:
  Registry() = default;
  std::string joined(const char* separator, bool with_descriptions) const {
    std::string out;
    for (const Entry& e : entries_) {
      if (!out.empty()) out += separator;
      out += e.name;
      if (with_descriptions && !e.description.empty()) out += " (" + e.description + ")";
    }
    return out;
  }
  std::vector<Entry> entries_;
};

}  // namespace tailor::core

#define TAILOR_REGISTRY_CONCAT_INNER(a, b) a##b
#define TAILOR_REGISTRY_CONCAT(a, b) TAILOR_REGISTRY_CONCAT_INNER(a, b)

/// Adds an entry {.name, .description, .rank, .make} to REGISTRY during
/// static initialization; the per-kind macros (TAILOR_REGISTER_CRITERION,
/// TAILOR_REGISTER_STRATEGY) name the registry.
#define TAILOR_REGISTER_PLUGIN(REGISTRY, ...)                                               \
  namespace {                                                                               \
  [[maybe_unused]] const bool TAILOR_REGISTRY_CONCAT(tailor_plugin_registered_, __LINE__) = \
      REGISTRY::instance().add({__VA_ARGS__});                                              \
  }
