// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Error types. Bad input and unmet preconditions throw; an algorithm that does not reach
/// its goal reports that in its result instead. The CLI's main() is the only catcher.

#include <optional>
#include <stdexcept>
#include <string>

namespace polyskel {

/// Base of every exception thrown by the library.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument or option is out of range or inconsistent.
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// A file cannot be read or written, or its content is malformed.
/// The message always names the file and, when known, the line.
class IoError : public Error {
 public:
  IoError(const std::string& path, const std::string& what, std::optional<long> line = {});
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::optional<long> line() const { return line_; }

 private:
  std::string path_;
  std::optional<long> line_;
};

/// The mesh does not have the topology the algorithm requires (closed, manifold, ...).
class TopologyError : public Error {
 public:
  using Error::Error;
};

/// A numerical solver (factorisation, max-flow, ...) failed.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// A broken internal invariant: a bug in polyskel, never the user's fault.
class InternalError : public Error {
 public:
  using Error::Error;
};

namespace detail {
[[noreturn]] void throw_check_failure(const char* condition, const char* file, int line,
                                      const std::string& message);
}  // namespace detail

}  // namespace polyskel

/// Always-on invariant check: throws polyskel::InternalError with file, line and condition.
#define POLYSKEL_CHECK(cond, msg)                                                    \
  do {                                                                               \
    if (!(cond)) ::polyskel::detail::throw_check_failure(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
