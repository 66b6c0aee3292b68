// Profile outputs of the CLI (see profile_output.h).
#include "apps/profile_output.h"

#include <cstdint>
#include <filesystem>

#include "framework/io/hdf5_file.h"

namespace tailor::apps {

std::map<std::string, double> profile_values(
    const core::Profile& profile, const std::vector<std::pair<std::string, double>>& phases) {
  std::map<std::string, double> values = profile.counters();
  for (const auto& [name, seconds] : phases) values["phase_" + name + "_seconds"] += seconds;
  return values;
}

nlohmann::json profile_json(const std::map<std::string, double>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : values) {
    // Counts print as integers, times as numbers.
    if (value == static_cast<double>(static_cast<long long>(value)) &&
        name.find("seconds") == std::string::npos)
      j[name] = static_cast<long long>(value);
    else
      j[name] = value;
  }
  return j;
}

void write_profile_table(const std::string& dir, const core::Profile& profile,
                         const std::map<std::string, double>& values) {
  const std::vector<core::KernelCall> calls = profile.kernel_calls();
  std::vector<std::int32_t> nodes, cut_points, searches, settled, route;
  std::vector<double> seconds;
  for (const auto& c : calls) {
    // Per-call sizes stay far below 2^31 (one region of one mesh).
    nodes.push_back(static_cast<std::int32_t>(c.nodes));
    cut_points.push_back(c.cut_points);
    searches.push_back(static_cast<std::int32_t>(c.searches));
    settled.push_back(static_cast<std::int32_t>(c.settled));
    route.push_back(c.route);
    seconds.push_back(c.seconds);
  }
  io::H5Writer h5((std::filesystem::path(dir) / "profile.h5").string());
  h5.attr("/", "schema", std::string("tailor-profile"));
  h5.attr("/", "schema_version", std::int64_t{1});
  for (const auto& [name, value] : values) h5.attr("/", name, value);
  h5.group("kernel_calls");
  h5.write("kernel_calls/nodes", nodes);
  h5.write("kernel_calls/cut_points", cut_points);
  h5.write("kernel_calls/searches", searches);
  h5.write("kernel_calls/settled", settled);
  h5.write("kernel_calls/route", route);
  h5.write("kernel_calls/seconds", seconds);
  h5.commit();
}

}  // namespace tailor::apps
