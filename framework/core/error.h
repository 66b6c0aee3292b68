// Typed exceptions of the Tailor library. Every error a user can cause (bad
// files, unusable surfaces, bad options) is one of these, carrying a one-line
// message that names the problem; the CLI prints it and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace tailor {

/// A file could not be read: missing, unreadable, truncated, malformed, or of
/// an unknown format. CLI exit status 1.
class ReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input was read but cannot be used (non-manifold, non-orientable, several
/// components, no pants decomposition, ...). CLI exit status 2.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An algorithm could not complete on valid input (a broken invariant). This
/// is a bug; the message says where.
class AlgorithmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tailor
