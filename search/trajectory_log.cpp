// The HDF5 trajectory log (docs/trajectory-log.md) on the HDF5 C API: RAII
// handles, the library's error printing silenced and its error stack turned
// into exceptions (std::runtime_error for the writer, ReadError for the reader).
#include "search/trajectory_log.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <hdf5.h>

#include "framework/core/error.h"
#include "framework/core/run_id.h"
#include "framework/io/atomic_file.h"
#include "framework/io/hdf5_errors.h"

namespace tailor::search {

namespace {

constexpr const char* kSchema = "tailor-trajectory";
constexpr int kSchemaVersion = 1;
#ifdef TAILOR_VERSION
constexpr const char* kBuiltVersion = TAILOR_VERSION;
#else
constexpr const char* kBuiltVersion = "0.1.0";
#endif

// Datasets with at least this many elements are chunked and compressed.
constexpr hsize_t kCompressMinElements = 1024;
constexpr hsize_t kChunkElements = 1 << 16;
constexpr hsize_t kCandidateChunkRows = 1024;
// The longest fixed-size string attribute a reader accepts (64 MiB).
constexpr std::size_t kMaxAttributeString = std::size_t{64} << 20;

// Raised by the helpers below; the public functions add the path and translate it.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using io::hdf5_message;
using QuietErrors = io::Hdf5QuietErrors;

// An owned HDF5 identifier, closed with its matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer close) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

Hid own(hid_t id, Hid::Closer close, const std::string& what) {
  if (id < 0) throw Failure(fmt::format("{} ({})", what, hdf5_message()));
  return Hid(id, close);
}

void ok(herr_t status, const std::string& what) {
  if (status < 0) throw Failure(fmt::format("{} ({})", what, hdf5_message()));
}

bool has_link(hid_t loc, const std::string& name) {
  const htri_t r = H5Lexists(loc, name.c_str(), H5P_DEFAULT);
  if (r < 0) throw Failure(fmt::format("cannot look up '{}' ({})", name, hdf5_message()));
  return r > 0;
}

bool has_attr(hid_t loc, const std::string& name) {
  const htri_t r = H5Aexists(loc, name.c_str());
  if (r < 0) throw Failure(fmt::format("cannot look up attribute '{}' ({})", name, hdf5_message()));
  return r > 0;
}

std::string step_name(int index) { return fmt::format("{:06d}", index); }

std::string iso_time_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

bool deflate_available() {
  static const bool available = H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0;
  return available;
}

// File access without file locks. The writer takes none so that readers
// (tailor validate, h5py, the plot script) may open the log of a live run,
// which is consistent after every flush; the reader takes none to match.
Hid unlocked_access() {
  Hid fapl = own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot make file access properties");
  ok(H5Pset_file_locking(fapl, false, true), "cannot disable file locking");
  return fapl;
}

Hid utf8_string_type() {
  Hid type = own(H5Tcopy(H5T_C_S1), H5Tclose, "cannot make a string type");
  ok(H5Tset_size(type, H5T_VARIABLE), "cannot make a string type");
  ok(H5Tset_cset(type, H5T_CSET_UTF8), "cannot make a string type");
  return type;
}

// ---- Writing attributes and datasets ----

Hid new_scalar_attr(hid_t loc, const std::string& name, hid_t file_type) {
  if (has_attr(loc, name))
    ok(H5Adelete(loc, name.c_str()), fmt::format("cannot replace attribute '{}'", name));
  Hid space = own(H5Screate(H5S_SCALAR), H5Sclose, "cannot make a dataspace");
  return own(H5Acreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
             fmt::format("cannot create attribute '{}'", name));
}

void attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Hid type = utf8_string_type();
  Hid attr = new_scalar_attr(loc, name, type);
  const char* p = value.c_str();
  ok(H5Awrite(attr, type, &p), fmt::format("cannot write attribute '{}'", name));
}

void attr_f64(hid_t loc, const std::string& name, double value) {
  Hid attr = new_scalar_attr(loc, name, H5T_IEEE_F64LE);
  ok(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), fmt::format("cannot write attribute '{}'", name));
}

void attr_i32(hid_t loc, const std::string& name, int value) {
  Hid attr = new_scalar_attr(loc, name, H5T_STD_I32LE);
  ok(H5Awrite(attr, H5T_NATIVE_INT, &value), fmt::format("cannot write attribute '{}'", name));
}

void attr_i64(hid_t loc, const std::string& name, long long value) {
  Hid attr = new_scalar_attr(loc, name, H5T_STD_I64LE);
  ok(H5Awrite(attr, H5T_NATIVE_LLONG, &value), fmt::format("cannot write attribute '{}'", name));
}

// A write-once dataset; large ones are chunked, shuffled and deflated.
void write_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const void* data) {
  hsize_t n = 1, row = 1;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    n *= dims[i];
    if (i > 0) row *= dims[i];
  }
  Hid space = own(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                  fmt::format("cannot make the dataspace of '{}'", name));
  Hid dcpl = own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot make dataset properties");
  if (n >= kCompressMinElements && deflate_available()) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::clamp<hsize_t>(kChunkElements / std::max<hsize_t>(row, 1), 1, dims[0]);
    ok(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "cannot set chunking");
    ok(H5Pset_shuffle(dcpl), "cannot set the shuffle filter");
    ok(H5Pset_deflate(dcpl, 4), "cannot set the deflate filter");
  }
  Hid ds = own(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
               H5Dclose, fmt::format("cannot create dataset '{}'", name));
  if (n > 0)
    ok(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
       fmt::format("cannot write dataset '{}'", name));
}

