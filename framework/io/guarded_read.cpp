// The guarded read of user-given HDF5 files (see guarded_read.h).
#include "framework/io/guarded_read.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <set>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "framework/core/error.h"
#include "framework/io/hdf5_errors.h"

// Set by the sanitizer runtimes (ASan, UBSan) when a build has them: the
// function a sanitizer report calls before the process dies. libFuzzer sets
// it to write the current input as a crash of the fuzz target; a guarded
// child must die alone (its death is the caller's refusal), so it clears it.
// Weak, so null in a build without sanitizers.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace tailor::io {

namespace {

// ---- The child's work: read every object ----

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw Failure(fmt::format("{}: {}", what, hdf5_message()));
  }
  ~Hid() { close_(id_); }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void ok(herr_t status, const std::string& what) {
  if (status < 0) throw Failure(fmt::format("{}: {}", what, hdf5_message()));
}

constexpr int kMaxGroupDepth = 64;
constexpr std::uint64_t kSlabBytes = std::uint64_t{64} << 20;  // read per hyperslab

struct Walk {
  hid_t file = -1;
  std::set<haddr_t> seen;  // objects already read (hard links share them)
};

// Reads `n` elements of `type` (a native type) with `read` into a buffer, and
// frees what variable-length data HDF5 allocated for them.
template <class ReadFn>
void read_buffer(hid_t type, hid_t mem_space, std::uint64_t n, const std::string& what,
                 ReadFn read) {
  const std::size_t size = std::max<std::size_t>(H5Tget_size(type), 1);
  if (n > kMaxDatasetBytes / size)
    throw Failure(fmt::format("{} declares {} values of {} bytes, more than {} GiB", what, n, size,
                              kMaxDatasetBytes >> 30));
  std::vector<unsigned char> buffer(n * size);
  if (n == 0) return;
  ok(read(buffer.data()), "reading " + what);
  if (H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tis_variable_str(type) > 0)
    H5Dvlen_reclaim(type, mem_space, H5P_DEFAULT, buffer.data());
}

herr_t read_attribute(hid_t loc, const char* name, const H5A_info_t*, void* failure) {
  try {
    const std::string what = fmt::format("attribute '{}'", name);
    Hid attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, "opening " + what);
    Hid ftype(H5Aget_type(attr), H5Tclose, "the type of " + what);
    Hid type(H5Tget_native_type(ftype, H5T_DIR_ASCEND), H5Tclose, "the type of " + what);
    Hid space(H5Aget_space(attr), H5Sclose, "the dataspace of " + what);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n < 0) throw Failure("the dataspace of " + what + ": " + hdf5_message());
    read_buffer(type, space, static_cast<std::uint64_t>(n), what,
                [&](void* buf) { return H5Aread(attr, type, buf); });
    return 0;
  } catch (const Failure& e) {
    *static_cast<std::string*>(failure) = e.what();
    return -1;
  }
}

void read_attributes(hid_t obj, const std::string& where) {
  hsize_t idx = 0;
  std::string failure;
  const herr_t status =
      H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, read_attribute, &failure);
  if (!failure.empty()) throw Failure(fmt::format("{} of {}", failure, where));
  ok(status, "the attributes of " + where);
}

