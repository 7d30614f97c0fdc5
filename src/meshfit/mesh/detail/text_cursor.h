#pragma once
//! \file
//! Private: a cursor over a text file in memory that splits it into whitespace-separated
//! tokens, tracks the 1-based line number, parses numbers with std::from_chars (locale
//! independent) and throws InvalidInputError("<source>:<line>: <problem>").

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "meshfit/core/error.h"

namespace meshfit::detail {

//! Outcome of parsing one token as a number.
enum class NumberStatus { ok, not_a_number, out_of_range };

//! Parses the whole token as a number of type T with std::from_chars (a leading '+' accepted;
//! for doubles also "inf" and "nan").
template <class T>
NumberStatus parse_number(std::string_view token, T& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc() || ptr != end || token.empty()) return NumberStatus::not_a_number;
  return NumberStatus::ok;
}

inline NumberStatus parse_double(std::string_view token, double& value) { return parse_number(token, value); }

template <class Int>
NumberStatus parse_integer(std::string_view token, Int& value) {
  return parse_number(token, value);
}

//! The token quoted for a message: at most 40 characters, unprintable bytes as \xNN.
inline std::string quote_token(std::string_view token) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string q = "'";
  for (std::size_t i = 0; i < token.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      q += static_cast<char>(c);
    } else {
      q += "\\x";
      q += hex[c >> 4];
      q += hex[c & 15];
    }
  }
  if (token.size() > 40) q += "...";
  return q + "'";
}

//! How a cursor treats comments and line ends.
struct CursorOptions {
  //! A comment runs from this character to the end of the line; '\n' means no comments.
  char comment = '\n';
  bool continuation = false;  //!< a backslash right before a line end joins the lines (OBJ)
};

class TextCursor {
 public:
  TextCursor(std::string_view data, std::string_view source, CursorOptions options = {})
      : data_(data), source_(source), options_(options) {}

  //! The next token on the current line; empty at the end of the line (or a comment).
  std::string_view token_in_line() {
    skip_blanks();
    return scan_token();
  }

  //! The next token, across line ends, blank lines and comments; empty at the end of the data.
  std::string_view token() {
    for (;;) {
      skip_blanks();
      if (pos_ == data_.size()) return {};
      const char c = data_[pos_];
      if (c == '\n') {
        ++pos_;
        ++line_;
      } else if (c == options_.comment) {
        skip_line();
      } else {
        return scan_token();
      }
    }
  }

  //! True when only blanks or a comment remain on the current line.
  bool at_line_end() {
    skip_blanks();
    return pos_ == data_.size() || data_[pos_] == '\n' || data_[pos_] == options_.comment;
  }

  //! Skips past the end of the current line (and its continuations).
  void skip_line() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_++];
      if (c == '\n') {
        ++line_;
        if (!(options_.continuation && ends_with_backslash(pos_ - 1))) return;
      }
    }
  }

  //! Skips blanks, then returns true when the data is exhausted.
  bool at_end() {
    skip_blanks();
    return pos_ == data_.size();
  }

  std::uint64_t line() const { return line_; }
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  std::string_view source() const { return source_; }

  //! Parses a double or throws "not a number: 'tok' (expected what)" / "number out of range ...".
  //! `what` is a string or a callable returning one, called only on failure (no allocation
  //! on the hot path).
  template <class What>
  double to_double(std::string_view token, const What& what) const {
    double v = 0;
    const NumberStatus s = parse_double(token, v);
    if (s != NumberStatus::ok) fail_number(token, describe(what), s);
    return v;
  }

  template <class Int, class What>
  Int to_integer(std::string_view token, const What& what) const {
    Int v = 0;
    const NumberStatus s = parse_integer(token, v);
    if (s != NumberStatus::ok) fail_number(token, describe(what), s);
    return v;
  }

  //! Throws InvalidInputError "<source>:<line>: <problem>".
  [[noreturn]] void fail(std::string_view problem) const { fail_at(line_, problem); }
  [[noreturn]] void fail_at(std::uint64_t line, std::string_view problem) const {
    throw InvalidInputError(std::string(source_) + ":" + std::to_string(line) + ": " + std::string(problem));
  }
  [[noreturn]] void fail_number(std::string_view token, std::string_view what, NumberStatus status) const {
    if (token.empty()) {
      fail("expected " + std::string(what) + (pos_ == data_.size() ? " but the file ends" : " but the line ends"));
    }
    if (status == NumberStatus::out_of_range) {
      fail("number out of range: " + quote_token(token) + " (" + std::string(what) + ")");
    }
    fail("not a number: " + quote_token(token) + " (expected " + std::string(what) + ")");
  }

 private:
  template <class What>
  static std::string describe(const What& what) {
    if constexpr (std::is_invocable_v<const What&>) {
      return what();
    } else {
      return std::string(what);
    }
  }

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

  bool ends_with_backslash(std::size_t newline) const {
    std::size_t i = newline;
    if (i > 0 && data_[i - 1] == '\r') --i;
    return i > 0 && data_[i - 1] == '\\';
  }

  void skip_blanks() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (is_blank(c)) {
        ++pos_;
      } else if (c == '\\' && options_.continuation && continuation_at(pos_)) {
        pos_ = data_.find('\n', pos_) + 1;
        ++line_;
      } else {
        return;
      }
    }
  }

  bool continuation_at(std::size_t i) const {
    ++i;
    if (i < data_.size() && data_[i] == '\r') ++i;
    return i < data_.size() && data_[i] == '\n';
  }

  std::string_view scan_token() {
    const std::size_t start = pos_;
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '\n' || is_blank(c) || c == options_.comment) break;
      ++pos_;
    }
    return data_.substr(start, pos_ - start);
  }

  std::string_view data_;
  std::string_view source_;
  CursorOptions options_;
  std::size_t pos_ = 0;
  std::uint64_t line_ = 1;
};

}  // namespace meshfit::detail
