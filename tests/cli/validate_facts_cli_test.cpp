// Issue 31 item 9: `tailor validate` recomputes every fact a
// decomposition.json records (apps/validate_facts.h): the mesh replaced by
// the original input, and each recorded count, genus, boundary count, cycle
// cost, total cost, format and schema version edited, are refused in one
// line; the untouched folders (length and a field criterion) stay valid.
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

class ValidateFacts : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static void SetUpTestSuite() {
    // Per process: ctest runs each test of the suite in its own, in parallel.
    dir_ = scratch_dir(fmt::format("validate_facts_{}", ::getpid()));
    input_ = generated_surface_file(dir_, 2, 1000);
    for (const char* criterion : {"length", "minima"}) {
      const auto r = run_cli(fmt::format("decompose -q {} --out {} --criterion {} --max-steps 2",
                                         input_.string(), (dir_ / criterion).string(), criterion));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
  }
  // A copy of a folder with its decomposition.json edited.
  static fs::path tampered(const std::string& from, const std::string& name,
                           const std::function<void(nlohmann::json&)>& edit) {
    const fs::path copy = dir_ / name;
    fs::remove_all(copy);
    fs::copy(dir_ / from, copy, fs::copy_options::recursive);
    nlohmann::json j = read_json(copy / "decomposition.json");
    edit(j);
    write_text(copy / "decomposition.json", j.dump(1));
    return copy;
  }
  static fs::path dir_, input_;
};
fs::path ValidateFacts::dir_, ValidateFacts::input_;

TEST_F(ValidateFacts, UntouchedFoldersAreValid) {
  for (const char* criterion : {"length", "minima"}) {
    const auto r = run_cli("validate " + (dir_ / criterion).string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
}

TEST_F(ValidateFacts, TheOriginalInputInPlaceOfMeshOffIsRefused) {
  const nlohmann::json j = read_json(dir_ / "length" / "decomposition.json");
  ASSERT_GT(j["refined_vertices"].get<int>(), 0) << "the run refined nothing: pick another input";
  const fs::path copy = tampered("length", "replaced_mesh", [](nlohmann::json&) {});
  fs::copy_file(input_, copy / "mesh.off", fs::copy_options::overwrite_existing);
  expect_one_line_refusal(run_cli("validate " + copy.string()), "was the mesh replaced?");
}

TEST_F(ValidateFacts, EveryEditedFactIsRefused) {
  struct Case {
    const char* name;
    std::function<void(nlohmann::json&)> edit;
    const char* fragment;
  };
  const Case cases[] = {
      {"faces", [](nlohmann::json& j) { j["faces"] = j["faces"].get<int>() + 2; }, "faces"},
      {"input_vertices",
       [](nlohmann::json& j) { j["input_vertices"] = j["input_vertices"].get<int>() - 1; },
       "refined vertices"},
      {"genus", [](nlohmann::json& j) { j["genus"] = 3; }, "records genus 3"},
      {"boundaries", [](nlohmann::json& j) { j["boundaries"] = 1; }, "records 1 boundaries"},
      {"cycle_cost",
       [](nlohmann::json& j) { j["cycle_costs"][1] = j["cycle_costs"][1].get<double>() * 1.001; },
       "cycle 1 costs"},
      {"cycle_cost_count", [](nlohmann::json& j) { j["cycle_costs"].erase(0); },
       "one cost per cycle"},
      {"cycle_cost_text", [](nlohmann::json& j) { j["cycle_costs"][0] = "1"; }, "finite number"},
      {"total_cost",
       [](nlohmann::json& j) { j["total_cost"] = j["total_cost"].get<double>() + 0.5; },
       "records total cost"},
      {"version", [](nlohmann::json& j) { j["version"] = 2; }, "schema version 2"},
      {"version_text", [](nlohmann::json& j) { j["version"] = "1"; }, "'version'"},
      {"format", [](nlohmann::json& j) { j["format"] = "other"; }, "not a Tailor decomposition"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path copy = tampered("length", std::string("edit_") + c.name, c.edit);
    expect_one_line_refusal(run_cli("validate " + copy.string()), c.fragment);
  }
}

TEST_F(ValidateFacts, AFieldCriterionsCostOutsideItsRangeIsRefused) {
  const fs::path copy = tampered("minima", "minima_cost", [](nlohmann::json& j) {
    j["cycle_costs"][0] = j["cycle_costs"][0].get<double>() * 30;
    double total = 0;
    for (const auto& c : j["cycle_costs"]) total += c.get<double>();
    j["total_cost"] = total;
  });
  expect_one_line_refusal(run_cli("validate " + copy.string()),
                          "outside what criterion minima gives it");
}

}  // namespace
}  // namespace tailor::testing
