// JSON files (see json_file.h).
#include "framework/io/json_file.h"

#include <fstream>

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::io {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ReadError(fmt::format("{}: cannot open the {}", path, what));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ReadError(fmt::format("{}: not valid JSON ({})", path, e.what()));
  }
}

}  // namespace tailor::io
