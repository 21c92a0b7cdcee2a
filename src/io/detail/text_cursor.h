// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Private parsing helpers shared by the readers: the whole file in memory, a token cursor
/// that tracks line numbers for error messages, and a bounds-checked binary cursor.
/// Numbers go through std::from_chars (no locale, no iostream): reading a 100K-face mesh is
/// dominated by the copy into memory, not by parsing.

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "polyskel/core/error.h"

namespace polyskel::io::detail {

/// Whole file as bytes. @throws IoError when missing, a folder, or unreadable.
std::string read_file_bytes(const std::filesystem::path& path);

/// Lower-case extension with the dot (".obj"), empty if none.
std::string lower_extension(const std::filesystem::path& path);

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Parses a whole token as a finite double; false on garbage, NaN or Inf.
bool parse_double(std::string_view token, double& value, bool& finite);

/// Parses a whole token as a (possibly signed) integer.
bool parse_long(std::string_view token, long& value);

/// A cursor over text: tokens separated by blanks and newlines, `comment` to end of line
/// skipped. Every error names the path and the line of the token being read.
class TextCursor {
 public:
  /// `first_line` numbers the first line of `text` (when it starts inside a file).
  TextCursor(std::string_view text, std::string path, char comment = '#', long first_line = 1)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()),
        path_(std::move(path)), comment_(comment), line_(first_line) {}

  /// Skips blanks, newlines and comments; true when nothing but those remains.
  bool at_end() {
    skip_space(true);
    return p_ == end_;
  }

  /// True when the current line holds another token (skips blanks and a trailing comment).
  bool line_has_more() {
    skip_space(false);
    return p_ != end_ && *p_ != '\n';
  }

  /// Next token, crossing lines. @throws IoError at the end of the file, naming `what`.
  std::string_view token(std::string_view what) {
    if (at_end()) fail("unexpected end of file (truncated?): expected " + std::string(what));
    return raw_token();
  }

  /// Next token on the current line; empty when the line has no more.
  std::string_view token_on_line() { return line_has_more() ? raw_token() : std::string_view{}; }

  /// Skips past the next newline.
  void skip_line() {
    const void* newline = std::memchr(p_, '\n', static_cast<size_t>(end_ - p_));
    p_ = newline ? static_cast<const char*>(newline) + 1 : end_;
    if (newline) ++line_;
  }

  double real(std::string_view what) { return to_real(token(what), what); }
  long integer(std::string_view what) { return to_integer(token(what), what); }

  double to_real(std::string_view token, std::string_view what) const {
    double value = 0.0;
    bool finite = true;
    if (!parse_double(token, value, finite))
      fail("expected a number (" + std::string(what) + "), found '" + clip(token) + "'");
    if (!finite) fail("non-finite value '" + clip(token) + "' (" + std::string(what) + ")");
    return value;
  }

  long to_integer(std::string_view token, std::string_view what) const {
    long value = 0;
    if (!parse_long(token, value))
      fail("expected an integer (" + std::string(what) + "), found '" + clip(token) + "'");
    return value;
  }

  [[nodiscard]] long line() const { return line_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] bool exhausted() const { return p_ == end_; }
  /// Bytes consumed so far.
  [[nodiscard]] size_t position() const { return static_cast<size_t>(p_ - begin_); }

  /// Throws IoError at the current line; at the end of a file that ends with a newline, the
  /// current line is the (non-existent) one after it, so the last real line is named.
  [[noreturn]] void fail(const std::string& message) const {
    const bool past_last_newline = p_ == end_ && p_ != begin_ && p_[-1] == '\n' && line_ > 1;
    throw IoError(path_, message, past_last_newline ? line_ - 1 : line_);
  }

  static std::string clip(std::string_view token) {
    return token.size() <= 40 ? std::string(token) : std::string(token.substr(0, 40)) + "...";
  }

 private:
  void skip_space(bool cross_lines) {
    while (p_ != end_) {
      const char c = *p_;
      if (is_blank(c)) {
        ++p_;
      } else if (c == comment_) {
        while (p_ != end_ && *p_ != '\n') ++p_;
      } else if (c == '\n' && cross_lines) {
        ++p_;
        ++line_;
      } else {
        return;
      }
    }
  }

  std::string_view raw_token() {
    const char* begin = p_;
    while (p_ != end_ && !is_blank(*p_) && *p_ != '\n' && *p_ != comment_) ++p_;
    return {begin, static_cast<size_t>(p_ - begin)};
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  std::string path_;
  char comment_;
  long line_;
};

/// Bounds-checked reader of binary data with a chosen byte order.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, size_t offset, std::string path, bool big_endian)
      : data_(bytes), pos_(offset), path_(std::move(path)), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  template <typename T>
  T read(std::string_view what) {
    if (data_.size() - pos_ < sizeof(T))
      throw IoError(path_, "truncated binary data: file ends while reading " + std::string(what));
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (swap_ && sizeof(T) > 1) value = byteswap(value);
    return value;
  }

  [[nodiscard]] size_t remaining() const { return data_.size() - pos_; }
  [[nodiscard]] size_t position() const { return pos_; }

 private:
  template <typename T>
  static T byteswap(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  std::string_view data_;
  size_t pos_;
  std::string path_;
  bool swap_;
};

/// Appends the fan triangulation (0,k,k+1) of a polygon to `triangles`.
inline void append_fan(std::vector<int>& triangles, const int* polygon, size_t n) {
  for (size_t k = 1; k + 1 < n; ++k) {
    triangles.push_back(polygon[0]);
    triangles.push_back(polygon[k]);
    triangles.push_back(polygon[k + 1]);
  }
}

}  // namespace polyskel::io::detail
