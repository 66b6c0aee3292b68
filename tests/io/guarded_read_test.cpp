// The guarded read of user-given HDF5 files (framework/io/guarded_read.h):
// a probe that crashes, loops, allocates too much or refuses is reported in
// one line and never affects the caller; a valid output reads; the fork is
// safe while other threads use libhdf5.
#include <signal.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "framework/core/error.h"
#include "framework/io/guarded_read.h"
#include "framework/io/hdf5_file.h"
#include "test_support.h"

namespace tailor::testing {
namespace {

namespace fs = std::filesystem;

TEST(GuardedRead, ASuccessfulProbeIsEmpty) {
  EXPECT_EQ(io::run_guarded([] { return std::string(); }), "");
}

TEST(GuardedRead, TheProbesRefusalIsPassedOn) {
  EXPECT_EQ(io::run_guarded([] { return std::string("bad\nthing"); }), "bad thing");
  EXPECT_EQ(io::run_guarded([]() -> std::string { throw ReadError("thrown"); }), "thrown");
}

TEST(GuardedRead, ACrashIsNamedBySignal) {
  const std::string why = io::run_guarded([]() -> std::string {
    raise(SIGSEGV);
    return "";
  });
  EXPECT_NE(why.find("signal 11, SIGSEGV"), std::string::npos) << why;
}

TEST(GuardedRead, AnEndlessLoopIsStoppedByTheTimeLimits) {
  const io::GuardLimits quick{.cpu_seconds = 1, .wall_seconds = 2};
  const auto start = std::chrono::steady_clock::now();
  const std::string why = io::run_guarded(
      [] {
        volatile unsigned long i = 0;
        while (true) i = i + 1;
        return std::string();
      },
      quick);
  EXPECT_NE(why.find("no result within"), std::string::npos) << why;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  // A sleeping child uses no CPU time: the wall-clock limit stops it.
  const std::string sleeper = io::run_guarded(
      [] {
        sleep(30);
        return std::string();
      },
      quick);
  EXPECT_NE(sleeper.find("no result within 2 s"), std::string::npos) << sleeper;
}

TEST(GuardedRead, AHugeAllocationIsRefusedByTheMemoryLimit) {
  if (kAddressSanitizer)
    GTEST_SKIP() << "address-space limits do not apply under AddressSanitizer (its shadow memory)";
  const io::GuardLimits small{.extra_address_space = std::uint64_t{256} << 20};
  const std::string why = io::run_guarded(
      [] {
        std::vector<char> big(std::size_t{2} << 30, 1);
        return std::string(big.empty() ? "empty" : "");
      },
      small);
  EXPECT_NE(why.find("memory"), std::string::npos) << why;
}

TEST(GuardedRead, EveryObjectOfAValidFileReads) {
  const fs::path dir = scratch_dir("guarded_read_valid");
  const std::string path = (dir / "x.h5").string();
  {
    io::H5Writer w(path);
    w.group("g");
    w.write("g/v", std::vector<double>(5000, 1.5), 5);
    w.write("g/i", std::vector<std::int32_t>{1, 2, 3});
    w.attr("/", "schema", std::string("tailor-test"));
    w.attr("g", "n", std::int64_t{3});
    w.commit();
  }
  EXPECT_EQ(io::read_every_hdf5_object(path), "");
  EXPECT_NO_THROW(io::guard_hdf5_file(path));
  // Not HDF5 at all: left to the reader, whose refusal names what it expected.
  write_text(dir / "text.h5", "not hdf5\n");
  EXPECT_NO_THROW(io::guard_hdf5_file((dir / "text.h5").string()));
}

TEST(GuardedRead, TheKnownLibhdf5CrashIsOneReadError) {
  const std::string file =
      (fs::path(TAILOR_SOURCE_DIR) / "tests/fuzz/known_hdf5/validate_sigsegv.h5").string();
  try {
    io::guard_hdf5_file(file);
    ADD_FAILURE() << "no refusal";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt or unreadable HDF5 file (the read was killed"),
              std::string::npos)
        << e.what();
  }
}

// Other threads inside libhdf5 at the fork: the child must never find its
// global lock held (it would hang until the time limit).
TEST(GuardedRead, SafeWhileOtherThreadsUseHdf5) {
  const fs::path dir = scratch_dir("guarded_read_threads");
  const std::string path = (dir / "x.h5").string();
  {
    io::H5Writer w(path);
    w.write("v", std::vector<double>(100, 2.0));
    w.commit();
  }
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&] {
      while (!stop) {
        const io::H5Reader r(path);
        std::size_t rows = 0, cols = 0;
        (void)r.read_f64("v", &rows, &cols);
      }
    });
  const io::GuardLimits quick{.cpu_seconds = 5, .wall_seconds = 10};
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(io::run_guarded([&] { return io::read_every_hdf5_object(path); }, quick), "");
  stop = true;
  for (auto& t : threads) t.join();
}

}  // namespace
}  // namespace tailor::testing