void read_dataset(hid_t ds, const std::string& where) {
  Hid ftype(H5Dget_type(ds), H5Tclose, "the type of " + where);
  Hid type(H5Tget_native_type(ftype, H5T_DIR_ASCEND), H5Tclose, "the type of " + where);
  Hid space(H5Dget_space(ds), H5Sclose, "the dataspace of " + where);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0 || rank > H5S_MAX_RANK) throw Failure("the dataspace of " + where + " is damaged");
  const hssize_t npoints = H5Sget_simple_extent_npoints(space);
  if (npoints < 0) throw Failure("the dataspace of " + where + ": " + hdf5_message());
  const auto n = static_cast<std::uint64_t>(npoints);
  const std::size_t size = std::max<std::size_t>(H5Tget_size(type), 1);
  if (const std::string problem = dataset_size_problem(ds, n, size); !problem.empty())
    throw Failure(where + " " + problem);
  if (n == 0) return;
  if (rank == 0) {
    read_buffer(type, H5S_ALL, n, where,
                [&](void* buf) { return H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
    return;
  }
  // Slabs along the first dimension, so a large dataset never sits in memory whole.
  std::vector<hsize_t> dims(rank), start(rank, 0), count(rank);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  const std::uint64_t row = n / std::max<hsize_t>(dims[0], 1);
  const hsize_t rows_per_slab =
      std::max<std::uint64_t>(1, kSlabBytes / std::max<std::uint64_t>(row * size, 1));
  for (hsize_t first = 0; first < dims[0]; first += rows_per_slab) {
    count = dims;
    count[0] = std::min(rows_per_slab, dims[0] - first);
    start[0] = first;
    ok(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
       "selecting rows of " + where);
    Hid mem(H5Screate_simple(rank, count.data(), nullptr), H5Sclose, "a dataspace");
    std::uint64_t m = 1;
    for (hsize_t c : count) m *= c;
    read_buffer(type, mem, m, where,
                [&](void* buf) { return H5Dread(ds, type, mem, space, H5P_DEFAULT, buf); });
  }
}

void read_object(Walk& walk, hid_t obj, const std::string& where, int depth);

struct GroupVisit {
  Walk* walk;
  std::string where;
  int depth;
  std::string failure;
};

herr_t visit_link(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* v = static_cast<GroupVisit*>(data);
  const std::string where = (v->where == "/" ? "/" : v->where + "/") + name;
  // Soft and external links are not followed: Tailor writes hard links only,
  // and its readers open objects by their hard paths.
  if (info->type != H5L_TYPE_HARD) return 0;
  try {
    Hid obj(H5Oopen(group, name, H5P_DEFAULT), H5Oclose, "opening " + where);
    read_object(*v->walk, obj, where, v->depth + 1);
    return 0;
  } catch (const Failure& e) {
    v->failure = e.what();
    return -1;
  }
}

void read_object(Walk& walk, hid_t obj, const std::string& where, int depth) {
  H5O_info_t info;
  ok(H5Oget_info2(obj, &info, H5O_INFO_BASIC), "the object header of " + where);
  if (!walk.seen.insert(info.addr).second) return;
  read_attributes(obj, where);
  if (info.type == H5O_TYPE_DATASET) {
    read_dataset(obj, where);
  } else if (info.type == H5O_TYPE_GROUP) {
    if (depth > kMaxGroupDepth)
      throw Failure(fmt::format("groups nested more than {} deep at {}", kMaxGroupDepth, where));
    GroupVisit v{&walk, where, depth, {}};
    hsize_t idx = 0;
    const herr_t status = H5Literate(obj, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, visit_link, &v);
    if (!v.failure.empty()) throw Failure(v.failure);
    ok(status, "listing " + where);
  }
}

// ---- Forking ----

// The child record: 'O' (read), 'E' + message (refused), 'M' (out of
// memory), then a 0 byte.
void write_record(int fd, char kind, const std::string& message) {
  std::string record(1, kind);
  record += message.substr(0, 1000);
  record.push_back('\0');
  const char* p = record.data();
  std::size_t left = record.size();
  while (left > 0) {
    const ssize_t n = write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

std::uint64_t address_space_bytes();
[[noreturn]] void run_child(const std::function<std::string()>& probe, const GuardLimits& limits,
                            std::uint64_t address_space, int fd, bool keep_stderr);

struct ForkRequest {
  const std::function<std::string()>* probe;
  const GuardLimits* limits;
  std::uint64_t address_space;
  int fd;  // the pipe's write end (the child's)
  bool keep_stderr;
  pid_t pid = -1;
  int error = 0;
  bool called = false;
};

// Forks inside H5Piterate's callback, so that this thread holds libhdf5's
// global lock at the fork and no other thread is inside the library. The
// child runs the probe right there, inside the callback: every libhdf5 call
// it makes only nests the lock it already holds (the lock's condition
// variable, whose state other threads of the caller shared, is never
// signalled in the child), and it leaves by _exit without returning.
herr_t fork_in_callback(hid_t, const char*, void* data) {
  auto* r = static_cast<ForkRequest*>(data);
  r->called = true;
  r->pid = fork();
  if (r->pid == 0) run_child(*r->probe, *r->limits, r->address_space, r->fd, r->keep_stderr);
  if (r->pid < 0) r->error = errno;
  return 1;  // stop after the first property
}

pid_t fork_holding_hdf5_lock(ForkRequest& r) {
  const hid_t plist = H5Pcreate(H5P_FILE_ACCESS);
  if (plist >= 0) {
    H5Piterate(plist, nullptr, fork_in_callback, &r);
    H5Pclose(plist);
  }
  if (!r.called) {  // no property to iterate over: a plain fork
    r.pid = fork();
    if (r.pid == 0) run_child(*r.probe, *r.limits, r.address_space, r.fd, r.keep_stderr);
    if (r.pid < 0) r.error = errno;
  }
  return r.pid;
}

std::uint64_t address_space_bytes() {
  unsigned long long pages = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  return pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

void run_child(const std::function<std::string()>& probe, const GuardLimits& limits,
               std::uint64_t address_space, int fd, bool keep_stderr) {
  // No handler or sanitizer callback of the caller (e.g. libFuzzer's, which
  // would record the input as a crash of the caller) runs when the child dies.
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGSYS, SIGXCPU, SIGALRM, SIGPIPE})
    signal(sig, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  rlimit as;
  if (getrlimit(RLIMIT_AS, &as) == 0) {
    const rlim_t want = static_cast<rlim_t>(address_space + limits.extra_address_space);
    if (as.rlim_max == RLIM_INFINITY || want < as.rlim_max) as.rlim_max = want;
    as.rlim_cur = as.rlim_max;
    setrlimit(RLIMIT_AS, &as);
  }
  const rlimit cpu{static_cast<rlim_t>(limits.cpu_seconds),
                   static_cast<rlim_t>(limits.cpu_seconds + 2)};
  setrlimit(RLIMIT_CPU, &cpu);
  if (const int null = open("/dev/null", O_WRONLY); null >= 0) {
    dup2(null, 1);
    if (!keep_stderr) dup2(null, 2);
    if (null > 2) close(null);
  }
  char kind = 'O';
  std::string message;
  try {
    message = probe();
    if (!message.empty()) kind = 'E';
  } catch (const std::bad_alloc&) {
    kind = 'M';
  } catch (const std::exception& e) {
    kind = 'E';
    message = e.what();
  } catch (...) {
    kind = 'E';
    message = "an unknown exception";
  }
  write_record(fd, kind, message);
  _exit(0);
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return s;
}

}  // namespace

std::string run_guarded(const std::function<std::string()>& probe, const GuardLimits& limits) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    return fmt::format("cannot make a pipe for the guarded read ({})", std::strerror(errno));
  const std::uint64_t address_space = address_space_bytes();
  const char* debug = std::getenv("TAILOR_HDF5_GUARD_DEBUG");
  const bool keep_stderr = debug && *debug && std::string(debug) != "0";
  ForkRequest request{.probe = &probe,
                      .limits = &limits,
                      .address_space = address_space,
                      .fd = fds[1],
                      .keep_stderr = keep_stderr};
  const pid_t pid = fork_holding_hdf5_lock(request);
  close(fds[1]);
  if (pid < 0) {
    close(fds[0]);
    return fmt::format("cannot start the guarded read ({})", std::strerror(request.error));
  }
  std::string record;
  bool complete = false, exited = false, timed_out = false;
  int status = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(limits.wall_seconds);
  while (!exited) {
    pollfd p{fds[0], POLLIN, 0};
    if (!complete && poll(&p, 1, 50) > 0) {
      char buf[512];
      const ssize_t n = read(fds[0], buf, sizeof buf);
      if (n > 0) {
        record.append(buf, static_cast<std::size_t>(n));
        complete = record.find('\0') != std::string::npos;
      }
    } else if (complete) {
      usleep(1000);
    }
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      exited = true;
    } else if (w < 0 && errno != EINTR) {
      // Reaped by someone else (SIGCHLD ignored): the record decides.
      exited = true;
      status = complete ? 0 : -1;
    } else if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      exited = timed_out = true;
    }
  }
  // The rest of a record written just before the child exited.
  while (!complete) {
    char buf[512];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    record.append(buf, static_cast<std::size_t>(n));
    complete = record.find('\0') != std::string::npos;
  }
  close(fds[0]);
  if (timed_out) return fmt::format("no result within {} s", limits.wall_seconds);
  if (status != -1 && WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU || sig == SIGKILL)
      return fmt::format("no result within {} s of CPU time", limits.cpu_seconds);
    const char* name = sigabbrev_np(sig);
    return fmt::format("the read was killed by signal {}{}", sig,
                       name ? fmt::format(", SIG{}", name) : std::string());
  }
  if (complete) {
    record.resize(record.find('\0'));
    if (record[0] == 'O') return {};
    if (record[0] == 'M')
      return fmt::format("needs more than {} GiB of memory", limits.extra_address_space >> 30);
    return one_line(record.substr(1));
  }
  if (status != -1 && WIFEXITED(status))
    return fmt::format("the read ended with exit status {} and no result", WEXITSTATUS(status));
  return "the read ended without a result";
}

