#pragma once
// Shared by the float and the filtered hull engines: one reentrant qhull run that owns its qhT
// and an in-memory stream for qhull's messages (the library never prints), and the reading of
// qhull's error text.
//
// Cancellation: qhull has no callback, but with option 'TF1' it reports its progress on its
// message stream after every point it adds. For a run with a cancellation token the stream is a
// custom one (fopencookie) whose write function, on such a report, looks at the token and, when
// a stop was requested, sets qhull's own 'TAn' limit (qh->STOPadd) so that qhull stops adding
// points and returns; the caller then throws Cancelled. The reports change nothing in qhull's
// computation and are not kept in the message text.

#include <libqhull_r/qhull_ra.h>  // declares its functions extern "C" itself

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/run_control.hpp"

namespace certgrasp::internal {

/// An in-memory FILE* for qhull's messages, closed on scope exit: open_memstream, or with a
/// cancellation token a stream that also stops the qhull run (see the top of this file).
class MessageStream {
public:
  explicit MessageStream(const RunControl& control = {}) {
    if (control.token) {
      token_ = *control.token;
      cookie_io_functions_t io{};
      io.write = &MessageStream::write;
      file_ = fopencookie(this, "w", io);
      if (file_) std::setvbuf(file_, nullptr, _IONBF, 0);
    } else {
      file_ = open_memstream(&buffer_, &size_);
    }
    if (!file_) throw HullError("float hull: cannot open an in-memory stream for qhull messages");
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  ~MessageStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  FILE* file() const { return file_; }
  /// The qhull options that make the stream see qhull's progress: "" without a token.
  const char* options() const { return token_ ? " TF1" : ""; }
  /// The run to stop when the token asks (set before qh_new_qhull).
  void watch(qhT* qh) { qh_ = qh; }
  /// Everything written so far (without the progress reports).
  std::string text() {
    std::fflush(file_);
    if (token_) return cookie_text_;
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

private:
  static ssize_t write(void* cookie, const char* data, std::size_t size) {
    auto* self = static_cast<MessageStream*>(cookie);
    const std::string_view chunk(data, size);
    if (chunk.starts_with("\nAt ") && chunk.find("qhull has created") != std::string_view::npos) {
      if (self->qh_ && self->token_->stop_requested()) self->qh_->STOPadd = 1;  // stop before the next point
    } else {
      self->cookie_text_.append(chunk);
    }
    return static_cast<ssize_t>(size);
  }

  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
  std::optional<CancellationToken> token_;
  qhT* qh_ = nullptr;
  std::string cookie_text_;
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
