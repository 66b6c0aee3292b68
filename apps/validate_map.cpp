// Independent check of a map file (see validate_map.h).
#include "apps/validate_map.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "apps/map_file_checks.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/json_file.h"
#include "framework/map/embedding_certificate.h"
#include "framework/map/half_patch.h"
#include "framework/map/map_metrics.h"
#include "framework/mesh/mesh_check.h"

namespace tailor::apps {

bool is_map_file(const std::string& path) {
  try {
    const io::H5Reader h5(path);
    return h5.attr_string("/", "schema") == kMapSchema;
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

// "" when the direction is a bijective-looking map, else the problem.
std::string check_direction(const io::H5Reader& h5, const std::string& h5_path,
                            const std::string& group, const mesh::TriangleMesh& source,
                            const mesh::TriangleMesh& target) {
  // The checked reader: one row per vertex in every dataset (a short one is
  // named with its own size), faces on the target (ReadError otherwise).
  const MapDirection d =
      read_map_direction(h5, h5_path, group, source.n_vertices(), target.n_faces());
  const std::vector<std::int32_t>& face = d.face;
  const std::vector<double>& bary = d.barycentric;
  const std::vector<double>& pos = d.position;
  const std::size_t n = static_cast<std::size_t>(source.n_vertices());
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

// Above this a flattening is not an embedding, or two flattenings that
// share their boundary points (or have straight sides) are not of one domain.
constexpr double kOverlapTolerance = 1e-9;
// Curved sides through each surface's own points ("own"): the two polygons
// are inscribed in the same curves, a chord gap apart; above this they are
// not two flattenings of one hexagon at all.
constexpr double kChordGapTolerance = 0.05;

std::vector<Eigen::Vector2d> read_uv(const io::H5Reader& h5, const std::string& name) {
  std::size_t rows = 0, cols = 0;
  const std::vector<double> xy = h5.read_f64(name, &rows, &cols);
  if (cols != 2) throw std::runtime_error(fmt::format("{}: {} columns, not 2", name, cols));
  std::vector<Eigen::Vector2d> uv(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    uv[i] = Eigen::Vector2d(xy[2 * i], xy[2 * i + 1]);
    if (!uv[i].allFinite())
      throw std::runtime_error(fmt::format("{}: row {} is not finite", name, i));
  }
  return uv;
}

std::vector<mesh::Index> read_indices(const io::H5Reader& h5, const std::string& name,
                                      std::size_t want_cols, std::size_t limit) {
  std::size_t rows = 0, cols = 0;
  const std::vector<std::int32_t> v = h5.read_i32(name, &rows, &cols);
  if (cols != want_cols)
    throw std::runtime_error(fmt::format("{}: {} columns, not {}", name, cols, want_cols));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] < 0 || static_cast<std::size_t>(v[i]) >= limit)
      throw std::runtime_error(
          fmt::format("{}: entry {} is {}, outside 0..{}", name, i, v[i], limit - 1));
  return {v.begin(), v.end()};
}

struct CertificateCheck {
  std::string problem;  // "" when it holds
  double worst = 0;     // the largest domain_overlap
  int exact = 0, total = 0;
};

// The bijectivity certificate, recomputed from the half-patches' flattenings:
// every flattening an embedding, the two of a half-patch embeddings of one
// domain (exactly where their boundary points are shared or their sides
// straight), and the recorded overlaps those recomputed.
CertificateCheck check_certificate(const io::H5Reader& h5) {
  CertificateCheck out;
  if (!h5.has_attr("/half_patches", "count")) {
    out.problem = "no half-patch flattenings (the certificate)";
    return out;
  }
  const std::int64_t count = h5.attr_i64("/half_patches", "count");
  if (count < 0 || count > 1'000'000) {
    out.problem = fmt::format("half_patches: count {}", count);
    return out;
  }
  out.total = static_cast<int>(count);
  for (std::int64_t i = 0; i < count; ++i) {
    const std::string g = fmt::format("half_patches/{:03d}", i);
    std::array<map::EmbeddingCertificate, 2> c;
    for (int k = 0; k < 2; ++k) {
      const std::string side = k == 0 ? "a" : "b";
      const std::vector<Eigen::Vector2d> uv = read_uv(h5, g + "/uv_" + side);
      const std::vector<mesh::Index> flat =
          read_indices(h5, g + "/triangles_" + side, 3, uv.size());
      std::vector<std::array<mesh::Index, 3>> tris(flat.size() / 3);
      for (std::size_t f = 0; f < tris.size(); ++f)
        tris[f] = {flat[3 * f], flat[3 * f + 1], flat[3 * f + 2]};
      const std::vector<mesh::Index> loop = read_indices(h5, g + "/boundary_" + side, 1, uv.size());
      c[k] = map::certify_embedding(tris, uv, loop);
      if (!c[k].embedding(kOverlapTolerance)) {
        out.problem = fmt::format(
            "{}: surface {}'s flattening is not an embedding ({} folded triangles, boundary {}, "
            "overlap {:.3g})",
            g, k == 0 ? "A" : "B", c[k].folded, c[k].boundary_simple ? "simple" : "not simple",
            c[k].overlap);
        return out;
      }
    }
    const double overlap = map::domain_overlap(c[0], c[1]);
    const double recorded = h5.attr_f64("/" + g, "domain_overlap");
    if (!(std::abs(overlap - recorded) <= kOverlapTolerance)) {
      out.problem =
          fmt::format("{}: the recorded domain_overlap {:.3g} is not the recomputed {:.3g}", g,
                      recorded, overlap);
      return out;
    }
    const std::string boundary = h5.attr_string("/" + g, "common_boundary");
    const bool must_be_exact = boundary == "shared" || boundary == "straight";
    if (!must_be_exact && boundary != "own") {
      out.problem = fmt::format("{}: unknown common_boundary '{}'", g, boundary);
      return out;
    }
    if (!(overlap <= (must_be_exact ? kOverlapTolerance : kChordGapTolerance))) {
      out.problem = fmt::format(
          "{}: its two flattenings are not of one domain (domain_overlap {:.3g}, "
          "boundary {})",
          g, overlap, boundary);
      return out;
    }
    if (overlap <= kOverlapTolerance) ++out.exact;
    out.worst = std::max(out.worst, overlap);
  }
  return out;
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
    check_map_header(h5, path, {a.n_vertices(), a.n_faces(), b.n_vertices(), b.n_faces()});
    for (const auto& [group, s, t] : {std::tuple{"a_to_b", &a, &b}, std::tuple{"b_to_a", &b, &a}}) {
      const std::string problem = check_direction(h5, path, group, *s, *t);
      if (!problem.empty()) {
        std::cerr << fmt::format("invalid: {}: {}\n", path, problem);
        return 1;
      }
    }
    auto invalid = [&](const std::string& problem) {
      std::cerr << fmt::format("invalid: {}: {}\n", path, problem);
      return 1;
    };
    const nlohmann::json recorded =
        io::parse_json(h5.attr_string("/", "metrics_json"), path + ": metrics_json");
    if (std::string why; !metrics_are_numeric(recorded, &why)) return invalid(why);
    const bool certified = h5.attr_i64("/", "schema_version") >= 2;
    CertificateCheck certificate;
    if (certified) {
      certificate = check_certificate(h5);
      if (!certificate.problem.empty()) return invalid(certificate.problem);
      if (!recorded.contains("domain_overlap") || !recorded["domain_overlap"].is_number() ||
          !(std::abs(recorded["domain_overlap"].get<double>() - certificate.worst) <=
            kOverlapTolerance))
        return invalid("metrics: domain_overlap is not the half-patches' largest");
    }
    if (!quiet)
      std::cout << fmt::format(
          "valid: {}: both directions map every vertex ({} and {}) onto a face, no flipped "
          "triangles, {}\n",
          path, a.n_vertices(), b.n_vertices(),
          certified ? fmt::format("every half-patch's flattenings are embeddings, of one domain "
                                  "exactly on {} of {} half-patches (domain_overlap {:.1e})",
                                  certificate.exact, certificate.total, certificate.worst)
                    : "no bijectivity certificate (a map of schema version 1)");
    return 0;
  } catch (const std::exception& e) {
    // Readers' messages may start with the path already.
    const std::string what = e.what();
    const bool named = what.rfind(path + ": ", 0) == 0;
    std::cerr << fmt::format("invalid: {}\n", named ? what : path + ": " + what);
    return 1;
  }
}

}  // namespace tailor::apps
