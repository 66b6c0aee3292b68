// Viewer page data and HTML (see view_page.h).
#include "apps/view_page.h"

#include <openssl/evp.h>
#include <zlib.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "apps/map_file_checks.h"
#include "apps/map_from.h"
#include "apps/run_folder.h"
#include "framework/consistent/surgery.h"
#include "framework/core/error.h"
#include "framework/io/colors.h"
#include "framework/io/guarded_read.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/json_file.h"
#include "framework/map/map_metrics.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/pd_graph.h"
#include "framework/pd/validate.h"
#include "framework/topology/topology.h"
#include "search/trajectory_log.h"
#include "search/vocabulary.h"

#ifndef TAILOR_VIEWER_BUILD_DIR
#define TAILOR_VIEWER_BUILD_DIR ""
#endif

namespace tailor::apps {
namespace {

namespace fs = std::filesystem;
using mesh::Index;

std::string base64_of_bytes(const unsigned char* bytes, std::size_t n) {
  std::string out(4 * ((n + 2) / 3) + 1, '\0');
  // EVP_EncodeBlock takes an int length: encode in chunks of a multiple of 3.
  constexpr std::size_t chunk = 3 << 20;
  std::size_t written = 0;
  for (std::size_t at = 0; at < n; at += chunk) {
    const int len = static_cast<int>(std::min(chunk, n - at));
    written +=
        EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()) + written, bytes + at, len);
  }
  out.resize(written);
  return out;
}

// gzip (zlib's deflate with a gzip header) of n bytes.
std::string gzip_of_bytes(const unsigned char* bytes, std::size_t n) {
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw AlgorithmError("view: cannot start zlib");
  std::string out(deflateBound(&z, static_cast<uLong>(n)), '\0');
  z.next_in = const_cast<unsigned char*>(bytes);
  z.avail_in = static_cast<uInt>(n);
  z.next_out = reinterpret_cast<unsigned char*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw AlgorithmError("view: zlib could not compress a buffer");
  return out;
}

// A typed array for the page: base64, and gzipped first ("gz:" prefix) when
// large (the page inflates it with the browser's DecompressionStream), which
// shrinks a mesh's page three- to fourfold and so the time the browser takes to
// read it (a PNG is not: it is compressed already).
template <class T>
std::string base64_of(const std::vector<T>& values) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  const std::size_t n = values.size() * sizeof(T);
  if (n < (1u << 16) || n > (1ull << 31)) return base64_of_bytes(bytes, n);
  const std::string z = gzip_of_bytes(bytes, n);
  return "gz:" + base64_of_bytes(reinterpret_cast<const unsigned char*>(z.data()), z.size());
}

std::string positions_b64(const std::vector<Eigen::Vector3d>& p) {
  std::vector<float> f;
  f.reserve(3 * p.size());
  for (const auto& x : p)
    for (int i = 0; i < 3; ++i) f.push_back(static_cast<float>(x[i]));
  return base64_of(f);
}

template <class Tri>
std::string faces_b64(const std::vector<Tri>& t) {
  std::vector<std::uint32_t> f;
  f.reserve(3 * t.size());
  for (const auto& x : t)
    for (int i = 0; i < 3; ++i) f.push_back(static_cast<std::uint32_t>(x[i]));
  return base64_of(f);
}

template <class Loop>
std::string loop_b64(const Loop& l) {
  std::vector<std::uint32_t> v(l.begin(), l.end());
  return base64_of(v);
}

std::string labels_b64(const std::vector<int>& labels) {
  std::vector<std::int32_t> v(labels.begin(), labels.end());
  return base64_of(v);
}

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

