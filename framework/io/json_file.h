// Reading a JSON file with one-line errors naming the file and what it was
// meant to be (a correspondence, a surgery plan, a criterion configuration).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace tailor::io {

/// \throw ReadError "<path>: cannot open the <what>" or "<path>: not valid JSON (...)".
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace tailor::io
