// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/io/labels_io.h"

#include <fmt/format.h>

#include <iterator>
#include <vector>

#include "io/detail/text_cursor.h"
#include "polyskel/core/atomic_file.h"

namespace polyskel::io {

namespace {
constexpr long kNumLabels = 6;  // +X, -X, +Y, -Y, +Z, -Z
}  // namespace

Eigen::VectorXi read_labels(const std::filesystem::path& path, int expected_count) {
  const std::string bytes = detail::read_file_bytes(path);
  detail::TextCursor cursor(bytes, path.string());
  std::vector<int> labels;
  labels.reserve(bytes.size() / 2);
  while (!cursor.at_end()) {
    const auto token = cursor.token("label");
    long label = -1;
    if (!detail::parse_long(token, label) || label < 0 || label >= kNumLabels)
      cursor.fail(fmt::format("label {} is '{}', not an integer in [0,5]", labels.size(),
                              detail::TextCursor::clip(token)));
    if (expected_count >= 0 && static_cast<long>(labels.size()) == expected_count)
      cursor.fail(fmt::format("more labels than the {} expected (one per triangle)", expected_count));
    labels.push_back(static_cast<int>(label));
  }
  if (labels.empty() && expected_count != 0) throw IoError(path.string(), "empty labelling file");
  if (expected_count >= 0 && static_cast<long>(labels.size()) != expected_count)
    throw IoError(path.string(), fmt::format("{} labels, expected {} (one per triangle)",
                                             labels.size(), expected_count));
  return Eigen::Map<const Eigen::VectorXi>(labels.data(), static_cast<Eigen::Index>(labels.size()));
}

void write_labels(const std::filesystem::path& path, const Eigen::VectorXi& labels) {
  for (Eigen::Index i = 0; i < labels.size(); ++i)
    if (labels[i] < 0 || labels[i] >= kNumLabels)
      throw InvalidInputError(fmt::format("{}: label {} is {}, not in [0,5]", path.string(), i, labels[i]));
  std::string buffer;
  buffer.reserve(static_cast<size_t>(labels.size()) * 2);
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    buffer += static_cast<char>('0' + labels[i]);
    buffer += '\n';
  }
  write_text_atomically(path, buffer);
}

}  // namespace polyskel::io