// An (rows x 3) dataset that is resized and overwritten in place on every
// call (chunked, unlimited rows), so rewriting the mesh does not grow the file.
void write_rows3(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type, hsize_t rows,
                 const void* data) {
  Hid ds;
  const hsize_t dims[2] = {rows, 3};
  if (has_link(loc, name)) {
    ds = own(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose,
             fmt::format("cannot open dataset '{}'", name));
    ok(H5Dset_extent(ds, dims), fmt::format("cannot resize dataset '{}'", name));
  } else {
    const hsize_t maxdims[2] = {H5S_UNLIMITED, 3};
    const hsize_t chunk[2] = {std::clamp<hsize_t>(rows, 64, 16384), 3};
    Hid space = own(H5Screate_simple(2, dims, maxdims), H5Sclose, "cannot make a dataspace");
    Hid dcpl = own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot make dataset properties");
    ok(H5Pset_chunk(dcpl, 2, chunk), "cannot set chunking");
    ds = own(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose, fmt::format("cannot create dataset '{}'", name));
  }
  if (rows > 0)
    ok(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
       fmt::format("cannot write dataset '{}'", name));
}

// ---- The /candidates compound type ----

// One row in memory; the file type is the same fields, packed, little-endian.
struct CandidateRow {
  std::int32_t step;
  std::int32_t cycle;
  std::int8_t move;  // enum: 'A' = 65, 'S' = 83
  std::int32_t alternative;
  double cost;
  double seconds;
  std::int8_t outcome;  // enum: the numeric values of search::Outcome
};

Hid move_enum(hid_t base) {
  Hid type = own(H5Tenum_create(base), H5Tclose, "cannot make the move enum");
  for (std::int8_t code : {std::int8_t('A'), std::int8_t('S')}) {
    const char name[2] = {char(code), '\0'};
    ok(H5Tenum_insert(type, name, &code), "cannot make the move enum");
  }
  return type;
}

Hid outcome_enum(hid_t base) {
  Hid type = own(H5Tenum_create(base), H5Tclose, "cannot make the outcome enum");
  for (Outcome o : kAllOutcomes) {
    const std::int8_t code = static_cast<std::int8_t>(o);
    const std::string name(to_string(o));
    ok(H5Tenum_insert(type, name.c_str(), &code), "cannot make the outcome enum");
  }
  return type;
}

Hid candidate_type(bool file) {
  const hid_t i32 = file ? H5T_STD_I32LE : H5T_NATIVE_INT32;
  const hid_t f64 = file ? H5T_IEEE_F64LE : H5T_NATIVE_DOUBLE;
  Hid move = move_enum(file ? H5T_STD_I8LE : H5T_NATIVE_INT8);
  Hid outcome = outcome_enum(file ? H5T_STD_I8LE : H5T_NATIVE_INT8);
  const std::size_t size = file ? 4 + 4 + 1 + 4 + 8 + 8 + 1 : sizeof(CandidateRow);
  Hid type = own(H5Tcreate(H5T_COMPOUND, size), H5Tclose, "cannot make the candidate type");
  struct Field {
    const char* name;
    std::size_t mem_offset, file_size;
    hid_t type;
  };
  const Field fields[] = {
      {"step", offsetof(CandidateRow, step), 4, i32},
      {"cycle", offsetof(CandidateRow, cycle), 4, i32},
      {"move", offsetof(CandidateRow, move), 1, move},
      {"alternative", offsetof(CandidateRow, alternative), 4, i32},
      {"cost", offsetof(CandidateRow, cost), 8, f64},
      {"seconds", offsetof(CandidateRow, seconds), 8, f64},
      {"outcome", offsetof(CandidateRow, outcome), 1, outcome},
  };
  std::size_t packed = 0;
  for (const Field& f : fields) {
    ok(H5Tinsert(type, f.name, file ? packed : f.mem_offset, f.type),
       "cannot make the candidate type");
    packed += f.file_size;
  }
  return type;
}

// ---- Reading ----

std::vector<hsize_t> dims_of(hid_t ds, const std::string& name) {
  Hid space = own(H5Dget_space(ds), H5Sclose, fmt::format("cannot read the shape of '{}'", name));
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) throw Failure(fmt::format("cannot read the shape of '{}'", name));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) ok(H5Sget_simple_extent_dims(space, dims.data(), nullptr), "cannot read a shape");
  return dims;
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return s + ")";
}

// Reads a whole numeric dataset of the given rank (and trailing dims, 0 =
// any) as `mem_type`; `klass` is the type class it must have.
template <typename T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, hid_t mem_type, H5T_class_t klass,
                            const std::vector<hsize_t>& trailing, std::vector<hsize_t>* dims_out) {
  if (!has_link(loc, name)) throw Failure(fmt::format("no dataset '{}'", name));
  Hid ds = own(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose,
               fmt::format("cannot open dataset '{}'", name));
  Hid ftype = own(H5Dget_type(ds), H5Tclose, fmt::format("cannot read the type of '{}'", name));
  if (H5Tget_class(ftype) != klass)
    throw Failure(fmt::format("dataset '{}' has the wrong element type (expected {})", name,
                              klass == H5T_FLOAT ? "floating point" : "integers"));
  const std::vector<hsize_t> dims = dims_of(ds, name);
  bool shape_ok = dims.size() == trailing.size() + 1;
  for (std::size_t i = 0; shape_ok && i < trailing.size(); ++i)
    shape_ok = trailing[i] == 0 || dims[i + 1] == trailing[i];
  if (!shape_ok) throw Failure(fmt::format("dataset '{}' has shape {}", name, shape_text(dims)));
  hsize_t n = 1;
  for (hsize_t d : dims) {
    if (d != 0 && n > io::kMaxDatasetBytes / d)
      throw Failure(fmt::format("dataset '{}' has an absurd shape {}", name, shape_text(dims)));
    n *= d;
  }
  if (const std::string problem = io::dataset_size_problem(ds, n, sizeof(T)); !problem.empty())
    throw Failure(fmt::format("dataset '{}' {}", name, problem));
  std::vector<T> out(n);
  if (n > 0)
    ok(H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
       fmt::format("cannot read dataset '{}'", name));
  if (dims_out) *dims_out = dims;
  return out;
}

