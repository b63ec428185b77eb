#pragma once
// Scratch directories for tests: created fresh under the system temporary directory ($TMPDIR,
// else /tmp) and removed with everything in them at the end of the test, so that no test leaves
// files behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace certgrasp::test_support {

/// A fresh directory <temp>/<prefix>-XXXXXX (mkdtemp), removed with its contents on destruction.
class TempDirectory {
public:
  /// Throws std::runtime_error when the directory cannot be created.
  explicit TempDirectory(const std::string& prefix = "certgrasp-test");
  ~TempDirectory();
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// path() / name, as a string.
  std::string file(const std::string& name) const;
  /// Writes `content` byte for byte to file(name) and returns that path.
  std::string write(const std::string& name, const std::string& content) const;

private:
  std::filesystem::path path_;
};

/// A GoogleTest fixture with a fresh scratch directory dir_ for every test, removed after it.
class TempDirTest : public ::testing::Test {
protected:
  /// dir_ / name, as a string.
  std::string path(const std::string& name) const { return scratch_.file(name); }
  /// Writes `content` byte for byte to path(name) and returns that path.
  std::string write(const std::string& name, const std::string& content) const {
    return scratch_.write(name, content);
  }

private:
  TempDirectory scratch_;

protected:
  const std::filesystem::path dir_ = scratch_.path();
};

}  // namespace certgrasp::test_support
