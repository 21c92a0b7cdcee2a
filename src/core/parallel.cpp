// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/parallel.h"

#include <tbb/global_control.h>

#include <optional>

namespace polyskel {

struct ThreadLimit::Impl {
  std::optional<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int n_threads) : impl_(std::make_unique<Impl>()) {
  if (n_threads > 0)
    impl_->control.emplace(tbb::global_control::max_allowed_parallelism,
                           static_cast<size_t>(n_threads));
}

ThreadLimit::~ThreadLimit() = default;

int max_threads() {
  return static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

}  // namespace polyskel
