// The fuzzers' seed corpus (tests/fuzz/corpus/<reader>/) through the same
// readers in the regular suite, without libFuzzer: every seed is read or
// refused with a one-line ReadError / InvalidInput (never another
// exception), and the seeds named valid* are read.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "fuzz/output_readers.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(FuzzCorpus, EverySeedIsReadOrRefusedInOneLine) {
  const fs::path corpus = fs::path(TAILOR_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  for (const fuzz::OutputReader& reader : fuzz::kOutputReaders) {
    const fs::path dir = corpus / std::string(reader.name);
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    int seeds = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      ++seeds;
      const std::string name = e.path().filename().string();
      const std::string what = std::string(reader.name) + "/" + name;
      const bool valid = name.rfind("valid", 0) == 0;
      try {
        reader.read(e.path().string());
        EXPECT_TRUE(valid) << what << " was read, but is not named valid*";
      } catch (const ReadError& x) {
        EXPECT_FALSE(valid) << what << ": " << x.what();
        EXPECT_EQ(std::string(x.what()).find('\n'), std::string::npos) << what << ": " << x.what();
      } catch (const InvalidInput& x) {
        EXPECT_FALSE(valid) << what << ": " << x.what();
        // A suite lists its problems one per line; every other reader has one.
        if (reader.name != "suite") {
          EXPECT_EQ(std::string(x.what()).find('\n'), std::string::npos)
              << what << ": " << x.what();
        }
      } catch (const std::exception& x) {
        ADD_FAILURE() << what << ": not a one-line error: " << x.what();
      }
    }
    EXPECT_GE(seeds, 3) << dir;
  }
}

}  // namespace
}  // namespace tailor::testing
