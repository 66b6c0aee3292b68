// The recorded facts of a decomposition.json (see validate_facts.h).
#include "apps/validate_facts.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "criteria/builtin.h"
#include "framework/core/cow_array.h"
#include "framework/core/error.h"
#include "framework/io/json_file.h"

namespace tailor::apps {

namespace {

bool close(double recorded, double recomputed, double tolerance) {
  return std::abs(recorded - recomputed) <=
         tolerance * std::max({1.0, std::abs(recorded), std::abs(recomputed)});
}

// The criterion the file names, with the options it recorded (an estimated
// symmetry plane as recorded, not estimated again); null when this tailor
// has no such criterion.
std::unique_ptr<criteria::Criterion> recorded_criterion(const nlohmann::json& j) {
  const std::string name = j.at("criterion").get<std::string>();
  const auto names = criteria::criterion_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return nullptr;
  nlohmann::json options = nlohmann::json::object();
  if (j.contains("options") && j["options"].is_object()) {
    const nlohmann::json& o = j["options"];
    if (o.contains("criterion_options") && o["criterion_options"].is_object())
      options = o["criterion_options"];
    const nlohmann::json* plane = nullptr;
    if (o.contains("criterion_config") && o["criterion_config"].is_object() &&
        o["criterion_config"].contains("plane") && o["criterion_config"]["plane"].is_object())
      plane = &o["criterion_config"]["plane"];
    if (plane && options.contains("symmetry_plane") && options["symmetry_plane"].is_null()) {
      const auto p = plane->at("point").get<std::vector<double>>();
      const auto n = plane->at("normal").get<std::vector<double>>();
      if (p.size() == 3 && n.size() == 3)
        options["symmetry_plane"] = std::vector<double>{p[0], p[1], p[2], n[0], n[1], n[2]};
    }
  }
  return criteria::make_criterion(name, options);
}

}  // namespace

std::string recorded_facts_problem(const nlohmann::json& j, const mesh::TriangleMesh& m,
                                   const std::vector<std::vector<mesh::Index>>& cycles,
                                   const pd::ValidationReport& r) {
  try {
    if (j.value("format", "") != "tailor-decomposition")
      return "not a Tailor decomposition ('format' is not \"tailor-decomposition\")";
    const int version =
        io::json_int(j.at("version"), 0, std::numeric_limits<int>::max(), "'version'");
    if (version < 1 || version > kDecompositionVersion)
      return fmt::format("schema version {} is not one this tailor reads (1 to {})", version,
                         kDecompositionVersion);
    const std::string mesh_name = j.value("mesh", "the mesh");
    auto count = [&](const char* key) {
      return io::json_integer(j.at(key), 0, io::kMaxIndexLimit, fmt::format("'{}'", key));
    };
    if (j.contains("vertices") && count("vertices") != m.n_vertices())
      return fmt::format("records {} vertices, but {} has {} (was the mesh replaced?)",
                         count("vertices"), mesh_name, m.n_vertices());
    if (j.contains("faces") && count("faces") != m.n_faces())
      return fmt::format("records {} faces, but {} has {} (was the mesh replaced?)", count("faces"),
                         mesh_name, m.n_faces());
    if (j.contains("input_vertices") && j.contains("refined_vertices") &&
        count("input_vertices") + count("refined_vertices") != m.n_vertices())
      return fmt::format("records {} input and {} refined vertices, but {} has {}",
                         count("input_vertices"), count("refined_vertices"), mesh_name,
                         m.n_vertices());
    if (j.contains("genus") && count("genus") != r.genus)
      return fmt::format("records genus {}, but the mesh has genus {}", count("genus"), r.genus);
    if (j.contains("boundaries") && count("boundaries") != r.boundaries)
      return fmt::format("records {} boundaries, but the mesh has {}", count("boundaries"),
                         r.boundaries);
    if (!j.contains("cycle_costs")) return {};
    const nlohmann::json& costs = j.at("cycle_costs");
    if (!costs.is_array() || costs.size() != cycles.size())
      return fmt::format("'cycle_costs' does not have one cost per cycle ({} cycles)",
                         cycles.size());
    for (const auto& c : costs)
      if (!c.is_number() || !std::isfinite(c.get<double>()))
        return "'cycle_costs' holds a value that is not a finite number";
    const auto criterion = recorded_criterion(j);
    if (!criterion) return {};  // a plugin this tailor lacks: not recomputable here
    // Field criteria: every field lies in [field_floor, 1] and an edge's
    // weight grows with its endpoints' fields, so a cycle's cost lies
    // between its weights with every field at the floor and at 1.
    const int n_fields = criterion->field_count();
    double floor = 0.05;
    if (n_fields > 0 && j.contains("options") && j["options"].is_object() &&
        j["options"].contains("criterion_options") &&
        j["options"]["criterion_options"].is_object() &&
        j["options"]["criterion_options"].contains("field_floor"))
      floor = j["options"]["criterion_options"]["field_floor"].get<double>();
    const std::vector<double> low(n_fields, floor), high(n_fields, 1.0);
    double sum = 0;
    for (std::size_t c = 0; c < cycles.size(); ++c) {
      const double recorded = costs[c].get<double>();
      const auto& cycle = cycles[c];
      if (n_fields == 0) {
        const double recomputed = criterion->cycle_cost(m.positions(), {}, cycle);
        if (!close(recorded, recomputed, kExactCostTolerance))
          return fmt::format("cycle {} costs {} under criterion {}, but {} is recorded", c,
                             recomputed, criterion->name(), recorded);
      } else {
        double lo = 0, hi = 0;
        for (std::size_t i = 0; i < cycle.size(); ++i) {
          const auto& pa = m.position(cycle[i]);
          const auto& pb = m.position(cycle[(i + 1) % cycle.size()]);
          lo += criterion->edge_weight(pa, pb, low, low);
          hi += criterion->edge_weight(pa, pb, high, high);
        }
        if (!(recorded >= lo * (1 - kExactCostTolerance) &&
              recorded <= hi * (1 + kExactCostTolerance)))
          return fmt::format(
              "cycle {} is recorded to cost {}, outside what criterion {} gives it ({} to {})", c,
              recorded, criterion->name(), lo, hi);
      }
      sum += recorded;
    }
    if (j.contains("total_cost")) {
      const double total = j.at("total_cost").get<double>();
      const core::CowArray<Eigen::Vector3d> positions(m.positions());
      const core::CowArray<std::array<mesh::Index, 3>> triangles(m.triangles());
      const core::CowArray<int> face_patch(r.face_patch);
      const double patch = criterion->patch_cost(positions, triangles, face_patch, r.n_patches);
      if (!std::isfinite(total) || !close(total, sum + patch, kExactCostTolerance))
        return fmt::format("records total cost {}, but its cycle costs{} sum to {}", total,
                           patch != 0 ? fmt::format(" and patch cost {}", patch) : std::string(),
                           sum + patch);
    }
  } catch (const nlohmann::json::exception& e) {
    return fmt::format("malformed record ({})", e.what());
  } catch (const InvalidInput& e) {
    return fmt::format("malformed record ({})", e.what());
  }
  return {};
}

}  // namespace tailor::apps
