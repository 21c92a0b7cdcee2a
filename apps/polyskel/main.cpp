// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel: one program, subcommands. main() only parses, configures logging and threads,
// dispatches, and maps exceptions to exit codes:
//   0 success, 1 usage error, 2 bad input or I/O, 3 algorithm failure, 4 internal error.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <memory>
#include <optional>

#include "command.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/core/parallel.h"

namespace polyskel::cli {

namespace {
CommandBody* pending_body = nullptr;
std::vector<std::unique_ptr<CommandBody>> bodies;
}  // namespace

void set_command_body(CLI::App* command, CommandBody body) {
  bodies.push_back(std::make_unique<CommandBody>(std::move(body)));
  CommandBody* stored = bodies.back().get();
  command->callback([stored] { pending_body = stored; });
}

}  // namespace polyskel::cli

int main(int argc, char** argv) {
  using namespace polyskel;
  cli::GlobalOptions global;
  CLI::App app{"polyskel: PolyCubes, curve-skeletons and pose registration "
               "(after M. Livesu's PhD thesis)"};
  app.set_version_flag("--version", "polyskel 0.1.0");
  app.require_subcommand(1);
  app.fallthrough();
  app.add_option("--threads", global.threads, "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("-v,--verbose", global.verbosity, "more log output on stderr (repeatable)");
  app.add_flag("-q,--quiet", global.quiet, "only errors on stderr");

  cli::register_info(app, global);
  cli::register_check(app, global);
  cli::register_polycube(app, global);
  cli::register_skeleton(app, global);
  cli::register_register(app, global);
  cli::register_render(app, global);
  cli::register_view(app, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  set_log_level(global.quiet ? spdlog::level::err
                : global.verbosity >= 3 ? spdlog::level::trace
                : global.verbosity >= 2 ? spdlog::level::debug
                : global.verbosity == 1 ? spdlog::level::info
                                        : spdlog::level::warn);
  ThreadLimit thread_limit(global.threads);
  if (cli::pending_body == nullptr) return 0;
  try {
    return (*cli::pending_body)();
  } catch (const InvalidInputError& e) {
    std::fprintf(stderr, "polyskel: error: %s\n", e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "polyskel: error: %s\n", e.what());
    return 2;
  } catch (const TopologyError& e) {
    std::fprintf(stderr, "polyskel: error: %s\n", e.what());
    return 2;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "polyskel: error: solver failed: %s\n", e.what());
    return 3;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "polyskel: %s (please report this bug)\n", e.what());
    return 4;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "polyskel: error: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "polyskel: error: %s\n", e.what());
    return 4;
  }
}
