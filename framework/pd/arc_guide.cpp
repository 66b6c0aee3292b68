// Distance to an arc guide (see arc_guide.h).
#include "framework/pd/arc_guide.h"

#include <algorithm>
#include <cmath>

namespace tailor::pd {

GuideDistance::GuideDistance(const ArcGuide& guide) {
  width_ = guide.width > 0 ? guide.width : 1.0;
  strength_ = guide.strength > 0 ? guide.strength : 1.0;
  cell_ = 2 * width_;
  // Samples every width / 4 along the polyline, so a sample is within
  // width / 8 of every point of it.
  const double step = width_ / 4;
  for (std::size_t k = 0; k < guide.points.size(); ++k) {
    const Eigen::Vector3d& a = guide.points[k];
    samples_.push_back(a);
    if (k + 1 == guide.points.size()) break;
    const Eigen::Vector3d& b = guide.points[k + 1];
    const int n = static_cast<int>(std::ceil((b - a).norm() / step));
    for (int s = 1; s < n; ++s) samples_.push_back(a + (b - a) * (static_cast<double>(s) / n));
  }
  for (int i = 0; i < static_cast<int>(samples_.size()); ++i)
    grid_[key(cell(samples_[i]))].push_back(i);
}

Eigen::Vector3i GuideDistance::cell(const Eigen::Vector3d& p) const {
  return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)),
          static_cast<int>(std::floor(p.z() / cell_))};
}

std::int64_t GuideDistance::key(const Eigen::Vector3i& c) const {
  // 21 bits per coordinate (cells far outside any mesh's extent alias, which
  // only makes a far point look nearer than 2 * width: a cheaper edge).
  const auto part = [](int x) { return static_cast<std::int64_t>(x & 0x1FFFFF); };
  return part(c.x()) | part(c.y()) << 21 | part(c.z()) << 42;
}

double GuideDistance::operator()(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i c = cell(p);
  double best2 = cell_ * cell_;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = grid_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
        if (it == grid_.end()) continue;
        for (int i : it->second) best2 = std::min(best2, (samples_[i] - p).squaredNorm());
      }
  return std::sqrt(best2);
}

double GuideDistance::factor(const Eigen::Vector3d& p) const {
  const double r = (*this)(p) / width_;
  return 1 + strength_ * r * r;
}

}  // namespace tailor::pd
