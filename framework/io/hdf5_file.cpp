// HDF5 C API behind hdf5_file.h.
#include "framework/io/hdf5_file.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <hdf5.h>

#include "framework/core/error.h"
#include "framework/io/atomic_file.h"
#include "framework/io/hdf5_errors.h"

namespace tailor::io {

namespace {

using Quiet = Hdf5QuietErrors;

// An owned identifier.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error(fmt::format("{}: {}", what, hdf5_message()));
  }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  void close() {
    if (id_ >= 0) close_(std::exchange(id_, H5I_INVALID_HID));
  }

 private:
  hid_t id_;
  Closer close_;
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(fmt::format("{}: {}", what, hdf5_message()));
}

Id string_type() {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(t, H5T_VARIABLE), "string type");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "string type");
  return t;
}

void write_dataset(hid_t file, const std::string& name, hid_t file_type, hid_t mem_type,
                   std::size_t n, std::size_t cols, const void* data) {
  const hsize_t rows = cols ? n / cols : 0;
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(cols)};
  const int rank = cols == 1 ? 1 : 2;
  Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "dataspace of " + name);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset properties");
  if (n >= 1024 && rows > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, std::max<hsize_t>(1, 65536 / cols)),
                              static_cast<hsize_t>(cols)};
    check(H5Pset_chunk(dcpl, rank, chunk), "chunking");
    check(H5Pset_shuffle(dcpl), "shuffle filter");
    check(H5Pset_deflate(dcpl, 4), "deflate filter");
  }
  Id ds(H5Dcreate2(file, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
        "cannot create dataset " + name);
  if (n > 0) check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
}

}  // namespace

struct H5Writer::Impl {
  std::string path;
  TempFolder folder;  // destroyed after the file is closed
  Id file;
  explicit Impl(const std::string& p)
      : path(p),
        folder(p),
        // H5F_ACC_EXCL: created here (O_EXCL), in a folder only this run can write to.
        file(H5Fcreate(folder.file().c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
             "cannot create " + p) {}
};

H5Writer::H5Writer(const std::string& path) {
  Quiet quiet;
  impl_ = std::make_unique<Impl>(path);
}

H5Writer::~H5Writer() {
  if (impl_) impl_->file.close();
}

void H5Writer::group(const std::string& name) {
  Quiet quiet;
  Id g(H5Gcreate2(impl_->file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
       "cannot create group " + name);
}

void H5Writer::write(const std::string& name, const std::vector<double>& data, std::size_t cols) {
  Quiet quiet;
  write_dataset(impl_->file, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data.size(), cols,
                data.data());
}

void H5Writer::write(const std::string& name, const std::vector<std::int32_t>& data,
                     std::size_t cols) {
  Quiet quiet;
  write_dataset(impl_->file, name, H5T_STD_I32LE, H5T_NATIVE_INT32, data.size(), cols, data.data());
}

namespace {
Id new_attr(hid_t file, const std::string& object, const std::string& name, hid_t type) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  return Id(H5Acreate_by_name(file, object.c_str(), name.c_str(), type, space, H5P_DEFAULT,
                              H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose, "cannot create attribute " + name);
}
}  // namespace

void H5Writer::attr(const std::string& object, const std::string& name, double value) {
  Quiet quiet;
  Id a = new_attr(impl_->file, object, name, H5T_IEEE_F64LE);
  check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), "writing attribute " + name);
}

void H5Writer::attr(const std::string& object, const std::string& name, std::int64_t value) {
  Quiet quiet;
  Id a = new_attr(impl_->file, object, name, H5T_STD_I64LE);
  check(H5Awrite(a, H5T_NATIVE_INT64, &value), "writing attribute " + name);
}

void H5Writer::attr(const std::string& object, const std::string& name, const std::string& value) {
  Quiet quiet;
  Id type = string_type();
  Id a = new_attr(impl_->file, object, name, type);
  const char* p = value.c_str();
  check(H5Awrite(a, type, &p), "writing attribute " + name);
}

void H5Writer::commit() {
  check(H5Fflush(impl_->file, H5F_SCOPE_GLOBAL), "flushing " + impl_->path);
  impl_->file.close();
  impl_->folder.commit();
}

struct H5Reader::Impl {
  Id file;
};

H5Reader::H5Reader(const std::string& path) : path_(path) {
  Quiet quiet;
  if (!std::filesystem::exists(path)) throw ReadError(fmt::format("{}: no such file", path));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw ReadError(fmt::format("{}: not an HDF5 file ({})", path, hdf5_message()));
  impl_ = std::make_unique<Impl>(Impl{Id(f, H5Fclose, path)});
}

H5Reader::~H5Reader() = default;