Hid open_attr(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) throw Failure(fmt::format("no attribute '{}'", name));
  return own(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose,
             fmt::format("cannot open attribute '{}'", name));
}

std::string read_attr_string(hid_t loc, const std::string& name) {
  Hid attr = open_attr(loc, name);
  Hid ftype = own(H5Aget_type(attr), H5Tclose, "cannot read an attribute type");
  if (H5Tget_class(ftype) != H5T_STRING)
    throw Failure(fmt::format("attribute '{}' is not a string", name));
  Hid space = own(H5Aget_space(attr), H5Sclose, "cannot read an attribute shape");
  if (H5Sget_simple_extent_npoints(space) != 1)
    throw Failure(fmt::format("attribute '{}' is not a single string", name));
  if (H5Tis_variable_str(ftype) > 0) {
    Hid mtype = own(H5Tcopy(H5T_C_S1), H5Tclose, "cannot make a string type");
    ok(H5Tset_size(mtype, H5T_VARIABLE), "cannot make a string type");
    ok(H5Tset_cset(mtype, H5Tget_cset(ftype)), "cannot make a string type");
    char* p = nullptr;
    ok(H5Aread(attr, mtype, &p), fmt::format("cannot read attribute '{}'", name));
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t size = H5Tget_size(ftype);
  if (size > kMaxAttributeString)
    throw Failure(fmt::format("attribute '{}' declares a string of {} bytes (the limit is {})",
                              name, size, kMaxAttributeString));
  Hid mtype = own(H5Tcopy(ftype), H5Tclose, "cannot make a string type");
  std::string buf(size, '\0');
  if (size > 0)
    ok(H5Aread(attr, mtype, buf.data()), fmt::format("cannot read attribute '{}'", name));
  buf.resize(std::min(buf.find('\0'), buf.size()));
  return buf;
}

double read_attr_f64(hid_t loc, const std::string& name) {
  Hid attr = open_attr(loc, name);
  Hid ftype = own(H5Aget_type(attr), H5Tclose, "cannot read an attribute type");
  const H5T_class_t klass = H5Tget_class(ftype);
  if (klass != H5T_FLOAT && klass != H5T_INTEGER)
    throw Failure(fmt::format("attribute '{}' is not a number", name));
  double v = 0;
  ok(H5Aread(attr, H5T_NATIVE_DOUBLE, &v), fmt::format("cannot read attribute '{}'", name));
  return v;
}

long long read_attr_int(hid_t loc, const std::string& name) {
  Hid attr = open_attr(loc, name);
  Hid ftype = own(H5Aget_type(attr), H5Tclose, "cannot read an attribute type");
  if (H5Tget_class(ftype) != H5T_INTEGER)
    throw Failure(fmt::format("attribute '{}' is not an integer", name));
  long long v = 0;
  ok(H5Aread(attr, H5T_NATIVE_LLONG, &v), fmt::format("cannot read attribute '{}'", name));
  return v;
}

int read_attr_i32(hid_t loc, const std::string& name) {
  const long long v = read_attr_int(loc, name);
  if (v < INT32_MIN || v > INT32_MAX)
    throw Failure(fmt::format("attribute '{}' is out of range ({})", name, v));
  return static_cast<int>(v);
}

// Opens a log read-only after checking it is there and is HDF5.
Hid open_log(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Failure("no such file");
  if (std::filesystem::is_directory(path, ec))
    throw Failure("is a directory, not a trajectory log");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) throw Failure("not an HDF5 file (a trajectory log is HDF5)");
  if (is_hdf5 < 0) throw Failure(fmt::format("cannot read the file ({})", hdf5_message()));
  // Unlocked like the writer: HDF5 refuses to share a file opened in this
  // process (a live writer) under different locking settings.
  Hid fapl = unlocked_access();
  Hid file =
      own(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose, "cannot open the HDF5 file");
  if (has_attr(file, "schema")) {
    const std::string schema = read_attr_string(file, "schema");
    if (schema != kSchema)
      throw Failure(fmt::format("not a Tailor trajectory log (schema '{}')", schema));
  }
  if (!has_link(file, "steps")) throw Failure("not a Tailor trajectory log (no /steps group)");
  return file;
}

int count_steps(hid_t file) {
  Hid steps = own(H5Gopen2(file, "steps", H5P_DEFAULT), H5Gclose, "cannot open /steps");
  H5G_info_t info;
  ok(H5Gget_info(steps, &info), "cannot list /steps");
  const int n = static_cast<int>(info.nlinks);
  for (int i = 0; i < n; ++i)
    if (!has_link(steps, step_name(i)))
      throw Failure(fmt::format("/steps has {} entries but no step {}", n, step_name(i)));
  return n;
}

// The group holding one surface's mesh and steps: the root of a
// single-surface log, /surfaces/NNN of a joint one.
Hid open_surface(hid_t file, int surface, int* n_surfaces) {
  const bool joint = has_link(file, "surfaces");
  const int n = joint ? (has_attr(file, "n_surfaces") ? read_attr_i32(file, "n_surfaces") : 0) : 1;
  if (n_surfaces) *n_surfaces = n;
  if (surface < 0 || surface >= n)
    throw Failure(n == 1
                      ? fmt::format("no surface {} (the log has one surface)", surface)
                      : fmt::format("no surface {} (the log has surfaces 0..{})", surface, n - 1));
  const std::string name = joint ? fmt::format("surfaces/{:03d}", surface) : std::string(".");
  return own(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose,
             fmt::format("cannot open /{}", name));
}

