#pragma once
// Checks shared by the mesh and point-cloud reader tests: a file reader and a stream reader
// given the same bytes throw the same typed error; a reader reads a FIFO (which can be read only
// once).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>

#include "certgrasp/errors.hpp"

namespace certgrasp {

/// Expects read_file() (reading the file `file`) and read_stream() (reading the same bytes from
/// a stream named "the-stream") to throw FileError with the same line and the same reason.
template <class ReadFile, class ReadStream>
void expect_same_file_error(const std::string& file, ReadFile read_file, ReadStream read_stream) {
  int file_line = -1;
  std::string file_reason;
  try {
    read_file();
    ADD_FAILURE() << "the file was accepted";
  } catch (const FileError& e) {
    file_line = e.line();
    file_reason = std::string(e.what()).substr(file.size());
  }
  try {
    read_stream();
    ADD_FAILURE() << "the stream was accepted";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), "the-stream");
    EXPECT_EQ(e.line(), file_line);
    EXPECT_EQ(std::string(e.what()).substr(std::string("the-stream").size()), file_reason);
  }
}

/// Creates the FIFO `fifo`, writes `bytes` into it from another thread and returns read(fifo)
/// (a default value, with a test failure, when it throws). Removes the FIFO.
template <class Result, class Read>
Result read_through_fifo(const std::string& fifo, const std::string& bytes, Read read) {
  Result r{};
  if (::mkfifo(fifo.c_str(), 0600) != 0) {
    ADD_FAILURE() << "cannot create the FIFO " << fifo;
    return r;
  }
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << bytes; });
  try {
    r = read(fifo);
  } catch (const Error& e) {
    ADD_FAILURE() << e.what();
    // Let the writer finish if the reader never opened the FIFO.
    const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    writer.join();
    ::close(fd);
  }
  if (writer.joinable()) writer.join();
  std::filesystem::remove(fifo);
  return r;
}

}  // namespace certgrasp
