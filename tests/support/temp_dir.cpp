#include "support/temp_dir.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace certgrasp::test_support {

namespace fs = std::filesystem;

TempDirectory::TempDirectory(const std::string& prefix) {
  const std::string pattern = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (::mkdtemp(name.data()) == nullptr)
    throw std::runtime_error("cannot create a temporary directory " + pattern + ": " +
                             std::error_code(errno, std::generic_category()).message());
  path_ = name.data();
}

TempDirectory::~TempDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string TempDirectory::file(const std::string& name) const { return (path_ / name).string(); }

std::string TempDirectory::write(const std::string& name, const std::string& content) const {
  const std::string p = file(name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

}  // namespace certgrasp::test_support
