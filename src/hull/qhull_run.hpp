#pragma once
// Shared by the float and the filtered hull engines: one reentrant qhull run that owns its qhT
// and an in-memory stream for qhull's messages (the library never prints), and the reading of
// qhull's error text.

#include <libqhull_r/qhull_ra.h>  // declares its functions extern "C" itself

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp::internal {

/// An in-memory FILE* for qhull's messages (open_memstream), closed on scope exit.
class MessageStream {
public:
  MessageStream() : file_(open_memstream(&buffer_, &size_)) {
    if (!file_) throw HullError("float hull: cannot open an in-memory stream for qhull messages");
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  ~MessageStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  FILE* file() const { return file_; }
  /// Everything written so far.
  std::string text() {
    std::fflush(file_);
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

/// The line of qhull's output that states the error: the first line carrying an error code
/// QH6xxx (qhull's error range), else the first line mentioning "error", else the first
/// non-empty line. Warnings (QH7xxx) may precede it.
inline std::string first_error_line(const std::string& text) {
  std::vector<std::string_view> lines;
  std::string_view rest(text);
  while (!rest.empty()) {
    auto nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
    if (!line.empty()) lines.push_back(line);
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  for (auto l : lines)
    if (l.size() >= 6 && l.substr(0, 3) == "QH6") return std::string(l);
  for (auto l : lines)
    if (l.find("error") != std::string_view::npos) return std::string(l);
  if (!lines.empty()) return std::string(lines.front());
  return "no message";
}

/// qhull's "the input is lower-dimensional" errors: QH6154 (initial simplex is flat) and
/// QH6214 (not enough points for an initial simplex).
inline bool is_flat_error(const std::string& text) {
  return text.find("QH6154") != std::string::npos || text.find("QH6214") != std::string::npos ||
         text.find("simplex is flat") != std::string::npos;  // "Initial simplex is flat"
}

/// Owns a qhT for one run; frees all of qhull's memory on scope exit (also after an error).
class QhullRun {
public:
  explicit QhullRun(FILE* errfile) { qh_zero(&qh_, errfile); }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  ~QhullRun() {
    int curlong = 0, totlong = 0;
    qh_freeqhull(&qh_, !qh_ALL);
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  qhT* get() { return &qh_; }

private:
  qhT qh_;
};

}  // namespace certgrasp::internal
