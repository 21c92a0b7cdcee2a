// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Progress reporting for long stages. The library calls a ProgressCallback; the CLI
/// turns it into a bar on stderr when stderr is a terminal, and into nothing otherwise.

#include <functional>
#include <string>

namespace polyskel {

/// Called with a stage name and the completed fraction in [0, 1].
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

/// Invokes callback if set; the convenience every algorithm uses.
inline void report_progress(const ProgressCallback& callback, const std::string& stage,
                            double fraction) {
  if (callback) callback(stage, fraction);
}

/// A text progress bar on stderr, drawn only when stderr is a terminal.
class TerminalProgressBar {
 public:
  TerminalProgressBar();
  ~TerminalProgressBar();
  TerminalProgressBar(const TerminalProgressBar&) = delete;
  TerminalProgressBar& operator=(const TerminalProgressBar&) = delete;

  /// A callback bound to this bar (no-op when stderr is not a terminal).
  [[nodiscard]] ProgressCallback callback();
  void update(const std::string& stage, double fraction);
  void finish();

 private:
  bool enabled_ = false;
  bool drawn_ = false;
  int last_permille_ = -1;
  std::string last_stage_;
};

}  // namespace polyskel
