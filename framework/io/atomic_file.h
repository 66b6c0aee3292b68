// Atomic file output: data goes to "<path>.tmp.<pid>" in the same directory
// and is renamed over <path> only once it is completely written, so readers
// never see a half-written file. Used for meshes and JSON outputs alike.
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

}  // namespace tailor::io
