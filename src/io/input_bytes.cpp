#include "io/input_bytes.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <system_error>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"

namespace certgrasp::internal {

std::string read_input_file(const std::string& path, std::string_view kind) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw FileError(path, 0, "no such file");
  if (std::filesystem::is_directory(status))
    throw FileError(path, 0, "is a directory, not a " + std::string(kind) + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  limits::check_file_size(path);
  return read_input_stream(in, path);
}

std::string read_input_stream(std::istream& in, const std::string& name) {
  // In chunks, so that an endless source (/dev/zero, a pipe) stops at the limit.
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::string bytes;
  while (in) {
    const std::size_t have = bytes.size();
    bytes.resize(have + kChunk);
    in.read(bytes.data() + have, static_cast<std::streamsize>(kChunk));
    bytes.resize(have + static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > limits::kMaxFileBytes)
      throw FileError(name, 0, "the input holds more than the limit of " + std::to_string(limits::kMaxFileBytes) +
                                   " bytes (certgrasp::limits::kMaxFileBytes)");
  }
  if (in.bad()) throw FileError(name, 0, "cannot read the file");
  return bytes;
}

}  // namespace certgrasp::internal
