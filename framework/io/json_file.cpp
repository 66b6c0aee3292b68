// JSON input (see json_file.h).
#include "framework/io/json_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <unordered_set>

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::io {

namespace {

// The first nesting level beyond kMaxJsonDepth, or 0: brackets outside
// strings (escapes skipped), so a deep input is refused before the parser
// builds it.
bool too_deep(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

// A library message cut to one short line.
std::string short_message(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (s.size() > 200) s = s.substr(0, 200) + "...";
  return s;
}

void append_excerpt(const nlohmann::json& v, std::string& out, std::size_t limit, int depth) {
  if (out.size() > limit) return;
  if (depth > 16 && v.is_structured()) {
    out += v.is_array() ? "[...]" : "{...}";
    return;
  }
  if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const auto& x : v) {
      if (out.size() > limit) break;
      if (!first) out += ',';
      first = false;
      append_excerpt(x, out, limit, depth + 1);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [key, x] : v.items()) {
      if (out.size() > limit) break;
      if (!first) out += ',';
      first = false;
      append_excerpt(nlohmann::json(key), out, limit, depth + 1);
      out += ':';
      append_excerpt(x, out, limit, depth + 1);
    }
    out += '}';
  } else if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    out += nlohmann::json(s.size() > limit ? s.substr(0, limit) : s).dump();
  } else {
    out += v.dump();
  }
}

std::string range_text(std::int64_t lo, std::int64_t hi) {
  if (hi == std::numeric_limits<std::int64_t>::max()) return fmt::format(">= {}", lo);
  return fmt::format("in {}..{}", lo, hi);
}

}  // namespace

nlohmann::json parse_json(std::string_view text, const std::string& where) {
  if (too_deep(text))
    throw ReadError(fmt::format("{}: JSON nested deeper than {} levels (the limit of JSON input)",
                                where, kMaxJsonDepth));
  // The keys seen in each open object, innermost last: a key given twice is
  // refused (nlohmann would keep the last one silently).
  std::vector<std::unordered_set<std::string>> keys;
  const auto refuse_duplicates = [&](int /*depth*/, nlohmann::json::parse_event_t event,
                                     nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      keys.emplace_back();
    } else if (event == Event::object_end) {
      if (!keys.empty()) keys.pop_back();
    } else if (event == Event::key && !keys.empty()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!keys.back().insert(key).second)
        throw ReadError(fmt::format("{}: key {} appears twice in one object (which one is meant?)",
                                    where, json_excerpt(parsed, 60)));
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, refuse_duplicates);
  } catch (const nlohmann::json::exception& e) {
    throw ReadError(fmt::format("{}: not valid JSON ({})", where, short_message(e.what())));
  }
}

std::string read_text_file(const std::string& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ReadError(fmt::format("{}: cannot open the {}", path, what));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw ReadError(fmt::format("{}: cannot open the {}", path, what));
  if (S_ISDIR(st.st_mode)) throw ReadError(fmt::format("{}: is a folder, not the {}", path, what));
  const auto too_large = [&] {
    return ReadError(fmt::format("{}: the {} is larger than {} MiB (the limit of a text input)",
                                 path, what, kMaxJsonFileBytes >> 20));
  };
  if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > kMaxJsonFileBytes)
    throw too_large();
  // Read to the end (a pipe or device too), never more than the limit.
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size));
  std::vector<char> chunk(std::size_t{1} << 16);
  for (;;) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ReadError(fmt::format("{}: cannot read the {}", path, what));
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > kMaxJsonFileBytes) throw too_large();
    // Text never holds a zero byte: /dev/zero or a binary file is refused at once.
    if (std::memchr(chunk.data(), '\0', static_cast<std::size_t>(n)))
      throw ReadError(fmt::format("{}: the {} is not text (it holds zero bytes)", path, what));
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  return text;
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  return parse_json(read_text_file(path, what), path);
}

std::string json_excerpt(const nlohmann::json& v, std::size_t max_chars) {
  std::string out;
  append_excerpt(v, out, max_chars, 0);
  if (out.size() > max_chars) out = out.substr(0, max_chars) + "...";
  return out;
}

std::int64_t json_integer(const nlohmann::json& v, std::int64_t lo, std::int64_t hi,
                          const std::string& what) {
  bool ok = false;
  std::int64_t x = 0;
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    ok = hi >= 0 && u <= static_cast<std::uint64_t>(hi) &&
         (lo <= 0 || u >= static_cast<std::uint64_t>(lo));
    x = ok ? static_cast<std::int64_t>(u) : 0;
  } else if (v.is_number_integer()) {
    x = v.get<std::int64_t>();
    ok = x >= lo && x <= hi;
  }
  if (!ok)
    throw InvalidInput(
        fmt::format("{} must be an integer {}, got {}", what, range_text(lo, hi), json_excerpt(v)));
  return x;
}

int json_int(const nlohmann::json& v, int lo, int hi, const std::string& what) {
  return static_cast<int>(json_integer(v, lo, hi, what));
}

int json_index(const nlohmann::json& v, std::int64_t limit, const std::string& what) {
  if (limit > kMaxIndexLimit) limit = kMaxIndexLimit;
  if (limit <= 0)
    throw InvalidInput(fmt::format("{} must be an index, got {}, but there is nothing to index",
                                   what, json_excerpt(v)));
  return static_cast<int>(json_integer(v, 0, limit - 1, what));
}

std::vector<int> json_index_list(const nlohmann::json& v, std::int64_t limit,
                                 const std::string& what) {
  if (!v.is_array())
    throw InvalidInput(
        fmt::format("{} must be an array of indices, got {}", what, json_excerpt(v)));
  if (limit > kMaxIndexLimit) limit = kMaxIndexLimit;
  std::vector<int> out;
  out.reserve(v.size());
  for (const auto& x : v) {
    // The common case without building a message.
    if (x.is_number_unsigned()) {
      const std::uint64_t u = x.get<std::uint64_t>();
      if (u < static_cast<std::uint64_t>(limit)) {
        out.push_back(static_cast<int>(u));
        continue;
      }
    } else if (x.is_number_integer()) {
      const std::int64_t i = x.get<std::int64_t>();
      if (i >= 0 && i < limit) {
        out.push_back(static_cast<int>(i));
        continue;
      }
    }
    out.push_back(json_index(x, limit, fmt::format("{}[{}]", what, out.size())));
  }
  return out;
}

std::vector<std::vector<int>> json_index_lists(const nlohmann::json& v, std::int64_t limit,
                                               const std::string& what) {
  if (!v.is_array())
    throw InvalidInput(
        fmt::format("{} must be an array of index arrays, got {}", what, json_excerpt(v)));
  std::vector<std::vector<int>> out;
  out.reserve(v.size());
  for (const auto& x : v)
    out.push_back(json_index_list(x, limit, fmt::format("{}[{}]", what, out.size())));
  return out;
}

}  // namespace tailor::io
