// Reading JSON input with one-line errors naming the file and what it was
// meant to be (a correspondence, a surgery plan, a criterion configuration),
// and the checked reads every JSON reader uses: nesting at most
// kMaxJsonDepth levels (checked before parsing, so no input can exhaust the
// stack), integers and indices of exact type and range (5.7 or 4294967296 are
// refused, never truncated), and bounded excerpts of values for messages.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace tailor::io {

/// The deepest nesting of arrays and objects a JSON input may have.
inline constexpr int kMaxJsonDepth = 256;

/// Parses JSON text; `where` names it in messages (a path, "job.json").
/// \throw ReadError "<where>: not valid JSON (...)" or "<where>: JSON nested deeper than ...".
nlohmann::json parse_json(std::string_view text, const std::string& where);

/// \throw ReadError "<path>: cannot open the <what>", "<path>: is a folder, not the <what>" or
/// the errors of parse_json.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

/// v's JSON text cut to about `max_chars` ("..." where cut), for messages: a
/// huge or deep input is never serialised whole.
std::string json_excerpt(const nlohmann::json& v, std::size_t max_chars = 80);

/// An exact JSON integer in lo..hi (a float such as 5.7 or 5.0, a bool or an
/// integer out of range is refused). \throw InvalidInput "<what> must be an
/// integer in lo..hi, got <excerpt>".
std::int64_t json_integer(const nlohmann::json& v, std::int64_t lo, std::int64_t hi,
                          const std::string& what);
/// json_integer in lo..hi narrowed to int (lo, hi within int's range).
int json_int(const nlohmann::json& v, int lo, int hi, const std::string& what);

/// An index in 0..limit-1 (limit at most 2^31: the mesh's 32-bit indices).
/// \throw InvalidInput as json_integer, naming `what`.
int json_index(const nlohmann::json& v, std::int64_t limit, const std::string& what);

/// An array of indices in 0..limit-1; an element's message names
/// "<what>[i]" (formatted only on error). \throw InvalidInput.
std::vector<int> json_index_list(const nlohmann::json& v, std::int64_t limit,
                                 const std::string& what);

/// An array of arrays of indices ("<what>[i][k]" in messages).
std::vector<std::vector<int>> json_index_lists(const nlohmann::json& v, std::int64_t limit,
                                               const std::string& what);

/// The largest index limit: every mesh index is a 32-bit signed integer.
inline constexpr std::int64_t kMaxIndexLimit = std::int64_t{1} << 31;

}  // namespace tailor::io
