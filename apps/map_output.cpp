// Map outputs: HDF5 (schema in docs/mapping.md), PLY, JSON.
#include "apps/map_output.h"

#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/core/run_id.h"
#include "framework/io/atomic_file.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/png_image.h"
#include "framework/io/write_mesh.h"

namespace tailor::apps {

namespace fs = std::filesystem;

MapOutputNames map_output_names(const std::string& input_a, const std::string& input_b) {
  MapOutputNames n;
  n.a = fs::path(input_a).stem().string();
  n.b = fs::path(input_b).stem().string();
  if (n.a == n.b) n.a += "_0", n.b += "_1";
  n.map_file = fmt::format("map_{}_to_{}.h5", n.a, n.b);
  n.a_on_b = fmt::format("{}_on_{}.ply", n.a, n.b);
  n.b_on_a = fmt::format("{}_on_{}.ply", n.b, n.a);
  return n;
}

namespace {

void write_direction(io::H5Writer& h5, const std::string& group, const map::DirectionalMap& d) {
  h5.group(group);
  std::vector<std::int32_t> face;
  std::vector<double> bary, position;
  for (std::size_t v = 0; v < d.position.size(); ++v) {
    face.push_back(d.on_target[v].face);
    for (int i = 0; i < 3; ++i) {
      bary.push_back(d.on_target[v].bary[i]);
      position.push_back(d.position[v][i]);
    }
  }
  h5.write(group + "/face", face);
  h5.write(group + "/barycentric", bary, 3);
  h5.write(group + "/position", position, 3);
  const std::string g = "/" + group;
  h5.attr(g, "flipped_triangles", static_cast<std::int64_t>(d.metrics.flipped));
  h5.attr(g, "unmapped_vertices", static_cast<std::int64_t>(d.metrics.unmapped));
  h5.attr(g, "symmetric_dirichlet", d.metrics.symmetric_dirichlet);
  h5.attr(g, "conformal_max", d.metrics.conformal_max);
  h5.attr(g, "coverage", d.metrics.coverage);
  h5.attr(g, "round_trip_mean", d.round_trip_mean);
  h5.attr(g, "round_trip_max", d.round_trip_max);
}

// Per half-patch both flattenings on the common domain (uv, triangles,
// boundary loop) and the domain_overlap computed from them, so that
// `tailor validate` recomputes the certificate from the file.
void write_half_patches(io::H5Writer& h5, const std::vector<map::HalfPatchReport>& patches) {
  h5.group("half_patches");
  h5.attr("/half_patches", "count", static_cast<std::int64_t>(patches.size()));
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const map::HalfPatchReport& r = patches[i];
    const std::string g = fmt::format("half_patches/{:03d}", i);
    h5.group(g);
    for (const auto& [side, uv, tris, loop] :
         {std::tuple{"a", &r.uv_a, &r.triangles_a, &r.boundary_a},
          std::tuple{"b", &r.uv_b, &r.triangles_b, &r.boundary_b}}) {
      std::vector<double> xy;
      for (const auto& q : *uv) xy.push_back(q.x()), xy.push_back(q.y());
      std::vector<std::int32_t> t;
      for (const auto& f : *tris) t.insert(t.end(), f.begin(), f.end());
      h5.write(g + "/uv_" + side, xy, 2);
      h5.write(g + "/triangles_" + side, t, 3);
      h5.write(g + "/boundary_" + side, std::vector<std::int32_t>(loop->begin(), loop->end()));
    }
    h5.attr("/" + g, "pants", static_cast<std::int64_t>(r.pants));
    h5.attr("/" + g, "half", static_cast<std::int64_t>(r.half));
    h5.attr("/" + g, "domain_overlap", r.domain_overlap);
    h5.attr("/" + g, "common_boundary", r.common_boundary);
  }
}

// One picture per pants: its two hexagons (rows) flattened from A and from
// B (columns) on their common planar hexagon, triangles coloured by their
// angle distortion (0 dark blue .. >= 0.5 yellow, the ramp at the bottom).
void write_flattening_picture(const std::string& path, const map::HalfPatchReport& h0,
                              const map::HalfPatchReport& h1) {
  constexpr int kPanel = 480, kMargin = 10, kBar = 24;
  io::RgbImage image(2 * kPanel, 2 * kPanel + kBar + kMargin);
  const map::HalfPatchReport* halves[2] = {&h0, &h1};
  for (int row = 0; row < 2; ++row) {
    const map::HalfPatchReport& r = *halves[row];
    Eigen::Vector2d lo = r.corners[0], hi = r.corners[0];
    for (const auto& c : map::outline({r.corners, r.controls}))
      lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
    const double scale = (kPanel - 2 * kMargin) / std::max((hi - lo).maxCoeff(), 1e-300);
    for (int col = 0; col < 2; ++col) {
      const auto& uv = col == 0 ? r.uv_a : r.uv_b;
      const auto& tris = col == 0 ? r.triangles_a : r.triangles_b;
      const auto& eps = col == 0 ? r.triangle_eps_a : r.triangle_eps_b;
      const Eigen::Vector2d origin(col * kPanel + kMargin, row * kPanel + kMargin);
      auto px = [&](const Eigen::Vector2d& p) {
        // y up in the domain, down in the picture
        return Eigen::Vector2d(origin.x() + (p.x() - lo.x()) * scale,
                               origin.y() + (hi.y() - p.y()) * scale);
      };
      for (std::size_t f = 0; f < tris.size(); ++f)
        image.fill_triangle(px(uv[tris[f][0]]), px(uv[tris[f][1]]), px(uv[tris[f][2]]),
                            io::colour_ramp(eps[f] / 0.5));
      const std::vector<Eigen::Vector2d> edge = map::outline({r.corners, r.controls});
      for (std::size_t k = 0; k < edge.size(); ++k)
        image.line(px(edge[k]), px(edge[(k + 1) % edge.size()]), {0, 0, 0}, 2);
    }
  }
  for (int x = 0; x < image.width(); ++x)
    image.fill_rect(x, 2 * kPanel + kMargin, x + 1, 2 * kPanel + kMargin + kBar,
                    io::colour_ramp(static_cast<double>(x) / (image.width() - 1)));
  image.write_png(path);
}

}  // namespace

