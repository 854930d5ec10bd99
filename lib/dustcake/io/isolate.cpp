#include "dustcake/io/isolate.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>

#include "dustcake/core/error.hpp"

namespace dustcake::io {

std::string Isolated::describe() const {
  if (timed_out) return "timed out";
  if (signal) return "signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  if (!ok) return error.empty() ? "failed" : error;
  return "ok";
}

Isolated run_isolated(const std::function<void()>& f, unsigned timeout_s) {
  int fds[2];
  if (::pipe(fds) != 0) throw IoError(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw IoError(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    for (int sig : {SIGALRM, SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);  // die plainly
    ::alarm(timeout_s);
    int code = 0;
    try {
      f();
    } catch (const std::exception& e) {
      const std::string w = e.what();
      if (::write(fds[1], w.data(), w.size()) < 0) {
      }
      code = 1;
    } catch (...) {
      code = 1;
    }
    ::_exit(code);
  }
  ::close(fds[1]);
  Isolated r;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      if (r.error.size() < 4096) r.error.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw IoError(std::string("waitpid: ") + std::strerror(errno));
  if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
    r.timed_out = r.signal == SIGALRM;
  } else {
    r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  return r;
}

}  // namespace dustcake::io