std::string read_every_hdf5_object(const std::string& path) {
  Hdf5QuietErrors quiet;
  try {
    const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
    // Not HDF5 at all: nothing of libhdf5 beyond the signature search runs,
    // so the reader's own refusal is safe and says it best.
    if (is_hdf5 == 0) return {};
    if (is_hdf5 < 0) throw Failure(fmt::format("cannot read the file ({})", hdf5_message()));
    // Opened as the trajectory log's reader opens it (no file locking: a
    // live writer in this process may hold the file).
    // The file may also be open in this process already (inherited from the
    // caller), and libhdf5 shares it only under the same locking settings:
    // then the default ones are tried too.
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
    ok(H5Pset_file_locking(fapl, false, true), "file access properties");
    Walk walk;
    hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
    if (id < 0) {
      H5Eclear2(H5E_DEFAULT);
      id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    }
    Hid file(id, H5Fclose, "cannot open the file");
    walk.file = file;
    Hid root(H5Oopen(file, "/", H5P_DEFAULT), H5Oclose, "opening /");
    read_object(walk, root, "/", 0);
    return {};
  } catch (const Failure& e) {
    return e.what();
  }
}

void guard_hdf5_file(const std::string& path, const GuardLimits& limits) {
  struct stat st;
  // Missing or a folder: the reader says what it expected.
  if (stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode)) return;
  const std::string why = run_guarded([&] { return read_every_hdf5_object(path); }, limits);
  if (!why.empty())
    throw ReadError(fmt::format("{}: corrupt or unreadable HDF5 file ({})", path, why));
}

}  // namespace tailor::io
