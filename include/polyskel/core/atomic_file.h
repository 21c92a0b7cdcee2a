// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Atomic output: every file polyskel writes goes to a temporary file in the same folder and
/// is renamed over the target only once it is complete, so a failed run leaves no half file.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace polyskel {

/// Writes `path` atomically: `write` fills a stream on a temporary sibling file, which is
/// flushed and renamed to `path`. If `write` throws, the temporary file is removed and the
/// exception propagates. @throws IoError when the file cannot be created or renamed.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary = false);

/// Same for a string payload.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace polyskel
