// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace polyskel {

spdlog::logger& logger() {
  static std::shared_ptr<spdlog::logger> instance = [] {
    auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    auto created = std::make_shared<spdlog::logger>("polyskel", sink);
    created->set_pattern("[%T.%e] [%^%l%$] %v");
    created->set_level(spdlog::level::warn);
    return created;
  }();
  return *instance;
}

void set_log_level(spdlog::level::level_enum level) { logger().set_level(level); }

}  // namespace polyskel
