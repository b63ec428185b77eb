#include "certgrasp/io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::string tmpl = path + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = mkstemp(name.data());
  if (fd < 0) throw FileError(path, 0, "cannot create a temporary file next to the output");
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
