// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// What every subcommand shares: its registration signature, the global options, the JSON
/// report printer and the progress bar. Each subcommand lives in its own cmd_<name>.cpp and
/// calls one library pipeline; no algorithm logic lives in the app.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>

#include "polyskel/core/progress.h"
#include "polyskel/core/types.h"

namespace polyskel::cli {

/// Options every subcommand sees (set by main before dispatch).
struct GlobalOptions {
  int threads = 0;      ///< --threads N (0: all cores)
  int verbosity = 0;    ///< -v (repeatable)
  bool quiet = false;   ///< -q
};

/// A subcommand body. Returns the process exit code; throws polyskel errors for failures.
using CommandBody = std::function<int()>;

/// Each cmd_<name>.cpp defines one of these; main() calls them all.
void register_info(CLI::App& app, const GlobalOptions& global);
void register_check(CLI::App& app, const GlobalOptions& global);
void register_polycube(CLI::App& app, const GlobalOptions& global);
void register_skeleton(CLI::App& app, const GlobalOptions& global);
void register_register(CLI::App& app, const GlobalOptions& global);
void register_render(CLI::App& app, const GlobalOptions& global);
void register_view(CLI::App& app, const GlobalOptions& global);

/// Attaches `body` as the callback of `command`; main runs it after parsing.
void set_command_body(CLI::App* command, CommandBody body);

/// Prints a report: JSON on stdout when `as_json`, otherwise `text` (already formatted).
void print_report(bool as_json, const nlohmann::json& report, const std::string& text);

/// Reads any supported mesh; requires triangles unless `allow_points`.
TriMesh read_input_mesh(const std::filesystem::path& path, bool allow_points = false);

/// Creates the output folder (and parents) if needed. @throws IoError when it cannot.
void ensure_output_folder(const std::filesystem::path& folder);

/// The progress callback for this run (a bar on a terminal, nothing otherwise).
ProgressCallback progress_callback();

}  // namespace polyskel::cli
