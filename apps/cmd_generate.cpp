// `tailor generate --genus G --vertices N --out F`: writes a closed, manifold,
// well-shaped test surface of genus G with about N vertices (deterministic).
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/mesh_output.h"
#include "framework/core/error.h"
#include "framework/generate/genus_surface.h"

namespace tailor::apps {
namespace {

struct GenerateOptions {
  int genus = 3;
  std::int64_t vertices = 10000;
  double bend = 0, taper = 0, major_radius = 3;
  std::string out;
};

int run_generate(const GenerateOptions& o) {
  generate::GenusSurfaceOptions g{.genus = o.genus,
                                  .target_vertices = o.vertices,
                                  .bend_degrees = o.bend,
                                  .taper = o.taper,
                                  .major_radius = o.major_radius};
  std::string why;
  if (!g.is_valid(&why)) throw InvalidInput(why);
  const auto t0 = std::chrono::steady_clock::now();
  const generate::GeneratedSurface s = generate::generate_genus_surface(g);
  write_mesh_by_extension(o.out, s.positions, s.triangles);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << fmt::format("generated genus {} surface: {} vertices, {} faces -> {} ({:.2f} s)\n",
                           o.genus, s.positions.size(), s.triangles.size(), o.out, secs);
  return 0;
}

}  // namespace

Runner add_generate_command(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub =
      app.add_subcommand("generate", "Write a closed genus-G test surface (OFF, OBJ or PLY)");
  sub->add_option("--genus", o->genus, "Genus (number of handles), 1..64")->capture_default_str();
  sub->add_option("--bend", o->bend,
                  "Bend the chain of tori by this total angle, degrees (0..180): a second shape "
                  "for cross-surface maps")
      ->capture_default_str();
  sub->add_option("--taper", o->taper,
                  "Scale the cross-section from 1 - taper to 1 + taper along the chain (0..0.5)")
      ->capture_default_str();
  sub->add_option("--major-radius", o->major_radius,
                  "Major radius of each torus in tube radii (1.5..6): below 2 the tori are fat "
                  "with small holes, like the chunky triple tori of the literature")
      ->capture_default_str();
  sub->add_option("--vertices", o->vertices, "Approximate vertex count, 1000..2000000")
      ->capture_default_str();
  sub->add_option("--out", o->out, "Output mesh file (.off, .obj or .ply)")->required();
  return [o] { return run_generate(*o); };
}

}  // namespace tailor::apps
