#include "certgrasp/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/output_path.hpp"
#include "io/temporary_file.hpp"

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

// A temporary file <target>.tmp-XXXXXX, created with mkstemp and registered for removal on a
// signal. fd is -1 and error the errno of mkstemp when it could not be created.
struct Temporary {
  int fd = -1;
  int slot = -1;
  int error = 0;
  std::string name;
};

Temporary create_temporary(const std::string& target) {
  const std::string tmpl = target + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  Temporary t;
  {
    const TerminationSignalsBlocked blocked;  // no signal between creation and registration
    t.fd = mkstemp(name.data());
    if (t.fd >= 0)
      t.slot = register_pending(name.data());
    else
      t.error = errno;
  }
  t.name = name.data();
  return t;
}

// Writes the whole output of `write` to a device or FIFO (or, through /proc, to what a
// descriptor names): opened without O_CREAT so that nothing is ever created there, written only
// once `write` has produced all of it.
void write_stream(const OutputTarget& t, const std::function<void(std::ostream&)>& write) {
  std::ostringstream buffer;
  write(buffer);
  const std::string bytes = std::move(buffer).str();
  const int fd = ::open(t.target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw FileError(t.path, 0, std::string("cannot open the output: ") + std::strerror(errno));
  struct stat st {};
  // A regular file reached through /proc (/dev/stdout redirected to a file): appended to, as
  // the descriptor it names would be, never truncated.
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_APPEND);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      throw FileError(t.path, 0, std::string("write failed: ") + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && errno != EINTR)
    throw FileError(t.path, 0, std::string("write failed: ") + std::strerror(errno));
}

}  // namespace

namespace detail {

int try_temporary_next_to(const std::string& target) {
  Temporary t = create_temporary(target);
  if (t.fd < 0) return t.error;
  ::close(t.fd);
  ::unlink(t.name.c_str());
  unregister_pending(t.slot);
  return 0;
}

}  // namespace detail

void remove_pending_temporary_files() noexcept {
  for (auto& slot : g_pending)
    if (slot.state.load() == 2) unlink(slot.name);
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const OutputTarget target = resolve_output_path(path);
  if (target.kind == OutputKind::stream) {
    write_stream(target, write);
    return;
  }
  const Temporary t = create_temporary(target.target);
  if (t.fd < 0)
    throw FileError(path, 0, std::string("cannot create a temporary file next to the output: ") + std::strerror(t.error));
  // mkstemp creates the file with mode 0600; give it what a plain open would: 0666 & ~umask.
  fchmod(t.fd, 0666 & ~current_umask());
  close(t.fd);
  try {
    {
      std::ofstream out(t.name, std::ios::binary | std::ios::trunc);
      if (!out) throw FileError(path, 0, "cannot open the temporary output file");
      write(out);
      out.flush();
      if (!out) throw FileError(path, 0, "write failed");
    }
    if (std::rename(t.name.c_str(), target.target.c_str()) != 0)
      throw FileError(path, 0, "cannot rename the temporary file onto the output");
  } catch (...) {
    std::remove(t.name.c_str());
    unregister_pending(t.slot);
    throw;
  }
  unregister_pending(t.slot);
}

}  // namespace certgrasp
