// `tailor info M [--json]`: reads and checks a mesh and reports its topology,
// whether it admits a pants decomposition, and every problem found.
// Exit status: 0 usable, 2 read but unusable, 1 unreadable.
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "framework/core/error.h"
#include "framework/io/read_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "framework/topology/topology.h"

namespace tailor::apps {
namespace {

struct InfoOptions {
  std::string input;
  bool json = false;
  bool largest_component = false;
  bool reorient = false;
};

int run_info(const InfoOptions& o) {
  mesh::PolygonSoup soup;
  try {
    soup = io::read_mesh(o.input);
  } catch (const ReadError& e) {
    if (o.json) {
      nlohmann::json j = {{"file", o.input}, {"readable", false}, {"problems", {e.what()}}};
      std::cout << j.dump(2) << "\n";
    }
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  mesh::MeshCheckResult check = mesh::check_mesh(
      soup, {.keep_largest_component = o.largest_component, .reorient = o.reorient});
  nlohmann::json j;
  j["file"] = o.input;
  j["readable"] = true;
  j["usable"] = check.ok();
  j["components"] = check.components;
  nlohmann::json problems = nlohmann::json::array(), warnings = nlohmann::json::array();
  for (const auto& p : check.errors) problems.push_back(p.message);
  for (const auto& p : check.warnings) warnings.push_back(p.message);
  topology::Topology topo;
  if (check.ok()) {
    topo = topology::compute_topology(*check.mesh);
    const auto& t = topo.type;
    j["vertices"] = topo.vertices;
    j["edges"] = topo.edges;
    j["faces"] = topo.faces;
    j["euler_characteristic"] = topo.euler_characteristic;
    j["genus"] = t.genus;
    j["boundaries"] = t.boundaries;
    j["boundary_lengths"] = topo.boundary_lengths;
    nlohmann::json sizes = nlohmann::json::array();
    for (const auto& l : topo.boundary_loops) sizes.push_back(l.size());
    j["boundary_sizes"] = sizes;
    j["surface_type"] = t.name();
    j["admits_pants_decomposition"] = t.admits_pants_decomposition();
    j["cycles"] = t.admits_pants_decomposition() ? nlohmann::json(t.n_cycles()) : nlohmann::json();
    j["pants"] = t.admits_pants_decomposition() ? nlohmann::json(t.n_pants()) : nlohmann::json();
    if (!t.admits_pants_decomposition()) j["why_no_decomposition"] = t.why_no_decomposition();
  } else {
    j["vertices"] = check.input_vertices;
    j["faces"] = check.input_faces;
    for (const char* key :
         {"edges", "euler_characteristic", "genus", "boundaries", "cycles", "pants"})
      j[key] = nullptr;
    j["admits_pants_decomposition"] = false;
  }
  j["problems"] = problems;
  j["warnings"] = warnings;

  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("file:        {}\n", o.input);
    if (check.ok()) {
      const auto& t = topo.type;
      std::cout << fmt::format("vertices:    {}\nedges:       {}\nfaces:       {}\n", topo.vertices,
                               topo.edges, topo.faces);
      std::cout << fmt::format("euler char.: {}\ncomponents:  {}\ngenus:       {}\n",
                               topo.euler_characteristic, check.components, t.genus);
      std::cout << fmt::format("boundaries:  {}", t.boundaries);
      if (t.boundaries) {
        std::cout << " (edges per loop:";
        for (std::size_t i = 0; i < topo.boundary_loops.size() && i < 12; ++i)
          std::cout << " " << topo.boundary_loops[i].size();
        if (topo.boundary_loops.size() > 12) std::cout << " ...";
        std::cout << ")";
      }
      std::cout << "\n";
      if (t.admits_pants_decomposition())
        std::cout << fmt::format("pants decomposition: yes, {} cycles, {} pants\n", t.n_cycles(),
                                 t.n_pants());
      else
        std::cout << fmt::format("pants decomposition: none: {}\n", t.why_no_decomposition());
    } else {
      std::cout << fmt::format("vertices:    {} (as read)\nfaces:       {} (as read)\n",
                               check.input_vertices, check.input_faces);
    }
    for (const auto& p : check.warnings) std::cout << "warning: " << p.message << "\n";
  }
  for (const auto& p : check.errors) std::cerr << "error: " << p.message << "\n";
  return check.ok() ? 0 : 2;
}

}  // namespace

Runner add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* sub =
      app.add_subcommand("info", "Report topology and problems of a mesh (OFF, OBJ, PLY, STL)");
  sub->add_option("mesh", options->input, "Input mesh file")->required();
  sub->add_flag("--json", options->json, "Print the report as JSON");
  sub->add_flag("--largest-component", options->largest_component,
                "Keep only the largest connected component");
  sub->add_flag("--reorient", options->reorient, "Fix inconsistent face orientation");
  return [options] { return run_info(*options); };
}

}  // namespace tailor::apps
