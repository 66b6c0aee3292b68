// The criteria registry's lookups, the two length criteria's registrations,
// and the (de)serialization and validation of the shared options.
#include "criteria/builtin.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "criteria/registry.h"
#include "framework/core/error.h"
#include "framework/io/json_file.h"

namespace tailor::criteria {
namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

double number(const nlohmann::json& value, const std::string& key) {
  if (!value.is_number())
    throw InvalidInput(fmt::format("criterion options: '{}' must be a number, got {}", key,
                                   io::json_excerpt(value)));
  return value.get<double>();
}

}  // namespace

TAILOR_REGISTER_CRITERION(
        .name = "length", .description = "Euclidean edge length", .rank = 0,
        .make = [](const core::PluginOptions&) { return std::make_unique<LengthCriterion>(); });
TAILOR_REGISTER_CRITERION(
        .name = "length2", .description = "squared edge length", .rank = 1,
        .make = [](const core::PluginOptions&) {
          return std::make_unique<SquaredLengthCriterion>();
        });

bool CriterionOptions::is_valid(std::string* why) const {
  if (!std::isfinite(alpha_m) || alpha_m < 0)
    return fail(why, fmt::format("alpha_m must be a finite number >= 0, got {}", alpha_m));
  if (!std::isfinite(alpha_s) || alpha_s < 0)
    return fail(why, fmt::format("alpha_s must be a finite number >= 0, got {}", alpha_s));
  if (!(field_floor > 0 && field_floor <= 1))
    return fail(why, fmt::format("field_floor must be in (0, 1], got {}", field_floor));
  // The smallest factor the terms can give; below ~1e-300 weights underflow.
  if ((alpha_m + alpha_s) * std::log10(field_floor) < -200)
    return fail(why, fmt::format("field_floor^(alpha_m + alpha_s) = {}^{} is below 1e-200",
                                 field_floor, alpha_m + alpha_s));
  if (symmetry_plane) {
    for (double x : *symmetry_plane)
      if (!std::isfinite(x)) return fail(why, "symmetry_plane must hold 6 finite numbers");
    const auto& s = *symmetry_plane;
    // stableNorm: (1e308, 1e308, 0) or (1e-320, 0, 0) neither overflow nor
    // underflow; the unit normal the criterion uses must come out finite.
    const Eigen::Vector3d normal(s[3], s[4], s[5]);
    const Eigen::Vector3d unit = normal.stableNormalized();
    if (!(normal.stableNorm() > 0) || !unit.allFinite() || !(unit.norm() > 0.5))
      return fail(why,
                  "symmetry_plane normal (elements 4-6) must not be zero and must have a "
                  "finite direction");
  }
  return true;
}

CriterionOptions CriterionOptions::from_json(const nlohmann::json& j) {
  if (!j.is_object())
    throw InvalidInput(
        fmt::format("criterion options must be a JSON object, got {}", io::json_excerpt(j)));
  CriterionOptions o;
  for (const auto& [key, value] : j.items()) {
    if (key == "alpha_m") {
      o.alpha_m = number(value, key);
    } else if (key == "alpha_s") {
      o.alpha_s = number(value, key);
    } else if (key == "field_floor") {
      o.field_floor = number(value, key);
    } else if (key == "symmetry_plane") {
      if (value.is_null()) {
        o.symmetry_plane.reset();
        continue;
      }
      if (!value.is_array() || value.size() != 6)
        throw InvalidInput(fmt::format(
            "criterion options: 'symmetry_plane' must be null or [px, py, pz, nx, ny, nz], got {}",
            io::json_excerpt(value)));
      std::array<double, 6> plane{};
      for (std::size_t i = 0; i < 6; ++i) plane[i] = number(value[i], key);
      o.symmetry_plane = plane;
    } else {
      throw InvalidInput(
          fmt::format("criterion options: unknown key '{}' (known: alpha_m, alpha_s, "
                      "symmetry_plane, field_floor)",
                      key));
    }
  }
  return o;
}

nlohmann::json CriterionOptions::to_json() const {
  nlohmann::json j{{"alpha_m", alpha_m},
                   {"alpha_s", alpha_s},
                   {"symmetry_plane", nullptr},
                   {"field_floor", field_floor}};
  if (symmetry_plane) j["symmetry_plane"] = *symmetry_plane;
  return j;
}

core::OptionSpec alpha_m_spec() {
  return {.key = "alpha_m",
          .kind = core::OptionSpec::Kind::Number,
          .description = "Exponent of the minima-rule term (eq. 1)",
          .default_value = 1.0,
          .min = 0};
}
core::OptionSpec alpha_s_spec() {
  return {.key = "alpha_s",
          .kind = core::OptionSpec::Kind::Number,
          .description = "Exponent of the symmetry term (eq. 1)",
          .default_value = 1.0,
          .min = 0};
}
core::OptionSpec symmetry_plane_spec() {
  return {
      .key = "symmetry_plane",
      .kind = core::OptionSpec::Kind::Numbers,
      .description = "Symmetry plane px,py,pz,nx,ny,nz (estimated from the mesh when not given)",
      .default_value = nullptr,
      .count = 6};
}
core::OptionSpec field_floor_spec() {
  return {.key = "field_floor",
          .kind = core::OptionSpec::Kind::Number,
          .description =
              "Lower clamp of the normalized fields (the cheapest edge costs this "
              "fraction of its length)",
          .default_value = 0.05,
          .min = 0,
          .max = 1,
          .min_exclusive = true};
}

CriterionOptions CriterionOptions::from_plugin(const core::PluginOptions& o) {
  CriterionOptions c;
  if (o.has("alpha_m")) c.alpha_m = o.number("alpha_m");
  if (o.has("alpha_s")) c.alpha_s = o.number("alpha_s");
  if (o.has("field_floor")) c.field_floor = o.number("field_floor");
  if (o.has("symmetry_plane"))
    if (const auto p = o.numbers("symmetry_plane")) {
      std::array<double, 6> plane{};
      std::copy(p->begin(), p->end(), plane.begin());
      c.symmetry_plane = plane;
    }
  std::string why;
  if (!c.is_valid(&why)) throw InvalidInput(why);
  return c;
}

std::vector<std::string> criterion_names() { return CriterionRegistry::instance().names(); }

const std::vector<core::OptionSpec>& criterion_option_specs(const std::string& name) {
  return CriterionRegistry::instance().get(name, "criterion").options;
}

std::unique_ptr<Criterion> make_criterion(const std::string& name, const nlohmann::json& options) {
  const auto& entry = CriterionRegistry::instance().get(name, "criterion");
  return entry.make(
      core::PluginOptions(fmt::format("criterion '{}'", name), entry.options, options));
}

std::unique_ptr<Criterion> make_criterion(const std::string& name,
                                          const CriterionOptions& options) {
  std::string why;
  if (!options.is_valid(&why))
    throw InvalidInput(fmt::format("criterion '{}': invalid options: {}", name, why));
  const nlohmann::json all = options.to_json();
  nlohmann::json own = nlohmann::json::object();
  for (const core::OptionSpec& s : criterion_option_specs(name))
    if (all.contains(s.key)) own[s.key] = all.at(s.key);
  return make_criterion(name, own);
}

}  // namespace tailor::criteria
