// One consistent run mapped (`tailor map`'s core), and its second tries:
// where the map fails, the consistent stage runs again with B's other
// choice of loops (own or traced along A's) or with A's paths, and the best
// map is kept.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/consistent_run.h"
#include "framework/map/cross_map.h"

namespace tailor::apps {

// The mesh whose vertices the map carries: the input's, or (`--map-mesh
// auto`) the decomposition's mesh where the consistent stage refined a
// coarse input to match the other's resolution. That mesh keeps the input's
// vertices first, and only at its resolution is a map of the other surface
// representable: CGAL's 19-vertex 3torus mapped onto genus3.off as 46
// triangles had round trips of 19-31 % of the diagonal and flipped chords
// across its cones; its refined mesh (5168 vertices) 1.0 % and none.
struct MappedMesh {
  mesh::TriangleMesh mesh;  // when refined
  bool refined = false;
};

struct MapAttempt {
  std::array<MappedMesh, 2> mapped;
  map::CrossMap result;
  map::SeamMetric seams = map::SeamMetric::Surface;  // the seams the kept map used
};

/// The map of a consistent run's two decompositions ("auto" | "input").
/// \throw AlgorithmError when a step of the map fails.
MapAttempt map_consistent_run(const ConsistentOutputs& run, const std::string& map_mesh,
                              map::CrossMapOptions options);

/// A map fails here when it has flipped triangles or unmapped vertices, or
/// a round trip above this fraction of the diagonal (issue 9's bound).
inline constexpr double kMapRoundTripBound = 0.01;

/// With the default --loop-transfer / --arc-guide auto, the consistent stage
/// chooses for B between its own cut loops (matched to A's by position) and
/// loops traced along A's, and between its own connecting paths and A's
/// carried over, by the alignment's quality and how alike the matched loops
/// look. When `attempt`'s map fails (flipped triangles, unmapped vertices, a
/// round trip above kMapRoundTripBound) or is empty (the map stage threw
/// `map_error`), the stage runs again in c.out with the other loops
/// (--loop-transfer always or never), then, if that map fails too, with A's
/// paths (--arc-guide always, where B had its own); the map with the fewest
/// flipped triangles and unmapped vertices, then the smallest worst round
/// trip, is kept with its run's files (the others' are removed), and
/// metrics.json `notes` says what was tried. Not with given loops, a given
/// correspondence, an explicit mode, or the smoothing or untangling off
/// (flips are expected then). On return `run` and `attempt` are the kept
/// ones; `attempt` stays empty when every run's map failed.
void retry_with_other_choices(const ConsistentCliOptions& c, const CLI::App& app,
                              const std::string& map_mesh, const map::CrossMapOptions& options,
                              ConsistentOutputs& run, std::optional<MapAttempt>& attempt,
                              const std::string& map_error,
                              const std::function<void(const std::string&)>& log);

/// `--seams auto`: when `attempt`'s map with the middle seams (options.seams
/// Surface) fails or is empty (the map threw `map_error`), `run` is mapped
/// again with the shortest seams (SeamMetric::Shortest) and the better map
/// kept (fewest flipped triangles and unmapped vertices, then the smaller
/// worst round trip), with a note in metrics.json `notes`; MapAttempt::seams
/// says which. Not with the smoothing or untangling off. Called after the
/// second tries, on the run they kept. `attempt` stays empty when neither maps.
void retry_with_shortest_seams(const ConsistentOutputs& run, const std::string& map_mesh,
                               const map::CrossMapOptions& options,
                               std::optional<MapAttempt>& attempt, const std::string& map_error,
                               const std::function<void(const std::string&)>& log);

}  // namespace tailor::apps
