// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace polyskel {

TerminalProgressBar::TerminalProgressBar() : enabled_(isatty(STDERR_FILENO) != 0) {}

TerminalProgressBar::~TerminalProgressBar() { finish(); }

ProgressCallback TerminalProgressBar::callback() {
  if (!enabled_) return {};
  return [this](const std::string& stage, double fraction) { update(stage, fraction); };
}

void TerminalProgressBar::update(const std::string& stage, double fraction) {
  if (!enabled_) return;
  const int permille = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000.0);
  // Redraw only when something visible changed: terminals are slow.
  if (permille / 5 == last_permille_ / 5 && stage == last_stage_) return;
  last_permille_ = permille;
  last_stage_ = stage;
  constexpr int kWidth = 30;
  const int filled = permille * kWidth / 1000;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r%-24.24s [%s] %5.1f%%", stage.c_str(), bar.c_str(), permille / 10.0);
  std::fflush(stderr);
  drawn_ = true;
}

void TerminalProgressBar::finish() {
  if (drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }
}

}  // namespace polyskel