// The pants of every face of a state, recomputed from its mesh and cycles.
// A logged step's faces use only some of the run's vertices (refinement adds
// more later): the mesh is restricted to the used ones, faces keep their order.
std::vector<int> face_pants_of(const std::vector<Eigen::Vector3d>& positions,
                               const std::vector<std::array<Index, 3>>& faces,
                               std::vector<std::vector<Index>> cycles,
                               const std::vector<pd::Pants>& pants,
                               const std::vector<std::vector<Index>>* boundary_loops,
                               const std::string& where) {
  std::vector<Index> new_id(positions.size(), mesh::kInvalid);
  std::vector<Eigen::Vector3d> used;
  std::vector<std::array<Index, 3>> tris = faces;
  for (auto& t : tris)
    for (Index& v : t) {
      if (v < 0 || v >= static_cast<Index>(positions.size()))
        throw ReadError(fmt::format("{}: a face uses a vertex outside the mesh", where));
      if (new_id[v] == mesh::kInvalid)
        new_id[v] = static_cast<Index>(used.size()), used.push_back(positions[v]);
      v = new_id[v];
    }
  auto remap = [&](std::vector<std::vector<Index>>& loops) {
    for (auto& l : loops)
      for (Index& v : l) {
        if (v < 0 || v >= static_cast<Index>(new_id.size()) || new_id[v] == mesh::kInvalid)
          throw ReadError(fmt::format("{}: a cycle or boundary uses a vertex no face has", where));
        v = new_id[v];
      }
  };
  remap(cycles);
  std::vector<std::vector<Index>> loops;
  if (boundary_loops) loops = *boundary_loops, remap(loops);
  const pd::ValidationReport r = pd::validate_decomposition(
      mesh::TriangleMesh(used, tris), cycles, &pants, boundary_loops ? &loops : nullptr);
  if (!r.valid)
    throw InvalidInput(fmt::format("{}: not a valid decomposition: {}", where, r.reason));
  try {
    return pd::pants_of_faces(r, pants);
  } catch (const InvalidInput& e) {
    throw InvalidInput(fmt::format("{}: {}", where, e.what()));
  }
}

std::vector<pd::Pants> pants_of_records(const std::vector<std::array<search::SlotRecord, 3>>& rec) {
  std::vector<pd::Pants> out(rec.size());
  for (std::size_t p = 0; p < rec.size(); ++p)
    for (int i = 0; i < 3; ++i)
      out[p].slots[i] = {
          .cycle = rec[p][i].cycle, .side = rec[p][i].side, .boundary = rec[p][i].boundary};
  return out;
}

nlohmann::json graph_json(const std::vector<pd::Pants>& pants, int n_cycles, int n_boundaries,
                          const std::vector<int>& holes) {
  const pd::PdGraph g = pd::build_pd_graph(pants, n_cycles, n_boundaries);
  nlohmann::json edges = nlohmann::json::array(), dangling = nlohmann::json::array();
  for (std::size_t c = 0; c < g.edges.size(); ++c)
    edges.push_back({{"cycle", c}, {"a", g.edges[c].left.pants}, {"b", g.edges[c].right.pants}});
  for (std::size_t b = 0; b < g.dangling.size(); ++b)
    dangling.push_back(
        {{"boundary", b},
         {"pants", g.dangling[b].pants},
         {"hole", std::find(holes.begin(), holes.end(), static_cast<int>(b)) != holes.end()}});
  return {
      {"nodes", pants.size()}, {"edges", edges}, {"dangling", dangling}, {"text", g.to_string()}};
}

struct SurfaceSource {
  std::string name;
  std::string decomposition_json;  // may be empty (a log alone)
  int log_surface = 0;
  bool name_from_input = false;  // a decompose folder: name it after its input
};

// The cycles with their costs (null where unknown or not finite).
template <class Loop>
nlohmann::json cycles_json(const std::vector<Loop>& cycles, const std::vector<double>& costs) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t c = 0; c < cycles.size(); ++c)
    out.push_back({{"vertices", loop_b64(cycles[c])},
                   {"cost", c < costs.size() ? number_or_null(costs[c]) : nlohmann::json()}});
  return out;
}

// Surgery holes a decomposition.json names (boundary indices).
std::vector<int> holes_of(const nlohmann::json& j) {
  if (j.contains("surgery") && j.at("surgery").contains("hole_boundaries"))
    return io::json_index_list(j.at("surgery").at("hole_boundaries"), io::kMaxIndexLimit,
                               "surgery hole_boundaries");
  return {};
}

