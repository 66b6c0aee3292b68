// A small RGB raster for result pictures (flattened hexagons and the like):
// filled triangles, lines, and PNG output through libpng, written
// atomically. Coordinates are pixels, y down.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tailor::io {

using Rgb = std::array<std::uint8_t, 3>;

class RgbImage {
 public:
  RgbImage(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb pixel(int x, int y) const { return pixels_[static_cast<std::size_t>(y) * width_ + x]; }
  void set(int x, int y, Rgb c);
  /// Fills the triangle (pixel centres inside it, either orientation).
  void fill_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                     Rgb colour);
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int thickness = 1);
  void fill_rect(int x0, int y0, int x1, int y1, Rgb colour);
  /// \throw std::runtime_error when the file cannot be written.
  void write_png(const std::string& path) const;

 private:
  int width_, height_;
  std::vector<Rgb> pixels_;
};

/// A perceptually ordered colour map (dark blue -> green -> yellow) of t in [0, 1].
Rgb colour_ramp(double t);

}  // namespace tailor::io
