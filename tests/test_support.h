// Shared helpers for the GoogleTest suite: where the shared model folder is,
// scratch directories, and running the `tailor` CLI.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/consistent/surgery.h"
#include "framework/mesh/triangle_mesh.h"

namespace tailor::testing {

/// Whether this build runs under AddressSanitizer (scripts/sanitize.sh): its
/// shadow memory needs terabytes of address space, so tests of address-space
/// limits (ulimit -v, RLIMIT_AS) cannot run there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

/// The folder of real test meshes (../shared/models next to the repository,
/// or $TAILOR_MODELS), or nullopt when it is absent (a user's clone).
std::optional<std::filesystem::path> shared_models_dir();

/// A fresh, empty scratch directory unique to the calling test.
std::filesystem::path scratch_dir(const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr, interleaved
};
/// Runs a shell command and captures its output (stdout and stderr).
CommandResult run_shell(const std::string& command);
/// Runs `tailor <args>` and captures its output.
CommandResult run_cli(const std::string& args);
/// How many times `what` occurs in `text`.
int count_occurrences(const std::string& text, const std::string& what);
/// A refusal: exit 1 or 2, one line, one "error: " (or `validate`'s
/// "invalid: ") naming `fragment`.
void expect_one_line_refusal(const CommandResult& r, const std::string& fragment);

/// Rows of a TSV file with a header line, as column -> cell.
std::vector<std::map<std::string, std::string>> read_tsv(const std::filesystem::path& path);
/// An experiment summary's rows without the columns that are timings or
/// memory (`*_s`, job_seconds, peak_rss_mb), which differ from run to run.
std::vector<std::map<std::string, std::string>> without_timings(
    std::vector<std::map<std::string, std::string>> rows);

/// The registered criteria / strategies that the `tailor` binary has: the
/// registries' names without the test binary's own example plugins
/// (tests/extending, named "example-...").
std::vector<std::string> cli_criteria();
std::vector<std::string> cli_strategies();

/// `tailor generate --genus G --vertices N` into DIR/g<G>_<N>.off (expects success).
std::filesystem::path generated_surface_file(const std::filesystem::path& dir, int genus,
                                             int vertices);
/// The same family bent by `bend` degrees and tapered by `taper`
/// (`tailor generate --bend --taper`): DIR/g<genus>_<vertices>_bent<bend>.off.
std::filesystem::path bent_surface_file(const std::filesystem::path& dir, int genus, int vertices,
                                        double bend, double taper);
/// The generated surface under a smooth map of space without symmetry (a
/// shear and a bend out of the chain's plane, so no pants is mirror
/// symmetric): DIR/g<genus>_<vertices>_sheared.off.
std::filesystem::path sheared_surface_file(const std::filesystem::path& dir, int genus,
                                           int vertices);
/// Parses a JSON file (a test's output).
nlohmann::json read_json(const std::filesystem::path& path);

/// Writes text to a file (creating parent folders).
void write_text(const std::filesystem::path& path, const std::string& text);

/// Corresponding surgery plans of two surfaces: the extremes of the first
/// along its principal axes (vertex ids), carried to the second by the
/// alignment (positions), with the given pairs.
std::vector<consistent::SurgeryPlan> corresponding_surgery_plans(
    const mesh::TriangleMesh& a, const mesh::TriangleMesh& b, int n_points,
    std::vector<std::pair<int, int>> pairs);

/// Writes a surgery plan joining the two points of the mesh with the largest
/// and the smallest x (for a generated torus: the outer equator at +x and -x,
/// the same points at every resolution) into a pair.
void write_equator_surgery_plan(const std::filesystem::path& mesh,
                                const std::filesystem::path& plan);

}  // namespace tailor::testing
