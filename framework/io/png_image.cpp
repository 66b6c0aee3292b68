// Rasterization by bounding box and edge functions; PNG by libpng into the
// atomic file writer's stream.
#include "framework/io/png_image.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include <png.h>

#include "framework/io/atomic_file.h"

namespace tailor::io {

RgbImage::RgbImage(int width, int height, Rgb background)
    : width_(std::max(width, 1)),
      height_(std::max(height, 1)),
      pixels_(static_cast<std::size_t>(width_) * height_, background) {}

void RgbImage::set(int x, int y, Rgb c) {
  if (x >= 0 && y >= 0 && x < width_ && y < height_)
    pixels_[static_cast<std::size_t>(y) * width_ + x] = c;
}

void RgbImage::fill_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                             const Eigen::Vector2d& c, Rgb colour) {
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 =
      std::min(height_ - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  auto edge = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, double x, double y) {
    return (q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x());
  };
  const double area = edge(a, b, c.x(), c.y());
  if (area == 0) return;
  const double s = area > 0 ? 1 : -1;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      if (s * edge(a, b, px, py) >= 0 && s * edge(b, c, px, py) >= 0 && s * edge(c, a, px, py) >= 0)
        pixels_[static_cast<std::size_t>(y) * width_ + x] = colour;
    }
  // Sub-pixel triangles still leave a mark.
  const Eigen::Vector2d m = (a + b + c) / 3;
  set(static_cast<int>(m.x()), static_cast<int>(m.y()), colour);
}

void RgbImage::line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int thickness) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(2 * length)));
  const int r = thickness / 2;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        set(static_cast<int>(p.x()) + dx, static_cast<int>(p.y()) + dy, colour);
  }
}

void RgbImage::fill_rect(int x0, int y0, int x1, int y1, Rgb colour) {
  for (int y = std::max(0, y0); y < std::min(height_, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(width_, x1); ++x) set(x, y, colour);
}

namespace {
void write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::ostream*>(png_get_io_ptr(png));
  out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
}
void flush_stream(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }
}  // namespace

void RgbImage::write_png(const std::string& path) const {
  write_file_atomically(path, [&](std::ostream& out) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (!png) throw std::runtime_error("libpng: cannot create a writer");
    png_infop info = png_create_info_struct(png);
    std::vector<png_byte> row(3 * static_cast<std::size_t>(width_));
    if (!info || setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, info ? &info : nullptr);
      throw std::runtime_error("libpng: writing failed");
    }
    png_set_write_fn(png, &out, write_to_stream, flush_stream);
    png_set_IHDR(png, info, width_, height_, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x)
        for (int k = 0; k < 3; ++k)
          row[3 * x + k] = pixels_[static_cast<std::size_t>(y) * width_ + x][k];
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
  });
}

Rgb colour_ramp(double t) {
  static constexpr std::array<std::array<double, 3>, 5> stops = {
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(t), stops.size() - 2);
  const double f = t - i;
  Rgb c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround((1 - f) * stops[i][k] + f * stops[i + 1][k]));
  return c;
}

}  // namespace tailor::io
