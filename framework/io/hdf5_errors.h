// HDF5 error handling shared by every HDF5 user (the trajectory log, the
// result files of hdf5_file.h): the innermost message of the thread's HDF5
// error stack, and a scope that stops HDF5 from printing that stack.
// Include only from .cpp files that link HDF5 (it pulls in hdf5.h).
#pragma once

#include <string>

#include <hdf5.h>

namespace tailor::io {

/// The most specific message on this thread's HDF5 error stack (which is
/// cleared), or "unknown HDF5 error".
std::string hdf5_message();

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
