// Checked reading of a map's files (see map_file_checks.h).
#include "apps/map_file_checks.h"

#include <cmath>

#include <fmt/format.h>

#include "framework/core/error.h"
#include "framework/io/json_file.h"

namespace tailor::apps {

std::string map_face_problem(const std::vector<std::int32_t>& face, std::int64_t target_faces) {
  for (std::size_t v = 0; v < face.size(); ++v)
    if (face[v] < -1 || face[v] >= target_faces)
      return fmt::format("vertex {} has face {}, outside -1..{}", v, face[v], target_faces - 1);
  return "";
}

void check_map_header(const io::H5Reader& h5, const std::string& path,
                      const MapMeshCounts& meshes) {
  auto fail = [&](const std::string& problem) {
    return ReadError(fmt::format("{}: {}", path, problem));
  };
  if (!h5.has_attr("/", "schema")) throw fail("no 'schema' attribute (not a Tailor map file)");
  if (const std::string schema = h5.attr_string("/", "schema"); schema != kMapSchema)
    throw fail(fmt::format("schema {}, not '{}' (not a Tailor map file)",
                           io::json_excerpt(nlohmann::json(schema)), kMapSchema));
  if (!h5.has_attr("/", "schema_version")) throw fail("no 'schema_version' attribute");
  if (const std::int64_t v = h5.attr_i64("/", "schema_version");
      v < kOldestMapSchemaVersion || v > kMapSchemaVersion)
    throw fail(fmt::format(
        "schema version {}, but this tailor reads map files of versions {}..{} (made by another "
        "tailor?)",
        v, kOldestMapSchemaVersion, kMapSchemaVersion));
  const std::pair<const char*, std::int64_t> counts[] = {{"vertices_a", meshes.vertices_a},
                                                         {"vertices_b", meshes.vertices_b},
                                                         {"faces_a", meshes.faces_a},
                                                         {"faces_b", meshes.faces_b}};
  for (const auto& [name, expected] : counts) {
    const bool vertices = name[0] == 'v';
    if (!h5.has_attr("/", name)) {
      if (vertices) throw fail(fmt::format("no '{}' attribute", name));
      continue;  // older map files record no face counts
    }
    if (const std::int64_t recorded = h5.attr_i64("/", name); recorded != expected)
      throw fail(fmt::format(
          "'{}' is {}, but the mapped mesh has {} {} (the meshes changed since the map was made?)",
          name, recorded, expected, vertices ? "vertices" : "faces"));
  }
}

MapDirection read_map_direction(const io::H5Reader& h5, const std::string& path,
                                const std::string& group, std::int64_t source_vertices,
                                std::int64_t target_faces, bool with_barycentric) {
  auto fail = [&](const std::string& dataset, const std::string& problem) {
    return ReadError(fmt::format("{}: {}/{}: {} (the meshes changed since the map was made?)", path,
                                 group, dataset, problem));
  };
  const std::size_t n = static_cast<std::size_t>(source_vertices);
  MapDirection d;
  std::size_t rows = 0, cols = 0;
  d.face = h5.read_i32(group + "/face", &rows, &cols);
  if (rows != n || cols != 1)
    throw fail("face", fmt::format("{} x {} values for {} vertices", rows, cols, n));
  if (const std::string p = map_face_problem(d.face, target_faces); !p.empty())
    throw fail("face", p);
  auto read_xyz = [&](const std::string& name) {
    std::vector<double> x = h5.read_f64(group + "/" + name, &rows, &cols);
    if (rows != n || cols != 3)
      throw fail(name, fmt::format("{} x {} values for {} vertices x 3", rows, cols, n));
    return x;
  };
  if (with_barycentric) d.barycentric = read_xyz("barycentric");
  d.position = read_xyz("position");
  if (const std::string p = map_value_problem(d.position, {}); !p.empty())
    throw fail("position", p);
  if (const std::string p = map_value_problem(d.barycentric, d.face); !p.empty())
    throw fail("barycentric", p);
  return d;
}

std::string map_value_problem(const std::vector<double>& xyz,
                              const std::vector<std::int32_t>& face) {
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const std::size_t v = i / 3;
    if (!face.empty() && (v >= face.size() || face[v] < 0)) continue;  // unmapped
    if (!std::isfinite(xyz[i]))
      return fmt::format("vertex {} has the value {} (a map holds finite numbers)", v, xyz[i]);
  }
  return "";
}

namespace {

// The first leaf of v that is neither a number nor null (its path in
// `where`), or nullptr.
const nlohmann::json* non_numeric_leaf(const nlohmann::json& v, std::string& where) {
  if (!v.is_structured()) return v.is_number() || v.is_null() ? nullptr : &v;
  for (const auto& [key, x] : v.items()) {
    const std::size_t length = where.size();
    where += "." + key;
    if (const nlohmann::json* bad = non_numeric_leaf(x, where)) return bad;
    where.resize(length);
  }
  return nullptr;
}

}  // namespace

bool metrics_are_numeric(const nlohmann::json& metrics, std::string* why) {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (!metrics.is_object()) return fail("metrics.json is not a JSON object");
  for (const char* d : {"a_to_b", "b_to_a"}) {
    if (!metrics.contains(d) || !metrics.at(d).is_object())
      return fail(fmt::format("no '{}' object", d));
    const nlohmann::json& dir = metrics.at(d);
    if (!dir.contains("metrics") || !dir.at("metrics").is_object())
      return fail(fmt::format("no '{}.metrics' object", d));
    for (const char* key : {"metrics", "before_smoothing", "round_trip_mean", "round_trip_max"}) {
      if (!dir.contains(key)) continue;
      std::string where = fmt::format("{}.{}", d, key);
      if (const nlohmann::json* bad = non_numeric_leaf(dir.at(key), where))
        return fail(fmt::format("'{}' is not a number: {}", where, io::json_excerpt(*bad)));
    }
  }
  for (const char* key : {"seconds", "domain_overlap"})
    if (metrics.contains(key) && !metrics.at(key).is_number() && !metrics.at(key).is_null())
      return fail(fmt::format("'{}' is not a number: {}", key, io::json_excerpt(metrics.at(key))));
  return true;
}

}  // namespace tailor::apps
