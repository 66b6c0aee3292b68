// Reading and writing a decomposition's output folder: decomposition.json,
// the mesh the cycles index into (mesh.off), patches.ply (per-face patch id
// and color) and cycles.obj (each cycle as a closed polyline). Every file is
// written to a temporary name and renamed into place, and decomposition.json
// comes last, so a failure never leaves half a file or a JSON without its mesh.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "framework/pd/decomposition.h"

namespace tailor::pd {

/// The JSON document of a decomposition (schema in docs/decomposition-json.md).
/// `extra` keys are merged in (e.g. input path, options).
nlohmann::json decomposition_to_json(const Decomposition& dec, const std::string& mesh_file,
                                     const nlohmann::json& extra = {});

/// Creates the output folder, or checks that an existing one may be
/// reused: it must be empty or hold a previous tailor output
/// (decomposition.json, consistent.json, trajectory.h5 or the run marker
/// .tailor-run), or only what a run killed before writing its marker leaves
/// (`*.tmp.*` temporaries, and subfolders holding only those).
/// \throw InvalidInput otherwise (nothing is touched).
void prepare_output_folder(const std::string& dir);

/// Writes the output files, each atomically (temporary file, then rename),
/// decomposition.json last, so it only appears when everything else is there.
/// \throw InvalidInput if `dir` cannot be used (see prepare_output_folder).
void write_decomposition_folder(const std::string& dir, const Decomposition& dec,
                                const nlohmann::json& extra = {});

struct DecompositionFile {
  /// The boundary loops in the order boundary slots index (empty in files
  /// written before they were recorded: then topological order).
  std::vector<std::vector<Index>> boundary_loops;
  std::string mesh_path;  // resolved against the JSON's folder
  std::vector<std::vector<Index>> cycles;
  std::vector<Pants> pants;
  nlohmann::json json;
};

/// Reads decomposition.json; every index (cycle and boundary vertices, slots)
/// is an exact integer within the counts the file records.
/// \throw ReadError when missing, malformed or out of range.
DecompositionFile read_decomposition_json(const std::string& path);

/// A pants slot: {"cycle": c, "side": +-1} with c < n_cycles, or {"boundary": b}
/// with b < n_boundaries. \throw InvalidInput (exact integers, in range).
BoundaryRef boundary_ref_from_json(const nlohmann::json& j, int n_cycles, int n_boundaries);
nlohmann::json boundary_ref_to_json(const BoundaryRef& r);

}  // namespace tailor::pd
