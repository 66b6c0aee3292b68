// Implementation of distinct_color (golden-ratio hue stepping in HSV).
#include "framework/io/colors.h"

#include <cmath>

namespace tailor::io {

std::array<std::uint8_t, 3> distinct_color(int label) {
  if (label < 0) return {128, 128, 128};
  constexpr double kGolden = 0.618033988749894848;  // 1 / phi
  const double hue = std::fmod(0.13 + kGolden * static_cast<double>(label), 1.0);
  static constexpr double kSaturation[3] = {0.80, 0.55, 0.95};
  static constexpr double kValue[2] = {0.95, 0.75};
  const double s = kSaturation[label % 3];
  const double v = kValue[(label / 3) % 2];

  // HSV -> RGB.
  const double h6 = hue * 6.0;
  const int sector = static_cast<int>(h6) % 6;
  const double frac = h6 - std::floor(h6);
  const double p = v * (1 - s), q = v * (1 - s * frac), t = v * (1 - s * (1 - frac));
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
      break;
  }
  auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(x * 255.0)); };
  return {byte(r), byte(g), byte(b)};
}

}  // namespace tailor::io