nlohmann::json boundaries_json(const std::vector<std::vector<Index>>& loops,
                               const std::vector<int>& holes) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t b = 0; b < loops.size(); ++b) {
    const bool hole = std::find(holes.begin(), holes.end(), static_cast<int>(b)) != holes.end();
    out.push_back({{"vertices", loop_b64(loops[b])}, {"hole", hole}});
  }
  return out;
}

// A surface from its decomposition folder alone (no log).
nlohmann::json surface_from_folder(const SurfaceSource& src, nlohmann::json* graph) {
  const pd::DecompositionFile file = pd::read_decomposition_json(src.decomposition_json);
  const mesh::TriangleMesh m = mesh::load_mesh(file.mesh_path);
  std::vector<std::vector<Index>> loops = file.boundary_loops;
  if (loops.empty()) loops = topology::boundary_loops(m);
  const std::vector<int> face_pants = face_pants_of(
      m.positions(), m.triangles(), file.cycles, file.pants,
      file.boundary_loops.empty() ? nullptr : &file.boundary_loops, src.decomposition_json);
  const nlohmann::json cycles =
      cycles_json(file.cycles, file.json.value("cycle_costs", std::vector<double>{}));
  const std::vector<int> holes = holes_of(file.json);
  if (graph)
    *graph = graph_json(file.pants, static_cast<int>(file.cycles.size()),
                        static_cast<int>(loops.size()), holes);
  std::string name = src.name;
  if (src.name_from_input && file.json.contains("input") && file.json.at("input").is_string())
    name = fs::path(file.json.at("input").get<std::string>()).stem().string();
  return {{"name", name},
          {"positions", positions_b64(m.positions())},
          {"faces", faces_b64(m.triangles())},
          {"face_pants", labels_b64(face_pants)},
          {"cycles", cycles},
          {"boundaries", boundaries_json(loops, holes)},
          {"genus", file.json.value("genus", 0)},
          {"total_cost", file.json.value("total_cost", 0.0)}};
}

