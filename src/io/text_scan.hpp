#pragma once
// Line and token scanning shared by the text readers (OFF, OBJ, STL, PLY, XYZ): they locate
// records for error messages and check values before CGAL parses (internal to the library).

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace certgrasp::internal {

/// `s` in ASCII lower case.
std::string lower(std::string s);

/// Whitespace inside a line: space, \t, \r, \v, \f.
bool is_blank(char c);

/// The whitespace-separated tokens of one line (into `tokens`, cleared first).
void tokenize(std::string_view line, std::vector<std::string_view>& tokens);

/// Calls f(line_number, line) for every line of `text` (without the '\n'), 1-based, until f
/// returns false.
template <class F>
void for_each_line(std::string_view text, F&& f) {
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    if (!f(number, text.substr(pos, end - pos))) return;
    pos = end + 1;
  }
}

/// A line with at least one token.
struct Line {
  int number;                                  ///< 1-based
  std::span<const std::string_view> tokens;    ///< after removing '#' comments (when asked)
};

/// The lines of a text that hold a token (blank lines are left out, numbers are kept). The
/// tokens of all lines are kept in one array (a million-line mesh needs no allocation per line);
/// the lines' spans point into it, so the object can be moved but not copied.
struct SplitLines {
  SplitLines() = default;
  SplitLines(SplitLines&&) = default;
  SplitLines& operator=(SplitLines&&) = default;
  SplitLines(const SplitLines&) = delete;
  SplitLines& operator=(const SplitLines&) = delete;
  std::vector<std::string_view> tokens;
  std::vector<Line> lines;
};

/// The lines of `text` that hold a token.
SplitLines split_lines(std::string_view text, bool strip_hash_comments);

/// True when `t` is a finite decimal number (digits, '.', 'e', signs only; strtod).
bool is_number(std::string_view t);

/// `t` as a decimal long long (strtoll), or nothing.
std::optional<long long> as_integer(std::string_view t);

/// A decimal number as the nearest double, into `out`. Returns the error text (malformed, NaN,
/// infinite, overflow), or nothing on success.
std::optional<std::string> parse_double(std::string_view t, double& out);

/// 't' quoted, cut to its first 40 characters (mesh messages).
std::string quote(std::string_view t);

/// 't' quoted, cut to its first 40 characters followed by "..." when cut (point-cloud messages).
std::string quote_marked(std::string_view t);

}  // namespace certgrasp::internal
