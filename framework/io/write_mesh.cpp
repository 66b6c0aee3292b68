// Implementation of the mesh and polyline writers.
#include "framework/io/write_mesh.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "framework/io/atomic_file.h"

namespace tailor::io {
namespace {

/// Text and bytes gathered in memory and handed to the stream in big chunks.
class OutBuffer {
 public:
  explicit OutBuffer(std::ostream& out) : out_(out) { buf_.reserve(kChunk + 256); }
  ~OutBuffer() = default;
  OutBuffer(const OutBuffer&) = delete;
  OutBuffer& operator=(const OutBuffer&) = delete;

  void text(std::string_view s) {
    buf_.append(s);
    maybe_flush();
  }
  void ch(char c) { buf_.push_back(c); }
  /// Shortest decimal form that parses back to exactly x.
  void number(double x) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    buf_.append(tmp, r.ptr);
  }
  void number(long long x) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    buf_.append(tmp, r.ptr);
  }
  template <class T>
  void raw(T value) {
    char tmp[sizeof(T)];
    std::memcpy(tmp, &value, sizeof(T));
    buf_.append(tmp, sizeof(T));
  }
  void maybe_flush() {
    if (buf_.size() >= kChunk) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    if (!out_) throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
  }

 private:
  static constexpr std::size_t kChunk = 1 << 20;
  std::ostream& out_;
  std::string buf_;
};

[[noreturn]] void bad_input(const std::string& path, const std::string& why) {
  throw std::runtime_error("cannot write " + path + ": " + why);
}

void check_triangles(const std::string& path, std::size_t n_vertices,
                     const std::vector<std::array<mesh::Index, 3>>& triangles) {
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (const mesh::Index v : triangles[f])
      if (v < 0 || static_cast<std::size_t>(v) >= n_vertices)
        bad_input(path, fmt::format("triangle {} has vertex index {} out of range (there are {} "
                                    "vertices)",
                                    f, v, n_vertices));
}

void put_point(OutBuffer& b, const Eigen::Vector3d& p) {
  b.number(p.x());
  b.ch(' ');
  b.number(p.y());
  b.ch(' ');
  b.number(p.z());
}

}  // namespace

void write_off(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::array<mesh::Index, 3>>& triangles) {
  check_triangles(path, positions.size(), triangles);
  write_file_atomically(path, [&](std::ostream& out) {
    OutBuffer b(out);
    b.text(fmt::format("OFF\n{} {} 0\n", positions.size(), triangles.size()));
    for (const Eigen::Vector3d& p : positions) {
      put_point(b, p);
      b.ch('\n');
      b.maybe_flush();
    }
    for (const auto& t : triangles) {
      b.text("3");
      for (const mesh::Index v : t) {
        b.ch(' ');
        b.number(static_cast<long long>(v));
      }
      b.ch('\n');
      b.maybe_flush();
    }
    b.flush();
  });
}

void write_obj(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::array<mesh::Index, 3>>& triangles) {
  check_triangles(path, positions.size(), triangles);
  write_file_atomically(path, [&](std::ostream& out) {
    OutBuffer b(out);
    b.text("# written by Tailor\n");
    for (const Eigen::Vector3d& p : positions) {
      b.text("v ");
      put_point(b, p);
      b.ch('\n');
      b.maybe_flush();
    }
    for (const auto& t : triangles) {
      b.ch('f');
      for (const mesh::Index v : t) {
        b.ch(' ');
        b.number(static_cast<long long>(v) + 1);
      }
      b.ch('\n');
      b.maybe_flush();
    }
    b.flush();
  });
}

