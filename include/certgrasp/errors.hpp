#pragma once
/// @file
/// Typed errors thrown by the library. Each carries the offending data in its message and fields;
/// the CLI turns them into one-line messages and non-zero exit codes.

#include <stdexcept>
#include <string>

namespace certgrasp {

/// Base of every error the library throws on purpose.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A user-supplied value is malformed or out of its allowed range.
/// `what` names the option or field, `value` is the offending text.
class InputError : public Error {
public:
  InputError(std::string field, std::string value, const std::string& reason)
      : Error(field + ": " + reason + (value.empty() ? "" : " (got '" + value + "')")),
        field_(std::move(field)), value_(std::move(value)) {}
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }

private:
  std::string field_, value_;
};

/// A file cannot be read or does not follow its format. `line` is 1-based, 0 if unknown.
class FileError : public Error {
public:
  FileError(std::string path, int line, const std::string& reason)
      : Error(compose(path, line, reason)), path_(std::move(path)), line_(line) {}
  const std::string& path() const { return path_; }
  int line() const { return line_; }

private:
  static std::string compose(const std::string& path, int line, const std::string& reason) {
    std::string m = path;
    if (line > 0) m.append(":").append(std::to_string(line));
    m.append(": ").append(reason);
    return m;
  }
  std::string path_;
  int line_;
};

/// The geometry does not allow the requested computation (open mesh without a centre,
/// zero-area contact face, zero-volume solid, ...).
class GeometryError : public Error {
public:
  using Error::Error;
};

/// A hull engine failed (the float engine reports qhull's own error text).
class HullError : public Error {
public:
  using Error::Error;
};

/// The computation was stopped by its RunControl's token (run_control.hpp) before it finished.
class Cancelled : public Error {
public:
  Cancelled() : Error("the computation was cancelled") {}
};

/// An internal invariant was violated: a bug in certgrasp, never a user error.
class InternalError : public Error {
public:
  using Error::Error;
};

}  // namespace certgrasp

/// Always-on internal assertion (tier 2 of the checks): throws InternalError with the location.
#define CERTGRASP_ASSERT(cond, msg)                                                               \
  do {                                                                                            \
    if (!(cond))                                                                                  \
      throw ::certgrasp::InternalError(std::string("internal invariant failed at ") + __FILE__ + \
                                       ":" + std::to_string(__LINE__) + ": " + (msg));            \
  } while (0)
