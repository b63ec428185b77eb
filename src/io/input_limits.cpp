#include "certgrasp/io/input_limits.hpp"

#include <filesystem>
#include <system_error>

#include "certgrasp/errors.hpp"

namespace certgrasp::limits {

void check_file_size(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return;
  if (size > kMaxFileBytes)
    throw FileError(path, 0, "the file has " + std::to_string(size) + " bytes, more than the limit of " +
                                 std::to_string(kMaxFileBytes) + " (certgrasp::limits::kMaxFileBytes)");
}

}  // namespace certgrasp::limits
