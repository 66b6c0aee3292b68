// Independent check of a map file (see validate_map.h).
#include "apps/validate_map.h"

#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "framework/io/hdf5_file.h"
#include "framework/map/map_metrics.h"
#include "framework/mesh/mesh_check.h"

namespace tailor::apps {

bool is_map_file(const std::string& path) {
  try {
    const io::H5Reader h5(path);
    return h5.attr_string("/", "schema") == "tailor-map";
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

// "" when the direction is a bijective-looking map, else the problem.
std::string check_direction(const io::H5Reader& h5, const std::string& group,
                            const mesh::TriangleMesh& source, const mesh::TriangleMesh& target) {
  std::size_t fr = 0, fc = 0, br = 0, bc = 0, pr = 0, pc = 0;
  const std::vector<std::int32_t> face = h5.read_i32(group + "/face", &fr, &fc);
  const std::vector<double> bary = h5.read_f64(group + "/barycentric", &br, &bc);
  const std::vector<double> pos = h5.read_f64(group + "/position", &pr, &pc);
  const std::size_t n = static_cast<std::size_t>(source.n_vertices());
  if (fr != n || br != n || pr != n || bc != 3 || pc != 3)
    return fmt::format("{}: {} rows for {} vertices", group, fr, n);
  std::vector<Eigen::Vector3d> image(n);
  std::vector<mesh::Index> image_face(n);
  for (std::size_t v = 0; v < n; ++v) {
    const std::int32_t f = face[v];
    if (f < 0 || f >= target.n_faces())
      return fmt::format("{}: vertex {} is not mapped (face {})", group, v, f);
    const Eigen::Vector3d b(bary[3 * v], bary[3 * v + 1], bary[3 * v + 2]);
    if (!b.allFinite() || b.minCoeff() < -1e-9 || std::abs(b.sum() - 1) > 1e-6)
      return fmt::format("{}: vertex {} has invalid barycentric coordinates", group, v);
    const auto& t = target.triangle(f);
    const Eigen::Vector3d p =
        b[0] * target.position(t[0]) + b[1] * target.position(t[1]) + b[2] * target.position(t[2]);
    const Eigen::Vector3d stored(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
    const double scale = (target.position(t[1]) - target.position(t[0])).norm() + 1e-300;
    if (!((p - stored).norm() <= 1e-6 * scale + 1e-12))
      return fmt::format("{}: vertex {}: position does not match its face and coordinates", group,
                         v);
    image[v] = p;
    image_face[v] = f;
  }
  const map::MapMetrics m = map::map_metrics(source.positions(), source.triangles(), image,
                                             image_face, target.positions(), target.triangles());
  if (m.flipped > 0) return fmt::format("{}: {} flipped image triangles", group, m.flipped);
  return "";
}

}  // namespace

int run_validate_map(const std::string& path, bool quiet) {
  try {
    const io::H5Reader h5(path);
    // The mapped meshes (the inputs, or their refinements; older maps name
    // only the inputs).
    auto mesh_of = [&](const char* side) {
      const std::string key = std::string("mesh_") + side;
      return mesh::load_mesh(h5.has_attr("/", key)
                                 ? h5.attr_string("/", key)
                                 : h5.attr_string("/", std::string("input_") + side));
    };
    const mesh::TriangleMesh a = mesh_of("a");
    const mesh::TriangleMesh b = mesh_of("b");
    if (a.n_vertices() != h5.attr_i64("/", "vertices_a") ||
        b.n_vertices() != h5.attr_i64("/", "vertices_b"))
      throw std::runtime_error("the input meshes changed since the map was made");
    for (const auto& [group, s, t] : {std::tuple{"a_to_b", &a, &b}, std::tuple{"b_to_a", &b, &a}}) {
      const std::string problem = check_direction(h5, group, *s, *t);
      if (!problem.empty()) {
        std::cerr << fmt::format("invalid: {}: {}\n", path, problem);
        return 1;
      }
    }
    if (!quiet)
      std::cout << fmt::format(
          "valid: {}: both directions map every vertex ({} and {}) onto a face, no flipped "
          "triangles\n",
          path, a.n_vertices(), b.n_vertices());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << fmt::format("invalid: {}: {}\n", path, e.what());
    return 1;
  }
}

}  // namespace tailor::apps
