// Deterministic, well-separated colors for labels (patches, pants, cycles)
// in colored mesh output.
#pragma once

#include <array>
#include <cstdint>

namespace tailor::io {

/// An RGB color for label: hues step by the golden ratio so consecutive
/// labels are far apart, with saturation and value alternating in a small
/// cycle so that labels whose hues come close still differ. The same label
/// always gives the same color. Negative labels (unassigned) are mid gray.
std::array<std::uint8_t, 3> distinct_color(int label);

}  // namespace tailor::io
