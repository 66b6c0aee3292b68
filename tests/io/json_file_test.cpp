// The checked JSON reads of framework/io/json_file.h: nesting capped at
// kMaxJsonDepth before parsing (a 10^5-deep input is one line, not a stack
// overflow), integers and indices of exact type and range (5.7, 5.0,
// 4294967296, -1, true refused, never truncated), bounded excerpts, and a
// folder given as a file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "framework/core/error.h"
#include "framework/io/json_file.h"
#include "framework/pd/decomposition_io.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(JsonFile, NestingIsCappedBeforeParsing) {
  EXPECT_NO_THROW(io::parse_json(nested(io::kMaxJsonDepth), "t"));
  for (int depth : {io::kMaxJsonDepth + 1, 100000}) {
    try {
      io::parse_json(nested(depth), "deep.json");
      ADD_FAILURE() << "depth " << depth << " accepted";
    } catch (const ReadError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("deep.json: JSON nested deeper than 256"), std::string::npos) << m;
      EXPECT_LT(m.size(), 200u);
    }
  }
  // Objects count too; brackets inside strings (escaped quotes too) do not.
  std::string objects;
  for (int i = 0; i < 300; ++i) objects += "{\"a\":";
  objects += "1" + std::string(300, '}');
  EXPECT_THROW(io::parse_json(objects, "t"), ReadError);
  const std::string in_string = "[\"" + std::string(1000, '[') + "\\\"" + "\"]";
  EXPECT_EQ(io::parse_json(in_string, "t").at(0).get<std::string>().size(), 1001u);
}

TEST(JsonFile, FilesAndBadTextGiveOneLine) {
  const fs::path dir = scratch_dir("json_file");
  write_text(dir / "deep.json", nested(100000));
  write_text(dir / "bad.json", "{\"a\": [1, 2,\n\n" + std::string(100000, 'x'));
  fs::create_directories(dir / "folder.json");
  for (const auto& [file, fragment] :
       std::vector<std::pair<std::string, std::string>>{{"deep.json", "nested deeper"},
                                                        {"bad.json", "not valid JSON"},
                                                        {"folder.json", "is a folder"},
                                                        {"missing.json", "cannot open"}}) {
    try {
      io::read_json_file((dir / file).string(), "suite");
      ADD_FAILURE() << file;
    } catch (const ReadError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_LT(m.size(), 400u) << m;
    }
  }
}

