#include "certgrasp/io/wrench_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>
#include <string_view>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "io/input_bytes.hpp"
#include "io/text_scan.hpp"

namespace certgrasp {

namespace {

// `stream`: the size of the input is not known (see internal::LineReader).
WrenchSet<Exact> parse(std::istream& in, const std::string& name, const InputLimits& limits, bool stream) {
  WrenchSet<Exact> out;
  internal::LineReader lines(in, name, limits, stream);
  std::string line;
  std::vector<std::string_view> tok;
  std::size_t columns = 0;  // 6 or 7, decided by the first row
  int first_row = 0;
  while (lines.next(line)) {
    const int lineno = lines.line_number();
    std::string_view text = line;
    if (auto hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    internal::tokenize(text, tok);
    if (tok.empty()) continue;
    if (tok.size() != 6 && tok.size() != 7)
      throw FileError(name, lineno, "expected 6 numbers per wrench (or contact + 6), got " +
                                        std::to_string(tok.size()));
    if (columns == 0) {
      columns = tok.size();
      first_row = lineno;
    } else if (tok.size() != columns) {
      throw FileError(name, lineno, std::to_string(tok.size()) + " columns, but line " + std::to_string(first_row) +
                                        " has " + std::to_string(columns) +
                                        " (every row must be 6 numbers, or every row a contact index and 6 numbers)");
    }
    if (out.size() >= limits.wrenches)
      throw FileError(name, lineno, "more wrenches than " + internal::limit_text("wrenches", limits.wrenches));
    int contact = 0;
    std::size_t first = 0;
    try {
      if (tok.size() == 7) {
        const Exact c = parse_rational(tok[0], "contact", limits);
        if (c.get_den() != 1 || c < 0 || c > 1000000)
          throw FileError(name, lineno, "contact index must be a non-negative integer, got '" +
                                            internal::shown(tok[0]) + "'");
        contact = static_cast<int>(c.get_num().get_si());
        first = 1;
      }
      Wrench<Exact> w;
      for (int i = 0; i < 6; ++i)
        w[i] = parse_rational(tok[first + static_cast<std::size_t>(i)], "wrench component " + std::to_string(i + 1),
                              limits);
      out.add(w, contact);
    } catch (const InputError& e) {
      throw FileError(name, lineno, e.what());
    }
  }
  if (out.size() == 0) throw FileError(name, 0, "no wrenches in file");
  return out;
}

}  // namespace

WrenchSet<Exact> parse_wrenches(std::istream& in, const std::string& name, const InputLimits& limits) {
  return parse(in, name, limits, true);
}

WrenchSet<Exact> read_wrench_file(const std::string& path, const InputLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, "cannot open file");
  internal::check_file_size(path, limits.file_bytes);
  std::error_code ec;
  return parse(in, path, limits, !std::filesystem::is_regular_file(path, ec));
}

void write_wrenches(std::ostream& out, const WrenchSet<Exact>& w) {
  for (std::size_t k = 0; k < w.size(); ++k) {
    out << w.contact_of[k];
    for (int i = 0; i < 6; ++i) out << ' ' << to_string(w.wrenches[k][i]);
    out << '\n';
  }
}

}  // namespace certgrasp
