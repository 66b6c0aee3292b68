// Option specs and validated plugin options (see plugin_options.h).
#include "framework/core/plugin_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/io/json_file.h"

namespace tailor::core {

std::string OptionSpec::flag() const {
  std::string f = "--" + key;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

std::string OptionSpec::kind_text() const {
  auto bounds = [&] {
    const bool lo = std::isfinite(min), hi = std::isfinite(max);
    if (lo && hi) return fmt::format(" in {}{}, {}]", min_exclusive ? "(" : "[", min, max);
    if (lo) return fmt::format(" {} {}", min_exclusive ? ">" : ">=", min);
    if (hi) return fmt::format(" <= {}", max);
    return std::string();
  };
  switch (kind) {
    case Kind::Integer:
      return "integer" + bounds();
    case Kind::Number:
      return "number" + bounds();
    case Kind::Numbers:
      return fmt::format("{} numbers", count);
    case Kind::Name: {
      std::string s;
      for (const auto& c : choices) s += (s.empty() ? "" : " | ") + c;
      return s;
    }
  }
  return "";
}

std::string OptionSpec::check(const nlohmann::json& v) const {
  auto in_range = [&](double x) {
    return std::isfinite(x) && (min_exclusive ? x > min : x >= min) && x <= max;
  };
  switch (kind) {
    case Kind::Integer:
      // integer() reads it as an int: nothing beyond int's range passes.
      if (!v.is_number_integer() || !in_range(v.get<double>()) ||
          v.get<double>() > std::numeric_limits<int>::max() ||
          v.get<double>() < std::numeric_limits<int>::min())
        return fmt::format("must be an {}, got {}", kind_text(), io::json_excerpt(v));
      return "";
    case Kind::Number:
      if (!v.is_number() || !in_range(v.get<double>()))
        return fmt::format("must be a {}, got {}", kind_text(), io::json_excerpt(v));
      return "";
    case Kind::Numbers: {
      if (v.is_null()) return "";
      bool ok = v.is_array() && static_cast<int>(v.size()) == count;
      if (ok)
        for (const auto& x : v) ok = ok && x.is_number() && std::isfinite(x.get<double>());
      if (!ok)
        return fmt::format("must be null or {} finite numbers, got {}", count, io::json_excerpt(v));
      return "";
    }
    case Kind::Name:
      if (!v.is_string() ||
          std::find(choices.begin(), choices.end(), v.get<std::string>()) == choices.end())
        return fmt::format("must be {}, got {}", kind_text(), io::json_excerpt(v));
      return "";
  }
  return "unknown kind";
}

nlohmann::json OptionSpec::parse(const std::string& text) const {
  auto number_of = [&](const std::string& t) {
    double x = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || p != t.data() + t.size())
      throw InvalidInput(fmt::format("{}: '{}' is not a number", flag(), t));
    return x;
  };
  nlohmann::json v;
  switch (kind) {
    case Kind::Integer: {
      long long x = 0;
      const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
      if (ec != std::errc() || p != text.data() + text.size())
        throw InvalidInput(fmt::format("{}: '{}' is not an integer", flag(), text));
      v = x;
      break;
    }
    case Kind::Number:
      v = number_of(text);
      break;
    case Kind::Numbers: {
      v = nlohmann::json::array();
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        const std::string part =
            text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        v.push_back(number_of(part));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      break;
    }
    case Kind::Name:
      v = text;
      break;
  }
  if (const std::string why = check(v); !why.empty())
    throw InvalidInput(fmt::format("{} {}", flag(), why));
  return v;
}

PluginOptions::PluginOptions(std::string what, std::vector<OptionSpec> specs,
                             const nlohmann::json& given)
    : what_(std::move(what)), specs_(std::move(specs)) {
  for (const OptionSpec& s : specs_) values_[s.key] = s.default_value;
  if (given.is_null()) return;
  if (!given.is_object())
    throw InvalidInput(
        fmt::format("{}: options must be a JSON object, got {}", what_, io::json_excerpt(given)));
  for (const auto& item : given.items()) {
    const std::string key = item.key();
    const nlohmann::json& value = item.value();
    const auto it = std::find_if(specs_.begin(), specs_.end(),
                                 [&](const OptionSpec& s) { return s.key == key; });
    if (it == specs_.end()) {
      std::string known;
      for (const OptionSpec& s : specs_) known += (known.empty() ? "" : ", ") + s.key;
      throw InvalidInput(fmt::format("{} has no option '{}' (its options: {})", what_, key,
                                     known.empty() ? "none" : known));
    }
    const nlohmann::json v = value.is_null() ? it->default_value : value;
    if (const std::string why = it->check(v); !why.empty())
      throw InvalidInput(fmt::format("{}: '{}' {}", what_, key, why));
    values_[key] = v;
  }
}

bool PluginOptions::has(const std::string& key) const { return values_.contains(key); }

const nlohmann::json& PluginOptions::at(const std::string& key) const {
  if (!values_.contains(key))
    throw std::logic_error(fmt::format("{}: no option '{}' declared", what_, key));
  return values_.at(key);
}

double PluginOptions::number(const std::string& key) const { return at(key).get<double>(); }
int PluginOptions::integer(const std::string& key) const { return at(key).get<int>(); }
const std::string& PluginOptions::name(const std::string& key) const {
  return at(key).get_ref<const std::string&>();
}
std::optional<std::vector<double>> PluginOptions::numbers(const std::string& key) const {
  const nlohmann::json& v = at(key);
  if (v.is_null()) return std::nullopt;
  return v.get<std::vector<double>>();
}

}  // namespace tailor::core
