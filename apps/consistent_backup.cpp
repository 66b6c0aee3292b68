// A consistent run's outputs moved aside and back (see consistent_backup.h).
#include "apps/consistent_backup.h"

#include <system_error>
#include <utility>

#include "framework/io/atomic_file.h"

namespace tailor::apps {

namespace fs = std::filesystem;

fs::path ConsistentBackup::aside(const fs::path& p) const {
  fs::path a = p;
  a += suffix_;
  return a;
}

ConsistentBackup::ConsistentBackup(const ConsistentCliOptions& c, const ConsistentOutputs& run,
                                   std::string suffix)
    : suffix_(std::move(suffix)) {
  std::vector<fs::path> paths(run.folders.begin(), run.folders.end());
  const fs::path dir(c.out);
  paths.push_back(dir / "correspondence.json");
  paths.push_back(dir / "consistent.json");
  paths.push_back(dir / "profile.h5");
  if (!c.run.no_log)
    paths.push_back(c.run.log_path.empty() ? dir / "trajectory.h5" : fs::path(c.run.log_path));
  try {
    for (const fs::path& p : paths) {
      if (!fs::exists(p)) continue;
      fs::remove_all(aside(p));
      // Files are copied (the output folder keeps its consistent.json, so
      // the next run recognizes it as a tailor folder), folders renamed; a
      // symbolic link is kept as a link (its target is never written).
      if (fs::is_symlink(p))
        fs::copy_symlink(p, aside(p));
      else if (fs::is_directory(p))
        fs::rename(p, aside(p));
      else
        io::copy_file_atomically(p.string(), aside(p).string());
      moved_.push_back(p);
    }
  } catch (...) {
    restore();
    throw;
  }
}

void ConsistentBackup::restore() {
  done_ = true;
  std::error_code ignored;
  for (const fs::path& p : moved_) {
    fs::remove_all(p, ignored);
    fs::rename(aside(p), p, ignored);
  }
  moved_.clear();
}

void ConsistentBackup::discard() {
  done_ = true;
  std::error_code ignored;
  for (const fs::path& p : moved_) fs::remove_all(aside(p), ignored);
  moved_.clear();
}

ConsistentBackup::~ConsistentBackup() {
  if (!done_) restore();
}

}  // namespace tailor::apps
