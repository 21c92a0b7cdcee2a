// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Thread-count control. Every parallel algorithm in polyskel is deterministic: results do
/// not depend on the number of threads (reductions are ordered, no racing writes).

#include <memory>

namespace polyskel {

/// Limits TBB to n threads while the returned handle lives (n <= 0: all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int n_threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Number of threads TBB may currently use.
int max_threads();

}  // namespace polyskel
