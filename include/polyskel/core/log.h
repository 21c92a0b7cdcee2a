// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The library logs through one spdlog logger writing to stderr; it never prints to stdout.

#include <spdlog/spdlog.h>

namespace polyskel {

/// The library-wide logger ("polyskel", stderr, level warn unless the CLI raises it).
spdlog::logger& logger();

/// Sets the level of logger(): spdlog::level::{trace,debug,info,warn,err,off}.
void set_log_level(spdlog::level::level_enum level);

}  // namespace polyskel
