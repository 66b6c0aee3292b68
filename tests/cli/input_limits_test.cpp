// Regression tests of issue 31 items 3 and 10 (size bombs, duplicate keys):
// a mesh that is /dev/zero or a 2 GB sparse file is refused at once with one
// line; a trajectory log or map .h5 declaring 10^8 vertices in a few KB is
// refused before anything is allocated; JSON inputs are capped in size,
// refuse zero bytes and a key given twice in one object.
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/io/hdf5_file.h"
#include "framework/io/json_file.h"
#include "framework/io/read_mesh.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(InputLimits, ZeroAndSparseMeshesAreRefusedAtOnce) {
  const fs::path dir = scratch_dir("limits_mesh");
  std::vector<std::string> inputs = {"/dev/zero"};
  for (const char* name : {"big.off", "big.stl", "big.ply", "big.obj", "big.mesh"}) {
    const fs::path p = dir / name;
    { std::ofstream(p.string()); }
    fs::resize_file(p, std::uintmax_t{2} << 30);  // sparse: no disk space used
    inputs.push_back(p.string());
  }
  for (const std::string& in : inputs) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_cli("info " + in);
    expect_one_line_refusal(r, "zero bytes: not a mesh file");
    EXPECT_LT(seconds_since(t0), 5.0) << in << " was read before being refused";
  }
  // A short file of zeros too; a file of text and a few zeros is the parser's to judge.
  write_text(dir / "short.off", std::string(100, '\0'));
  EXPECT_THROW(io::read_mesh((dir / "short.off").string()), ReadError);
}

TEST(InputLimits, JsonInputsAreCappedAndHoldNoZeroBytes) {
  const fs::path dir = scratch_dir("limits_json");
  const fs::path big = dir / "big.json";
  { std::ofstream(big.string()); }
  fs::resize_file(big, io::kMaxJsonFileBytes + 1);
  try {
    io::read_json_file(big.string(), "suite");
    ADD_FAILURE() << "no error";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 256 MiB"), std::string::npos) << e.what();
  }
  auto r = run_cli("experiment /dev/zero --out " + (dir / "o").string() + " --dry-run");
  expect_one_line_refusal(r, "is not text (it holds zero bytes)");
  const fs::path mesh = generated_surface_file(dir, 1, 1000);
  r = run_cli("decompose -q " + mesh.string() + " --out " + (dir / "d").string() +
              " --criterion-config /dev/zero");
  expect_one_line_refusal(r, "is not text");
  EXPECT_FALSE(fs::exists(dir / "d"));
}

TEST(InputLimits, DuplicateJsonKeysAreRefused) {
  EXPECT_THROW(io::parse_json(R"({"a": 1, "a": 2})", "x"), ReadError);
  EXPECT_THROW(io::parse_json(R"([{"b": {"a": 1, "c": 0, "a": 1}}])", "x"), ReadError);
  try {
    io::parse_json(R"({"name": "s", "grid": {}, "name": "t"})", "suite.json");
    ADD_FAILURE() << "no error";
  } catch (const ReadError& e) {
    EXPECT_EQ(std::string(e.what()),
              "suite.json: key \"name\" appears twice in one object (which one is meant?)");
  }
  // The same key in different objects, nested or side by side, is fine.
  const auto j =
      io::parse_json(R"({"a": {"a": 1}, "l": [{"a": 1}, {"a": 2}], "b": {"a": 3}})", "x");
  EXPECT_EQ(j["l"][1]["a"], 2);
  const fs::path dir = scratch_dir("limits_dup");
  write_text(dir / "suite.json",
             R"({"name": "s", "command": "decompose", "models": ["a.off"], "models": ["b.off"]})");
  expect_one_line_refusal(run_cli("experiment " + (dir / "suite.json").string() + " --out " +
                                  (dir / "o").string() + " --dry-run"),
                          "key \"models\" appears twice");
}

// Replaces dataset `name` of the HDF5 file by one of `rows` x `cols` doubles
// that are never written (chunked: the file stays a few KB).
void replace_with_huge_dataset(const fs::path& file, const std::string& name, hsize_t rows,
                               hsize_t cols) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  if (H5Lexists(f, name.c_str(), H5P_DEFAULT) > 0) {
    ASSERT_GE(H5Ldelete(f, name.c_str(), H5P_DEFAULT), 0);
  }
  const hsize_t dims[2] = {rows, cols}, chunk[2] = {65536, cols};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 2, chunk);
  const hid_t ds =
      H5Dcreate2(f, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Fclose(f);
}

TEST(InputLimits, HugeDeclaredDatasetsAreRefusedBeforeAllocating) {
  const fs::path dir = scratch_dir("limits_h5");
  const fs::path mesh = generated_surface_file(dir, 2, 2000);
  ASSERT_EQ(run_cli("decompose -q " + mesh.string() + " --out " + (dir / "d").string()).exit_code,
            0);
  const fs::path bomb = dir / "bomb.h5";
  fs::copy_file(dir / "d" / "trajectory.h5", bomb);
  replace_with_huge_dataset(bomb, "/mesh/vertices", 100'000'000, 3);
  EXPECT_LT(fs::file_size(bomb), 4u << 20);
  const auto t0 = std::chrono::steady_clock::now();
  // 2.4 GB declared (under the 4 GiB limit) in a few KB: with 3 GB of address
  // space an attempt to allocate it would fail as bad_alloc (exit 3). (Not
  // under AddressSanitizer, whose shadow memory needs more address space.)
  if (!kAddressSanitizer) {
    const auto r =
        run_shell(fmt::format("ulimit -v 3000000; {} validate {} 2>&1", TAILOR_CLI, bomb.string()));
    expect_one_line_refusal(r, "declares 300000000 values but stores only");
    EXPECT_LT(seconds_since(t0), 10.0);
  }
  // The same shape over the 4 GiB limit is refused by size alone.
  replace_with_huge_dataset(bomb, "/mesh/vertices", 1'000'000'000, 3);
  expect_one_line_refusal(run_cli("validate " + bomb.string()), "more than the limit of 4 GiB");
  expect_one_line_refusal(run_cli("view " + bomb.string() + " --out " + (dir / "v.html").string()),
                          "declares");

  // The map file reader (view, validate, morph of a map folder) checks the same.
  const fs::path h5 = dir / "map.h5";
  {
    io::H5Writer w(h5.string());
    w.group("a_to_b");
    w.write("a_to_b/position", std::vector<double>(30, 1.0), 3);
    w.commit();
  }
  replace_with_huge_dataset(h5, "a_to_b/position", 200'000'000, 3);
  const io::H5Reader in(h5.string());
  std::size_t rows = 0, cols = 0;
  try {
    in.read_f64("a_to_b/position", &rows, &cols);
    ADD_FAILURE() << "no error";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 600000000 values"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tailor::testing