void write_map_outputs(const std::string& dir, const MapOutputNames& names,
                       const std::array<MappedSurface, 2>& surfaces, const map::CrossMap& result,
                       const map::CrossMapOptions& options, double seconds) {
  const fs::path out(dir);
  const mesh::TriangleMesh& a = *surfaces[0].mesh;
  const mesh::TriangleMesh& b = *surfaces[1].mesh;
  // The mapped mesh of each surface, as a file the readers (validate,
  // morph, view) load: the input, or the refined mesh written here.
  std::array<std::string, 2> mesh_path;
  for (int k = 0; k < 2; ++k) {
    const MappedSurface& s = surfaces[k];
    if (!s.mesh_file.empty()) io::write_off(s.mesh_file, s.mesh->positions(), s.mesh->triangles());
    mesh_path[k] = fs::absolute(s.mesh_file.empty() ? s.input : s.mesh_file).string();
  }
  nlohmann::json metrics = result.to_json();
  metrics["schema"] = "tailor-map";
  metrics["surfaces"] = nlohmann::json::object();
  for (int k = 0; k < 2; ++k) {
    const MappedSurface& s = surfaces[k];
    metrics["surfaces"][k == 0 ? "a" : "b"] = {{"name", k == 0 ? names.a : names.b},
                                               {"input", fs::absolute(s.input).string()},
                                               {"mesh", mesh_path[k]},
                                               {"refined", !s.mesh_file.empty()},
                                               {"input_vertices", s.input_vertices},
                                               {"vertices", s.mesh->n_vertices()},
                                               {"faces", s.mesh->n_faces()}};
  }
  metrics["options"] = {{"hexagon", map::to_string(options.layout)},
                        {"interior", map::to_string(options.interior)},
                        {"curve_anchor", map::to_string(options.anchor)},
                        {"seams", map::to_string(options.seams)},
                        {"seam_winding", options.match_seam_winding ? "match" : "free"},
                        {"hexagon_sides", options.optimizer.curved_sides ? "curved" : "straight"},
                        {"smooth_iterations", options.smoothing.iterations},
                        {"smooth_band", options.smoothing.band},
                        {"untangle_rounds", options.smoothing.untangle_rounds},
                        {"hexagon_iterations", options.optimizer.max_iterations},
                        {"composed_iterations", options.composed.max_iterations}};
  metrics["seconds"] = seconds;
  if (!core::current_run_id().empty()) metrics["run_id"] = core::current_run_id();
  metrics["files"] = {{"map", names.map_file},
                      {"a_on_b", names.a_on_b},
                      {"b_on_a", names.b_on_a},
                      {"flattening", "flattening/pants_NNN.png"}};

  io::H5Writer h5((out / names.map_file).string());
  h5.attr("/", "schema", std::string("tailor-map"));
  // Version 2: the half-patches' flattenings (the bijectivity certificate).
  h5.attr("/", "schema_version", std::int64_t{2});
  h5.attr("/", "input_a", fs::absolute(surfaces[0].input).string());
  h5.attr("/", "input_b", fs::absolute(surfaces[1].input).string());
  h5.attr("/", "mesh_a", mesh_path[0]);
  h5.attr("/", "mesh_b", mesh_path[1]);
  h5.attr("/", "vertices_a", static_cast<std::int64_t>(a.n_vertices()));
  h5.attr("/", "vertices_b", static_cast<std::int64_t>(b.n_vertices()));
  h5.attr("/", "faces_a", static_cast<std::int64_t>(a.n_faces()));
  h5.attr("/", "faces_b", static_cast<std::int64_t>(b.n_faces()));
  h5.attr("/", "metrics_json", metrics.dump());
  if (!core::current_run_id().empty()) h5.attr("/", "run_id", core::current_run_id());
  write_direction(h5, "a_to_b", result.a_to_b);
  write_direction(h5, "b_to_a", result.b_to_a);
  write_half_patches(h5, result.half_patches);
  h5.commit();
  io::write_ply((out / names.a_on_b).string(), result.a_to_b.position, a.triangles());
  io::write_ply((out / names.b_on_a).string(), result.b_to_a.position, b.triangles());
  fs::create_directories(out / "flattening");
  for (std::size_t i = 0; i + 1 < result.half_patches.size(); i += 2)
    write_flattening_picture(
        (out / "flattening" / fmt::format("pants_{:03d}.png", result.half_patches[i].pants))
            .string(),
        result.half_patches[i], result.half_patches[i + 1]);
  io::write_text_atomically((out / "metrics.json").string(), metrics.dump(1) + "\n");
}

}  // namespace tailor::apps