// Surfaces and steps from a trajectory log (single or joint).
void add_log(const std::string& log, const std::vector<SurfaceSource>& sources,
             const ViewOptions& options, nlohmann::json& data) {
  io::guard_hdf5_file(log);  // libhdf5 itself may crash on a corrupt file
  const search::TrajectoryContents first = search::read_trajectory_mesh(log, 0);
  const int n = first.n_surfaces;
  if (first.n_steps == 0) throw ReadError(fmt::format("{}: the log has no steps", log));
  nlohmann::json surfaces = nlohmann::json::array();
  nlohmann::json steps = nlohmann::json::array();
  for (int s = 0; s < first.n_steps; ++s) steps.push_back({{"surfaces", nlohmann::json::array()}});
  long long budget = options.label_budget_faces;
  for (int k = 0; k < n; ++k) {
    const search::TrajectoryContents c = k == 0 ? first : search::read_trajectory_mesh(log, k);
    const std::vector<std::vector<Index>>* loops =
        c.boundary_loops.empty() ? nullptr : &c.boundary_loops;
    std::vector<int> holes;
    std::string name = fs::path(c.input_path).stem().string();
    for (const SurfaceSource& src : sources)
      if (src.log_surface == k && !src.decomposition_json.empty()) {
        if (sources.size() > 1) name = src.name;  // consistent folders: "<k>-<stem>"
        // Holes are named by the folder's record; torn sides (a torn surface's
        // log has the torn mesh) are the boundaries after the folder's own.
        const nlohmann::json j = io::read_json_file(src.decomposition_json, "decomposition");
        holes = holes_of(j);
        if (j.contains("torn_handles"))
          for (const auto& t : j.at("torn_handles"))
            holes.push_back(io::json_index(t.at("left_boundary"), io::kMaxIndexLimit,
                                           "a torn handle's left_boundary")),
                holes.push_back(io::json_index(t.at("right_boundary"), io::kMaxIndexLimit,
                                               "a torn handle's right_boundary"));
      }
    std::vector<std::array<Index, 3>> faces = c.faces, previous_faces;
    std::vector<int> last_labels;
    for (int s = 0; s < c.n_steps; ++s) {
      const search::LoggedStep st = search::read_trajectory_step(log, s, k);
      const std::vector<std::array<Index, 3>>& step_faces = st.faces.empty() ? c.faces : st.faces;
      nlohmann::json e;
      nlohmann::json cycles = nlohmann::json::array();
      std::vector<std::vector<Index>> cyc;
      for (const auto& cy : st.cycles) {
        cycles.push_back(loop_b64(cy));
        cyc.emplace_back(cy.begin(), cy.end());
      }
      e["cycles"] = cycles;
      nlohmann::json costs = nlohmann::json::array();
      for (double x : st.cycle_costs) costs.push_back(number_or_null(x));
      e["cycle_costs"] = costs;
      e["total_cost"] = st.total_cost;
      // A step's own faces only where they change, and never the final
      // faces again (the surface has them): "faces_final" stands for them.
      if (s == 0 || step_faces != previous_faces) {
        if (step_faces == c.faces)
          e["faces_final"] = true;
        else
          e["faces"] = faces_b64(step_faces);
      }
      const bool last = s + 1 == c.n_steps;
      budget -= static_cast<long long>(step_faces.size());
      if (budget >= 0 || last) {
        last_labels = face_pants_of(c.positions, step_faces, cyc, pants_of_records(st.pants), loops,
                                    fmt::format("{}: step {} of surface {}", log, s, k));
        // The last step's labels are the surface's own (not repeated).
        if (!last) e["face_pants"] = labels_b64(last_labels);
      }
      previous_faces = step_faces;
      if (k == 0) {
        steps[s]["index"] = s;
        steps[s]["move"] = std::string(search::to_string(st.move));
        steps[s]["moved_cycle"] = st.moved_cycle;
        steps[s]["alternative"] = st.alternative;
        steps[s]["total_cost"] = st.joint_total_cost;
        steps[s]["elapsed"] = st.elapsed;
      }
      steps[s]["surfaces"].push_back(e);
      if (last) {
        const std::vector<std::vector<Index>> bl =
            loops ? *loops : topology::boundary_loops(mesh::TriangleMesh(c.positions, step_faces));
        if (k == 0)
          data["graph"] = graph_json(pants_of_records(st.pants), static_cast<int>(cyc.size()),
                                     static_cast<int>(bl.size()), holes);
        const nlohmann::json cyc_json = cycles_json(cyc, st.cycle_costs);
        surfaces.push_back({{"name", name},
                            {"positions", positions_b64(c.positions)},
                            {"faces", faces_b64(step_faces)},
                            {"face_pants", labels_b64(last_labels)},
                            {"cycles", cyc_json},
                            {"boundaries", boundaries_json(bl, holes)},
                            {"genus", c.genus},
                            {"total_cost", st.total_cost}});
      }
    }
  }
  nlohmann::json candidates = nlohmann::json::array();
  for (const search::CandidateRecord& r : search::read_trajectory_candidates(log))
    candidates.push_back({{"step", r.step},
                          {"cycle", r.cycle},
                          {"move", std::string(search::to_string(r.move))},
                          {"alternative", r.alternative},
                          {"cost", number_or_null(r.cost)},
                          {"outcome", std::string(search::to_string(r.outcome))}});
  data["surfaces"] = surfaces;
  data["search"] = {
      {"steps", steps}, {"candidates", candidates}, {"status", first.status}, {"log", log}};
}

std::string float_b64(const std::vector<double>& values) {
  std::vector<float> f(values.begin(), values.end());
  return base64_of(f);
}

