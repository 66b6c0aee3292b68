// The hostile-input corpus of issue 31 ("What must hold"): every class the
// probe tried, generated deterministically in a scratch folder (no random
// numbers, no clock): bad meshes in every format (non-manifold,
// non-orientable, several components, NaN / inf, truncated, zero-filled and
// sparse, absurd declared sizes, out-of-range / truncated / fractional
// indices), bad JSON inputs (nesting, duplicate keys, 4294967296, 5.7, wrong
// types, truncation, files that are not files) for every JSON input and the
// loops file, tampered outputs (decomposition.json, its mesh and run marker,
// correspondence, consistent.json, metrics.json with strings / HTML, the map
// and trajectory .h5 edited value by value and corrupted byte by byte),
// planted symlinks in output folders, and runs killed at several moments.
//
// Every input runs through the `tailor` command that reads it, each in a
// child process with TMPDIR in a private folder, and must: finish within
// kTimeout (no hang), die by no signal (no crash), exit 0 only where the
// input is valid or harmless (no silent acceptance of an input marked
// Refuse), else exit 1 or 2 with exactly one line of output (-q everywhere),
// leave every file outside the paths it may write unchanged (a listing of the
// whole scratch folder with sizes, times and link targets before and after),
// and leave TMPDIR empty. Each class is one test, so ctest runs them in
// parallel; each prints its counts ("corpus CLASS: N inputs, ...").
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

extern char** environ;

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr double kTimeout = 30.0;  // seconds per command

enum class Expect { Refuse, Accept, Either };

struct Case {
  std::string name;
  std::vector<std::string> args;  // after `tailor`
  Expect expect = Expect::Refuse;
  std::vector<fs::path> writes;  // what the command may create or change
  bool reports = false;          // prints a report on stdout (info), even when refusing
  int max_lines = 1;             // a suite's refusal: one line per problem, at most 11
};

struct Outcome {
  int exit_code = -1;  // -1: killed by a signal
  int signal = 0;
  bool timed_out = false;
  double seconds = 0;
  std::string output, errors;  // stdout, stderr
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// Runs `tailor args` in `cwd` with TMPDIR=tmp, stdin /dev/null, stdout into
// `log`, stderr into `log`.err, killed (with its process group) after `timeout` s.
Outcome run_tailor(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& tmp,
                   const fs::path& log, double timeout = kTimeout) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "TMPDIR=", 7) != 0) env_strings.emplace_back(*e);
  env_strings.push_back("TMPDIR=" + tmp.string());
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_strings = {TAILOR_CLI};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string cwd_s = cwd.string(), log_s = log.string(), err_s = log_s + ".err";

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(cwd_s.c_str()) != 0) _exit(125);
    const int out = open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (out < 0 || err < 0 || in < 0) _exit(125);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    execve(argv[0], argv.data(), envp.data());
    _exit(126);
  }
  Outcome o;
  int status = 0;
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeout) {
      o.timed_out = true;
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.output = read_all(log);
  o.errors = read_all(err_s);
  return o;
}

// Every entry under `root` (links not followed) with its type, size,
// modification time and link target, except the paths in `skip` and below.
std::map<std::string, std::string> listing(const fs::path& root,
                                           const std::vector<fs::path>& skip) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::path p = it->path();
    const bool skipped = std::any_of(skip.begin(), skip.end(), [&](const fs::path& s) {
      const auto rel = p.lexically_relative(s);
      return !rel.empty() && *rel.begin() != "..";
    });
    if (skipped) {
      if (it->is_directory() && !it->is_symlink()) it.disable_recursion_pending();
      continue;
    }
    struct stat st {};
    if (lstat(p.c_str(), &st) != 0) continue;
    std::string sig;
    if (S_ISLNK(st.st_mode))
      sig = "link " + fs::read_symlink(p, ec).string();
    else if (S_ISDIR(st.st_mode))
      sig = "dir";
    else
      sig = fmt::format("file {} {}.{:09d} {:o}", st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec,
                        st.st_mode);
    out[p.lexically_relative(root).string()] = sig;
  }
  return out;
}

// The corpus of one class under `root` (the scratch folder holding every
// input): runs each case and checks it, then prints the class's counts.
class Corpus {
 public:
  Corpus(std::string cls, fs::path root) : cls_(std::move(cls)), root_(std::move(root)) {
    tmp_ = root_.parent_path() / (root_.filename().string() + "-tmp");
    log_ = root_.parent_path() / (root_.filename().string() + "-output.log");
    fs::create_directories(tmp_);
    fs::create_directories(root_);
  }
  const fs::path& root() const { return root_; }
  fs::path path(const std::string& rel) const { return root_ / rel; }

  // Runs `c` now (so cases may depend on the outputs of earlier ones).
  Outcome run(const Case& c) {
    for (const fs::path& w : c.writes) fs::create_directories(w.parent_path());
    const auto before = listing(root_, c.writes);
    const Outcome o = run_tailor(c.args, root_, tmp_, log_);
    ++inputs_;
    max_seconds_ = std::max(max_seconds_, o.seconds);
    std::string args;
    for (const auto& a : c.args) args += " " + a;
    const std::string what = fmt::format("[{}] {}: tailor{}", cls_, c.name, args);
    std::string out = o.errors;
    if (!out.empty() && out.back() == '\n') out.pop_back();
    if (o.exit_code != 0 && !c.reports && !o.output.empty())
      fail(fmt::format("{}: refused with output on stdout: {}", what, o.output.substr(0, 300)));
    if (o.timed_out) {
      fail(what + ": no end within " + std::to_string(kTimeout) + " s (hang)");
      ++hangs_;
    } else if (o.signal != 0) {
      fail(fmt::format("{}: killed by signal {} (crash): {}", what, o.signal, out));
      ++crashes_;
    } else if (o.exit_code == 0) {
      ++accepted_;
      if (c.expect == Expect::Refuse) {
        fail(what + ": accepted (silent acceptance): " + (o.output + out).substr(0, 300));
        ++silent_;
      }
    } else {
      ++refused_;
      if (o.exit_code != 1 && o.exit_code != 2)
        fail(fmt::format("{}: exit {} (not 1 or 2): {}", what, o.exit_code, out.substr(0, 300)));
      const int lines = count_occurrences(out, "\n") + 1;
      const bool each_an_error =
          out.rfind("error: ", 0) == 0 && lines == count_occurrences(out, "\nerror: ") + 1;
      if (out.empty() || lines > c.max_lines || (lines > 1 && !each_an_error)) {
        fail(fmt::format("{}: refusal not one line: {}", what, out.substr(0, 600)));
        ++multiline_;
      }
      if (c.expect == Expect::Accept)
        fail(fmt::format("{}: refused a valid input: {}", what, out.substr(0, 300)));
    }
    const auto after = listing(root_, c.writes);
    if (before != after) {
      std::string diff;
      for (const auto& [p, s] : after)
        if (!before.count(p) || before.at(p) != s) diff += " +" + p + " (" + s + ")";
      for (const auto& [p, s] : before)
        if (!after.count(p)) diff += " -" + p;
      fail(what + ": changed files outside its outputs:" + diff.substr(0, 600));
      ++outside_;
    }
    if (!fs::is_empty(tmp_)) {
      fail(what + ": left files in TMPDIR");
      ++outside_;
      for (const auto& e : fs::directory_iterator(tmp_)) fs::remove_all(e.path());
    }
    return o;
  }
  void run_all(const std::vector<Case>& cases) {
    for (const Case& c : cases) run(c);
  }

  ~Corpus() {
    std::cout << fmt::format(
                     "corpus {}: {} inputs, {} refused, {} accepted; crashes {}, hangs {}, silent "
                     "acceptances {}, multi-line refusals {}, writes outside outputs {}; slowest "
                     "{:.2f} s",
                     cls_, inputs_, refused_, accepted_, crashes_, hangs_, silent_, multiline_,
                     outside_, max_seconds_)
              << std::endl;
    std::string all;
    for (std::size_t k = 0; k < failures_.size() && k < 200; ++k) all += failures_[k] + "\n";
    EXPECT_TRUE(failures_.empty()) << failures_.size() << " failures:\n" << all;
  }

 private:
  void fail(const std::string& s) { failures_.push_back(s); }
  std::string cls_;
  fs::path root_, tmp_, log_;
  std::vector<std::string> failures_;
  int inputs_ = 0, refused_ = 0, accepted_ = 0, crashes_ = 0, hangs_ = 0, silent_ = 0,
      multiline_ = 0, outside_ = 0;
  double max_seconds_ = 0;
};

void must(const CommandResult& r) { ASSERT_EQ(r.exit_code, 0) << r.output; }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// ---------------------------------------------------------------------------
// Meshes: a generated genus-2 surface as text tokens, written in every format.

struct TextMesh {
  std::vector<std::array<std::string, 3>> v;
  std::vector<std::vector<std::string>> f;  // 0-based indices (any token)
};

TextMesh read_off(const fs::path& p) {
  std::ifstream in(p);
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  TextMesh m;
  m.v.resize(nv);
  for (auto& x : m.v) in >> x[0] >> x[1] >> x[2];
  m.f.resize(nf);
  for (auto& f : m.f) {
    int k = 0;
    in >> k;
    f.resize(k);
    for (auto& t : f) in >> t;
  }
  return m;
}

bool is_int(const std::string& t, long long* value = nullptr) {
  if (t.empty()) return false;
  std::size_t pos = 0;
  try {
    const long long x = std::stoll(t, &pos);
    if (value) *value = x;
  } catch (...) {
    return false;
  }
  return pos == t.size();
}

std::string off_text(const TextMesh& m, const std::string& counts = "") {
  std::string s =
      "OFF\n" + (counts.empty() ? fmt::format("{} {} 0", m.v.size(), m.f.size()) : counts) + "\n";
  for (const auto& x : m.v) s += x[0] + " " + x[1] + " " + x[2] + "\n";
  for (const auto& f : m.f) {
    s += std::to_string(f.size());
    for (const auto& t : f) s += " " + t;
    s += "\n";
  }
  return s;
}

