#include "support/fifo_reader.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <utility>

namespace certgrasp::test_support {

FifoReader::FifoReader(std::string path) : path_(std::move(path)) {
  thread_ = std::thread([this] {
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    received_ = s.str();
  });
}

FifoReader::~FifoReader() { finish(); }

std::string FifoReader::finish() {
  if (thread_.joinable()) {
    // A writer of our own, at once closed: ends a reader still waiting (fails harmlessly with
    // ENXIO when the reader is gone already).
    const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    thread_.join();
  }
  return received_;
}

}  // namespace certgrasp::test_support