// Per face of a map's input mesh: the pants of the decomposition's faces
// around its corners (majority; the decomposition's mesh is the input
// refined, with surgery holes punched, so input vertices keep a vertex there).
std::vector<int> input_face_pants(const mesh::TriangleMesh& input,
                                  const std::string& decomposition_json) {
  const pd::DecompositionFile file = pd::read_decomposition_json(decomposition_json);
  const mesh::TriangleMesh m = mesh::load_mesh(file.mesh_path);
  const std::vector<int> face_pants = face_pants_of(
      m.positions(), m.triangles(), file.cycles, file.pants,
      file.boundary_loops.empty() ? nullptr : &file.boundary_loops, decomposition_json);
  std::vector<int> vertex_pants(m.n_vertices(), -1);
  for (Index f = 0; f < m.n_faces(); ++f)
    for (Index v : m.triangle(f))
      if (vertex_pants[v] < 0) vertex_pants[v] = face_pants[f];
  std::vector<Index> to_decomposition(input.n_vertices());
  for (Index v = 0; v < input.n_vertices(); ++v)
    to_decomposition[v] = v < m.n_vertices() ? v : mesh::kInvalid;
  if (file.json.contains("surgery"))
    to_decomposition =
        consistent::apply_surgery(
            input, consistent::SurgeryPlan::from_json(file.json.at("surgery").at("plan")))
            .old_to_new;
  std::vector<int> out(input.n_faces(), -1);
  for (Index f = 0; f < input.n_faces(); ++f) {
    int label[3];
    for (int i = 0; i < 3; ++i) {
      const Index d = to_decomposition[input.triangle(f)[i]];
      label[i] = d >= 0 && d < m.n_vertices() ? vertex_pants[d] : -1;
    }
    out[f] = label[1] >= 0 && label[1] == label[2] ? label[1]
             : label[0] >= 0                       ? label[0]
             : label[1] >= 0                       ? label[1]
                                                   : label[2];
  }
  return out;
}

// A map folder's surfaces: the input meshes with their images on the other
// surface (the morph), the map's distortion per face and the pants labels,
// plus the flattened hexagons (flattening/pants_NNN.png).
void add_map(const fs::path& dir, const std::vector<SurfaceSource>& sources, nlohmann::json& data) {
  const nlohmann::json metrics = io::read_json_file((dir / "metrics.json").string(), "map metrics");
  if (metrics.value("schema", "") != "tailor-map")
    throw InvalidInput(
        fmt::format("{}: not a map's metrics.json", (dir / "metrics.json").string()));
  if (sources.size() != 2)
    throw InvalidInput(fmt::format("{}: a map folder has two surfaces", dir.string()));
  if (std::string why; !metrics_are_numeric(metrics, &why))
    throw ReadError(fmt::format("{}: {}", (dir / "metrics.json").string(), why));
  const std::string map_path = (dir / metrics.at("files").at("map").get<std::string>()).string();
  io::guard_hdf5_file(map_path);
  const io::H5Reader h5(map_path);
  const std::array<std::string, 2> side = {"a", "b"};
  std::array<mesh::TriangleMesh, 2> meshes;
  for (int k = 0; k < 2; ++k) {
    // The mapped mesh (the input, or its refinement; older maps name the input).
    const nlohmann::json& s = metrics.at("surfaces").at(side[k]);
    meshes[k] = mesh::load_mesh(s.value("mesh", s.at("input").get<std::string>()));
  }
  check_map_header(
      h5, map_path,
      {meshes[0].n_vertices(), meshes[0].n_faces(), meshes[1].n_vertices(), meshes[1].n_faces()});
  // The morph moves each surface onto its images brought into its own frame
  // (the alignment of the correspondence), so it is a change of shape, not a
  // rigid motion of one surface onto the other's place.
  const nlohmann::json corr =
      io::read_json_file((dir / "correspondence.json").string(), "correspondence");
  consistent::Similarity b_to_a;
  try {
    b_to_a = similarity_from_json(corr.at("surfaces").at(1).at("to_first"));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(fmt::format("{}: no alignment of surface 1 ({})",
                                   (dir / "correspondence.json").string(), e.what()));
  }
  const std::array<consistent::Similarity, 2> into_own = {b_to_a, b_to_a.inverse()};
  nlohmann::json surfaces = nlohmann::json::array();
  for (int k = 0; k < 2; ++k) {
    const int o = 1 - k;
    const std::string group = side[k] + "_to_" + side[o];
    // Rows and face indices checked against the meshes before any is used.
    const MapDirection d =
        read_map_direction(h5, map_path, group, meshes[k].n_vertices(), meshes[o].n_faces(), false);
    const std::vector<double>& pos = d.position;
    const std::vector<std::int32_t>& face = d.face;
    std::vector<Eigen::Vector3d> image(meshes[k].n_vertices()), morph(meshes[k].n_vertices());
    for (Index v = 0; v < meshes[k].n_vertices(); ++v) {
      image[v] = {pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]};
      morph[v] = image[v].allFinite() ? into_own[k].apply(image[v]) : image[v];
    }
    const std::vector<Index> image_face(face.begin(), face.end());
    const std::vector<double> distortion =
        map::face_distortion(meshes[k].positions(), meshes[k].triangles(), image, image_face,
                             meshes[o].positions(), meshes[o].triangles());
    surfaces.push_back(
        {{"name", metrics.at("surfaces").at(side[k]).value("name", side[k])},
         {"positions", positions_b64(meshes[k].positions())},
         {"faces", faces_b64(meshes[k].triangles())},
         {"face_pants", labels_b64(input_face_pants(meshes[k], sources[k].decomposition_json))},
         {"face_distortion", float_b64(distortion)},
         {"morph_target", positions_b64(morph)},
         {"morph_frame", k},
         {"cycles", nlohmann::json::array()},
         {"boundaries", boundaries_json(topology::boundary_loops(meshes[k]), {})}});
  }
  data["surfaces"] = surfaces;
  nlohmann::json flattening = nlohmann::json::array();
  const int n_pants = data["graph"].value("nodes", 0);
  for (int p = 0; p < n_pants; ++p) {
    const fs::path png = dir / "flattening" / fmt::format("pants_{:03d}.png", p);
    if (!fs::exists(png)) continue;
    std::ifstream in(png, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    flattening.push_back(
        {{"pants", p},
         {"png",
          base64_of_bytes(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size())}});
  }
  auto summary = [&](const std::string& d) {
    const nlohmann::json& m = metrics.at(d);
    return nlohmann::json{{"metrics", m.value("metrics", nlohmann::json())},
                          {"round_trip_mean", m.value("round_trip_mean", 0.0)}};
  };
  data["map"] = {
      {"a_to_b", summary("a_to_b")}, {"b_to_a", summary("b_to_a")}, {"flattening", flattening}};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(fmt::format("the viewer is incomplete: cannot read {}", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_once(std::string& text, const std::string& marker, const std::string& with) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos)
    throw InvalidInput(fmt::format("viewer template: no {} marker", marker));
  text.replace(at, marker.size(), with);
}

// Text that may sit inside a <script> element: no "</script" can end it
// early ("<\/" means "</" in JSON strings and in JavaScript strings).
std::string script_safe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 1)) {
    std::string next = s.substr(at + 2, 6);
    for (char& ch : next) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (next == "script") s.replace(at, 2, "<\\/");
  }
  return s;
}

