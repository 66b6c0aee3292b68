// `tailor validate` of a cross-surface map (the .h5 that `tailor map`
// writes): every vertex of both surfaces mapped to a valid face with valid
// barycentric coordinates, stored positions consistent with them, and no
// flipped image triangle in either direction (recomputed from the inputs).
#pragma once

#include <string>

namespace tailor::apps {

/// True when the HDF5 file's root says schema "tailor-map".
bool is_map_file(const std::string& path);

/// Prints "valid: ..." (unless quiet) or "invalid: <reason>" and returns 0 or 1.
int run_validate_map(const std::string& path, bool quiet);

}  // namespace tailor::apps
