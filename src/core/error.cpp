// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/error.h"

namespace polyskel {

namespace {
std::string io_message(const std::string& path, const std::string& what, std::optional<long> line) {
  std::string message;
  message.append(path);
  if (line) message.append(":").append(std::to_string(*line));
  message.append(": ").append(what);
  return message;
}
}  // namespace

IoError::IoError(const std::string& path, const std::string& what, std::optional<long> line)
    : Error(io_message(path, what, line)), path_(path), line_(line) {}

namespace detail {
void throw_check_failure(const char* condition, const char* file, int line,
                         const std::string& message) {
  throw InternalError(std::string("internal error at ") + file + ":" + std::to_string(line) +
                      ": check '" + condition + "' failed: " + message);
}
}  // namespace detail

}  // namespace polyskel