// The page's data as JSON that cannot change the page's structure: every
// '<', '>' and '&' (they occur only inside strings) is written as a \u
// escape, so no input text (a file name with "</script>" or "<!--<script>")
// can end or alter the <script> element that holds it; invalid UTF-8 in a
// name is replaced, not fatal.
std::string embeddable_json(const nlohmann::json& data) {
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

nlohmann::json view_data_of(const std::string& input, const ViewOptions& options) {
  const fs::path in(input);
  // A folder must be complete and of one run (a log by itself is shown as it is).
  if (fs::is_directory(in))
    if (const std::string problem = run_folder_problem(input); !problem.empty())
      throw ReadError(problem);
  nlohmann::json data;
  data["schema"] = "tailor-view";
  data["schema_version"] = 1;
  std::vector<SurfaceSource> sources;
  std::string log;
  if (fs::is_regular_file(in) && in.extension() == ".h5") {
    log = input;
    data["kind"] = "search";
  } else if (fs::is_directory(in) && fs::exists(in / "consistent.json")) {
    const nlohmann::json summary =
        io::read_json_file((in / "consistent.json").string(), "consistent summary");
    if (summary.value("schema", "") != "tailor-consistent")
      throw InvalidInput(fmt::format(
          "{}: not a Tailor consistent folder (consistent.json has another schema)", input));
    int k = 0;
    for (const auto& s : summary.at("surfaces"))
      sources.push_back({s.value("folder", std::to_string(k)),
                         (in / s.at("decomposition").get<std::string>()).string(), k}),
          ++k;
    data["kind"] = fs::exists(in / "metrics.json") ? "map" : "consistent";
    if (fs::exists(in / "trajectory.h5")) log = (in / "trajectory.h5").string();
  } else if (fs::is_directory(in) && fs::exists(in / "decomposition.json")) {
    sources.push_back({in.filename().string(), (in / "decomposition.json").string(), 0, true});
    data["kind"] = "decomposition";
    const nlohmann::json j =
        io::read_json_file((in / "decomposition.json").string(), "decomposition");
    // The folder's own log first (a copied folder), else the one it records.
    if (fs::exists(in / "trajectory.h5"))
      log = (in / "trajectory.h5").string();
    else if (j.contains("trajectory") && j.at("trajectory").is_string() &&
             fs::exists(j.at("trajectory").get<std::string>()))
      log = j.at("trajectory").get<std::string>();
  } else if (fs::is_directory(in) && fs::exists(in / "jobs") && fs::exists(in / "summary.md")) {
    throw InvalidInput(fmt::format(
        "{}: an experiment folder: view one job's output (DIR/jobs/<id>/out), or see summary.md "
        "(with --renders N it shows pictures of the best jobs)",
        input));
  } else if (fs::is_directory(in) && fs::exists(in / "morph.json")) {
    throw InvalidInput(
        fmt::format("{}: a morph's frames: view the map folder it was made from (its page has "
                    "the morph slider)",
                    input));
  } else if (fs::exists(in)) {
    throw InvalidInput(
        fmt::format("{}: not Tailor output (want a folder with decomposition.json or "
                    "consistent.json, or a trajectory .h5)",
                    input));
  } else {
    throw ReadError(fmt::format("{}: no such file or folder", input));
  }
  if (options.no_search && !sources.empty()) log.clear();
  // A map page shows the input surfaces through the map (the decompositions'
  // search is `tailor view DIR/trajectory.h5`).
  if (data["kind"] == "map") log.clear();
  if (!log.empty()) {
    add_log(log, sources, options, data);
  } else {
    nlohmann::json surfaces = nlohmann::json::array();
    nlohmann::json graph;
    for (std::size_t k = 0; k < sources.size(); ++k)
      surfaces.push_back(surface_from_folder(sources[k], k == 0 ? &graph : nullptr));
    data["surfaces"] = surfaces;
    data["graph"] = graph;
  }
  if (data["kind"] == "map") add_map(in, sources, data);
  const int n_pants = data["graph"].value("nodes", 0);
  nlohmann::json palette = nlohmann::json::array();
  for (int p = 0; p < n_pants; ++p) {
    const auto c = io::distinct_color(p);
    palette.push_back({c[0], c[1], c[2]});
  }
  data["palette"] = palette;
  std::string names;
  for (const auto& s : data["surfaces"])
    names += (names.empty() ? "" : " / ") + s.value("name", std::string());
  data["title"] =
      fmt::format("{} of {}: {} pants", data["kind"].get<std::string>(), names, n_pants);
  return data;
}

}  // namespace

