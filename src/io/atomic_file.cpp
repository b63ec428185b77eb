#include "certgrasp/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

// The process umask, read without changing it (umask(2) can only be read by setting it, which
// would race with other threads creating files).
mode_t current_umask() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  }
  return 022;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::string tmpl = path + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = mkstemp(name.data());
  if (fd < 0) throw FileError(path, 0, "cannot create a temporary file next to the output");
  // mkstemp creates the file with mode 0600; give it what a plain open would: 0666 & ~umask.
  fchmod(fd, 0666 & ~current_umask());
  close(fd);
  const std::string tmp(name.data());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw FileError(path, 0, "cannot open the temporary output file");
      write(out);
      out.flush();
      if (!out) throw FileError(path, 0, "write failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw FileError(path, 0, "cannot rename the temporary file onto the output");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

}  // namespace certgrasp
