#include "certgrasp/io/atomic_file.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

// Registry of temporary files in progress, read by remove_pending_temporary_files from a signal
// handler: fixed storage (no allocation), a slot's name is written before it is published.
// Slot states: 0 free, 1 being filled or emptied by its owner, 2 published.
struct PendingSlot {
  std::atomic<int> state{0};
  char name[kMaxTemporaryPath];
};
PendingSlot g_pending[kMaxPendingTemporaryFiles];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

int register_pending(const char* name) {
  const std::size_t len = std::strlen(name);
  if (len >= static_cast<std::size_t>(kMaxTemporaryPath)) return -1;
  for (int i = 0; i < kMaxPendingTemporaryFiles; ++i) {
    int expected = 0;
    if (g_pending[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_pending[i].name, name, len + 1);
      g_pending[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void unregister_pending(int slot) {
  if (slot >= 0) g_pending[slot].state.store(0);
}

// Blocks the signals that end a run (SIGINT, SIGTERM, SIGHUP) in this thread while alive.
class TerminationSignalsBlocked {
public:
  TerminationSignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~TerminationSignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  TerminationSignalsBlocked(const TerminationSignalsBlocked&) = delete;
  TerminationSignalsBlocked& operator=(const TerminationSignalsBlocked&) = delete;

private:
  sigset_t old_;
};

}  // namespace

void remove_pending_temporary_files() noexcept {
  for (auto& slot : g_pending)
    if (slot.state.load() == 2) unlink(slot.name);
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::string tmpl = path + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = -1, slot = -1;
  {
    const TerminationSignalsBlocked blocked;  // no signal between creation and registration
    fd = mkstemp(name.data());
    if (fd >= 0) slot = register_pending(name.data());
  }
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
    unregister_pending(slot);
    throw;
  }
  unregister_pending(slot);
}

}  // namespace certgrasp
