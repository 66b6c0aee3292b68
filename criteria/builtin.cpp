// The criteria registry's lookups, the two length criteria's registrations,
// and the (de)serialization and validation of the shared options.
#include "criteria/builtin.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "criteria/registry.h"
#include "framework/core/error.h"

namespace tailor::criteria {
namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

double number(const nlohmann::json& value, const std::string& key) {
  if (!value.is_number())
    throw InvalidInput(
        fmt::format("criterion options: '{}' must be a number, got {}", key, value.dump()));
  return value.get<double>();
}

}  // namespace

TAILOR_REGISTER_CRITERION(
        .name = "length", .description = "Euclidean edge length", .rank = 0,
        .make = [](const CriterionOptions&) { return std::make_unique<LengthCriterion>(); });
TAILOR_REGISTER_CRITERION(
        .name = "length2", .description = "squared edge length", .rank = 1,
        .make = [](const CriterionOptions&) { return std::make_unique<SquaredLengthCriterion>(); });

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
    if (!(Eigen::Vector3d(s[3], s[4], s[5]).norm() > 0))
      return fail(why, "symmetry_plane normal (elements 4-6) must not be zero");
  }
  return true;
}

CriterionOptions CriterionOptions::from_json(const nlohmann::json& j) {
  if (!j.is_object())
    throw InvalidInput(fmt::format("criterion options must be a JSON object, got {}", j.dump()));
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
            value.dump()));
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

std::vector<std::string> criterion_names() { return CriterionRegistry::instance().names(); }

std::unique_ptr<Criterion> make_criterion(const std::string& name,
                                          const CriterionOptions& options) {
  std::string why;
  if (!options.is_valid(&why))
    throw InvalidInput(fmt::format("criterion '{}': invalid options: {}", name, why));
  const CriterionRegistry& registry = CriterionRegistry::instance();
  if (const auto* entry = registry.find(name)) return entry->make(options);
  throw InvalidInput(
      fmt::format("unknown criterion '{}' (known: {})", name, registry.joined_names()));
}

}  // namespace tailor::criteria
