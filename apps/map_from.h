// Reading back the output folder of `tailor consistent` (or `tailor map`),
// so that `tailor map --from DIR` maps an earlier run's decompositions
// without recomputing them.
#pragma once

#include <string>

#include "apps/consistent_run.h"

namespace tailor::apps {

/// The inputs (re-read from the paths the run recorded), the final
/// decompositions (mesh.off and decomposition.json, checked and with their
/// faces' pants recomputed), the alignment of every surface to surface 0 and,
/// with surgery, the punched meshes (surgery re-applied from the recorded plan).
/// \throw ReadError / InvalidInput with one line.
ConsistentOutputs load_consistent_outputs(const std::string& dir);

/// A correspondence.json "to_first" object. \throw InvalidInput when malformed.
consistent::Similarity similarity_from_json(const nlohmann::json& j);

}  // namespace tailor::apps