std::string obj_text(const TextMesh& m) {
  std::string s;
  for (const auto& x : m.v) s += "v " + x[0] + " " + x[1] + " " + x[2] + "\n";
  for (const auto& f : m.f) {
    s += "f";
    for (const auto& t : f) {
      long long i = 0;
      s += " " + (is_int(t, &i) && i >= 0 ? std::to_string(i + 1) : t);
    }
    s += "\n";
  }
  return s;
}

std::string ply_header(std::size_t nv, std::size_t nf, const std::string& format,
                       const std::string& vertex_count = "", const std::string& face_count = "") {
  return fmt::format(
      "ply\nformat {} 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float "
      "z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
      format, vertex_count.empty() ? std::to_string(nv) : vertex_count,
      face_count.empty() ? std::to_string(nf) : face_count);
}

std::string ply_text(const TextMesh& m) {
  std::string s = ply_header(m.v.size(), m.f.size(), "ascii");
  for (const auto& x : m.v) s += x[0] + " " + x[1] + " " + x[2] + "\n";
  for (const auto& f : m.f) {
    s += std::to_string(f.size());
    for (const auto& t : f) s += " " + t;
    s += "\n";
  }
  return s;
}

template <class T>
void put(std::string& s, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  s.append(b, sizeof(T));
}

float to_float(const std::string& t) { return static_cast<float>(std::strtod(t.c_str(), nullptr)); }

// Binary little-endian PLY; false when an index is no 32-bit integer.
bool ply_binary(const TextMesh& m, std::string* s) {
  *s = ply_header(m.v.size(), m.f.size(), "binary_little_endian");
  for (const auto& x : m.v)
    for (const auto& c : x) put(*s, to_float(c));
  for (const auto& f : m.f) {
    put(*s, static_cast<std::uint8_t>(f.size()));
    for (const auto& t : f) {
      long long i = 0;
      if (!is_int(t, &i) || i < std::numeric_limits<std::int32_t>::min() ||
          i > std::numeric_limits<std::int32_t>::max())
        return false;
      put(*s, static_cast<std::int32_t>(i));
    }
  }
  return true;
}

// STL (ascii or binary) of the triangles; false when a face is not a
// triangle of in-range indices (STL has positions only).
bool stl_text(const TextMesh& m, bool binary, std::string* s) {
  std::vector<std::array<const std::array<std::string, 3>*, 3>> tris;
  for (const auto& f : m.f) {
    if (f.size() != 3) return false;
    std::array<const std::array<std::string, 3>*, 3> t{};
    for (int k = 0; k < 3; ++k) {
      long long i = 0;
      if (!is_int(f[k], &i) || i < 0 || i >= static_cast<long long>(m.v.size())) return false;
      t[k] = &m.v[i];
    }
    tris.push_back(t);
  }
  if (binary) {
    *s = std::string(80, ' ');
    put(*s, static_cast<std::uint32_t>(tris.size()));
    for (const auto& t : tris) {
      for (int k = 0; k < 3; ++k) put(*s, 0.0f);
      for (const auto* p : t)
        for (const auto& c : *p) put(*s, to_float(c));
      put(*s, std::uint16_t{0});
    }
  } else {
    *s = "solid t\n";
    for (const auto& t : tris) {
      *s += "facet normal 0 0 0\nouter loop\n";
      for (const auto* p : t) *s += "vertex " + (*p)[0] + " " + (*p)[1] + " " + (*p)[2] + "\n";
      *s += "endloop\nendfacet\n";
    }
    *s += "endsolid t\n";
  }
  return true;
}

