// Small pieces both across-a-cut kernels share: turning a node path of the
// sliced graph into the kernel's result, and the length of a node path
// summed in path order (so equal paths give bit-equal lengths in both).
#pragma once

#include <vector>

#include "framework/pd/across_cut.h"

namespace tailor::pd {

/// Sum of the arc weights along `nodes`, first to last.
/// \throw AlgorithmError when two consecutive nodes are not joined by an arc.
double path_length(const SlicedGraph& g, const std::vector<Index>& nodes);

/// The result for terminal `terminal` whose node path (left copy to right
/// copy) is `nodes`: the cycle drops the right copy, which repeats the first vertex.
AcrossCutResult result_from_path(const SlicedGraph& g, int terminal, double length,
                                 const std::vector<Index>& nodes);

}  // namespace tailor::pd
