// Reading JSON input with one-line errors naming the file and what it was
// meant to be (a correspondence, a surgery plan, a criterion configuration),
// and the checked reads every JSON reader uses: nesting at most
// kMaxJsonDepth levels (checked before parsing, so no input can exhaust the
// stack), integers and indices of exact type and range (5.7 or 4294967296 are
// refused, never truncated), no key twice in one object, files of at most
// kMaxJsonFileBytes, and bounded excerpts of values for messages.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace tailor::io {

/// The deepest nesting of arrays and objects a JSON input may have.
inline constexpr int kMaxJsonDepth = 256;

/// The largest JSON or other text input read (256 MiB; a device or pipe is
/// read up to it).
inline constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t{256} << 20;

/// Parses JSON text; `where` names it in messages (a path, "job.json").
/// \throw ReadError "<where>: not valid JSON (...)", "<where>: JSON nested deeper than ..." or
/// "<where>: key "k" appears twice in one object ...".
nlohmann::json parse_json(std::string_view text, const std::string& where);

/// A whole text input (JSON, a loops file): a regular file, pipe or device of
/// at most kMaxJsonFileBytes without zero bytes (/dev/zero is refused at once).
/// \throw ReadError "<path>: cannot open the <what>", "<path>: is a folder, not the <what>",
/// "<path>: the <what> is larger than 256 MiB ..." or "... is not text (it holds zero bytes)".
std::string read_text_file(const std::string& path, const std::string& what);

/// read_text_file, then parse_json. \throw ReadError.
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
