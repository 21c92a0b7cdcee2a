// SPDX-License-Identifier: GPL-3.0-or-later
// Placeholder: the 'polycube' subcommand is not registered until its module lands.
#include "command.h"

namespace polyskel::cli {
void register_polycube(CLI::App& /*app*/, const GlobalOptions& /*global*/) {}
}  // namespace polyskel::cli
