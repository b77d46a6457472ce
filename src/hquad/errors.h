#pragma once
// The one error policy of hquad. Every error a user can fix is a subclass of
// hquad::Error with a message that says what is wrong and where; the CLI maps
// each class to a documented exit code. The library never prints or exits.
#include <stdexcept>
#include <string>

namespace hquad {

/// Base of every hquad error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A malformed or unreadable input file (syntax, NaN, bad index, truncation).
class InputError : public Error {
 public:
  using Error::Error;
};

/// The input mesh cannot be made a manifold without guessing (non-manifold
/// edge, non-orientable component, empty after repair).
class TopologyError : public Error {
 public:
  using Error::Error;
};

/// Bad constraints: missing vertex, unclosed loop, too few distinct values.
class ConstraintError : public Error {
 public:
  using Error::Error;
};

/// Bad option values (spacing <= 0, NaN, unknown weights).
class OptionError : public Error {
 public:
  using Error::Error;
};

/// A file that could not be opened, read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A sparse factorisation or solve failed.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// The caller cancelled a running computation (RemeshOptions::cancelled
/// returned true at a stage or attempt boundary). Not a failure of the
/// input or of hquad: front ends that offer cancelling catch it.
class Cancelled : public Error {
 public:
  using Error::Error;
};

/// An internal invariant broke: a bug in hquad, never the user's fault.
class InternalError : public Error {
 public:
  using Error::Error;
};

}  // namespace hquad

/// Internal invariant check, on in every build type: a broken invariant throws
/// InternalError naming the file and line instead of writing a broken result.
#define HQUAD_ASSERT(cond, msg)                                                        \
  do {                                                                                 \
    if (!(cond))                                                                       \
      throw ::hquad::InternalError(std::string("internal error: ") + (msg) + " (" +   \
                                   __FILE__ + ":" + std::to_string(__LINE__) + ")"); \
  } while (0)
