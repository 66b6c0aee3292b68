// HDF5 error handling shared by every HDF5 user (the trajectory log, the
// result files of hdf5_file.h): the innermost message of the thread's HDF5
// error stack, a scope that stops HDF5 from printing that stack, and the size
// check every reader makes before it allocates memory for a dataset.
// Include only from .cpp files that link HDF5 (it pulls in hdf5.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <hdf5.h>

namespace tailor::io {

/// The most specific message on this thread's HDF5 error stack (which is
/// cleared), or "unknown HDF5 error".
std::string hdf5_message();

/// The most memory one dataset read from a file may take (4 GiB): a file
/// declaring more is refused before anything is allocated.
inline constexpr std::uint64_t kMaxDatasetBytes = std::uint64_t{4} << 30;

/// Why reading `elements` values of `element_bytes` each from dataset `ds`
/// must not be tried, or "" when it may: more than kMaxDatasetBytes, or more
/// than its stored bytes can hold (deflate packs at most 1032 bytes into one,
/// so a small file declaring a huge extent of unwritten or "compressed" data
/// is damaged or forged).
std::string dataset_size_problem(hid_t ds, std::uint64_t elements, std::size_t element_bytes);

/// Stops HDF5 from printing its error stack to stderr for this scope (the
/// library is thread-safe: the setting is per thread).
class Hdf5QuietErrors {
 public:
  Hdf5QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Hdf5QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  Hdf5QuietErrors(const Hdf5QuietErrors&) = delete;
  Hdf5QuietErrors& operator=(const Hdf5QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace tailor::io