nlohmann::json view_data(const std::string& input, const ViewOptions& options) {
  try {
    return view_data_of(input, options);
  } catch (const nlohmann::json::exception& e) {
    // A record with a key missing or of the wrong type (a tampered output).
    throw ReadError(fmt::format("{}: malformed Tailor output ({})", input, e.what()));
  }
}

std::string viewer_dir() {
  const char* env = std::getenv("TAILOR_VIEWER_DIR");
  const std::string dir = env && *env ? env : TAILOR_VIEWER_BUILD_DIR;
  if (dir.empty() || !fs::exists(fs::path(dir) / "viewer.bundle.js"))
    throw InvalidInput(
        "the viewer was not built (it needs Node.js and npm: run scripts/install-deps.sh, then "
        "rebuild), "
        "or set TAILOR_VIEWER_DIR to a built viewer folder");
  return dir;
}

std::string view_page_html(const nlohmann::json& data) {
  const std::string dir = viewer_dir();
  std::string page = read_text((fs::path(dir) / "page.html").string());
  replace_once(page, "/*TAILOR_DATA*/", embeddable_json(data));
  replace_once(page, "/*TAILOR_VIEWER*/",
               script_safe(read_text((fs::path(dir) / "viewer.bundle.js").string())));
  return page;
}

}  // namespace tailor::apps
