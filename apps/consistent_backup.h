// Moving the files of a finished consistent run aside and back, so that
// `tailor map` can run the consistent stage again in the same output folder
// (with other options) and keep whichever run maps better. Each output is
// put next to itself (`<name>.first` by default: folders renamed, files copied, so the
// folder stays recognizably a tailor output), and a log outside the folder
// stays on its own file system; the paths the outputs record stay valid.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "apps/consistent_run.h"

namespace tailor::apps {

class ConsistentBackup {
 public:
  /// Moves the outputs `run_consistent(c, ...)` wrote (the surface folders,
  /// correspondence.json, consistent.json, the trajectory log, profile.h5)
  /// aside (files copied, folders renamed). \throw std::filesystem::filesystem_error when a rename
  /// fails (whatever was moved is moved back first).
  /// `suffix` names the copies (two backups of different runs can coexist).
  ConsistentBackup(const ConsistentCliOptions& c, const ConsistentOutputs& run,
                   std::string suffix = ".first");
  /// Removes what a newer run wrote at those paths and moves the first run's
  /// files back.
  void restore();
  /// Deletes the first run's files (the newer run's stay).
  void discard();
  /// Restores unless restore() or discard() was called.
  ~ConsistentBackup();
  ConsistentBackup(const ConsistentBackup&) = delete;
  ConsistentBackup& operator=(const ConsistentBackup&) = delete;

 private:
  std::filesystem::path aside(const std::filesystem::path& p) const;
  std::string suffix_;
  std::vector<std::filesystem::path> moved_;  // original paths whose files are aside
  bool done_ = false;
};

}  // namespace tailor::apps
