// A guard for reading HDF5 files a user gives (trajectory logs, .h5 maps):
// libhdf5 1.10 itself can crash (SIGSEGV in H5F__accum_read), loop for ever
// (H5Aread of a variable-length string over a corrupt global heap) or
// allocate gigabytes on a corrupt file, and no range check of ours runs
// before that. So before a reader opens such a file, guard_hdf5_file() reads
// the whole file once in a forked child process under resource limits: every
// group, link, dataset and attribute, the way Tailor's readers read them (the
// same open, native types, variable-length strings read and reclaimed, the
// dataset size checks of hdf5_errors.h). Only when the child reports that it
// read everything does the caller go on to read the file for real; if the
// child dies by a signal, exceeds its limits or finds the file unreadable,
// the caller gets one ReadError "FILE: corrupt or unreadable HDF5 file
// (why)" and the file was never read in the calling process.
//
// Limits of the child (kGuardLimits): address space at most 6 GiB above the
// caller's own size (one dataset may take 4 GiB, see kMaxDatasetBytes), 60 s
// of CPU time, 120 s of wall-clock time; no core dump; its stdout and stderr
// go to /dev/null (TAILOR_HDF5_GUARD_DEBUG=1 keeps stderr).
//
// Safe to call from a multi-threaded process: the fork is made inside an
// HDF5 callback, i.e. while this thread holds libhdf5's global lock (the
// thread-safe build takes it for the whole API call in 1.10), so no other
// thread is inside libhdf5 at the fork, and the child runs its read right
// there, inside the callback, so that its libhdf5 calls only nest that lock
// (never wake waiters that were the caller's threads). Otherwise the child
// only reads the file, writes one result record to a pipe and leaves by
// _exit (no atexit handlers, no flushing of the caller's HDF5 files or
// streams). The one remaining race, another thread entering libhdf5 at the
// very instant of the fork, can only make the child stop at its time limit:
// a refusal, never a crash or a wrong acceptance. Costs one fork and one
// extra read of the file per call (milliseconds for the CLI's outputs).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace tailor::io {

struct GuardLimits {
  std::uint64_t extra_address_space = std::uint64_t{6} << 30;  // bytes above the caller's
  int cpu_seconds = 60;
  int wall_seconds = 120;
};
inline constexpr GuardLimits kGuardLimits{};

/// Runs `probe` in a forked child under `limits`. Returns "" when the probe
/// returned an empty string there, else why not: the probe's own message,
/// "killed by signal N (NAME)", "no result within S s", "more than N GiB of
/// memory", "exited with status N". `probe` must not rely on other threads
/// of the caller (the child has none).
std::string run_guarded(const std::function<std::string()>& probe,
                        const GuardLimits& limits = kGuardLimits);

/// Reads every object of the HDF5 file `path` in a guarded child (see the
/// file comment). \throw ReadError "<path>: no such file", "<path>: not an
/// HDF5 file (...)" or "<path>: corrupt or unreadable HDF5 file (why)".
void guard_hdf5_file(const std::string& path, const GuardLimits& limits = kGuardLimits);

/// The child's work, in this process, unguarded (for tests): "" when every
/// object of the file reads, else why not.
std::string read_every_hdf5_object(const std::string& path);

}  // namespace tailor::io
