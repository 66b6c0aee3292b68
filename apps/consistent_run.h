// `tailor consistent` as a function, so that `tailor map` runs the same
// pipeline (same options, same outputs) before it builds the map.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/run_options.h"
#include "framework/consistent/consistent_decomposition.h"
#include "framework/consistent/surgery.h"
#include "framework/mesh/triangle_mesh.h"
#include "framework/pd/decomposition.h"

namespace tailor::apps {

struct ConsistentCliOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::string correspondence_file;
  /// Corresponding landmarks, punched as surgery holes (mapped exactly).
  std::string landmarks_file;
  std::vector<std::string> loops_files;
  std::vector<double> weights;
  double cycle_matching = 1;  // search::SearchOptions::cycle_matching
  std::string loop_transfer = "auto";
  std::string arc_guide = "auto";
  std::string match_resolution = "on";
  RunOptions run;
  /// Refuse (one line, before any output) surfaces that would need torn
  /// handles (different genus): the map stage cannot use them yet.
  bool refuse_torn_handles = false;
  /// A --correspondence file of landmarks only is used as --landmarks (`map`).
  bool landmark_holes = false;
  /// The command named in the output folder's run marker (apps/run_folder.h).
  std::string run_command = "consistent";
};

/// Registers the meshes, --out and the consistent options on `sub`; with
/// `pair` the meshes are two and optional (`map --from DIR` reads them).
void add_consistent_options(CLI::App* sub, ConsistentCliOptions& o, bool pair = false);

struct ConsistentOutputs {
  std::vector<std::string> inputs;                // the input paths
  std::vector<mesh::TriangleMesh> meshes;         // the inputs as read
  std::vector<pd::Decomposition> decompositions;  // final, validated, consistent
  consistent::Correspondence correspondence;
  std::vector<consistent::SurgeryResult> surgery;  // per surface with surgery (else empty)
  std::vector<std::string> folders;                // DIR/<k>-<stem>
};

/// Runs `tailor consistent` and writes its outputs to c.out.
/// \throw ReadError / InvalidInput / AlgorithmError with one line.
ConsistentOutputs run_consistent(const ConsistentCliOptions& c, const CLI::App& app);

}  // namespace tailor::apps