// A Klein bottle (closed, non-orientable) or Moebius band: an n x m grid
// whose i = n column is glued to i = 0 with j reversed.
TextMesh twisted_grid(int n, int m, bool closed) {
  TextMesh t;
  const int rows = closed ? m : m + 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < rows; ++j) {
      const double u = 2 * M_PI * i / n, w = 2 * M_PI * j / m;
      t.v.push_back({fmt::format("{:.9g}", (3 + std::cos(w)) * std::cos(u)),
                     fmt::format("{:.9g}", (3 + std::cos(w)) * std::sin(u)),
                     fmt::format("{:.9g}", std::sin(w) + 0.01 * j)});
    }
  auto idx = [&](int i, int j) {
    if (i == n) {
      i = 0;
      j = closed ? (m - j) % m : m - j;
    }
    if (closed) j = ((j % m) + m) % m;
    return std::to_string(i * rows + j);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < (closed ? m : m); ++j) {
      t.f.push_back({idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      t.f.push_back({idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  return t;
}

TextMesh translated_copy(const TextMesh& a, double dx, double scale) {
  TextMesh m = a;
  const std::size_t n = a.v.size();
  for (const auto& x : a.v)
    m.v.push_back({fmt::format("{:.17g}", std::strtod(x[0].c_str(), nullptr) * scale + dx),
                   fmt::format("{:.17g}", std::strtod(x[1].c_str(), nullptr) * scale),
                   fmt::format("{:.17g}", std::strtod(x[2].c_str(), nullptr) * scale)});
  for (const auto& f : a.f) {
    std::vector<std::string> g;
    for (const auto& t : f) g.push_back(std::to_string(std::stoll(t) + static_cast<long long>(n)));
    m.f.push_back(g);
  }
  return m;
}

struct MeshVariant {
  std::string name;
  TextMesh mesh;
  Expect expect;
  std::string extra_flag;  // e.g. --reorient
};

std::vector<MeshVariant> mesh_variants(const TextMesh& base) {
  std::vector<MeshVariant> out;
  auto with = [&](const std::string& name, Expect e, const std::function<void(TextMesh&)>& edit,
                  const std::string& flag = "") {
    TextMesh m = base;
    edit(m);
    out.push_back({name, std::move(m), e, flag});
  };
  const std::size_t n = base.v.size();
  with("valid", Expect::Accept, [](TextMesh&) {});
  // A fin on the first face's first edge: three faces at one edge.
  with("nonmanifold_edge", Expect::Refuse, [&](TextMesh& m) {
    m.v.push_back({"9", "9", "9"});
    m.f.push_back({base.f[0][1], base.f[0][0], std::to_string(n)});
  });
  with("duplicate_face", Expect::Refuse, [&](TextMesh& m) { m.f.push_back(base.f[7]); });
  // Two far vertices glued: two fans at one vertex.
  with("nonmanifold_vertex", Expect::Refuse, [&](TextMesh& m) {
    const std::string from = std::to_string(n / 2), to = "0";
    for (auto& f : m.f)
      for (auto& t : f)
        if (t == from) t = to;
  });
  with("flipped_face", Expect::Refuse, [](TextMesh& m) { std::swap(m.f[3][0], m.f[3][1]); });
  with(
      "flipped_face_reoriented", Expect::Accept,
      [](TextMesh& m) { std::swap(m.f[3][0], m.f[3][1]); }, "--reorient");
  out.push_back({"klein_bottle", twisted_grid(40, 24, true), Expect::Refuse, ""});
  out.push_back(
      {"klein_bottle_reoriented", twisted_grid(40, 24, true), Expect::Refuse, "--reorient"});
  out.push_back({"moebius_band", twisted_grid(40, 8, false), Expect::Refuse, ""});
  out.push_back({"two_components", translated_copy(base, 20, 1), Expect::Refuse, ""});
  out.push_back({"two_components_largest", translated_copy(base, 20, 0.5), Expect::Accept,
                 "--largest-component"});
  out.push_back({"three_components", translated_copy(translated_copy(base, 20, 1), 60, 1),
                 Expect::Refuse, ""});
  with("nan_coordinate", Expect::Refuse, [](TextMesh& m) { m.v[5][1] = "nan"; });
  with("inf_coordinate", Expect::Refuse, [](TextMesh& m) { m.v[5][2] = "inf"; });
  with("minus_inf_coordinate", Expect::Refuse, [](TextMesh& m) { m.v[0][0] = "-inf"; });
  with("overflowing_coordinate", Expect::Refuse, [](TextMesh& m) { m.v[9][0] = "1e400"; });
  with("huge_coordinate", Expect::Either, [](TextMesh& m) { m.v[9][0] = "1e308"; });
  with("word_coordinate", Expect::Refuse, [](TextMesh& m) { m.v[9][0] = "x"; });
  with("index_out_of_range", Expect::Refuse, [&](TextMesh& m) { m.f[10][2] = std::to_string(n); });
  with("index_negative", Expect::Refuse, [](TextMesh& m) { m.f[10][2] = "-5000"; });
  with("index_4294967296", Expect::Refuse, [](TextMesh& m) { m.f[10][0] = "4294967296"; });
  with("index_4294967297", Expect::Refuse, [](TextMesh& m) { m.f[10][0] = "4294967297"; });
  with("index_fraction", Expect::Refuse, [](TextMesh& m) { m.f[10][1] = "5.7"; });
  with("index_word", Expect::Refuse, [](TextMesh& m) { m.f[10][1] = "five"; });
  with("repeated_vertex_in_face", Expect::Refuse, [](TextMesh& m) { m.f[12][1] = m.f[12][0]; });
  with("face_of_two", Expect::Refuse, [](TextMesh& m) { m.f[12].pop_back(); });
  with("no_faces", Expect::Refuse, [](TextMesh& m) { m.f.clear(); });
  with("no_vertices", Expect::Refuse, [](TextMesh& m) {
    m.v.clear();
    m.f.clear();
  });
  with("unreferenced_vertex", Expect::Either, [](TextMesh& m) { m.v.push_back({"0", "0", "0"}); });
  with("one_hole", Expect::Either, [](TextMesh& m) { m.f.erase(m.f.begin() + 20); });
  return out;
}

TEST(HostileCorpus, BadMeshes) {
  const fs::path dir = scratch_dir("meshes");
  Corpus corpus("meshes", dir / "root");
  const fs::path in = corpus.path("in");
  fs::create_directories(in);
  must(run_cli("generate --genus 2 --vertices 1000 --out " + q(in / "base.off")));
  const TextMesh base = read_off(in / "base.off");
  fs::remove(in / "base.off");
  int k = 0;
  std::vector<Case> cases;
  auto add = [&](const std::string& name, const fs::path& file, Expect e,
                 const std::string& flag = "") {
    const fs::path out = corpus.path(fmt::format("out/{:03d}", k++));
    Case c{
        name,
        {"decompose", "-q", file.string(), "--out", out.string(), "--max-steps", "0", "--no-log"},
        e,
        {out}};
    if (!flag.empty()) c.args.push_back(flag);
    cases.push_back(c);
    // `info` reports a mesh's problems (exit 0) or refuses what it cannot read.
    if (file.extension() == ".off" || name.rfind("file_", 0) == 0)
      cases.push_back({"info " + name, {"info", file.string()}, Expect::Either, {}, true});
  };
  for (const MeshVariant& v : mesh_variants(base)) {
    const std::string stem = (in / v.name).string();
    write_file(stem + ".off", off_text(v.mesh));
    add(v.name + ".off", stem + ".off", v.expect, v.extra_flag);
    write_file(stem + ".obj", obj_text(v.mesh));
    // OBJ reads negative indices as relative ones (-5000 from 1014 is out of range still).
    add(v.name + ".obj", stem + ".obj", v.expect, v.extra_flag);
    write_file(stem + ".ply", ply_text(v.mesh));
    add(v.name + ".ply", stem + ".ply", v.expect, v.extra_flag);
    std::string s;
    // Binary formats hold numbers only (a word cannot be written).
    const bool words = v.name.find("word") != std::string::npos;
    if (!words && ply_binary(v.mesh, &s)) {
      write_file(stem + "_bin.ply", s);
      add(v.name + "_bin.ply", stem + "_bin.ply", v.expect, v.extra_flag);
    }
    const bool positional = v.name.find("index") == std::string::npos &&
                            v.name.find("face_of_two") == std::string::npos &&
                            v.name.find("vertex") == std::string::npos &&
                            v.name.find("no_") == std::string::npos && !words;
    if (positional && stl_text(v.mesh, false, &s)) {
      // STL welds equal positions, so a flipped triangle stays flipped, a
      // glued vertex cannot be written, and "1e400" reads as inf (refused).
      write_file(stem + ".stl", s);
      add(v.name + ".stl", stem + ".stl", v.expect, v.extra_flag);
      if (stl_text(v.mesh, true, &s)) {
        write_file(stem + "_bin.stl", s);
        add(v.name + "_bin.stl", stem + "_bin.stl", v.expect, v.extra_flag);
      }
    }
  }
  // Truncated files (every format, several cut points) and absurd declared sizes.
  const std::string off = off_text(base), obj = obj_text(base), ply = ply_text(base);
  std::string ply_bin, stl_bin, stl_ascii;
  ply_binary(base, &ply_bin);
  stl_text(base, true, &stl_bin);
  stl_text(base, false, &stl_ascii);
  const std::vector<std::pair<std::string, const std::string*>> texts = {
      {"off", &off},         {"obj", &obj},       {"ply", &ply},
      {"bin.ply", &ply_bin}, {"stl", &stl_ascii}, {"bin.stl", &stl_bin}};
  for (const auto& [ext, text] : texts)
    for (const double cut : {0.01, 0.3, 0.77, 0.999}) {
      const std::string name = fmt::format("truncated_{}_{}", static_cast<int>(cut * 1000), ext);
      const fs::path p = in / (name + (ext.find('.') == std::string::npos ? "." + ext : "_" + ext));
      std::size_t len = static_cast<std::size_t>(text->size() * cut);
      // An OBJ cut between lines is a smaller valid mesh with a hole
      // (either); cut inside a line it is refused; a cut ASCII STL lacks endsolid.
      while (ext == "obj" && len > 0 && (*text)[len - 1] == '\n') --len;
      write_file(p, text->substr(0, len));
      add(name, p, ext == "obj" ? Expect::Either : Expect::Refuse);
    }
  const auto declared = [&](const std::string& name, const std::string& text) {
    write_file(in / name, text);
    add("declared_" + name, in / name, Expect::Refuse);
  };
  declared("huge_vertices.off", off_text(base, "1000000000 2032 0"));
  declared("huge_faces.off", off_text(base, "1014 4000000000 0"));
  declared("negative_count.off", off_text(base, "-1 2032 0"));
  declared("fraction_count.off", off_text(base, "1014.5 2032 0"));
  declared("count_4294967296.off", off_text(base, "4294967296 2032 0"));
  declared("huge_vertices.ply", ply_header(0, 0, "ascii", "3000000000", "1") + "0 0 0\n");
  declared("huge_faces_bin.ply",
           ply_header(0, 0, "binary_little_endian", "3", "2000000000") + std::string(36, '\1'));
  declared("huge_list.ply", ply_header(0, 0, "ascii", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n255 0 1\n");
  declared("no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  {
    std::string s = std::string(80, ' ');
    put(s, std::uint32_t{0xffffffffu});
    s += std::string(50 * 4, '\0');
    declared("huge_count_bin.stl", s);
  }
  // Files that are no meshes at all.
  const auto file = [&](const std::string& name, const std::string& text) {
    write_file(in / name, text);
    add("file_" + name, in / name, Expect::Refuse);
  };
  for (const std::string ext : {"off", "obj", "ply", "stl"}) {
    file("empty." + ext, "");
    file("blank." + ext, "  \n\n\t\n");
    file("zeros." + ext, std::string(1 << 20, '\0'));
    std::string bytes;
    std::uint32_t x = 12345;
    for (int i = 0; i < 65536; ++i) {
      x = x * 1103515245u + 12345u;
      bytes += static_cast<char>(x >> 24);
    }
    file("noise." + ext, bytes);
    file("nul_in_header." + ext, std::string("OFF\0\n", 5) + off.substr(4));
    {
      const fs::path p = in / ("sparse." + ext);
      write_file(p, "");
      fs::resize_file(p, std::uint64_t{2} << 30);
      add("file_sparse." + ext, p, Expect::Refuse);
    }
    fs::create_directories(in / ("folder." + ext));
    add("file_folder." + ext, in / ("folder." + ext), Expect::Refuse);
    fs::create_symlink("/dev/zero", in / ("devzero." + ext));
    add("file_devzero." + ext, in / ("devzero." + ext), Expect::Refuse);
    add("file_missing." + ext, in / ("missing." + ext), Expect::Refuse);
    fs::create_symlink(in / ("dangling-target." + ext), in / ("dangling." + ext));
    add("file_dangling." + ext, in / ("dangling." + ext), Expect::Refuse);
  }
  // Read by their content (an OFF file), whatever the name.
  file("unknown.xyz", off);
  cases[cases.size() - 2].expect = Expect::Either;
  file("noextension", off);
  cases[cases.size() - 2].expect = Expect::Either;
  add("file_dev_zero", "/dev/zero", Expect::Refuse);
  add("file_dev_null", "/dev/null", Expect::Refuse);
  file("crlf.off", [&] {
    std::string s;
    for (char c : off) s += c == '\n' ? std::string("\r\n") : std::string(1, c);
    return s;
  }());
  cases[cases.size() - 2].expect = Expect::Either;
  corpus.run_all(cases);
}

// ---------------------------------------------------------------------------
// JSON inputs (and the loops file): structural breakage and value mutations.

// Every path to a number (or, with strings, a string) leaf of `j`.
void leaves(const ordered_json& j, const ordered_json::json_pointer& at, bool strings,
            std::vector<ordered_json::json_pointer>* out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) leaves(v, at / k, strings, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) leaves(j[i], at / i, strings, out);
  } else if (j.is_number() || (strings && j.is_string())) {
    out->push_back(at);
  }
}

// Structural breakage of a JSON file; all must be refused.
std::vector<std::pair<std::string, std::string>> broken_json(const std::string& valid) {
  std::vector<std::pair<std::string, std::string>> out = {
      {"empty", ""},
      {"blank", " \n\t\n"},
      {"null", "null"},
      {"array", "[]"},
      {"number", "5"},
      {"string", "\"x\""},
      {"nested_arrays", std::string(100000, '[') + std::string(100000, ']')},
      {"nested_objects",
       [] {
         std::string s;
         for (int i = 0; i < 100000; ++i) s += "{\"a\":";
         s += "1";
         s += std::string(100000, '}');
         return s;
       }()},
      {"nested_300", std::string(300, '[') + std::string(300, ']')},
      {"unclosed_nesting", std::string(50000, '[')},
      {"trailing_garbage", valid + " }"},
      {"two_documents", valid + valid},
      {"comment", "// c\n" + valid},
      {"nul",
       valid.substr(0, valid.size() / 2) + std::string(1, '\0') + valid.substr(valid.size() / 2)},
      {"bad_utf8", "{\"name\": \"\xff\xfe\"}"},
      {"nan_literal", "{\"x\": NaN}"},
  };
  for (const double cut : {0.1, 0.5, 0.9, 0.99})
    out.push_back({fmt::format("truncated_{}", static_cast<int>(cut * 100)),
                   valid.substr(0, static_cast<std::size_t>(valid.size() * cut))});
  return out;
}

struct JsonKind {
  std::string name;
  ordered_json valid;
  // The command reading FILE, OUT its output folder.
  std::function<std::vector<std::string>(const fs::path& file, const fs::path& out)> command;
  // Which leaves are indices or counts: any change of type, fraction or
  // range is refused (the others, e.g. coordinates or weights, may take
  // another number).
  std::function<bool(const std::string& pointer)> strict;
  bool null_is_default = false;  // plugin options: null = the option's default (docs/extending.md)
};

void add_json_cases(Corpus& corpus, const JsonKind& kind, std::vector<Case>* cases, int* k) {
  const fs::path in = corpus.path("in/" + kind.name);
  fs::create_directories(in);
  auto add = [&](const std::string& name, const fs::path& file, Expect e) {
    const fs::path out = corpus.path(fmt::format("out/{:03d}", (*k)++));
    cases->push_back({kind.name + "/" + name,
                      kind.command(file, out),
                      e,
                      {out},
                      false,
                      kind.name == "suite" ? 11 : 1});
  };
  const std::string valid = kind.valid.dump(1);
  write_file(in / "valid.json", valid);
  add("valid", in / "valid.json", Expect::Accept);
  for (const auto& [name, text] : broken_json(valid)) {
    write_file(in / (name + ".json"), text);
    add(name, in / (name + ".json"), Expect::Refuse);
  }
  fs::create_directories(in / "folder.json");
  add("folder", in / "folder.json", Expect::Refuse);
  add("missing", in / "missing.json", Expect::Refuse);
  fs::create_symlink("/dev/zero", in / "devzero.json");
  add("devzero", in / "devzero.json", Expect::Refuse);
  add("dev_null", "/dev/null", Expect::Refuse);
  {
    const fs::path p = in / "sparse.json";
    write_file(p, valid);
    fs::resize_file(p, std::uint64_t{300} << 20);
    add("huge_sparse", p, Expect::Refuse);
  }
  // A key given twice, at the top and inside.
  {
    std::string text = valid;
    const std::size_t brace = text.find('{');
    const std::string first_key = kind.valid.begin().key();
    text.insert(brace + 1, "\"" + first_key + "\": " + kind.valid.begin().value().dump() + ",");
    write_file(in / "duplicate_top_key.json", text);
    add("duplicate_top_key", in / "duplicate_top_key.json", Expect::Refuse);
    const std::size_t inner = valid.find('{', brace + 1);
    if (inner != std::string::npos) {
      text = valid;
      const std::size_t quote = text.find('"', inner);
      const std::size_t end = text.find('"', quote + 1);
      const std::string key = text.substr(quote, end - quote + 1);
      text.insert(inner + 1, key + ": 0,");
      write_file(in / "duplicate_inner_key.json", text);
      add("duplicate_inner_key", in / "duplicate_inner_key.json", Expect::Refuse);
    }
  }
  // Each leaf replaced by values that must never be truncated or coerced.
  std::vector<ordered_json::json_pointer> ptrs;
  leaves(kind.valid, ordered_json::json_pointer(), true, &ptrs);
  const std::vector<std::pair<std::string, ordered_json>> bad_numbers = {
      {"4294967296", 4294967296LL},
      {"4294967297", 4294967297LL},
      {"5.7", 5.7},
      {"minus1", -1},
      {"string", "1"},
      {"null", nullptr},
      {"true", true},
      {"array", ordered_json::array({1})},
      {"2147483648", 2147483648LL},
      {"1e300", 1e300}};
  const std::vector<std::pair<std::string, ordered_json>> bad_strings = {
      {"number", 5}, {"null", nullptr}, {"array", ordered_json::array({"x"})}};
  int leaf = 0;
  for (const auto& p : ptrs) {
    const bool is_string = kind.valid.at(p).is_string();
    const bool strict = kind.strict(p.to_string());
    for (const auto& [what, value] : is_string ? bad_strings : bad_numbers) {
      ordered_json j = kind.valid;
      j[p] = value;
      const std::string name = fmt::format("leaf{}_{}", leaf, what);
      write_file(in / (name + ".json"), j.dump(1));
      // A type change is refused anywhere; a number in range may be valid
      // where the leaf is not an index or count.
      const bool type_change = is_string || value.is_string() ||
                               (value.is_null() && !kind.null_is_default) || value.is_boolean() ||
                               // a suite's lists are grid values
                               (value.is_array() && kind.name != "suite");
      add(name + " (" + p.to_string() + ")", in / (name + ".json"),
          (strict && !(value.is_array() && kind.name == "suite")) || type_change ? Expect::Refuse
                                                                                 : Expect::Either);
    }
    ++leaf;
  }
}

TEST(HostileCorpus, BadJsonInputs) {
  const fs::path dir = scratch_dir("json");
  Corpus corpus("json inputs", dir / "root");
  const fs::path a = corpus.path("a.off"), b = corpus.path("b.off");
  must(run_cli("generate --genus 2 --vertices 1000 --out " + q(a)));
  must(run_cli("generate --genus 2 --vertices 1000 --bend 20 --out " + q(b)));
  const auto decompose = [&](const std::vector<std::string>& extra) {
    return [=](const fs::path& file, const fs::path& out) {
      std::vector<std::string> args = {"decompose",  "-q",          a.string(), "--out",
                                       out.string(), "--max-steps", "0",        "--no-log"};
      for (const auto& e : extra) args.push_back(e == "FILE" ? file.string() : e);
      return args;
    };
  };
  const auto never = [](const std::string&) { return false; };
  const auto always = [](const std::string&) { return true; };
  std::vector<JsonKind> kinds = {
      {"criterion_config",
       ordered_json::parse(R"({"field_floor": 0.1, "alpha_m": 1.0, "alpha_s": 2.0})"),
       decompose({"--criterion", "combined", "--criterion-config", "FILE"}), never, true},
      {"surgery",
       ordered_json::parse(
           R"({"points": [0, {"vertex": 500}, {"xyz": [0.5, 0, 1]}, 700], "pairs": [[0, 1], [2, 3]]})"),
       decompose({"--surgery", "FILE"}),
       [](const std::string& p) { return p.find("xyz") == std::string::npos; }},
      {"landmarks", ordered_json::parse(R"({"landmarks": [[0, 300, 700], [0, 300, 700]]})"),
       [&](const fs::path& file, const fs::path& out) {
         return std::vector<std::string>{"consistent", "-q",          a.string(),    b.string(),
                                         "--out",      out.string(),  "--max-steps", "0",
                                         "--no-log",   "--landmarks", file.string()};
       },
       always},
      {"suite",
       ordered_json::parse(
           R"({"name": "s", "models": [{"generate": {"genus": [2, 3], "vertices": 1000}}], "grid": [{"criterion": ["length", "minima"], "max_steps": 10}], "repeats": 2, "threads": 1, "max_jobs": 100})"),
       [](const fs::path& file, const fs::path& out) {
         return std::vector<std::string>{"experiment", "-q",         file.string(),
                                         "--out",      out.string(), "--dry-run"};
       },
       always},
  };
  std::vector<Case> cases;
  int k = 0;
  for (const JsonKind& kind : kinds) add_json_cases(corpus, kind, &cases, &k);
  // The suite's own limits: a grid of 10^6 jobs, 10^9 jobs.
  {
    ordered_json s = kinds[3].valid;
    s["models"][0]["generate"]["vertices"] = ordered_json::array();
    for (int i = 0; i < 1000; ++i) s["models"][0]["generate"]["vertices"].push_back(1000 + i);
    s["repeats"] = 1000;
    write_file(corpus.path("in/suite/million_jobs.json"), s.dump());
    cases.push_back(
        {"suite/million_jobs",
         kinds[3].command(corpus.path("in/suite/million_jobs.json"), corpus.path("out/million")),
         Expect::Refuse,
         {corpus.path("out/million")}});
  }
  // Loops files (text): a valid cut system from a decomposition, and broken ones.
  must(run_cli("consistent -q " + q(a) + " " + q(b) + " --max-steps 0 --no-log --out " +
               q(dir / "c")));
  const nlohmann::json corr = read_json(dir / "c" / "correspondence.json");
  std::string valid_loops;
  for (const auto& loop : corr["surfaces"][0]["cut_loops"]) {
    std::string line;
    for (const auto& v : loop) {
      if (!line.empty()) line += ' ';
      line += std::to_string(v.get<int>());
    }
    valid_loops += line + "\n";
  }
  const fs::path loops_in = corpus.path("in/loops");
  fs::create_directories(loops_in);
  const std::string first_line = valid_loops.substr(0, valid_loops.find('\n'));
  const std::vector<std::tuple<std::string, std::string, Expect>> loops = {
      {"valid", valid_loops, Expect::Accept},
      {"comments", "# cut loops\n" + valid_loops + "# end\n", Expect::Accept},
      {"empty", "", Expect::Refuse},
      {"comments_only", "# nothing\n# here\n", Expect::Refuse},
      {"blank_lines", "\n\n  \n", Expect::Refuse},
      {"one_loop_of_two", first_line + "\n", Expect::Refuse},
      {"three_loops", valid_loops + first_line + "\n", Expect::Refuse},
      {"same_loop_twice", first_line + "\n" + first_line + "\n", Expect::Refuse},
      {"out_of_range", valid_loops + "0 1 100000\n", Expect::Refuse},
      {"negative", "-1 " + valid_loops, Expect::Refuse},
      {"index_4294967296", "4294967296 " + valid_loops, Expect::Refuse},
      {"index_fraction", "5.7 " + valid_loops, Expect::Refuse},
      {"word", "five six seven\n" + valid_loops, Expect::Refuse},
      {"not_a_loop", "0 500 900\n" + valid_loops.substr(valid_loops.find('\n') + 1),
       Expect::Refuse},
      {"one_vertex", "7\n" + valid_loops.substr(valid_loops.find('\n') + 1), Expect::Refuse},
      {"nul", valid_loops + std::string(1, '\0'), Expect::Refuse},
      {"truncated", valid_loops.substr(0, valid_loops.size() / 2), Expect::Refuse},
      {"huge_line", std::string(1 << 20, '1') + "\n", Expect::Refuse},
  };
  for (const auto& [name, text, expect] : loops) {
    write_file(loops_in / (name + ".txt"), text);
    const fs::path out = corpus.path(fmt::format("out/{:03d}", k++));
    cases.push_back({"loops/" + name,
                     {"decompose", "-q", a.string(), "--out", out.string(), "--max-steps", "0",
                      "--no-log", "--loops", (loops_in / (name + ".txt")).string()},
                     expect,
                     {out}});
  }
  fs::create_directories(loops_in / "folder");
  fs::create_symlink("/dev/zero", loops_in / "devzero.txt");
  for (const std::string name : {"folder", "devzero.txt", "missing.txt"}) {
    const fs::path out = corpus.path(fmt::format("out/{:03d}", k++));
    cases.push_back({"loops/" + name,
                     {"decompose", "-q", a.string(), "--out", out.string(), "--max-steps", "0",
                      "--no-log", "--loops", (loops_in / name).string()},
                     Expect::Refuse,
                     {out}});
  }
  corpus.run_all(cases);
}

// ---------------------------------------------------------------------------
// Tampered outputs of decompose (decomposition.json, mesh.off, run marker,
// trajectory.h5) and of map (metrics.json, correspondence.json,
// consistent.json, the surfaces' folders, the map .h5).

// Every dataset of an HDF5 file (paths from the root).
std::vector<std::string> datasets(const fs::path& file) {
  std::vector<std::string> out;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  H5Ovisit(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &out);
  H5Fclose(f);
  return out;
}

// Sets element `index` of dataset `name` (any numeric type) to `value`, in
// place; returns false when the dataset is not numeric or too short.
bool set_value(const fs::path& file, const std::string& name, hsize_t index, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  bool done = false;
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t type = H5Dget_type(d);
    const H5T_class_t cls = H5Tget_class(type);
    const hid_t space = H5Dget_space(d);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if ((cls == H5T_INTEGER || cls == H5T_FLOAT) && n > 0 && index < static_cast<hsize_t>(n)) {
      const bool integer = cls == H5T_INTEGER;
      std::vector<double> fv(integer ? 0 : n);
      std::vector<long long> iv(integer ? n : 0);
      const hid_t mem = integer ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
      void* buf = integer ? static_cast<void*>(iv.data()) : static_cast<void*>(fv.data());
      if (H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0) {
        if (integer)
          iv[index] = static_cast<long long>(value);
        else
          fv[index] = value;
        done = H5Dwrite(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0;
      }
    }
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(d);
  }
  H5Fclose(f);
  return done;
}

// Replaces (or adds) the root string attribute `name` by `value`.
void set_root_string(const fs::path& file, const std::string& name, const std::string& value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  if (H5Aexists(f, name.c_str()) > 0) H5Adelete(f, name.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* s = value.c_str();
  H5Awrite(a, type, &s);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
}

void set_root_int(const fs::path& file, const std::string& name, long long value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  if (H5Aexists(f, name.c_str()) > 0) H5Adelete(f, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_LLONG, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Fclose(f);
}

void delete_link(const fs::path& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  H5Ldelete(f, name.c_str(), H5P_DEFAULT);
  H5Fclose(f);
}

// Byte-level corruption of a file: flips, zeroed blocks, truncation.
std::vector<std::pair<std::string, std::function<void(const fs::path&)>>> byte_damage(
    std::size_t size) {
  std::vector<std::pair<std::string, std::function<void(const fs::path&)>>> out;
  for (int i = 0; i < 6; ++i) {
    // Offsets spread over the file, denser in the first 4 KB (the metadata).
    const std::size_t at = i < 3 ? static_cast<std::size_t>(i * 1301 + 40) : size * (i - 2) / 4;
    out.push_back({fmt::format("flip_{}", at), [at](const fs::path& p) {
                     std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
                     f.seekg(at);
                     char c = 0;
                     f.get(c);
                     f.seekp(at);
                     f.put(static_cast<char>(c ^ 0xff));
                   }});
  }
  for (const std::size_t at : {std::size_t{0}, std::size_t{2048}, size / 2}) {
    out.push_back({fmt::format("zero_4k_at_{}", at), [at](const fs::path& p) {
                     std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
                     f.seekp(at);
                     const std::string z(4096, '\0');
                     f.write(z.data(), z.size());
                   }});
  }
  for (const std::size_t len :
       {std::size_t{0}, std::size_t{100}, std::size_t{4096}, size / 2, size - 1})
    out.push_back(
        {fmt::format("truncate_{}", len), [len](const fs::path& p) { fs::resize_file(p, len); }});
  return out;
}

class Tampered {
 public:
  explicit Tampered(Corpus& corpus) : corpus_(corpus) {}
  // A fresh copy of `original` (a folder) as case `name`; `edit` changes it.
  fs::path copy(const fs::path& original, const std::string& name) {
    const fs::path dst = corpus_.path("t/" + name);
    fs::remove_all(dst);
    fs::create_directories(dst.parent_path());
    fs::copy(original, dst, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    return dst;
  }
  Corpus& corpus_;
};

// JSON edit helpers for tampered output files.
void edit_json(const fs::path& p, const std::function<void(ordered_json&)>& edit) {
  ordered_json j = ordered_json::parse(read_all(p));
  edit(j);
  write_file(p, j.dump(1));
}

TEST(HostileCorpus, TamperedDecompositions) {
  const fs::path dir = scratch_dir("tampered_decompositions");
  Corpus corpus("tampered decompositions", dir / "root");
  const fs::path a = corpus.path("a.off"), other = corpus.path("other.off");
  must(run_cli("generate --genus 2 --vertices 1000 --out " + q(a)));
  must(run_cli("generate --genus 2 --vertices 1200 --out " + q(other)));
  const fs::path d = corpus.path("d");
  must(run_cli("decompose -q " + q(a) + " --out " + q(d) + " --max-steps 3"));
  Tampered t(corpus);
  // Readers of a decomposition folder: validate (must refuse every edited
  // fact) and view (must refuse what it cannot draw; other edits: either).
  const auto readers = [&](const std::string& name, const fs::path& folder, Expect validate,
                           Expect view, const std::string& file = "decomposition.json") {
    corpus.run({name + " [validate]", {"validate", "-q", (folder / file).string()}, validate, {}});
    const fs::path page = folder.parent_path() / (folder.filename().string() + ".html");
    // view reads a log alone, or a decomposition folder: with --no-search
    // its decomposition.json and mesh (which must be refused when edited),
    // else the search's log (and may not read what was edited).
    if (file == "decomposition.json") {
      corpus.run({name + " [view --no-search]",
                  {"view", "-q", folder.string(), "--no-search", "--out", page.string()},
                  view,
                  {page}});
      corpus.run({name + " [view]",
                  {"view", "-q", folder.string(), "--out", page.string()},
                  view == Expect::Accept ? Expect::Accept : Expect::Either,
                  {page}});
    } else {
      corpus.run({name + " [view]",
                  {"view", "-q", (folder / file).string(), "--out", page.string()},
                  view,
                  {page}});
    }
    // Each tampered copy is read at once and removed (so every case's
    // listing of the scratch folder stays small).
    if (folder != d) {
      fs::remove_all(folder);
      fs::remove_all(folder.parent_path() / (folder.filename().string() + ".html"));
    }
  };
  readers("untouched", d, Expect::Accept, Expect::Accept);
  readers("untouched log", d, Expect::Accept, Expect::Accept, "trajectory.h5");
  const ordered_json original = ordered_json::parse(read_all(d / "decomposition.json"));
  // Every fact validate recomputes, edited.
  struct Edit {
    std::string name;
    std::function<void(ordered_json&)> edit;
    Expect view = Expect::Either;
  };
  const std::size_t nv = original["vertices"].get<std::size_t>();
  std::vector<Edit> edits = {
      {"vertices+1", [](ordered_json& j) { j["vertices"] = j["vertices"].get<int>() + 1; }},
      {"vertices_4294967296", [](ordered_json& j) { j["vertices"] = 4294967296LL; }},
      {"faces-1", [](ordered_json& j) { j["faces"] = j["faces"].get<int>() - 1; }},
      {"faces_5.7", [](ordered_json& j) { j["faces"] = 5.7; }},
      {"genus_3", [](ordered_json& j) { j["genus"] = 3; }},
      {"genus_string", [](ordered_json& j) { j["genus"] = "2"; }},
      {"boundaries_1", [](ordered_json& j) { j["boundaries"] = 1; }},
      {"format", [](ordered_json& j) { j["format"] = "tailor-something"; }},
      {"format_number", [](ordered_json& j) { j["format"] = 1; }},
      {"version_99", [](ordered_json& j) { j["version"] = 99; }},
      {"version_fraction", [](ordered_json& j) { j["version"] = 1.5; }},
      {"total_cost",
       [](ordered_json& j) { j["total_cost"] = j["total_cost"].get<double>() * 0.5; }},
      {"total_cost_string", [](ordered_json& j) { j["total_cost"] = "<b>1</b>"; }},
      {"cycle_cost", [](ordered_json& j) { j["cycle_costs"][0] = 0.001; }},
      {"cycle_cost_negative", [](ordered_json& j) { j["cycle_costs"][1] = -1.0; }},
      {"cycle_cost_null", [](ordered_json& j) { j["cycle_costs"][1] = nullptr; }},
      {"cycle_costs_short", [](ordered_json& j) { j["cycle_costs"].erase(0); }},
      {"cycle_vertex_out_of_range", [nv](ordered_json& j) { j["cycles"][0][0] = nv; },
       Expect::Refuse},
      {"cycle_vertex_negative", [](ordered_json& j) { j["cycles"][0][1] = -1; }, Expect::Refuse},
      {"cycle_vertex_4294967296", [](ordered_json& j) { j["cycles"][0][0] = 4294967296LL; },
       Expect::Refuse},
      {"cycle_vertex_fraction", [](ordered_json& j) { j["cycles"][1][0] = 5.7; }, Expect::Refuse},
      {"cycle_vertex_string", [](ordered_json& j) { j["cycles"][1][0] = "5"; }, Expect::Refuse},
      {"cycle_vertex_moved", [](ordered_json& j) { j["cycles"][0][2] = 0; }},
      {"cycle_reversed",
       [](ordered_json& j) {
         auto& c = j["cycles"][2];
         std::reverse(c.begin(), c.end());
       }},
      {"cycle_empty", [](ordered_json& j) { j["cycles"][2] = ordered_json::array(); }},
      {"cycle_dropped", [](ordered_json& j) { j["cycles"].erase(2); }},
      {"cycle_duplicated", [](ordered_json& j) { j["cycles"].push_back(j["cycles"][0]); }},
      {"cycles_object", [](ordered_json& j) { j["cycles"] = ordered_json::object(); },
       Expect::Refuse},
      {"slot_cycle_3", [](ordered_json& j) { j["pants"][0]["slots"][0]["cycle"] = 3; },
       Expect::Refuse},
      {"slot_cycle_negative", [](ordered_json& j) { j["pants"][0]["slots"][0]["cycle"] = -1; },
       Expect::Refuse},
      {"slot_cycle_4294967296",
       [](ordered_json& j) { j["pants"][0]["slots"][0]["cycle"] = 4294967296LL; }, Expect::Refuse},
      {"slot_cycle_fraction", [](ordered_json& j) { j["pants"][1]["slots"][2]["cycle"] = 0.5; },
       Expect::Refuse},
      {"slot_side_0", [](ordered_json& j) { j["pants"][1]["slots"][0]["side"] = 0; }},
      {"slot_side_2", [](ordered_json& j) { j["pants"][1]["slots"][0]["side"] = 2; }},
      {"slot_side_string", [](ordered_json& j) { j["pants"][1]["slots"][0]["side"] = "+"; }},
      {"slot_swapped",
       [](ordered_json& j) {
         std::swap(j["pants"][0]["slots"][0]["cycle"], j["pants"][1]["slots"][0]["cycle"]);
       }},
      {"pants_dropped", [](ordered_json& j) { j["pants"].erase(1); }},
      {"pants_extra", [](ordered_json& j) { j["pants"].push_back(j["pants"][0]); }},
      {"slots_two", [](ordered_json& j) { j["pants"][0]["slots"].erase(2); }},
      {"mesh_elsewhere", [](ordered_json& j) { j["mesh"] = "../other.off"; }},
      {"mesh_absolute", [](ordered_json& j) { j["mesh"] = "/dev/zero"; }},
      {"mesh_empty", [](ordered_json& j) { j["mesh"] = ""; }},
      {"mesh_number", [](ordered_json& j) { j["mesh"] = 5; }, Expect::Refuse},
      {"mesh_html", [](ordered_json& j) { j["mesh"] = "<!--<script>.off"; }},
      {"run_id_other", [](ordered_json& j) { j["run_id"] = "0000000000000000-20200101T000000Z"; }},
      {"run_id_number", [](ordered_json& j) { j["run_id"] = 7; }},
      {"duplicate_key", [](ordered_json&) {}},  // written by hand below
      {"deep", [](ordered_json&) {}},
      {"truncated", [](ordered_json&) {}},
  };
  for (const Edit& e : edits) {
    const fs::path folder = t.copy(d, "decomposition_" + e.name);
    const fs::path json = folder / "decomposition.json";
    if (e.name == "duplicate_key") {
      std::string s = read_all(json);
      s.insert(s.find('{') + 1, "\"genus\": 2,");
      write_file(json, s);
    } else if (e.name == "deep") {
      std::string s = read_all(json);
      s.insert(s.rfind('}'), ",\"x\":" + std::string(100000, '[') + std::string(100000, ']'));
      write_file(json, s);
    } else if (e.name == "truncated") {
      const std::string s = read_all(json);
      write_file(json, s.substr(0, s.size() / 2));
    } else {
      edit_json(json, e.edit);
    }
    const bool structural = e.name == "duplicate_key" || e.name == "deep" || e.name == "truncated";
    readers("decomposition.json " + e.name, folder, Expect::Refuse,
            structural ? Expect::Refuse : e.view);
  }
  // The folder's other files.
  const auto folder_edit = [&](const std::string& name,
                               const std::function<void(const fs::path&)>& edit, Expect view) {
    const fs::path folder = t.copy(d, "folder_" + name);
    edit(folder);
    readers("folder " + name, folder, Expect::Refuse, view);
  };
  folder_edit(
      "mesh_is_input",
      [&](const fs::path& f) {
        fs::copy_file(a, f / "mesh.off", fs::copy_options::overwrite_existing);
      },
      Expect::Either);
  folder_edit(
      "mesh_is_other",
      [&](const fs::path& f) {
        fs::copy_file(other, f / "mesh.off", fs::copy_options::overwrite_existing);
      },
      Expect::Either);
  folder_edit(
      "mesh_removed", [](const fs::path& f) { fs::remove(f / "mesh.off"); }, Expect::Refuse);
  folder_edit(
      "mesh_truncated", [](const fs::path& f) { fs::resize_file(f / "mesh.off", 5000); },
      Expect::Refuse);
  folder_edit(
      "mesh_zeros", [](const fs::path& f) { write_file(f / "mesh.off", std::string(8192, '\0')); },
      Expect::Refuse);
  folder_edit(
      "mesh_folder",
      [](const fs::path& f) {
        fs::remove(f / "mesh.off");
        fs::create_directories(f / "mesh.off");
      },
      Expect::Refuse);
  folder_edit(
      "mesh_link_devzero",
      [](const fs::path& f) {
        fs::remove(f / "mesh.off");
        fs::create_symlink("/dev/zero", f / "mesh.off");
      },
      Expect::Refuse);
  folder_edit(
      "run_marker_in_progress",
      [](const fs::path& f) {
        edit_json(f / ".tailor-run", [](ordered_json& j) { j["state"] = "in-progress"; });
      },
      Expect::Refuse);
  folder_edit(
      "run_marker_other_run",
      [](const fs::path& f) {
        edit_json(f / ".tailor-run",
                  [](ordered_json& j) { j["run_id"] = "1111111111111111-20200101T000000Z"; });
      },
      Expect::Refuse);
  folder_edit(
      "run_marker_garbage", [](const fs::path& f) { write_file(f / ".tailor-run", "{"); },
      Expect::Refuse);
  folder_edit(
      "run_marker_deep",
      [](const fs::path& f) {
        write_file(f / ".tailor-run", std::string(100000, '[') + std::string(100000, ']'));
      },
      Expect::Refuse);
  folder_edit(
      "run_marker_folder",
      [](const fs::path& f) {
        fs::remove(f / ".tailor-run");
        fs::create_directories(f / ".tailor-run");
      },
      Expect::Refuse);
  // The trajectory log: every dataset's values edited, and bytes damaged.
  const fs::path log = d / "trajectory.h5";
  int n = 0;
  for (const std::string& ds : datasets(log)) {
    std::vector<std::pair<std::string, double>> values = {{"nan", std::nan("")}};
    // Indices (cycles' and boundaries' vertex ids, offsets, pants slots,
    // faces); mesh/vertices are coordinates.
    const bool index = (ds.find("_vertices") != std::string::npos && ds != "mesh/vertices") ||
                       ds.find("offsets") != std::string::npos ||
                       ds.find("slots") != std::string::npos ||
                       ds.find("faces") != std::string::npos;
    // Costs and times may take any value: NaN and one huge value stand for all.
    if (index) values.push_back({"minus1", -1});
    values.push_back({"huge", 2147483647});
    for (const auto& [what, value] : values) {
      const fs::path folder = t.copy(d, fmt::format("log_{}_{}", n++, what));
      if (!set_value(folder / "trajectory.h5", ds, 0, value)) {
        fs::remove_all(folder);
        continue;
      }
      // Index datasets must be refused; others (costs, times) may take any value.
      readers("trajectory.h5 " + ds + " = " + what, folder,
              index && what != "nan" ? Expect::Refuse : Expect::Either,
              index && what != "nan" ? Expect::Refuse : Expect::Either, "trajectory.h5");
    }
  }
  for (const auto& [what, damage] : byte_damage(fs::file_size(log))) {
    const fs::path folder = t.copy(d, "log_bytes_" + what);
    damage(folder / "trajectory.h5");
    readers("trajectory.h5 " + what, folder, Expect::Either, Expect::Either, "trajectory.h5");
  }
}

TEST(HostileCorpus, TamperedMaps) {
  const fs::path dir = scratch_dir("tampered_maps");
  Corpus corpus("tampered maps", dir / "root");
  const fs::path a = corpus.path("a.off"), b = corpus.path("b.off");
  must(run_cli("generate --genus 2 --vertices 1000 --out " + q(a)));
  must(run_cli("generate --genus 2 --vertices 1100 --bend 20 --out " + q(b)));
  const fs::path m = corpus.path("m");
  must(run_cli("map -q " + q(a) + " " + q(b) + " --out " + q(m) + " --max-steps 0"));
  Tampered t(corpus);
  // Readers of a map folder: validate, view and morph; edits of facts they
  // all read must be refused by all three.
  // `which`: the readers run (1 validate, 2 view, 4 morph; those that do
  // not read an edited dataset are skipped).
  const auto readers = [&](const std::string& name, const fs::path& folder, Expect validate,
                           Expect view, Expect morph, int which = 7) {
    if (which & 1)
      corpus.run({name + " [validate]", {"validate", "-q", folder.string()}, validate, {}});
    const fs::path page = folder.parent_path() / (folder.filename().string() + ".html");
    if (which & 2)
      corpus.run({name + " [view]",
                  {"view", "-q", folder.string(), "--out", page.string()},
                  view,
                  {page}});
    const fs::path frames = folder.parent_path() / (folder.filename().string() + "-frames");
    if (which & 4)
      corpus.run({name + " [morph]",
                  {"morph", "-q", folder.string(), "--frames", "2", "--out", frames.string()},
                  morph,
                  {frames}});
    // Each tampered copy is read at once and removed (so every case's
    // listing of the scratch folder stays small).
    if (folder != m) {
      fs::remove_all(folder);
      fs::remove_all(folder.parent_path() / (folder.filename().string() + ".html"));
      fs::remove_all(folder.parent_path() / (folder.filename().string() + "-frames"));
    }
  };
  readers("untouched", m, Expect::Accept, Expect::Accept, Expect::Accept);
  const std::string map_name =
      ordered_json::parse(read_all(m / "metrics.json"))["files"]["map"].get<std::string>();
  // metrics.json: markup and strings where numbers belong, broken JSON.
  const std::vector<std::pair<std::string, std::function<void(ordered_json&)>>> metrics = {
      {"flipped_html",
       [](ordered_json& j) {
         j["a_to_b"]["metrics"]["flipped_triangles"] = "<img src=x onerror=alert(3)>";
       }},
      {"coverage_string", [](ordered_json& j) { j["a_to_b"]["metrics"]["coverage"] = "1"; }},

      {"metric_object",
       [](ordered_json& j) {
         j["a_to_b"]["metrics"]["conformal_max"] = ordered_json::object({{"x", "<script>"}});
       }},

      {"files_map_elsewhere", [](ordered_json& j) { j["files"]["map"] = "../../a.off"; }},
      {"files_map_number", [](ordered_json& j) { j["files"]["map"] = 5; }},
      {"run_id_other", [](ordered_json& j) { j["run_id"] = "2222222222222222-20200101T000000Z"; }},
  };
  for (const auto& [name, edit] : metrics) {
    const fs::path folder = t.copy(m, "metrics_" + name);
    edit_json(folder / "metrics.json", edit);
    readers("metrics.json " + name, folder, Expect::Refuse, Expect::Refuse, Expect::Either);
  }
  for (const auto& [name, text] : broken_json(read_all(m / "metrics.json"))) {
    if (name == "nested_300" || name == "string" || name == "number") continue;
    const fs::path folder = t.copy(m, "metrics_broken_" + name);
    write_file(folder / "metrics.json", text);
    readers("metrics.json " + name, folder, Expect::Refuse, Expect::Refuse, Expect::Refuse);
  }
  // correspondence.json and consistent.json, and a surface's decomposition.
  const std::vector<std::tuple<std::string, std::string, std::function<void(ordered_json&)>>>
      jsons = {
          {"correspondence.json", "pairing_4294967296",
           [](ordered_json& j) { j["pairing"][0][0] = 4294967296LL; }},
          {"correspondence.json", "pairing_fraction",
           [](ordered_json& j) { j["pairing"][0][1] = 3.5; }},
          {"correspondence.json", "cut_loop_vertex_out_of_range",
           [](ordered_json& j) { j["surfaces"][0]["cut_loops"][0][0] = 99999; }},
          {"correspondence.json", "cut_loops_empty",
           [](ordered_json& j) { j["surfaces"][1]["cut_loops"] = ordered_json::array(); }},
          {"correspondence.json", "schema_version_2",
           [](ordered_json& j) { j["schema_version"] = 2; }},
          {"correspondence.json", "schema_other",
           [](ordered_json& j) { j["schema"] = "tailor-other"; }},
          {"correspondence.json", "cut_loop_vertex_fraction",
           [](ordered_json& j) { j["surfaces"][1]["cut_loops"][0][1] = 3.5; }},
          {"correspondence.json", "cut_loop_too_short",
           [](ordered_json& j) {
             j["surfaces"][0]["cut_loops"][1] = ordered_json::array({1, 2});
           }},
          {"correspondence.json", "boundary_loop_vertex_4294967296",
           [](ordered_json& j) {
             j["surfaces"][0]["boundary_loops"] = ordered_json::array({{1, 2, 4294967296LL}});
           }},
          {"correspondence.json", "boundary_loop_vertex_out_of_range",
           [](ordered_json& j) {
             j["surfaces"][1]["boundary_loops"] = ordered_json::array({{1, 2, 99999}});
           }},
          {"correspondence.json", "pairing_reversed",
           [](ordered_json& j) {
             j["pairing"][0] = ordered_json::array({j["pairing"][0][1], j["pairing"][0][0]});
           }},
          {"correspondence.json", "pairing_out_of_range",
           [](ordered_json& j) { j["pairing"][0][1] = 99; }},
          {"correspondence.json", "one_surface", [](ordered_json& j) { j["surfaces"].erase(1); }},
          {"correspondence.json", "run_id_other",
           [](ordered_json& j) { j["run_id"] = "3333333333333333-20200101T000000Z"; }},
          {"consistent.json", "run_id_other",
           [](ordered_json& j) { j["run_id"] = "4444444444444444-20200101T000000Z"; }},
          {"0-a/decomposition.json", "cycle_vertex_out_of_range",
           [](ordered_json& j) { j["cycles"][0][0] = 99999; }},
          {"0-a/decomposition.json", "cycle_vertex_fraction",
           [](ordered_json& j) { j["cycles"][0][0] = 1.5; }},
          {"0-a/decomposition.json", "genus_4294967298",
           [](ordered_json& j) { j["genus"] = 4294967298LL; }},
          {"1-b/decomposition.json", "slot_cycle_9",
           [](ordered_json& j) { j["pants"][0]["slots"][0]["cycle"] = 9; }},
          {"1-b/decomposition.json", "run_id_other",
           [](ordered_json& j) { j["run_id"] = "5555555555555555-20200101T000000Z"; }},
      };
  // Numbers or null (a metric not computed) anywhere in metrics.json are by
  // design (map_file_checks.h): no markup can get in, so either.
  for (const auto& [name, edit] :
       std::vector<std::pair<std::string, std::function<void(ordered_json&)>>>{
           {"coverage_null", [](ordered_json& j) { j["b_to_a"]["metrics"]["coverage"] = nullptr; }},
           {"metric_array", [](ordered_json& j) {
              j["a_to_b"]["metrics"]["symmetric_dirichlet"] = ordered_json::array({1, 2});
            }}}) {
    const fs::path folder = t.copy(m, "metrics_" + name);
    edit_json(folder / "metrics.json", edit);
    readers("metrics.json " + name, folder, Expect::Either, Expect::Either, Expect::Either);
  }
  int n = 0;
  for (const auto& [file, name, edit] : jsons) {
    const fs::path folder = t.copy(m, fmt::format("json_{}_{}", n++, name));
    edit_json(folder / file, edit);
    // validate checks everything; view and morph read the map and refuse a
    // folder of mixed runs; other edits they may not read.
    const bool mixed = name == "run_id_other";
    // validate reads correspondence.json back and checks it against the
    // decompositions (cmd_validate.cpp, correspondence_problem).
    const Expect validate = Expect::Refuse;
    readers(file + " " + name, folder, validate, mixed ? Expect::Refuse : Expect::Either,
            mixed ? Expect::Refuse : Expect::Either);
  }
  for (const std::string surface : {"0-a", "1-b"}) {
    const fs::path folder = t.copy(m, "mesh_swapped_" + surface);
    fs::copy_file(surface == "0-a" ? b : a, folder / surface / "mesh.off",
                  fs::copy_options::overwrite_existing);
    readers(surface + "/mesh.off swapped", folder, Expect::Refuse, Expect::Either, Expect::Either);
  }
  {
    const fs::path folder = t.copy(m, "run_marker_in_progress");
    edit_json(folder / ".tailor-run", [](ordered_json& j) { j["state"] = "in-progress"; });
    readers(".tailor-run in progress", folder, Expect::Refuse, Expect::Refuse, Expect::Refuse);
  }
  // The map .h5: every dataset's values edited; attributes; bytes damaged.
  const fs::path h5 = m / map_name;
  for (const std::string& ds : datasets(h5)) {
    // One half-patch stands for all (the run time).
    if (ds.rfind("half_patches/", 0) == 0 && ds.rfind("half_patches/000/", 0) != 0) continue;
    const bool face = ds.find("face") != std::string::npos;
    std::vector<std::pair<std::string, double>> values;
    if (face)
      values = {{"minus1", -1}, {"faces", 1e6}, {"max", 2147483647}};
    else
      values = {{"nan", std::nan("")}, {"inf", INFINITY}, {"1e300", 1e300}};
    for (const auto& [what, value] : values) {
      const fs::path folder = t.copy(m, fmt::format("h5_{}_{}", n++, what));
      if (!set_value(folder / map_name, ds, 4, value)) {
        fs::remove_all(folder);
        continue;
      }
      // A face off the mesh, a NaN or inf barycentric coordinate or
      // position: refused by all; 1e300 is as bad, but only where read.
      // view and morph refuse it where they read it (faces and positions;
      // morph only its direction, a-to-b); face -1 is an unmapped vertex.
      const bool read_by_view = ds.rfind("a_to_b/", 0) == 0 || ds.rfind("b_to_a/", 0) == 0;
      const bool used = read_by_view && ds.find("barycentric") == std::string::npos;
      const Expect e = what == "1e300" || what == "minus1" ? Expect::Either : Expect::Refuse;
      // view reads both directions, morph a-to-b (b-to-a only to transfer a
      // texture, which these meshes have none of); the half-patches are
      // validate's alone.
      readers(map_name + " " + ds + " = " + what, folder, e, used ? e : Expect::Either,
              used && ds.rfind("a_to_b/", 0) == 0 ? e : Expect::Either,
              1 | (read_by_view ? 2 : 0) | (ds.rfind("a_to_b/", 0) == 0 ? 4 : 0));
    }
  }
  {
    const fs::path folder = t.copy(m, "h5_short");
    delete_link(folder / map_name, "b_to_a/face");
    readers(map_name + " without b_to_a/face", folder, Expect::Refuse, Expect::Refuse,
            Expect::Either);
  }
  for (const auto& [attr, value] : std::vector<std::pair<std::string, std::string>>{
           {"schema", "tailor-other"},
           {"run_id", "6666666666666666-20200101T000000Z"},
           {"metrics_json", "{\"x\": \"<script>alert(1)</script>\"}"},
           {"metrics_json", std::string(100000, '[')}}) {
    const fs::path folder = t.copy(m, fmt::format("h5_attr_{}_{}", n++, attr));
    set_root_string(folder / map_name, attr, value);
    // Every reader checks the schema and the run id (check_map_header,
    // run_folder.h); metrics_json is read by validate only.
    const Expect all = attr == "schema" || attr == "run_id" ? Expect::Refuse : Expect::Either;
    readers(map_name + " attribute " + attr, folder, Expect::Refuse, all, all);
  }
  for (const auto& [attr, value] :
       std::vector<std::pair<std::string, long long>>{{"vertices_a", 5},
                                                      {"vertices_b", 4294967296LL},
                                                      {"faces_a", -1},
                                                      {"faces_b", 7},
                                                      {"schema_version", 99},
                                                      {"schema_version", 0}}) {
    const fs::path folder = t.copy(m, fmt::format("h5_attr_{}_{}", n++, attr));
    set_root_int(folder / map_name, attr, value);
    // The header's schema version and counts: checked by every reader.
    readers(map_name + " attribute " + attr, folder, Expect::Refuse, Expect::Refuse,
            Expect::Refuse);
  }
  for (const auto& [what, damage] : byte_damage(fs::file_size(h5))) {
    const fs::path folder = t.copy(m, "h5_bytes_" + what);
    damage(folder / map_name);
    readers(map_name + " " + what, folder, Expect::Either, Expect::Either, Expect::Either);
  }
}

// ---------------------------------------------------------------------------
// Symlinks planted in output folders, and runs killed at several moments.

TEST(HostileCorpus, PlantedLinksAndKills) {
  const fs::path dir = scratch_dir("links_and_kills");
  Corpus corpus("links and kills", dir / "root");
  const fs::path a = corpus.path("a.off"), b = corpus.path("b.off");
  must(run_cli("generate --genus 2 --vertices 1000 --out " + q(a)));
  must(run_cli("generate --genus 2 --vertices 1100 --bend 20 --out " + q(b)));
  const fs::path victims = corpus.path("victims");
  fs::create_directories(victims / "folder");
  write_file(victims / "file", "precious\n");
  int k = 0;
  // An output folder with `link` -> a victim planted first.
  const auto planted = [&](const std::string& link, const fs::path& target) {
    const fs::path out = corpus.path(fmt::format("links/{:02d}", k++));
    fs::create_directories((out / link).parent_path());
    fs::create_symlink(target, out / link);
    return out;
  };
  const std::vector<std::string> decompose_files = {
      "decomposition.json", "trajectory.h5", "mesh.off", "cycles.obj",
      "patches.ply",        ".tailor-run",   "view.html"};
  for (const std::string& f : decompose_files)
    for (const fs::path& target : {victims / "file", victims / "folder", victims / "absent"}) {
      const fs::path out = planted(f, target);
      corpus.run({"decompose into " + f + " -> " + target.filename().string(),
                  {"decompose", "-q", a.string(), "--out", out.string(), "--max-steps", "1"},
                  Expect::Either,
                  {out}});
    }
  {
    const fs::path out = corpus.path("links/log");
    fs::create_symlink(victims / "file", corpus.path("links/log.h5"));
    corpus.run({"decompose --log through a link",
                {"decompose", "-q", a.string(), "--out", out.string(), "--max-steps", "1", "--log",
                 corpus.path("links/log.h5").string()},
                Expect::Either,
                {out, corpus.path("links/log.h5")}});
  }
  for (const std::string& f : {std::string("map_a_to_b.h5"), std::string("metrics.json"),
                               std::string("correspondence.json"), std::string("0-a"),
                               std::string("flattening"), std::string("a_on_b.ply")}) {
    const fs::path out =
        planted(f, f == "0-a" || f == "flattening" ? victims / "folder" : victims / "file");
    corpus.run({"map into " + f + " -> victim",
                {"map", "-q", a.string(), b.string(), "--out", out.string(), "--max-steps", "0"},
                Expect::Either,
                {out}});
  }
  const fs::path m = corpus.path("m");
  must(run_cli("map -q " + q(a) + " " + q(b) + " --out " + q(m) + " --max-steps 0"));
  {
    fs::create_symlink(victims / "file", corpus.path("links/page.html"));
    corpus.run({"view --out a link",
                {"view", "-q", m.string(), "--out", corpus.path("links/page.html").string()},
                Expect::Either,
                {corpus.path("links/page.html")}});
    const fs::path frames = planted("frame_0000.ply", victims / "file");
    corpus.run({"morph into a planted frame link",
                {"morph", "-q", m.string(), "--frames", "2", "--out", frames.string()},
                Expect::Either,
                {frames}});
    const fs::path suite = corpus.path("suite.json");
    write_file(suite,
               R"({"name": "s", "models": [")" + a.string() + R"("], "grid": [{"max_steps": 0}]})");
    // An experiment writes nothing through a link in its folder (the jobs
    // folder, a job's folder, the summaries, the lock): refused in one line.
    for (const std::string& f :
         {std::string("jobs"), std::string("jobs/x.partial"), std::string("summary.tsv"),
          std::string("summary.md"), std::string(".lock"), std::string("suite.json")}) {
      const fs::path out =
          planted(f, f == "jobs" || f == "jobs/x.partial" ? victims / "folder" : victims / "file");
      corpus.run({"experiment into " + f + " -> victim",
                  {"experiment", "-q", suite.string(), "--out", out.string(), "--no-plots"},
                  Expect::Refuse,
                  {}});
    }
    // --summarize of a finished experiment's folder with a planted summary link.
    const fs::path done = corpus.path("links/experiment_done");
    must(run_cli("experiment -q " + q(suite) + " --out " + q(done) + " --no-plots"));
    for (const std::string& f : {std::string("summary.md"), std::string("jobs")}) {
      fs::rename(done / f, done / (f + ".real"));
      fs::create_symlink(f == "jobs" ? done / "jobs.real" : victims / "file", done / f);
      corpus.run({"experiment --summarize with " + f + " a link",
                  {"experiment", "-q", "--summarize", done.string(), "--no-plots"},
                  Expect::Refuse,
                  {}});
      fs::remove(done / f);
      fs::rename(done / (f + ".real"), done / f);
    }
  }
  // Kills: decompose, map and experiment stopped with SIGKILL at several
  // moments (fresh and over a complete older folder), then read back: a
  // folder is either complete and valid or refused in one line; a rerun
  // into it succeeds and is valid.
  const fs::path suite = corpus.path("suite.json");
  struct Killed {
    std::string name;
    std::vector<std::string> args;
    bool map = false;
  };
  int kill_n = 0;
  for (const double at : {0.1, 0.5}) {
    for (const bool over_older : {false, true}) {
      for (const int what : {0, 1, 2}) {
        const fs::path out = corpus.path(fmt::format("kills/{:02d}", kill_n++));
        std::vector<std::string> args;
        if (what == 0)
          args = {"decompose", "-q", a.string(), "--out", out.string(), "--max-steps", "20"};
        else if (what == 1)
          args = {"map", "-q", a.string(), b.string(), "--out", out.string(), "--max-steps", "0"};
        else
          args = {"experiment", "-q", suite.string(), "--out", out.string(), "--no-plots"};
        if (over_older && what == 1) fs::copy(m, out, fs::copy_options::recursive);
        if (over_older && what != 1) {
          const Outcome first = run_tailor(args, corpus.root(), dir / "root-tmp", dir / "k.log");
          ASSERT_EQ(first.exit_code, 0) << first.output;
        }
        const fs::path tmp = dir / "root-tmp";
        const Outcome killed = run_tailor(args, corpus.root(), tmp, dir / "k.log", at);
        for (const auto& e : fs::directory_iterator(tmp)) fs::remove_all(e.path());
        const std::string name =
            fmt::format("{} killed at {} s{}", args[0], at, over_older ? " over an older run" : "");
        const std::string target =
            what == 2 ? out.string()
                      : (what == 0 ? (out / "decomposition.json").string() : out.string());
        (void)killed;
        if (what != 2) {
          corpus.run({name + " [validate]", {"validate", "-q", target}, Expect::Either, {}});
          const fs::path page = out.string() + ".html";
          corpus.run({name + " [view]",
                      {"view", "-q", target, "--out", page.string()},
                      Expect::Either,
                      {page}});
        } else {
          corpus.run({name + " [summarize]",
                      {"experiment", "-q", "--summarize", out.string(), "--no-plots"},
                      Expect::Either,
                      {out}});
        }
        if (what == 1) {
          const fs::path frames = out.string() + "-frames";
          corpus.run({name + " [morph]",
                      {"morph", "-q", out.string(), "--frames", "2", "--out", frames.string()},
                      Expect::Either,
                      {frames}});
        }
        // The rerun completes, and its folder is valid.
        corpus.run({name + " [rerun]", args, Expect::Accept, {out}});
        if (what != 2)
          corpus.run({name + " [rerun validate]", {"validate", "-q", target}, Expect::Accept, {}});
      }
    }
  }
  // What a run killed before its marker leaves (the moment a kill above may
  // miss): only temporaries and subfolders of them, accepted by a rerun; a
  // foreign file beside them is still refused.
  for (const bool foreign : {false, true}) {
    const fs::path out = corpus.path(fmt::format("kills/leftovers_{}", foreign));
    write_file(out / ".tailor-run.tmp.AbCdEf", "{");
    write_file(out / "0-a" / "mesh.off.tmp.QwErTy", "OFF\n");
    fs::create_directories(out / "flattening");
    if (foreign) write_file(out / "notes.txt", "mine\n");
    corpus.run({fmt::format("decompose into a killed run's leftovers{}",
                            foreign ? " and a foreign file" : ""),
                {"decompose", "-q", a.string(), "--out", out.string(), "--max-steps", "1"},
                foreign ? Expect::Refuse : Expect::Accept,
                foreign ? std::vector<fs::path>{} : std::vector<fs::path>{out}});
  }
  // The victims are unchanged (the listing checks cover them too).
  EXPECT_EQ(read_all(victims / "file"), "precious\n");
  EXPECT_TRUE(fs::is_empty(victims / "folder"));
  EXPECT_FALSE(fs::exists(victims / "absent"));
}

}  // namespace
}  // namespace tailor::testing
