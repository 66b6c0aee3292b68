// Atomic file output: data goes to a temporary file "<path>.tmp.XXXXXX" with
// a fresh unique name in the same directory, created with
// O_CREAT|O_EXCL|O_NOFOLLOW (so it is never an existing file or a planted
// symbolic link), and is renamed over <path> only once it is completely
// written, so readers never see a half-written file. rename(2) replaces
// whatever is at <path>: an existing symbolic link is replaced by the new
// file, never written through. Used for meshes, JSON, PNG and logs alike;
// writers that must open their file by name (HDF5) get a fresh private
// folder to create it in (TempFolder).
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace tailor::io {

/// Calls writer on a binary output stream to a temporary file next to path,
/// then renames it to path. On any failure (cannot create, write error,
/// exception thrown by writer, rename fails) the temporary file is removed and
/// std::runtime_error("cannot write <path>: <reason>") is thrown. The parent
/// directory must exist.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer);

/// Writes text (byte for byte) to path atomically, as write_file_atomically.
void write_text_atomically(const std::string& path, const std::string& text);

/// Copies the file `from` to `to` atomically (the bytes of `from`; a
/// symbolic link `from` is read through, `to` is never written through).
void copy_file_atomically(const std::string& from, const std::string& to);

/// A fresh private folder "<path>.tmp.XXXXXX" (mkdtemp: unique, created by
/// this call, mode 0700) next to `path`, for writers that can only open a
/// file by name: file() names a file inside it that nobody else can have
/// created or linked. commit() renames file() over `path` (replacing a link
/// at `path`, not its target) and removes the folder; the destructor removes
/// the folder and its contents unless committed.
class TempFolder {
 public:
  /// \throw std::runtime_error("cannot write <path>: cannot create ...").
  explicit TempFolder(const std::string& path);
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::string& file() const { return file_; }
  /// Checks that file() is a regular file (not a link), renames it over the
  /// target path and removes the folder. \throw std::runtime_error.
  void commit();

 private:
  std::string path_, folder_, file_;
  bool committed_ = false;
};

}  // namespace tailor::io
