// libFuzzer targets for the readers of Tailor's own formats (issue 31: a fuzz
// test per reader), one per build: TAILOR_FUZZ_READER is the 1-based index
// into kOutputReaders (output_readers.h): decomposition.json, correspondence,
// surgery plan, loops file, experiment suite, trajectory .h5, map .h5. The
// input bytes become a file that the reader opens as the CLI does. Expected
// failures are tailor::ReadError and tailor::InvalidInput (the one-line
// errors); any other exception escaping, a crash, a hang, a sanitizer report
// or an HDF5 object left open after the reader returned is a finding
// (libhdf5's own leaks on corrupt files are suppressed, tests/fuzz/lsan.supp).
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "output_readers.h"

#ifndef TAILOR_FUZZ_READER
#error "define TAILOR_FUZZ_READER as 1..7 (see output_readers.h)"
#endif

namespace {

constexpr const tailor::fuzz::OutputReader& kReader =
    tailor::fuzz::kOutputReaders[TAILOR_FUZZ_READER - 1];

// A folder of this process's own: the suite reader expands globs beside it.
const std::filesystem::path& own_folder() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d =
        std::filesystem::path(tmp ? tmp : "/tmp") / ("tailor-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (own_folder() / kReader.file).string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    kReader.read(path);
  } catch (const tailor::ReadError&) {
  } catch (const tailor::InvalidInput&) {
  }
  // Every file, dataset, attribute and type the reader opened is closed again.
  if (const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); open > 0) {
    std::fprintf(stderr, "%s: %zd HDF5 objects left open\n", std::string(kReader.name).c_str(),
                 open);
    std::abort();
  }
  return 0;
}
