#include "certgrasp/io/wrench_file.hpp"

#include <fstream>
#include <sstream>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"

namespace certgrasp {

WrenchSet<Exact> parse_wrenches(std::istream& in, const std::string& name) {
  WrenchSet<Exact> out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::vector<std::string> tok;
    for (std::string t; fields >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    if (tok.size() != 6 && tok.size() != 7)
      throw FileError(name, lineno, "expected 6 numbers per wrench (or contact + 6), got " +
                                        std::to_string(tok.size()));
    int contact = 0;
    std::size_t first = 0;
    if (tok.size() == 7) {
      Exact c;
      try {
        c = parse_rational(tok[0], "contact");
      } catch (const InputError& e) {
        throw FileError(name, lineno, e.what());
      }
      if (c.get_den() != 1 || c < 0 || c > 1000000)
        throw FileError(name, lineno, "contact index must be a non-negative integer, got '" + tok[0] + "'");
      contact = static_cast<int>(c.get_num().get_si());
      first = 1;
    }
    Wrench<Exact> w;
    for (int i = 0; i < 6; ++i) {
      try {
        w[i] = parse_rational(tok[first + i], "wrench component " + std::to_string(i + 1));
      } catch (const InputError& e) {
        throw FileError(name, lineno, e.what());
      }
    }
    if (out.size() >= limits::kMaxWrenches)
      throw FileError(name, lineno, "more than " + std::to_string(limits::kMaxWrenches) +
                                        " wrenches (certgrasp::limits::kMaxWrenches)");
    out.add(w, contact);
  }
  if (in.bad()) throw FileError(name, lineno, "read error");
  if (out.size() == 0) throw FileError(name, 0, "no wrenches in file");
  return out;
}

WrenchSet<Exact> read_wrench_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, 0, "cannot open file");
  limits::check_file_size(path);
  return parse_wrenches(in, path);
}

void write_wrenches(std::ostream& out, const WrenchSet<Exact>& w) {
  for (std::size_t k = 0; k < w.size(); ++k) {
    out << w.contact_of[k];
    for (int i = 0; i < 6; ++i) out << ' ' << to_string(w.wrenches[k][i]);
    out << '\n';
  }
}

}  // namespace certgrasp
