// `tailor validate DIR/decomposition.json`: recomputes from the files alone
// whether the cycles form a pants decomposition of the mesh. Exit 0 valid,
// 1 invalid (or unreadable), with the reason.
#include <iostream>

#include <fmt/format.h>

#include "apps/commands.h"
#include "framework/core/error.h"
#include "framework/mesh/mesh_check.h"
#include "framework/pd/decomposition_io.h"
#include "framework/pd/validate.h"

namespace tailor::apps {
namespace {

struct ValidateOptions {
  std::string input;
  bool quiet = false;
};

int run_validate(const ValidateOptions& o) {
  pd::DecompositionFile file;
  mesh::TriangleMesh m;
  try {
    file = pd::read_decomposition_json(o.input);
    m = mesh::load_mesh(file.mesh_path);
  } catch (const std::exception& e) {
    std::cerr << "invalid: " << e.what() << "\n";
    return 1;
  }
  const pd::ValidationReport r = pd::validate_decomposition(m, file.cycles, file.pants.empty() ? nullptr : &file.pants);
  if (!r.valid) {
    std::cerr << fmt::format("invalid: {}: {}\n", o.input, r.reason);
    return 1;
  }
  if (!o.quiet)
    std::cout << fmt::format("valid: {}: genus {}, {} boundaries, {} cycles, {} pants (each Euler "
                             "characteristic -1 with 3 boundary loops)\n",
                             o.input, r.genus, r.boundaries, r.n_cycles, r.n_patches);
  return 0;
}

}  // namespace

Runner add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand("validate", "Check a decomposition.json independently");
  sub->add_option("decomposition", o->input, "Path to decomposition.json")->required();
  sub->add_flag("-q,--quiet", o->quiet, "Print nothing when valid");
  return [o] { return run_validate(*o); };
}

}  // namespace tailor::apps
