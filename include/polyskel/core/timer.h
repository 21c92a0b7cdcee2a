// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Wall-clock stopwatch and an ordered record of per-stage timings for reports.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace polyskel {

class Timer {
 public:
  Timer() : start_(Clock::now()) {}
  void reset() { start_ = Clock::now(); }
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

/// Stage name -> seconds, in the order the stages ran.
using StageTimes = std::vector<std::pair<std::string, double>>;

}  // namespace polyskel