bool H5Reader::has(const std::string& name) const {
  Quiet quiet;
  // Every parent must exist for H5Lexists to answer.
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(impl_->file, name.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(impl_->file, name.c_str(), H5P_DEFAULT) > 0;
}

bool H5Reader::has_attr(const std::string& object, const std::string& name) const {
  Quiet quiet;
  if (object != "/" && !has(object)) return false;
  return H5Aexists_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

namespace {
template <class T>
std::vector<T> read_any(hid_t file, const std::string& path, const std::string& name,
                        hid_t mem_type, std::size_t* rows, std::size_t* cols) {
  Quiet quiet;
  try {
    Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "no dataset " + name);
    Id space(H5Dget_space(ds), H5Sclose, "dataspace of " + name);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 1 || rank > 2) throw std::runtime_error(name + " is not 1-D or 2-D");
    H5Sget_simple_extent_dims(space, dims, nullptr);
    if (rank == 1) dims[1] = 1;
    if (dims[1] != 0 && dims[0] > kMaxDatasetBytes / dims[1])
      throw std::runtime_error(fmt::format("{} has an absurd shape", name));
    if (const std::string problem = dataset_size_problem(ds, dims[0] * dims[1], sizeof(T));
        !problem.empty())
      throw std::runtime_error(name + " " + problem);
    std::vector<T> data(dims[0] * dims[1]);
    if (!data.empty())
      check(H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "reading " + name);
    if (rows) *rows = dims[0];
    if (cols) *cols = dims[1];
    return data;
  } catch (const std::runtime_error& e) {
    throw ReadError(fmt::format("{}: {}", path, e.what()));
  }
}
}  // namespace

std::vector<double> H5Reader::read_f64(const std::string& name, std::size_t* rows,
                                       std::size_t* cols) const {
  return read_any<double>(impl_->file, path_, name, H5T_NATIVE_DOUBLE, rows, cols);
}

std::vector<std::int32_t> H5Reader::read_i32(const std::string& name, std::size_t* rows,
                                             std::size_t* cols) const {
  return read_any<std::int32_t>(impl_->file, path_, name, H5T_NATIVE_INT32, rows, cols);
}

namespace {
Id open_attr(hid_t file, const std::string& path, const std::string& object,
             const std::string& name) {
  const hid_t a = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw ReadError(fmt::format("{}: no attribute {} on {}", path, name, object));
  return Id(a, H5Aclose, name);
}
}  // namespace

double H5Reader::attr_f64(const std::string& object, const std::string& name) const {
  Quiet quiet;
  Id a = open_attr(impl_->file, path_, object, name);
  double v = 0;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0)
    throw ReadError(fmt::format("{}: attribute {} is not a number", path_, name));
  return v;
}

std::int64_t H5Reader::attr_i64(const std::string& object, const std::string& name) const {
  Quiet quiet;
  Id a = open_attr(impl_->file, path_, object, name);
  std::int64_t v = 0;
  if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0)
    throw ReadError(fmt::format("{}: attribute {} is not an integer", path_, name));
  return v;
}

std::string H5Reader::attr_string(const std::string& object, const std::string& name) const {
  Quiet quiet;
  Id a = open_attr(impl_->file, path_, object, name);
  Id type = string_type();
  char* p = nullptr;
  if (H5Aread(a, type, &p) < 0 || !p)
    throw ReadError(fmt::format("{}: attribute {} is not a string", path_, name));
  std::string s(p);
  H5free_memory(p);
  return s;
}

namespace {
herr_t innermost_error(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err->desc) *static_cast<std::string*>(data) = err->desc;
  return 0;
}
}  // namespace

std::string dataset_size_problem(hid_t ds, std::uint64_t elements, std::size_t element_bytes) {
  if (elements == 0) return "";
  const std::uint64_t limit_elements = kMaxDatasetBytes / std::max<std::size_t>(element_bytes, 1);
  if (elements > limit_elements)
    return fmt::format(
        "declares {} values ({:.1f} GiB), more than the limit of {} GiB for one "
        "dataset",
        elements, static_cast<double>(elements) * element_bytes / (1 << 30),
        kMaxDatasetBytes >> 30);
  // Deflate's best ratio is 1032:1; allow a little more plus a fixed slack.
  const std::uint64_t stored = H5Dget_storage_size(ds);
  std::uint64_t file_bytes = element_bytes;  // the size of one value as stored
  if (const hid_t type = H5Dget_type(ds); type >= 0) {
    file_bytes = std::max<std::size_t>(H5Tget_size(type), 1);
    H5Tclose(type);
  }
  const std::uint64_t logical = elements * file_bytes;
  if (logical > 1100 * stored + (std::uint64_t{1} << 20))
    return fmt::format(
        "declares {} values but stores only {} bytes (more than any compression "
        "holds: the file is damaged)",
        elements, stored);
  return "";
}

std::string hdf5_message() {
  std::string msg;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, &msg);
  H5Eclear2(H5E_DEFAULT);
  return msg.empty() ? "unknown HDF5 error" : msg;
}

}  // namespace tailor::io
