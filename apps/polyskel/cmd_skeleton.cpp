// SPDX-License-Identifier: GPL-3.0-or-later
// Placeholder: the 'skeleton' subcommand is not registered until its module lands.
#include "command.h"

namespace polyskel::cli {
void register_skeleton(CLI::App& /*app*/, const GlobalOptions& /*global*/) {}
}  // namespace polyskel::cli
