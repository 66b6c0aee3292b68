// Typed options of a plugin (criterion, search strategy): each plugin
// declares its options once, as a list of OptionSpec (key, kind, default,
// bounds, one-line description), in its registration. Everything else is
// derived from that list: the CLI flags (--key, '_' spelled '-'), their help
// text and one-line errors, the experiment suites' keys, validation, the
// JSON round trip, and the run configuration in the logs. A plugin reads its
// validated options (defaults filled in) from a PluginOptions.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tailor::core {

struct OptionSpec {
  enum class Kind { Integer, Number, Numbers, Name };
  std::string key;  // JSON key; the CLI flag is --key with '_' spelled '-'
  Kind kind = Kind::Number;
  std::string description;                                // one line, for --help
  nlohmann::json default_value;                           // null: unset by default (Numbers only)
  double min = -std::numeric_limits<double>::infinity();  // Integer, Number: bounds
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;        // (min, max] instead of [min, max]
  int count = 0;                     // Numbers: exactly this many
  std::vector<std::string> choices;  // Name: the allowed values

  /// "--alpha-m" for key "alpha_m".
  std::string flag() const;
  /// "" when `v` is a valid value, else the problem in a few words.
  std::string check(const nlohmann::json& v) const;
  /// The value a CLI flag's text stands for (numbers comma-separated for
  /// Numbers). \throw InvalidInput naming the flag when it is not one.
  nlohmann::json parse(const std::string& text) const;
  /// "integer >= 1", "number in (0, 1]", "6 numbers", "on | off".
  std::string kind_text() const;
};

/// A plugin's options: its specs' defaults, overridden by given values.
class PluginOptions {
 public:
  PluginOptions() = default;
  /// `what` names the plugin in errors ("criterion 'combined'"). `given` is a
  /// JSON object; null values reset a key to its default.
  /// \throw InvalidInput (one line) for an unknown key, a wrong type or a
  /// value out of range.
  PluginOptions(std::string what, std::vector<OptionSpec> specs,
                const nlohmann::json& given = nlohmann::json::object());

  double number(const std::string& key) const;
  int integer(const std::string& key) const;
  const std::string& name(const std::string& key) const;
  /// Empty when unset.
  std::optional<std::vector<double>> numbers(const std::string& key) const;
  bool has(const std::string& key) const;
  /// Every option with its value (defaults filled in): what from_json reads back.
  const nlohmann::json& to_json() const { return values_; }
  const std::vector<OptionSpec>& specs() const { return specs_; }

 private:
  const nlohmann::json& at(const std::string& key) const;
  std::string what_;
  std::vector<OptionSpec> specs_;
  nlohmann::json values_ = nlohmann::json::object();
};

}  // namespace tailor::core