// Runs a reader body, turning every failure into ReadError("<path>: ...").
template <typename F>
auto reading(const std::string& path, F&& body) {
  QuietErrors quiet;
  try {
    return body();
  } catch (const Failure& e) {
    throw ReadError(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace

// ---- Writer ----

namespace {

// Where one surface's mesh and per-step datasets live: the file's root for a
// single-surface log, /surfaces/NNN for a joint one.
struct SurfaceGroup {
  Hid group;  // /surfaces/NNN (unset for a single-surface log: the file is the root)
  Hid mesh;
  Hid steps;
  std::string prefix;  // "" or "/surfaces/NNN"
  // The last step's faces as stored, and the step that holds the dataset.
  std::vector<std::array<int, 3>> last_faces;
  int last_faces_step = -1;
};

void write_surface_attrs(hid_t loc, const RunInfo& info) {
  attr_string(loc, "input_path", info.input_path);
  attr_string(loc, "input_sha256", info.input_sha256);
  attr_i64(loc, "input_vertices", info.input_vertices);
  attr_i64(loc, "input_faces", info.input_faces);
  attr_i32(loc, "genus", info.genus);
  attr_i32(loc, "boundaries", info.boundaries);
}

// Checks one surface's part of a step record.
void check_surface_step(const StepRecord& step) {
  const std::size_t k = step.cycles.size();
  if (step.cycle_costs.size() != k)
    throw Failure(fmt::format("step {}: {} cycles but {} cycle costs", step.index, k,
                              step.cycle_costs.size()));
  for (std::size_t p = 0; p < step.pants.size(); ++p)
    for (const SlotRecord& s : step.pants[p]) {
      const bool is_cycle = s.cycle >= 0, is_boundary = s.boundary >= 0;
      if (is_cycle == is_boundary || s.cycle >= static_cast<int>(k) || s.cycle < -1 ||
          s.boundary < -1)
        throw Failure(
            fmt::format("step {}: pants {} has a slot (cycle {}, side {}, boundary {}) that is "
                        "neither a cycle side nor a boundary",
                        step.index, p, s.cycle, s.side, s.boundary));
    }
  for (std::size_t f = 0; f < step.faces.size(); ++f)
    for (int v : step.faces[f])
      if (v < 0) throw Failure(fmt::format("step {}: face {} has vertex {}", step.index, f, v));
}

// Writes one surface's datasets of a step into `g` (its /steps/NNNNNN group).
void write_surface_step(hid_t file, SurfaceGroup& s, hid_t g, const StepRecord& step) {
  std::vector<std::int32_t> vertices;
  std::vector<std::int64_t> offsets = {0};
  for (const auto& cycle : step.cycles) {
    vertices.insert(vertices.end(), cycle.begin(), cycle.end());
    offsets.push_back(static_cast<std::int64_t>(vertices.size()));
  }
  std::vector<std::int32_t> slots;
  slots.reserve(step.pants.size() * 9);
  for (const auto& p : step.pants)
    for (const SlotRecord& r : p) slots.insert(slots.end(), {r.cycle, r.side, r.boundary});
  write_dataset(g, "cycle_vertices", H5T_STD_I32LE, H5T_NATIVE_INT32, {vertices.size()},
                vertices.data());
  write_dataset(g, "cycle_offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, {offsets.size()},
                offsets.data());
  write_dataset(g, "cycle_costs", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {step.cycles.size()},
                step.cycle_costs.data());
  write_dataset(g, "pants_slots", H5T_STD_I32LE, H5T_NATIVE_INT32, {step.pants.size(), 3, 3},
                slots.data());
  const bool new_faces =
      !step.faces.empty() && (s.last_faces_step < 0 || step.faces != s.last_faces);
  if (new_faces) {
    std::vector<std::int32_t> tri;
    tri.reserve(step.faces.size() * 3);
    for (const auto& f : step.faces) tri.insert(tri.end(), f.begin(), f.end());
    write_dataset(g, "faces", H5T_STD_I32LE, H5T_NATIVE_INT32, {step.faces.size(), 3}, tri.data());
    s.last_faces = step.faces;
    s.last_faces_step = step.index;
  } else if (!step.faces.empty()) {
    const std::string target = s.prefix + "/steps/" + step_name(s.last_faces_step) + "/faces";
    ok(H5Lcreate_hard(file, target.c_str(), g, "faces", H5P_DEFAULT, H5P_DEFAULT),
       fmt::format("cannot link {}", target));
  }
  attr_f64(g, "total_cost", step.total_cost);
}

// The attributes of a step that describe the move (shared by all surfaces).
void write_move_attrs(hid_t g, const StepRecord& step) {
  attr_f64(g, "total_cost", step.total_cost);
  attr_string(g, "move", std::string(to_string(step.move)));
  attr_i32(g, "moved_cycle", step.moved_cycle);
  attr_i32(g, "alternative", step.alternative);
  attr_i32(g, "parent", step.parent);
  attr_f64(g, "seconds", step.seconds);
  attr_f64(g, "elapsed", step.elapsed);
}

Hid new_group(hid_t loc, const std::string& name) {
  return own(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
             fmt::format("cannot create group '{}'", name));
}

// A chunked, deflated, growable dataset of `cols` float64 per row.
Hid growable_rows(hid_t loc, const std::string& name, hid_t file_type, int rank, hsize_t cols) {
  const hsize_t dims[2] = {0, cols}, maxdims[2] = {H5S_UNLIMITED, cols},
                chunk[2] = {kCandidateChunkRows, std::max<hsize_t>(cols, 1)};
  Hid space = own(H5Screate_simple(rank, dims, maxdims), H5Sclose, "cannot make a dataspace");
  Hid dcpl = own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot make dataset properties");
  ok(H5Pset_chunk(dcpl, rank, chunk), "cannot set chunking");
  if (deflate_available()) {
    ok(H5Pset_shuffle(dcpl), "cannot set the shuffle filter");
    ok(H5Pset_deflate(dcpl, 4), "cannot set the deflate filter");
  }
  return own(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose, fmt::format("cannot create /{}", name));
}

}  // namespace

struct TrajectoryLog::Impl {
  // Declared first so it is closed last.
  Hid file;
  std::vector<SurfaceGroup> surfaces;
  Hid shared_steps;  // /steps (a joint log's shared step attributes)
  Hid candidates;
  Hid candidate_costs;  // /candidate_surface_costs (joint logs only)
  Hid candidate_mem_type;
  std::string path;
  int n_steps = 0;
  long long n_candidates = 0;
  bool finished = false;
  std::mutex mutex;

  bool joint() const { return surfaces.size() > 1; }
  void flush() { ok(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush"); }

  // Runs a writer body, turning failures into std::runtime_error("<path>: <op>: ...").
  template <typename F>
  void writing(const char* op, F&& body) {
    std::lock_guard lock(mutex);
    QuietErrors quiet;
    try {
      body();
    } catch (const Failure& e) {
      throw std::runtime_error(fmt::format("{}: {}: {}", path, op, e.what()));
    }
  }
};

TrajectoryLog::TrajectoryLog(const std::string& path, const RunInfo& info)
    : TrajectoryLog(path, std::vector<RunInfo>{info}) {}

TrajectoryLog::TrajectoryLog(const std::string& path, const std::vector<RunInfo>& surfaces)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.writing("cannot create the trajectory log", [&] {
    if (surfaces.empty()) throw Failure("a log needs at least one surface");
    Hid fapl = unlocked_access();
    // Created under a fresh name in a private folder (H5F_ACC_EXCL: never an
    // existing file or a planted link), renamed over `path` once its header is
    // written: a link at `path` is replaced, never written through. The log
    // then grows in place, so a killed run keeps its history.
    io::TempFolder folder(path);
    m.file = own(H5Fcreate(folder.file().c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl), H5Fclose,
                 "cannot create the HDF5 file");
    const RunInfo& first = surfaces.front();
    attr_string(m.file, "schema", kSchema);
    attr_i32(m.file, "schema_version", kSchemaVersion);
    attr_i32(m.file, "n_surfaces", static_cast<int>(surfaces.size()));
    if (surfaces.size() == 1) write_surface_attrs(m.file, first);
    attr_string(m.file, "config", first.config_json);
    attr_string(m.file, "tailor_version",
                first.tailor_version.empty() ? kBuiltVersion : first.tailor_version);
    unsigned major = 0, minor = 0, release = 0;
    H5get_libversion(&major, &minor, &release);
    attr_string(m.file, "hdf5_version", fmt::format("{}.{}.{}", major, minor, release));
    attr_string(m.file, "created", iso_time_now());
    attr_string(m.file, "status", "running");
    // The run that writes it (apps/run_folder.h); none outside a command.
    if (!core::current_run_id().empty()) attr_string(m.file, "run_id", core::current_run_id());

    m.surfaces.resize(surfaces.size());
    if (surfaces.size() == 1) {
      SurfaceGroup& s = m.surfaces[0];
      s.mesh = new_group(m.file, "mesh");
      s.steps = new_group(m.file, "steps");
    } else {
      Hid all = new_group(m.file, "surfaces");
      for (std::size_t k = 0; k < surfaces.size(); ++k) {
        SurfaceGroup& s = m.surfaces[k];
        const std::string name = fmt::format("{:03d}", k);
        s.prefix = "/surfaces/" + name;
        s.group = new_group(all, name);
        write_surface_attrs(s.group, surfaces[k]);
        s.mesh = new_group(s.group, "mesh");
        s.steps = new_group(s.group, "steps");
      }
      m.shared_steps = new_group(m.file, "steps");
      m.candidate_costs = growable_rows(m.file, "candidate_surface_costs", H5T_IEEE_F64LE, 2,
                                        static_cast<hsize_t>(surfaces.size()));
    }

    Hid file_type = candidate_type(true);
    m.candidate_mem_type = candidate_type(false);
    m.candidates = growable_rows(m.file, "candidates", file_type, 1, 1);
    m.flush();
    folder.commit();
  });
}

TrajectoryLog::~TrajectoryLog() {
  if (!impl_ || impl_->file.get() < 0) return;
  try {
    if (!impl_->finished)
      impl_->writing("cannot close", [&] {
        attr_string(impl_->file, "status", "aborted");
        impl_->flush();
      });
  } catch (...) {
    // A destructor must not throw; the log keeps whatever was flushed.
  }
  QuietErrors quiet;
  impl_.reset();
}

const std::string& TrajectoryLog::path() const { return impl_->path; }
int TrajectoryLog::steps_written() const { return impl_->n_steps; }
long long TrajectoryLog::candidates_written() const { return impl_->n_candidates; }
int TrajectoryLog::n_surfaces() const { return static_cast<int>(impl_->surfaces.size()); }

void TrajectoryLog::write_mesh(const std::vector<Eigen::Vector3d>& positions,
                               const std::vector<std::array<int, 3>>& faces) {
  write_mesh(0, positions, faces);
}

void TrajectoryLog::write_mesh(int surface, const std::vector<Eigen::Vector3d>& positions,
                               const std::vector<std::array<int, 3>>& faces) {
  Impl& m = *impl_;
  m.writing("cannot write the mesh", [&] {
    if (surface < 0 || surface >= static_cast<int>(m.surfaces.size()))
      throw Failure(fmt::format("no surface {} (the log has {})", surface, m.surfaces.size()));
    SurfaceGroup& s = m.surfaces[surface];
    const long long n = static_cast<long long>(positions.size());
    std::vector<double> xyz;
    xyz.reserve(positions.size() * 3);
    for (const Eigen::Vector3d& p : positions) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
    std::vector<std::int32_t> tri;
    tri.reserve(faces.size() * 3);
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (int v : faces[f]) {
        if (v < 0 || v >= n)
          throw Failure(fmt::format("face {} references vertex {} of {}", f, v, n));
        tri.push_back(v);
      }
    write_rows3(s.mesh, "vertices", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, positions.size(),
                xyz.data());
    write_rows3(s.mesh, "faces", H5T_STD_I32LE, H5T_NATIVE_INT32, faces.size(), tri.data());
    attr_i32(s.mesh, "steps_written", m.n_steps);
    m.flush();
  });
}

void TrajectoryLog::write_boundary_loops(int surface, const std::vector<std::vector<int>>& loops) {
  Impl& m = *impl_;
  m.writing("cannot write the boundary loops", [&] {
    if (surface < 0 || surface >= static_cast<int>(m.surfaces.size()))
      throw Failure(fmt::format("no surface {} (the log has {})", surface, m.surfaces.size()));
    std::vector<std::int32_t> vertices;
    std::vector<std::int64_t> offsets = {0};
    for (const auto& l : loops) {
      vertices.insert(vertices.end(), l.begin(), l.end());
      offsets.push_back(static_cast<std::int64_t>(vertices.size()));
    }
    const SurfaceGroup& s = m.surfaces[surface];
    write_dataset(s.mesh, "boundary_vertices", H5T_STD_I32LE, H5T_NATIVE_INT32, {vertices.size()},
                  vertices.data());
    write_dataset(s.mesh, "boundary_offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, {offsets.size()},
                  offsets.data());
    m.flush();
  });
}

void TrajectoryLog::append_step(const StepRecord& step) {
  append_step(step, std::vector<StepRecord>{});
}

void TrajectoryLog::append_step(const StepRecord& move, const std::vector<StepRecord>& surfaces) {
  Impl& m = *impl_;
  m.writing("cannot append a step", [&] {
    if (move.index != m.n_steps)
      throw Failure(fmt::format("step index {} out of order (expected {})", move.index, m.n_steps));
    const std::string name = step_name(move.index);
    if (!m.joint()) {
      if (!surfaces.empty()) throw Failure("a single-surface log takes one record per step");
      check_surface_step(move);
      Hid g = new_group(m.surfaces[0].steps, name);
      write_surface_step(m.file, m.surfaces[0], g, move);
      write_move_attrs(g, move);
    } else {
      if (surfaces.size() != m.surfaces.size())
        throw Failure(fmt::format("step {}: {} surface records for {} surfaces", move.index,
                                  surfaces.size(), m.surfaces.size()));
      std::vector<double> costs;
      for (std::size_t k = 0; k < surfaces.size(); ++k) {
        StepRecord r = surfaces[k];
        r.index = move.index;
        check_surface_step(r);
        if (k > 0 && (r.cycles.size() != surfaces[0].cycles.size() ||
                      r.pants.size() != surfaces[0].pants.size()))
          throw Failure(fmt::format("step {}: surface {} has another number of cycles or pants",
                                    move.index, k));
        Hid g = new_group(m.surfaces[k].steps, name);
        write_surface_step(m.file, m.surfaces[k], g, r);
        costs.push_back(r.total_cost);
      }
      Hid g = new_group(m.shared_steps, name);
      write_dataset(g, "surface_costs", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {costs.size()},
                    costs.data());
      write_move_attrs(g, move);
    }
    m.flush();
    ++m.n_steps;
  });
}

void TrajectoryLog::append_candidates(const std::vector<CandidateRecord>& rows) {
  Impl& m = *impl_;
  if (rows.empty()) return;
  m.writing("cannot append candidates", [&] {
    std::vector<CandidateRow> buf;
    std::vector<double> costs;
    buf.reserve(rows.size());
    const std::size_t n_surfaces = m.surfaces.size();
    for (const CandidateRecord& r : rows) {
      if (r.move != StepKind::A && r.move != StepKind::S)
        throw Failure("a candidate's move must be A or S");
      if (!parse_outcome(to_string(r.outcome)))
        throw Failure(fmt::format("candidate outcome code {} is unknown", int(r.outcome)));
      if (m.joint()) {
        if (r.surface_costs.size() != n_surfaces)
          throw Failure(fmt::format("a candidate has {} surface costs for {} surfaces",
                                    r.surface_costs.size(), n_surfaces));
        costs.insert(costs.end(), r.surface_costs.begin(), r.surface_costs.end());
      }
      buf.push_back({.step = r.step,
                     .cycle = r.cycle,
                     .move = static_cast<std::int8_t>(r.move == StepKind::A ? 'A' : 'S'),
                     .alternative = r.alternative,
                     .cost = r.cost,
                     .seconds = r.seconds,
                     .outcome = static_cast<std::int8_t>(r.outcome)});
    }
    const hsize_t start[2] = {static_cast<hsize_t>(m.n_candidates), 0};
    const hsize_t count[2] = {buf.size(), n_surfaces};
    const hsize_t total[2] = {start[0] + count[0], n_surfaces};
    auto append = [&](hid_t ds, int rank, hid_t mem_type, const void* data, const char* what) {
      ok(H5Dset_extent(ds, total), fmt::format("cannot grow /{}", what));
      Hid fspace = own(H5Dget_space(ds), H5Sclose, fmt::format("cannot get the /{} space", what));
      ok(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr),
         "cannot select rows");
      Hid mspace = own(H5Screate_simple(rank, count, nullptr), H5Sclose, "cannot make a dataspace");
      ok(H5Dwrite(ds, mem_type, mspace, fspace, H5P_DEFAULT, data),
         fmt::format("cannot write /{}", what));
    };
    append(m.candidates, 1, m.candidate_mem_type, buf.data(), "candidates");
    if (m.joint())
      append(m.candidate_costs, 2, H5T_NATIVE_DOUBLE, costs.data(), "candidate_surface_costs");
    m.flush();
    m.n_candidates = static_cast<long long>(total[0]);
  });
}

void TrajectoryLog::write_profile(const std::map<std::string, double>& values) {
  Impl& m = *impl_;
  m.writing("cannot write the profile to the trajectory log", [&] {
    for (const auto& [name, value] : values) attr_f64(m.file, "profile_" + name, value);
    m.flush();
  });
}

void TrajectoryLog::finish(int final_step, double final_cost, SearchStatus status) {
  Impl& m = *impl_;
  m.writing("cannot finish the trajectory log", [&] {
    attr_i32(m.file, "final_step", final_step);
    attr_f64(m.file, "final_cost", final_cost);
    attr_string(m.file, "status", std::string(to_string(status)));
    attr_string(m.file, "finished", iso_time_now());
    m.flush();
    m.finished = true;
  });
}

// ---- Reader ----

TrajectoryContents read_trajectory_mesh(const std::string& path, int surface) {
  return reading(path, [&] {
    Hid file = open_log(path);
    TrajectoryContents c;
    Hid base = open_surface(file, surface, &c.n_surfaces);
    if (!has_link(base, "mesh")) throw Failure("no /mesh group");
    if (!has_link(base, "mesh/vertices"))
      throw Failure("no /mesh/vertices (the run wrote no mesh)");
    const auto xyz =
        read_dataset<double>(base, "mesh/vertices", H5T_NATIVE_DOUBLE, H5T_FLOAT, {3}, nullptr);
    const auto tri =
        read_dataset<std::int32_t>(base, "mesh/faces", H5T_NATIVE_INT32, H5T_INTEGER, {3}, nullptr);
    c.positions.resize(xyz.size() / 3);
    for (std::size_t i = 0; i < c.positions.size(); ++i)
      c.positions[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    const long long n = static_cast<long long>(c.positions.size());
    c.faces.resize(tri.size() / 3);
    for (std::size_t f = 0; f < c.faces.size(); ++f)
      for (int j = 0; j < 3; ++j) {
        const int v = tri[3 * f + j];
        if (v < 0 || v >= n)
          throw Failure(fmt::format("/mesh/faces: face {} references vertex {} of {}", f, v, n));
        c.faces[f][j] = v;
      }
    if (has_link(base, "mesh/boundary_offsets")) {
      const auto bv = read_dataset<std::int32_t>(base, "mesh/boundary_vertices", H5T_NATIVE_INT32,
                                                 H5T_INTEGER, {}, nullptr);
      const auto bo = read_dataset<std::int64_t>(base, "mesh/boundary_offsets", H5T_NATIVE_INT64,
                                                 H5T_INTEGER, {}, nullptr);
      if (bo.empty() || bo.front() != 0 || bo.back() != static_cast<std::int64_t>(bv.size()))
        throw Failure("/mesh/boundary_offsets do not span /mesh/boundary_vertices");
      for (std::size_t i = 0; i + 1 < bo.size(); ++i)
        if (bo[i + 1] < bo[i] || bo[i + 1] > static_cast<std::int64_t>(bv.size()))
          throw Failure("/mesh/boundary_offsets decrease or run past /mesh/boundary_vertices");
      for (std::size_t i = 0; i < bv.size(); ++i)
        if (bv[i] < 0 || bv[i] >= n)
          throw Failure(
              fmt::format("/mesh/boundary_vertices: entry {} is vertex {} of {}", i, bv[i], n));
      for (std::size_t i = 0; i + 1 < bo.size(); ++i)
        c.boundary_loops.emplace_back(bv.begin() + bo[i], bv.begin() + bo[i + 1]);
    }
    c.n_steps = count_steps(file);
    c.config_json = read_attr_string(file, "config");
    c.genus = read_attr_i32(base, "genus");
    c.boundaries = read_attr_i32(base, "boundaries");
    c.input_path = read_attr_string(base, "input_path");
    c.input_sha256 = read_attr_string(base, "input_sha256");
    c.status = has_attr(file, "status") ? read_attr_string(file, "status") : "";
    if (has_link(file, "candidates")) {
      Hid ds = own(H5Dopen2(file, "candidates", H5P_DEFAULT), H5Dclose, "cannot open /candidates");
      const auto dims = dims_of(ds, "candidates");
      c.n_candidates = dims.size() == 1 ? static_cast<long long>(dims[0]) : 0;
    }
    return c;
  });
}

LoggedStep read_trajectory_step(const std::string& path, int step, int surface) {
  return reading(path, [&] {
    Hid file = open_log(path);
    const int n = count_steps(file);
    if (step < 0 || step >= n)
      throw Failure(n == 0 ? fmt::format("no step {} (the log has no steps)", step)
                           : fmt::format("no step {} (the log has steps 0..{})", step, n - 1));
    int n_surfaces = 1;
    Hid base = open_surface(file, surface, &n_surfaces);
    const std::string where = (n_surfaces > 1 ? fmt::format("/surfaces/{:03d}", surface) : "") +
                              "/steps/" + step_name(step);
    Hid g = own(H5Gopen2(file, where.c_str(), H5P_DEFAULT), H5Gclose,
                fmt::format("cannot open {}", where));
    // The move's attributes: the step group itself, or the shared /steps/NNNNNN.
    const std::string shared_where = "/steps/" + step_name(step);
    Hid shared = own(H5Gopen2(file, shared_where.c_str(), H5P_DEFAULT), H5Gclose,
                     fmt::format("cannot open {}", shared_where));
    try {
      LoggedStep s;
      const auto vertices = read_dataset<std::int32_t>(g, "cycle_vertices", H5T_NATIVE_INT32,
                                                       H5T_INTEGER, {}, nullptr);
      const auto offsets = read_dataset<std::int64_t>(g, "cycle_offsets", H5T_NATIVE_INT64,
                                                      H5T_INTEGER, {}, nullptr);
      s.cycle_costs =
          read_dataset<double>(g, "cycle_costs", H5T_NATIVE_DOUBLE, H5T_FLOAT, {}, nullptr);
      const auto slots = read_dataset<std::int32_t>(g, "pants_slots", H5T_NATIVE_INT32, H5T_INTEGER,
                                                    {3, 3}, nullptr);
      const std::size_t k = s.cycle_costs.size();
      if (offsets.size() != k + 1)
        throw Failure(fmt::format("{} cycle costs but {} cycle offsets (expected {})", k,
                                  offsets.size(), k + 1));
      if (offsets.front() != 0 || offsets.back() != static_cast<std::int64_t>(vertices.size()))
        throw Failure("cycle_offsets do not span cycle_vertices");
      long long n_vertices = -1;
      if (has_link(base, "mesh") && has_link(base, "mesh/vertices")) {
        Hid ds = own(H5Dopen2(base, "mesh/vertices", H5P_DEFAULT), H5Dclose,
                     "cannot open /mesh/vertices");
        const auto dims = dims_of(ds, "mesh/vertices");
        if (!dims.empty()) n_vertices = static_cast<long long>(dims[0]);
      }
      for (std::size_t c = 0; c < k; ++c) {
        if (offsets[c + 1] < offsets[c] ||
            offsets[c + 1] > static_cast<std::int64_t>(vertices.size()))
          throw Failure("cycle_offsets decrease or run past cycle_vertices");
        std::vector<int> cycle(vertices.begin() + offsets[c], vertices.begin() + offsets[c + 1]);
        for (int v : cycle)
          if (v < 0 || (n_vertices >= 0 && v >= n_vertices))
            throw Failure(fmt::format("cycle {} references vertex {} but /mesh has {} vertices", c,
                                      v, n_vertices));
        s.cycles.push_back(std::move(cycle));
      }
      // Slots name a cycle of this step with a side, or a boundary (checked
      // against the mesh by whoever validates the state).
      s.pants.resize(slots.size() / 9);
      for (std::size_t p = 0; p < s.pants.size(); ++p)
        for (int j = 0; j < 3; ++j) {
          const SlotRecord r{.cycle = slots[9 * p + 3 * j],
                             .side = slots[9 * p + 3 * j + 1],
                             .boundary = slots[9 * p + 3 * j + 2]};
          if ((r.cycle >= 0) == (r.boundary >= 0) || r.cycle >= static_cast<int>(k) ||
              (r.cycle >= 0 && r.side != 1 && r.side != -1))
            throw Failure(fmt::format("pants {} slot {} is (cycle {}, side {}, boundary {})", p, j,
                                      r.cycle, r.side, r.boundary));
          s.pants[p][j] = r;
        }
      if (has_link(g, "faces")) {
        const auto tri =
            read_dataset<std::int32_t>(g, "faces", H5T_NATIVE_INT32, H5T_INTEGER, {3}, nullptr);
        s.faces.resize(tri.size() / 3);
        for (std::size_t f = 0; f < s.faces.size(); ++f)
          for (int j = 0; j < 3; ++j) {
            const int v = tri[3 * f + j];
            if (v < 0 || (n_vertices >= 0 && v >= n_vertices))
              throw Failure(fmt::format("face {} references vertex {} but /mesh has {} vertices", f,
                                        v, n_vertices));
            s.faces[f][j] = v;
          }
      }
      s.total_cost = read_attr_f64(g, "total_cost");
      s.joint_total_cost = read_attr_f64(shared, "total_cost");
      if (n_surfaces > 1)
        s.surface_costs = read_dataset<double>(shared, "surface_costs", H5T_NATIVE_DOUBLE,
                                               H5T_FLOAT, {}, nullptr);
      const std::string move = read_attr_string(shared, "move");
      const auto kind = parse_step_kind(move);
      if (!kind) throw Failure(fmt::format("move '{}' is not init, A or S", move));
      s.move = *kind;
      s.moved_cycle = read_attr_i32(shared, "moved_cycle");
      s.alternative = read_attr_i32(shared, "alternative");
      s.parent = read_attr_i32(shared, "parent");
      s.seconds = read_attr_f64(shared, "seconds");
      s.elapsed = read_attr_f64(shared, "elapsed");
      return s;
    } catch (const Failure& e) {
      throw Failure(fmt::format("{}: {}", where, e.what()));
    }
  });
}

std::vector<CandidateRecord> read_trajectory_candidates(const std::string& path) {
  return reading(path, [&] {
    Hid file = open_log(path);
    if (!has_link(file, "candidates")) throw Failure("no /candidates dataset");
    Hid ds = own(H5Dopen2(file, "candidates", H5P_DEFAULT), H5Dclose, "cannot open /candidates");
    const auto dims = dims_of(ds, "candidates");
    if (dims.size() != 1) throw Failure(fmt::format("/candidates has shape {}", shape_text(dims)));
    Hid mtype = candidate_type(false);
    if (const std::string problem = io::dataset_size_problem(ds, dims[0], sizeof(CandidateRow));
        !problem.empty())
      throw Failure("/candidates " + problem);
    std::vector<CandidateRow> rows(dims[0]);
    if (!rows.empty())
      ok(H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), "cannot read /candidates");
    std::vector<CandidateRecord> out;
    out.reserve(rows.size());
    for (const CandidateRow& r : rows) {
      const Outcome outcome = static_cast<Outcome>(r.outcome);
      if (to_string(outcome) == "unknown")
        throw Failure(fmt::format("/candidates: outcome code {} is unknown", r.outcome));
      if (r.move != 'A' && r.move != 'S')
        throw Failure(fmt::format("/candidates: move code {} is not A or S", r.move));
      out.push_back({.step = r.step,
                     .cycle = r.cycle,
                     .move = r.move == 'A' ? StepKind::A : StepKind::S,
                     .alternative = r.alternative,
                     .cost = r.cost,
                     .seconds = r.seconds,
                     .outcome = outcome});
    }
    if (has_link(file, "candidate_surface_costs")) {
      std::vector<hsize_t> cdims;
      const auto costs = read_dataset<double>(file, "candidate_surface_costs", H5T_NATIVE_DOUBLE,
                                              H5T_FLOAT, {0}, &cdims);
      if (cdims[0] != out.size())
        throw Failure(fmt::format("/candidate_surface_costs has {} rows for {} candidates",
                                  cdims[0], out.size()));
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i].surface_costs.assign(costs.begin() + i * cdims[1],
                                    costs.begin() + (i + 1) * cdims[1]);
    }
    return out;
  });
}

}  // namespace tailor::search