void write_ply(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::array<mesh::Index, 3>>& triangles,
               const std::vector<int>* face_labels,
               const std::vector<std::array<std::uint8_t, 3>>* face_colors, bool binary,
               const PlyVertexAttributes* attributes) {
  check_triangles(path, positions.size(), triangles);
  std::vector<char> is_colour;
  if (attributes) {
    if (attributes->names.size() != attributes->values.size())
      bad_input(path, "vertex attribute names and values differ in number");
    for (std::size_t j = 0; j < attributes->names.size(); ++j) {
      if (attributes->values[j].size() != positions.size())
        bad_input(path,
                  fmt::format("{} values of '{}' for {} vertices", attributes->values[j].size(),
                              attributes->names[j], positions.size()));
      const std::string& n = attributes->names[j];
      is_colour.push_back(n == "red" || n == "green" || n == "blue" || n == "alpha");
    }
  }
  auto colour_byte = [](double x) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(std::isfinite(x) ? x : 0.0), 0L, 255L));
  };
  if (face_labels && face_labels->size() != triangles.size())
    bad_input(path, fmt::format("{} face labels for {} triangles", face_labels->size(),
                                triangles.size()));
  if (face_colors && face_colors->size() != triangles.size())
    bad_input(path, fmt::format("{} face colors for {} triangles", face_colors->size(),
                                triangles.size()));

  std::string header = "ply\n";
  header += binary
                ? (std::endian::native == std::endian::little ? "format binary_little_endian 1.0\n"
                                                              : "format binary_big_endian 1.0\n")
                : "format ascii 1.0\n";
  header += "comment written by Tailor\n";
  header += fmt::format("element vertex {}\n", positions.size());
  header += "property double x\nproperty double y\nproperty double z\n";
  if (attributes)
    for (std::size_t j = 0; j < attributes->names.size(); ++j)
      header +=
          fmt::format("property {} {}\n", is_colour[j] ? "uchar" : "float", attributes->names[j]);
  header += fmt::format("element face {}\n", triangles.size());
  header += "property list uchar int vertex_indices\n";
  if (face_labels) header += "property int label\n";
  if (face_colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header += "end_header\n";

  write_file_atomically(path, [&](std::ostream& out) {
    OutBuffer b(out);
    b.text(header);
    if (binary) {
      for (std::size_t v = 0; v < positions.size(); ++v) {
        const Eigen::Vector3d& p = positions[v];
        b.raw(p.x());
        b.raw(p.y());
        b.raw(p.z());
        if (attributes)
          for (std::size_t j = 0; j < attributes->names.size(); ++j) {
            const double x = attributes->values[j][v];
            if (is_colour[j])
              b.raw(colour_byte(x));
            else
              b.raw(static_cast<float>(x));
          }
        b.maybe_flush();
      }
      for (std::size_t f = 0; f < triangles.size(); ++f) {
        b.raw(std::uint8_t{3});
        for (const mesh::Index v : triangles[f]) b.raw(static_cast<std::int32_t>(v));
        if (face_labels) b.raw(static_cast<std::int32_t>((*face_labels)[f]));
        if (face_colors)
          for (const std::uint8_t c : (*face_colors)[f]) b.raw(c);
        b.maybe_flush();
      }
    } else {
      for (std::size_t v = 0; v < positions.size(); ++v) {
        put_point(b, positions[v]);
        if (attributes)
          for (std::size_t j = 0; j < attributes->names.size(); ++j) {
            b.ch(' ');
            const double x = attributes->values[j][v];
            if (is_colour[j])
              b.number(static_cast<long long>(colour_byte(x)));
            else
              b.number(static_cast<double>(static_cast<float>(x)));
          }
        b.ch('\n');
        b.maybe_flush();
      }
      for (std::size_t f = 0; f < triangles.size(); ++f) {
        b.ch('3');
        for (const mesh::Index v : triangles[f]) {
          b.ch(' ');
          b.number(static_cast<long long>(v));
        }
        if (face_labels) {
          b.ch(' ');
          b.number(static_cast<long long>((*face_labels)[f]));
        }
        if (face_colors)
          for (const std::uint8_t c : (*face_colors)[f]) {
            b.ch(' ');
            b.number(static_cast<long long>(c));
          }
        b.ch('\n');
        b.maybe_flush();
      }
    }
    b.flush();
  });
}

void write_polylines_obj(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<std::vector<mesh::Index>>& closed_loops) {
  // Renumber the used vertices in order of first use (OBJ ids start at 1).
  std::vector<long long> obj_id(positions.size(), 0);
  std::vector<mesh::Index> used;
  for (std::size_t l = 0; l < closed_loops.size(); ++l) {
    if (closed_loops[l].empty()) bad_input(path, fmt::format("loop {} is empty", l));
    for (const mesh::Index v : closed_loops[l]) {
      if (v < 0 || static_cast<std::size_t>(v) >= positions.size())
        bad_input(path, fmt::format("loop {} has vertex index {} out of range (there are {} "
                                    "vertices)",
                                    l, v, positions.size()));
      if (obj_id[static_cast<std::size_t>(v)] == 0) {
        used.push_back(v);
        obj_id[static_cast<std::size_t>(v)] = static_cast<long long>(used.size());
      }
    }
  }
  write_file_atomically(path, [&](std::ostream& out) {
    OutBuffer b(out);
    b.text(fmt::format("# written by Tailor: {} closed polylines\n", closed_loops.size()));
    for (const mesh::Index v : used) {
      b.text("v ");
      put_point(b, positions[static_cast<std::size_t>(v)]);
      b.ch('\n');
      b.maybe_flush();
    }
    for (const auto& loop : closed_loops) {
      b.ch('l');
      for (const mesh::Index v : loop) {
        b.ch(' ');
        b.number(obj_id[static_cast<std::size_t>(v)]);
      }
      b.ch(' ');
      b.number(obj_id[static_cast<std::size_t>(loop.front())]);
      b.ch('\n');
      b.maybe_flush();
    }
    b.flush();
  });
}

}  // namespace tailor::io
