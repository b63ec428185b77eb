#include "io/input_bytes.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <system_error>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp::internal {

namespace {

std::string too_large(std::uintmax_t max_bytes, bool stream) {
  return "the input holds more bytes than " + limit_text(stream ? "stream_bytes" : "file_bytes", max_bytes);
}

std::string nul_at(std::size_t column) {
  return "a NUL byte (\\0) at column " + std::to_string(column) + ": not a text file";
}

std::string line_too_long(const InputLimits& limits) {
  return "the line has more bytes than " + limit_text("line_bytes", limits.line_bytes);
}

}  // namespace

std::string read_input_file(const std::string& path, std::string_view kind, const InputLimits& limits,
                            bool text_head) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw FileError(path, 0, "no such file");
  if (std::filesystem::is_directory(status))
    throw FileError(path, 0, "is a directory, not a " + std::string(kind) + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  check_file_size(path, limits.file_bytes);
  const bool regular = std::filesystem::is_regular_file(status);
  return read_input_stream(in, path, limits, !regular, text_head);
}

std::string read_input_stream(std::istream& in, const std::string& name, const InputLimits& limits, bool stream,
                              bool text_head) {
  const std::uintmax_t max_bytes = stream ? limits.stream_bytes : limits.file_bytes;
  // In chunks kept apart and joined once at the end: an endless source (/dev/zero, a pipe)
  // stops at the limit holding at most that many bytes (a growing string would copy itself
  // on every doubling, holding up to three times as much).
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::vector<std::string> chunks;
  std::uintmax_t total = 0;
  while (in) {
    std::string chunk(kChunk, '\0');
    in.read(chunk.data(), static_cast<std::streamsize>(kChunk));
    chunk.resize(static_cast<std::size_t>(in.gcount()));
    total += chunk.size();
    if (total > max_bytes) throw FileError(name, 0, too_large(max_bytes, stream));
    if (text_head && chunks.empty()) {
      const std::string_view head = skip_bom(chunk);
      check_text_lines(name, head.substr(0, std::min(head.find('\n'), head.size())), limits);
    }
    if (!chunk.empty()) chunks.push_back(std::move(chunk));
  }
  if (in.bad()) throw FileError(name, 0, "cannot read the file");
  if (chunks.size() == 1) return std::move(chunks.front());
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(total));
  for (std::string& c : chunks) {
    bytes += c;
    std::string().swap(c);
  }
  return bytes;
}

LineReader::LineReader(std::istream& in, std::string name, const InputLimits& limits, bool stream)
    : in_(in), name_(std::move(name)), limits_(limits), stream_(stream) {}

bool LineReader::next(std::string& line) {
  line.clear();
  std::streambuf* buf = in_.rdbuf();
  bool any = false;
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) break;
    if (!any) {
      any = true;
      ++number_;
    }
    const std::uintmax_t max = stream_ ? limits_.stream_bytes : limits_.file_bytes;
    if (++bytes_ > max) throw FileError(name_, number_, too_large(max, stream_));
    if (c == '\n') break;
    if (c == 0) throw FileError(name_, number_, nul_at(line.size() + 1));
    if (line.size() >= limits_.line_bytes) throw FileError(name_, number_, line_too_long(limits_));
    line += static_cast<char>(c);
  }
  if (!any) return false;
  if (number_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

std::string_view skip_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

void check_text_lines(const std::string& name, std::string_view text, const InputLimits& limits, int first_line) {
  for (std::size_t start = 0, number = static_cast<std::size_t>(first_line);; ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    const int n = static_cast<int>(number);
    if (const auto z = line.find('\0'); z != std::string_view::npos) throw FileError(name, n, nul_at(z + 1));
    if (line.size() > limits.line_bytes) throw FileError(name, n, line_too_long(limits));
    if (end == text.size()) return;
    start = end + 1;
  }
}

}  // namespace certgrasp::internal
