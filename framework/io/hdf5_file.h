// A small typed layer over the HDF5 C API for write-once result files (the
// cross-surface map): groups, 1-D/2-D datasets of doubles and 32-bit ints
// (large ones chunked and deflated), scalar attributes. The writer creates
// its file in a fresh private folder "<path>.tmp.XXXXXX" (see TempFolder in
// atomic_file.h: never an existing file or a planted link) and renames it
// over <path> in commit() (a link at <path> is replaced, not written
// through), so a failed run never leaves a half-written file. Errors are
// std::runtime_error with the innermost HDF5 message.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tailor::io {

class H5Writer {
 public:
  explicit H5Writer(const std::string& path);
  ~H5Writer();  // removes the temporary folder and file unless committed
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void group(const std::string& name);  // e.g. "a_to_b"
  /// `cols` = 1 for a 1-D dataset, else rows = data.size() / cols.
  void write(const std::string& name, const std::vector<double>& data, std::size_t cols = 1);
  void write(const std::string& name, const std::vector<std::int32_t>& data, std::size_t cols = 1);
  /// Attributes of the object at `object` ("/" for the file).
  void attr(const std::string& object, const std::string& name, double value);
  void attr(const std::string& object, const std::string& name, std::int64_t value);
  void attr(const std::string& object, const std::string& name, const std::string& value);
  /// Closes the file and renames it into place.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class H5Reader {
 public:
  /// \throw ReadError when the file is missing or not HDF5.
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  bool has(const std::string& name) const;
  /// Whether `object` ("/" or a group / dataset path) has attribute `name`.
  bool has_attr(const std::string& object, const std::string& name) const;
  /// Data and its shape (rows, cols; cols = 1 for 1-D). \throw ReadError.
  std::vector<double> read_f64(const std::string& name, std::size_t* rows, std::size_t* cols) const;
  std::vector<std::int32_t> read_i32(const std::string& name, std::size_t* rows,
                                     std::size_t* cols) const;
  double attr_f64(const std::string& object, const std::string& name) const;
  std::int64_t attr_i64(const std::string& object, const std::string& name) const;
  std::string attr_string(const std::string& object, const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace tailor::io
