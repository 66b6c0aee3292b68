// The run marker of output folders (see run_folder.h).
#include "apps/run_folder.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <mutex>
#include <set>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/core/run_id.h"
#include "framework/io/atomic_file.h"
#include "framework/io/guarded_read.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/json_file.h"

namespace tailor::apps {

namespace fs = std::filesystem;

namespace {

std::mutex& begun_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& begun() {
  static std::set<std::string> folders;
  return folders;
}

std::string key_of(const std::string& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(dir), ec);
  return (ec ? fs::absolute(dir) : p).lexically_normal().string();
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return stamp;
}

// Temporary files of a write (NAME.tmp.XXXXXX, or NAME.tmp.PID from older
// tailors; HDF5 files in a private folder of that name) left by a killed
// run: in the folder and its subfolders (not through links).
void remove_stale_temporaries(const fs::path& dir, int depth) {
  std::error_code ec;
  std::vector<fs::path> stale, subfolders;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find(".tmp.") != std::string::npos)
      stale.push_back(it->path());
    else if (depth > 0 && it->is_directory(ec) && !it->is_symlink(ec))
      subfolders.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);  // a link itself, never its target
  for (const fs::path& p : subfolders) remove_stale_temporaries(p, depth - 1);
}

void write_marker(const fs::path& dir, const std::string& id, const std::string& state,
                  const std::string& command, const std::string& started) {
  nlohmann::json j{{"schema", "tailor-run"}, {"run_id", id},      {"state", state},
                   {"command", command},     {"pid", ::getpid()}, {"started", started}};
  if (state == "complete") j["finished"] = utc_now();
  io::write_text_atomically((dir / kRunMarker).string(), j.dump(1) + "\n");
}

nlohmann::json read_marker(const fs::path& dir) {
  const nlohmann::json j = io::read_json_file((dir / kRunMarker).string(), "run marker");
  if (!j.is_object() || j.value("schema", "") != "tailor-run" || !j.contains("run_id") ||
      !j["run_id"].is_string() || !j.contains("state") || !j["state"].is_string())
    throw ReadError(fmt::format("{}: not a Tailor run marker", (dir / kRunMarker).string()));
  return j;
}

struct Part {
  std::string file;  // relative to the folder
  std::string run_id;
  bool has_id = false;
};

Part json_part(const fs::path& dir, const std::string& rel) {
  const nlohmann::json j = io::read_json_file((dir / rel).string(), "output file");
  Part p{rel, "", false};
  if (j.is_object() && j.contains("run_id")) {
    if (!j["run_id"].is_string())
      throw ReadError(fmt::format("{}: 'run_id' is not a string", (dir / rel).string()));
    p.run_id = j["run_id"].get<std::string>();
    p.has_id = true;
  }
  return p;
}

Part h5_part(const fs::path& dir, const std::string& rel) {
  const std::string path = (dir / rel).string();
  io::guard_hdf5_file(path);
  Part p{rel, "", false};
  const io::H5Reader h5(path);
  if (h5.has_attr("/", "run_id")) {
    p.run_id = h5.attr_string("/", "run_id");
    p.has_id = true;
  }
  return p;
}

// Every part of the folder a reader reads: the JSON records, the surfaces'
// decompositions consistent.json names, the map file metrics.json names and
// the trajectory log (files of an earlier run under other names, e.g. of
// other inputs, are not read and do not count).
std::vector<Part> parts_of(const fs::path& dir) {
  std::vector<Part> parts;
  std::error_code ec;
  for (const char* name :
       {"decomposition.json", "consistent.json", "correspondence.json", "metrics.json"})
    if (fs::is_regular_file(dir / name, ec)) parts.push_back(json_part(dir, name));
  auto named = [&](const char* record,
                   const std::function<std::vector<std::string>(const nlohmann::json&)>& files) {
    if (!fs::is_regular_file(dir / record, ec)) return;
    const nlohmann::json j = io::read_json_file((dir / record).string(), "output file");
    std::vector<std::string> names;
    try {
      names = files(j);
    } catch (const nlohmann::json::exception&) {
      return;  // malformed: the reader that reads it says so
    }
    for (const std::string& name : names)
      if (name.find("..") == std::string::npos && fs::is_regular_file(dir / name, ec))
        parts.push_back(fs::path(name).extension() == ".h5" ? h5_part(dir, name)
                                                            : json_part(dir, name));
  };
  named("consistent.json", [](const nlohmann::json& j) {
    std::vector<std::string> names;
    for (const auto& s : j.at("surfaces")) names.push_back(s.at("decomposition"));
    return names;
  });
  named("metrics.json", [](const nlohmann::json& j) {
    return std::vector<std::string>{j.at("files").at("map").get<std::string>()};
  });
  if (fs::is_regular_file(dir / "trajectory.h5", ec))
    parts.push_back(h5_part(dir, "trajectory.h5"));
  return parts;
}

}  // namespace

void begin_run_folder(const std::string& dir, const std::string& command,
                      const std::string& adopt_id) {
  {
    std::lock_guard lock(begun_mutex());
    if (!begun().insert(key_of(dir)).second) return;
  }
  if (!adopt_id.empty())
    core::set_current_run_id(adopt_id);
  else if (core::current_run_id().empty())
    core::set_current_run_id(core::new_run_id());
  remove_stale_temporaries(dir, 2);
  write_marker(dir, core::current_run_id(), "in-progress", command, utc_now());
}

void finish_run_folder(const std::string& dir) {
  nlohmann::json marker;
  try {
    marker = read_marker(dir);
  } catch (const std::exception&) {
  }
  write_marker(dir, core::current_run_id(), "complete", marker.value("command", ""),
               marker.value("started", utc_now()));
}

std::string folder_run_id(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / kRunMarker, ec)) return {};
  return read_marker(dir)["run_id"].get<std::string>();
}

std::string run_folder_problem(const std::string& dir) {
  const fs::path root(dir);
  const std::string rerun = "rerun the command that writes it";
  try {
    std::error_code ec;
    const bool marked = fs::exists(root / kRunMarker, ec);
    const std::vector<Part> parts = parts_of(root);
    if (!marked) {
      for (const Part& p : parts)
        if (p.has_id)
          return fmt::format(
              "{}: {} belongs to run {}, but the folder has no {} marker (a mixed or damaged "
              "folder); {}",
              dir, p.file, p.run_id, kRunMarker, rerun);
      return {};  // an older tailor's folder
    }
    const nlohmann::json marker = read_marker(root);
    const std::string id = marker["run_id"].get<std::string>();
    const std::string state = marker["state"].get<std::string>();
    if (state != "complete")
      return fmt::format(
          "{}: the run that writes this folder has not finished (state '{}', run {}: still "
          "running, or killed); {}",
          dir, state, id, rerun);
    for (const Part& p : parts)
      if (!p.has_id || p.run_id != id)
        return fmt::format("{}: {} comes from {} than the folder (run {}): a mixed folder; {}", dir,
                           p.file, p.has_id ? "run " + p.run_id + ", another run" : "an older run",
                           id, rerun);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::string run_folder_problem_of_file(const std::string& file) {
  const fs::path dir =
      fs::path(file).parent_path().empty() ? fs::path(".") : fs::path(file).parent_path();
  std::error_code ec;
  if (!fs::exists(dir / kRunMarker, ec)) return {};
  return run_folder_problem(dir.string());
}

}  // namespace tailor::apps
