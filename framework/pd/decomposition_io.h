// Reading and writing a decomposition's output folder: decomposition.json,
// the mesh the cycles index into (mesh.off), patches.ply (per-face patch id
// and color) and cycles.obj (each cycle as a closed polyline). The folder is
// written next to its destination and renamed into place, so a failure never
// leaves half an output.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "framework/pd/decomposition.h"

namespace tailor::pd {

/// The JSON document of a decomposition (schema in docs/decomposition-json.md).
/// `extra` keys are merged in (e.g. input path, options).
nlohmann::json decomposition_to_json(const Decomposition& dec, const std::string& mesh_file,
                                     const nlohmann::json& extra = {});

/// Writes the whole output folder atomically. An existing folder is replaced
/// only if it is empty or holds a previous decomposition.json.
/// \throw InvalidInput if `dir` exists and is something else.
void write_decomposition_folder(const std::string& dir, const Decomposition& dec,
                                const nlohmann::json& extra = {});

struct DecompositionFile {
  std::string mesh_path;  // resolved against the JSON's folder
  std::vector<std::vector<Index>> cycles;
  std::vector<Pants> pants;
  nlohmann::json json;
};

/// Reads decomposition.json. \throw ReadError when missing or malformed.
DecompositionFile read_decomposition_json(const std::string& path);

BoundaryRef boundary_ref_from_json(const nlohmann::json& j);
nlohmann::json boundary_ref_to_json(const BoundaryRef& r);

}  // namespace tailor::pd