TEST(JsonFile, IntegersAreExact) {
  using nlohmann::json;
  EXPECT_EQ(io::json_integer(json(7), 0, 10, "x"), 7);
  EXPECT_EQ(io::json_integer(json(-3), -5, 10, "x"), -3);
  EXPECT_EQ(io::json_int(json::parse("2147483647"), 0, std::numeric_limits<int>::max(), "x"),
            std::numeric_limits<int>::max());
  for (const char* bad : {"5.7", "5.0", "4294967296", "4294967297", "18446744073709551615", "-1",
                          "true", "\"3\"", "null", "[1]", "1e3", "11"}) {
    SCOPED_TRACE(bad);
    try {
      io::json_integer(json::parse(bad), 0, 10, "'genus'");
      ADD_FAILURE() << "accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("'genus' must be an integer in 0..10"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(io::json_int(json::parse("4294967296"), 0, std::numeric_limits<int>::max(), "x"),
               InvalidInput);
}

TEST(JsonFile, IndexListsNameTheBadElement) {
  using nlohmann::json;
  EXPECT_EQ(io::json_index_list(json::parse("[0, 4, 2]"), 5, "loop"), (std::vector<int>{0, 4, 2}));
  EXPECT_EQ(io::json_index_lists(json::parse("[[1], [], [3, 0]]"), 4, "cycles"),
            (std::vector<std::vector<int>>{{1}, {}, {3, 0}}));
  for (const auto& [text, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"[0, 5]", "loop[1] must be an integer in 0..4, got 5"},
           {"[0, 4294967296]", "loop[1] must be an integer in 0..4, got 4294967296"},
           {"[5.7]", "loop[0] must be an integer in 0..4, got 5.7"},
           {"[-1]", "loop[0]"},
           {"{\"a\": 1}", "loop must be an array of indices"}}) {
    try {
      io::json_index_list(json::parse(text), 5, "loop");
      ADD_FAILURE() << text;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  // A limit beyond 32-bit indices is the 32-bit limit.
  EXPECT_THROW(io::json_index(json::parse("2147483648"), std::int64_t{1} << 40, "v"), InvalidInput);
}

TEST(JsonFile, ExcerptsAreBounded) {
  nlohmann::json big = nlohmann::json::array();
  for (int i = 0; i < 100000; ++i) big.push_back(i);
  const std::string e = io::json_excerpt(big, 40);
  EXPECT_LE(e.size(), 43u);
  EXPECT_EQ(e.substr(0, 8), "[0,1,2,3");
  EXPECT_EQ(e.substr(e.size() - 3), "...");
  EXPECT_EQ(io::json_excerpt(nlohmann::json(std::string(1 << 20, 'a')), 10).size(), 13u);
  EXPECT_EQ(io::json_excerpt(nlohmann::json::parse(R"({"a":[1,2]})")), R"({"a":[1,2]})");
  EXPECT_EQ(io::json_excerpt(io::parse_json(nested(io::kMaxJsonDepth), "t")).substr(0, 3), "[[[");
}

// decomposition.json: every index read is an exact integer in range.
TEST(JsonFile, DecompositionIndicesAreCheckedOnRead) {
  const fs::path dir = scratch_dir("json_decomposition");
  const std::string good = R"({"format": "tailor-decomposition", "mesh": "mesh.off",
      "vertices": 10, "genus": 0, "boundaries": 3, "cycles": [[0, 1, 2]],
      "boundary_loops": [[3, 4, 5], [6, 7, 8], [9, 0, 1]],
      "pants": [{"slots": [{"cycle": 0, "side": 1}, {"boundary": 0}, {"boundary": 1}]},
                {"slots": [{"cycle": 0, "side": -1}, {"boundary": 2}, {"boundary": 2}]}]})";
  write_text(dir / "good.json", good);
  const pd::DecompositionFile f = pd::read_decomposition_json((dir / "good.json").string());
  EXPECT_EQ(f.cycles, (std::vector<std::vector<int>>{{0, 1, 2}}));
  EXPECT_EQ(f.pants.size(), 2u);
  EXPECT_EQ(f.pants[1].slots[0].side, -1);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"[[0, 1, 2]]", "[[4294967296, 1, 2]]", "cycles[0][0]"},
      {"[[0, 1, 2]]", "[[5.7, 1, 2]]", "cycles[0][0]"},
      {"[[0, 1, 2]]", "[[0, 1, 10]]", "cycles[0][2] must be an integer in 0..9"},
      {"[[3, 4, 5]", "[[3, -4, 5]", "boundary_loops[0][1]"},
      {"{\"cycle\": 0, \"side\": 1}", "{\"cycle\": 1, \"side\": 1}", "pants 0 slot 0"},
      {"{\"cycle\": 0, \"side\": 1}", "{\"cycle\": 0, \"side\": 0}", "side"},
      {"{\"cycle\": 0, \"side\": 1}", "{\"cycle\": 0.0, \"side\": 1}", "cycle"},
      {"{\"boundary\": 0}", "{\"boundary\": 3}", "a slot's boundary must be an integer in 0..2"},
      {"{\"boundary\": 0}", "{\"boundary\": 4294967296}", "boundary"},
      {"\"vertices\": 10", "\"vertices\": 10.5", "'vertices'"},
  };
  for (const auto& [from, to, fragment] : cases) {
    SCOPED_TRACE(to);
    write_text(dir / "bad.json", with(from, to));
    try {
      pd::read_decomposition_json((dir / "bad.json").string());
      ADD_FAILURE() << "accepted";
    } catch (const ReadError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("not a valid decomposition file"), std::string::npos) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace tailor::testing
