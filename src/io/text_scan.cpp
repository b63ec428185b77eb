#include "io/text_scan.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace certgrasp::internal {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

void tokenize(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !is_blank(line[j])) ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
}

SplitLines split_lines(std::string_view text, bool strip_hash_comments) {
  SplitLines out;
  std::vector<std::string_view> tokens;
  std::vector<std::pair<int, std::size_t>> ends;  // line number, end of its tokens in out.tokens
  for_each_line(text, [&](int number, std::string_view line) {
    if (strip_hash_comments)
      if (auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    tokenize(line, tokens);
    if (!tokens.empty()) {
      out.tokens.insert(out.tokens.end(), tokens.begin(), tokens.end());
      ends.emplace_back(number, out.tokens.size());
    }
    return true;
  });
  out.lines.reserve(ends.size());
  std::size_t begin = 0;
  for (const auto& [number, end] : ends) {
    out.lines.push_back({number, std::span<const std::string_view>(out.tokens.data() + begin, end - begin)});
    begin = end;
  }
  return out;
}

bool is_number(std::string_view t) {
  if (t.empty()) return false;
  for (char c : t)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
          c == '+' || c == '-'))
      return false;
  std::string s(t);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

std::optional<long long> as_integer(std::string_view t) {
  std::string s(t);
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

std::optional<std::string> parse_double(std::string_view t, double& out) {
  std::string_view s = t;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const std::string l = lower(std::string(s));
  const std::string_view body = std::string_view(l).substr(!l.empty() && l[0] == '-' ? 1 : 0);
  if (body.substr(0, 3) == "nan") return quote_marked(t) + " is not a number (NaN)";
  if (body == "inf" || body == "infinity") return quote_marked(t) + " is infinite";
  for (char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
          c == '+' || c == '-'))
      return "malformed number " + quote_marked(t);
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ptr != s.data() + s.size() || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
    return "malformed number " + quote_marked(t);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves v untouched; strtod gives the nearest double (0 or a subnormal on
    // underflow, infinity on overflow).
    const std::string copy(s);
    char* end = nullptr;
    v = std::strtod(copy.c_str(), &end);
    if (end != copy.c_str() + copy.size()) return "malformed number " + quote_marked(t);
  }
  if (!std::isfinite(v)) return quote_marked(t) + " overflows a double";
  out = v;
  return std::nullopt;
}

std::string quote(std::string_view t) {
  std::string q(1, '\'');
  q.append(t.substr(0, 40));
  q += '\'';
  return q;
}

std::string quote_marked(std::string_view t) {
  std::string q(1, '\'');
  q.append(t.substr(0, 40));
  if (t.size() > 40) q += "...";
  q += '\'';
  return q;
}

}  // namespace certgrasp::internal
