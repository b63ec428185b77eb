#pragma once
// A reader on the far end of a FIFO, for tests that write to one: reads everything written
// until the last writer closes it, in a thread of its own.

#include <string>
#include <thread>

namespace certgrasp::test_support {

class FifoReader {
public:
  /// Starts reading the FIFO at `path` (which must exist).
  explicit FifoReader(std::string path);
  /// Joins the reader (see finish).
  ~FifoReader();
  FifoReader(const FifoReader&) = delete;
  FifoReader& operator=(const FifoReader&) = delete;

  /// Everything read. When no writer ever opened the FIFO, the reader is released by opening
  /// and closing it here, and "" is returned.
  std::string finish();

private:
  std::string path_;
  std::string received_;
  std::thread thread_;
};

}  // namespace certgrasp::test_support
