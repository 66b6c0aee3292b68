// `tailor morph DIR --frames N --out FRAMES`: a morph along a cross-surface
// map made by `tailor map` (DIR): N meshes (PLY) that move the source's
// vertices linearly from where they are (frame 0) to their images on the
// target (frame N - 1), and texture transfer: per-vertex colours or UVs of
// the source (PLY red/green/blue/alpha, u/v, s/t, texture_u/texture_v) are
// carried to the target's vertices through the reverse map
// (<target>_textured.ply).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/map_file_checks.h"
#include "apps/run_folder.h"
#include "framework/core/error.h"
#include "framework/io/atomic_file.h"
#include "framework/io/guarded_read.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/json_file.h"
#include "framework/io/read_mesh.h"
#include "framework/io/write_mesh.h"
#include "framework/map/triangle_locator.h"
#include "framework/mesh/mesh_check.h"

namespace tailor::apps {
namespace {

namespace fs = std::filesystem;
using mesh::Index;

struct MorphOptions {
  std::string dir;
  std::string out;
  int frames = 10;
  std::string direction = "a-to-b";
  bool quiet = false;
};

std::string json_string(const nlohmann::json& j, const std::string& what) {
  if (!j.is_string()) throw ReadError(fmt::format("metrics.json: {} is missing", what));
  return j.get<std::string>();
}

int run_morph_checked(const MorphOptions& o) {
  if (o.frames < 2 || o.frames > 10000)
    throw InvalidInput(fmt::format("--frames must be in 2..10000, not {}", o.frames));
  const bool forward = o.direction == "a-to-b";
  if (!forward && o.direction != "b-to-a")
    throw InvalidInput(fmt::format("--direction must be a-to-b or b-to-a, not '{}'", o.direction));
  const fs::path dir(o.dir);
  if (const std::string problem = run_folder_problem(o.dir); !problem.empty())
    throw ReadError(problem);  // not complete, or parts of different runs
  // Not const: a missing key reads as null (and is refused below), never out of range.
  nlohmann::json metrics = io::read_json_file((dir / "metrics.json").string(),
                                              "map metrics (is this a `tailor map` folder?)");
  if (metrics.value("schema", "") != "tailor-map")
    throw ReadError(fmt::format("{}: not a map's metrics.json", (dir / "metrics.json").string()));
  const std::string from = forward ? "a" : "b", to = forward ? "b" : "a";
  const std::string from_input = json_string(metrics["surfaces"][from]["input"], "the input");
  const std::string to_input = json_string(metrics["surfaces"][to]["input"], "the input");
  const std::string from_name = json_string(metrics["surfaces"][from]["name"], "the name");
  const std::string to_name = json_string(metrics["surfaces"][to]["name"], "the name");
  const std::string map_path =
      (dir / json_string(metrics["files"]["map"], "the map file")).string();
  io::guard_hdf5_file(map_path);  // libhdf5 itself may crash on a corrupt file
  const io::H5Reader h5(map_path);
  // The mapped meshes: the inputs, or their refinements (older maps name
  // only the inputs).
  auto mesh_path = [&](const std::string& side) {
    const auto& s = metrics["surfaces"][side];
    return s.contains("mesh") ? json_string(s["mesh"], "the mapped mesh")
                              : json_string(s["input"], "the input");
  };
  const std::string from_mesh = mesh_path(from), to_mesh = mesh_path(to);
  const mesh::TriangleMesh source = mesh::load_mesh(from_mesh);
  const mesh::TriangleMesh target = mesh::load_mesh(to_mesh);
  {
    const mesh::TriangleMesh& a = forward ? source : target;
    const mesh::TriangleMesh& b = forward ? target : source;
    check_map_header(h5, map_path, {a.n_vertices(), a.n_faces(), b.n_vertices(), b.n_faces()});
  }
  // Every row and face index checked against the meshes before any is used.
  const std::vector<double> image = read_map_direction(h5, map_path, from + "_to_" + to,
                                                       source.n_vertices(), target.n_faces(), false)
                                        .position;
  fs::create_directories(o.out);
  for (int f = 0; f < o.frames; ++f) {
    const double t = static_cast<double>(f) / (o.frames - 1);
    std::vector<Eigen::Vector3d> p(source.n_vertices());
    for (Index v = 0; v < source.n_vertices(); ++v) {
      const Eigen::Vector3d y(image[3 * v], image[3 * v + 1], image[3 * v + 2]);
      p[v] = y.allFinite() ? Eigen::Vector3d((1 - t) * source.position(v) + t * y)
                           : source.position(v);
    }
    io::write_ply((fs::path(o.out) / fmt::format("frame_{:04d}.ply", f)).string(), p,
                  source.triangles());
  }
  if (!o.quiet)
    std::cerr << fmt::format("morph: {} frames of {} -> {} in {}\n", o.frames, from_name, to_name,
                             o.out);

  // Texture transfer through the reverse map.
  nlohmann::json summary = {{"frames", o.frames},
                            {"direction", o.direction},
                            {"source", from_input},
                            {"target", to_input},
                            {"textured", nullptr}};
  const mesh::PolygonSoup soup = io::read_mesh(from_input);
  const nlohmann::json& recorded_input = metrics["surfaces"][from]["input_vertices"];
  const std::size_t input_vertices =
      recorded_input.is_null()
          ? static_cast<std::size_t>(source.n_vertices())
          : static_cast<std::size_t>(io::json_integer(recorded_input, 0, io::kMaxIndexLimit,
                                                      "metrics.json: input_vertices"));
  if (soup.vertex_property_names.empty()) {
    if (!o.quiet)
      std::cerr << fmt::format("morph: {} has no per-vertex colours or UVs: no texture transfer\n",
                               from_input);
  } else if (soup.points.size() != input_vertices ||
             input_vertices > static_cast<std::size_t>(source.n_vertices())) {
    std::cerr << fmt::format(
        "warning: {}: its vertices were renumbered when read ({} in the file, {} used): no "
        "texture transfer\n",
        from_input, soup.points.size(), source.n_vertices());
  } else {
    const MapDirection reverse =
        read_map_direction(h5, map_path, to + "_to_" + from, target.n_vertices(), source.n_faces());
    const std::vector<std::int32_t>& face = reverse.face;
    const std::vector<double>& bary = reverse.barycentric;
    io::PlyVertexAttributes attrs;
    attrs.names = soup.vertex_property_names;
    // On a refined source the input's vertices come first; the others lie on
    // the input's faces and take their values from there.
    std::vector<std::pair<std::array<Index, 3>, Eigen::Vector3d>> on_input;
    if (input_vertices < static_cast<std::size_t>(source.n_vertices())) {
      const mesh::TriangleMesh input = mesh::load_mesh(from_input);
      const map::TriangleLocator locate(input.positions(), input.triangles());
      for (Index v = static_cast<Index>(input_vertices); v < source.n_vertices(); ++v) {
        const map::SurfacePoint p = locate.closest(source.position(v)).at;
        on_input.push_back({input.triangle(p.face), p.bary});
      }
    }
    for (const auto& input_values : soup.vertex_properties) {
      std::vector<double> values = input_values;
      for (const auto& [corners, bary] : on_input)
        values.push_back(bary[0] * input_values[corners[0]] + bary[1] * input_values[corners[1]] +
                         bary[2] * input_values[corners[2]]);
      std::vector<double> carried(target.n_vertices(), 0);
      for (Index w = 0; w < target.n_vertices(); ++w) {
        const std::int32_t f = face[w];
        if (f < 0) continue;  // unmapped (read_map_direction checked the range)
        const auto& tri = source.triangle(f);
        for (int i = 0; i < 3; ++i) carried[w] += bary[3 * w + i] * values[tri[i]];
      }
      attrs.values.push_back(std::move(carried));
    }
    const std::string file = to_name + "_textured.ply";
    io::write_ply((fs::path(o.out) / file).string(), target.positions(), target.triangles(),
                  nullptr, nullptr, true, &attrs);
    summary["textured"] = file;
    summary["attributes"] = attrs.names;
    std::string names;
    for (const auto& n : attrs.names) names += (names.empty() ? "" : ", ") + n;
    if (!o.quiet)
      std::cerr << fmt::format("morph: {} carried from {} to {}: {}\n", names, from_name, to_name,
                               (fs::path(o.out) / file).string());
  }
  io::write_text_atomically((fs::path(o.out) / "morph.json").string(), summary.dump(1) + "\n");
  return 0;
}

int run_morph(const MorphOptions& o) {
  try {
    return run_morph_checked(o);
  } catch (const nlohmann::json::exception& e) {
    throw ReadError(fmt::format("{}: malformed map metrics ({})", o.dir, e.what()));
  }
}

}  // namespace

Runner add_morph_command(CLI::App& app) {
  auto o = std::make_shared<MorphOptions>();
  CLI::App* sub = app.add_subcommand(
      "morph", "Morph frames along a cross-surface map (DIR of `tailor map`) and texture transfer");
  sub->add_option("dir", o->dir, "Output folder of `tailor map`")->required();
  sub->add_option("--out", o->out, "Folder for the frames (frame_0000.ply, ...)")->required();
  sub->add_option("--frames", o->frames,
                  "Number of frames, 2..10000 (first = source, last = its "
                  "image on the target)")
      ->capture_default_str();
  sub->add_option("--direction", o->direction, "a-to-b (A moves onto B) | b-to-a")
      ->capture_default_str();
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  return [o] { return run_morph(*o); };
}

}  // namespace tailor::apps
