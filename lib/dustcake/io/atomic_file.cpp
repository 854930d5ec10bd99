#include "dustcake/io/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "dustcake/core/error.hpp"

namespace dustcake::io {

namespace {

std::string why() { return std::strerror(errno); }

// ---- temporaries in flight (for the interrupt handlers) ----
// Fixed storage, so the signal handler touches no allocator: a slot is claimed (used), filled, then
// published (ready); the handler unlinks every published path.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<bool> used{false}, ready{false};
  char path[kPathMax];
};
std::array<Slot, kSlots> g_slots;

int claim(const std::string& tmp) {
  if (tmp.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[static_cast<std::size_t>(i)].used.compare_exchange_strong(expected, true)) {
      Slot& s = g_slots[static_cast<std::size_t>(i)];
      std::memcpy(s.path, tmp.c_str(), tmp.size() + 1);
      s.ready.store(true);
      return i;
    }
  }
  return -1;  // more than kSlots writes at once: that one is not cleaned on a signal (still on the next run)
}
void release(int slot) {
  if (slot < 0) return;
  Slot& s = g_slots[static_cast<std::size_t>(slot)];
  s.ready.store(false);
  s.used.store(false);
}

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction g_previous[3];
std::once_flag g_install_once;

extern "C" void on_interrupt(int sig) {
  for (auto& s : g_slots)
    if (s.ready.load()) ::unlink(s.path);
  for (int k = 0; k < 3; ++k)
    if (kSignals[k] == sig) ::sigaction(sig, &g_previous[k], nullptr);
  ::raise(sig);  // delivered with the previous disposition once this handler returns
}

// ---- stale temporaries ----
std::mutex g_cleaned_mutex;
std::set<std::string> g_cleaned;

void split_path(const std::string& path, std::string& dir, std::string& base) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) {
    dir = ".";
    base = path;
  } else {
    dir = slash == 0 ? "/" : path.substr(0, slash);
    base = path.substr(slash + 1);
  }
}

void remove_stale_once(const std::string& path) {
  {
    std::lock_guard<std::mutex> lock(g_cleaned_mutex);
    if (!g_cleaned.insert(path).second) return;
  }
  (void)remove_stale_temporaries(path);
}

void fsync_directory(const std::string& path) {
  std::string dir, base;
  split_path(path, dir, base);
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the rename itself succeeded
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string temporary_name(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

int remove_stale_temporaries(const std::string& path) {
  std::string dir, base;
  split_path(path, dir, base);
  if (base.empty()) return 0;
  const std::string prefix = base + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  int removed = 0;
  const long self = static_cast<long>(::getpid());
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid <= 0 || pid == self) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    if (::unlink((dir + "/" + name).c_str()) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

void install_interrupt_cleanup() {
  std::call_once(g_install_once, [] {
    for (int k = 0; k < 3; ++k) {
      struct sigaction sa {};
      sa.sa_handler = on_interrupt;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = 0;
      ::sigaction(kSignals[k], &sa, &g_previous[k]);
      if (g_previous[k].sa_handler == SIG_IGN) ::sigaction(kSignals[k], &g_previous[k], nullptr);  // keep ignored
    }
  });
}

AtomicOutput::AtomicOutput(std::string path) : m_path(std::move(path)) {
  if (m_path.empty()) throw IoError("output path is empty");
  remove_stale_once(m_path);
  m_tmp = temporary_name(m_path);
  m_slot = claim(m_tmp);
}

AtomicOutput::~AtomicOutput() {
  if (!m_done) ::unlink(m_tmp.c_str());
  release(m_slot);
}

void AtomicOutput::commit() {
  m_done = true;
  const int fd = ::open(m_tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string w = why();
    if (fd >= 0) ::close(fd);
    ::unlink(m_tmp.c_str());
    throw IoError("cannot write '" + m_path + "': " + w);
  }
  ::close(fd);
  if (std::rename(m_tmp.c_str(), m_path.c_str()) != 0) {
    const std::string w = why();
    ::unlink(m_tmp.c_str());
    throw IoError("cannot write '" + m_path + "': " + w);
  }
  fsync_directory(m_path);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  if (path.empty()) throw IoError("output path is empty");
  remove_stale_once(path);
  const std::string tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError("cannot write '" + path + "': cannot create its temporary '" + tmp + "': " + why());
  const int slot = claim(tmp);
  auto fail = [&](const std::string& reason) {
    ::close(fd);
    ::unlink(tmp.c_str());
    release(slot);
    throw IoError("cannot write '" + path + "': " + reason);
  };
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(why());
    }
    if (n == 0) fail("write returned 0 bytes");
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail(why());  // EINVAL: a special file that cannot sync
  if (::close(fd) != 0) {
    const std::string w = why();
    ::unlink(tmp.c_str());
    release(slot);
    throw IoError("cannot write '" + path + "': " + w);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string w = why();
    ::unlink(tmp.c_str());
    release(slot);
    throw IoError("cannot write '" + path + "': " + w);
  }
  release(slot);
  fsync_directory(path);
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open '" + path + "': " + why());
  std::stringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw IoError("cannot read '" + path + "': " + why());
  return ss.str();
}

}  // namespace dustcake::io
