// libFuzzer target for one mesh reader (the format is fixed at build time by
// TAILOR_FUZZ_EXT): the input bytes become a file, which is read, checked and,
// when usable, given its topology, exactly as `tailor info` does. Expected
// failures are tailor::ReadError and tailor::InvalidInput (one-line errors);
// anything else escaping, a crash, a hang or a sanitizer report is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "framework/core/error.h"
#include "framework/io/read_mesh.h"
#include "framework/mesh/mesh_check.h"
#include "framework/topology/topology.h"

#ifndef TAILOR_FUZZ_EXT
#error "define TAILOR_FUZZ_EXT, e.g. \".off\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::getenv("TMPDIR") ? std::string(std::getenv("TMPDIR")) : std::string("/tmp")) +
      "/tailor-fuzz-" + std::to_string(::getpid()) + TAILOR_FUZZ_EXT;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const tailor::mesh::PolygonSoup soup = tailor::io::read_mesh(path);
    const tailor::mesh::MeshCheckResult check = tailor::mesh::check_mesh(soup);
    if (check.ok() && check.mesh) {
      const tailor::topology::Topology t = tailor::topology::compute_topology(*check.mesh);
      (void)t.type.admits_pants_decomposition();
    }
  } catch (const tailor::ReadError&) {
  } catch (const tailor::InvalidInput&) {
  }
  return 0;
}
