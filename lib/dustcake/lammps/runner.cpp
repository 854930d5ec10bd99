#include "dustcake/lammps/runner.hpp"

#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/deck.hpp"

namespace dustcake::lammps {

namespace {

std::optional<std::string> which(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) == 0) return name;
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::istringstream is(path);
  std::string dir;
  while (std::getline(is, dir, ':')) {
    if (dir.empty()) continue;
    const std::string p = dir + "/" + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

// In a forked child before exec: stdout and stderr to `out_fd` (closed), stdin from /dev/null, one OpenMP
// thread, and the environment Open MPI needs to run as root (together with --allow-run-as-root).
void child_setup(int out_fd) {
  ::dup2(out_fd, 1);
  ::dup2(out_fd, 2);
  ::close(out_fd);
  const int nul = ::open("/dev/null", O_RDONLY);
  if (nul >= 0) ::dup2(nul, 0);
  ::setenv("OMP_NUM_THREADS", "1", 0);
  if (::geteuid() == 0) {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
}

}  // namespace

std::optional<std::string> find_lmp() {
  if (const char* e = std::getenv("DUSTCAKE_LMP"); e && *e) return which(e);
  return which("lmp");
}

bool has_package(const std::string& lmp) {
  int fds[2];
  if (::pipe(fds) != 0) return false;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_setup(fds[1]);
    ::execl(lmp.c_str(), lmp.c_str(), "-h", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) out.append(buf, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) break;
  // The full build lists "dustcake" among the pair styles (and DUSTCAKE among the installed packages).
  return out.find("pair_style dustcake") != std::string::npos || out.find(" dustcake ") != std::string::npos ||
         out.find("DUSTCAKE") != std::string::npos;
}

std::optional<std::string> find_package_lmp(const std::string& explicit_lmp) {
  namespace fs = std::filesystem;
  if (!explicit_lmp.empty()) {
    const auto p = which(explicit_lmp);
    if (p && has_package(*p)) return p;
    return std::nullopt;
  }
  if (const char* e = std::getenv("DUSTCAKE_PKG_LMP"); e && *e) {
    if (::access(e, X_OK) == 0) return std::string(e);
    return std::nullopt;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const fs::path& cand : {exe.parent_path().parent_path().parent_path() / "lammps" / "lmp",
                                 exe.parent_path().parent_path() / "lammps" / "lmp"})
      if (::access(cand.c_str(), X_OK) == 0) return cand.string();
  if (const auto p = find_lmp(); p && has_package(*p)) return p;
  return std::nullopt;
}

std::string package_missing_message(const std::string& why) {
  return "LAMMPS with the DUSTCAKE package not found (" + why +
         "): build it with `bash scripts/build-lammps.sh` (-> build/lammps/lmp, found by dustcake in its build "
         "tree), or name it with --lmp or $DUSTCAKE_PKG_LMP; or run the stock pair_style granular mapping with "
         "--model lammps-2021 (docs/lammps.md)";
}

std::string lammps_error_text(const std::string& output) {
  std::istringstream is(output);
  std::string line, err, last;
  while (std::getline(is, line)) {
    if (line.rfind("ERROR", 0) == 0) {
      if (err.find(line) == std::string::npos) {
        if (!err.empty()) err += "; ";
        err += line;
      }
    } else if (line.rfind("Last command:", 0) == 0) {
      last = line;
    }
  }
  if (!err.empty() && !last.empty()) err += " (" + last + ")";
  return err;
}

std::vector<std::string> lammps_command(const RunOptions& opt, const std::string& lmp, const std::string& input) {
  std::vector<std::string> argv;
  if (opt.ranks > 1) {
    const std::string mpirun = opt.mpirun.empty() ? "mpirun" : opt.mpirun;
    argv = {mpirun, "-np", std::to_string(opt.ranks)};
    // Open MPI refuses to run as root without both the flag and the environment (set in run_lammps).
    if (::geteuid() == 0) argv.push_back("--allow-run-as-root");
    argv.push_back("--oversubscribe");
  }
  for (const auto& s : {lmp, std::string("-nocite"), std::string("-in"), input, std::string("-log"), std::string(kLogFile)})
    argv.push_back(s);
  return argv;
}

// One launch of LAMMPS in `dir` with res.command: its exit code, wall time and screen output into res.
static void launch_lammps(const std::string& dir, RunResult& res, const std::string& screen) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot start LAMMPS: fork failed");
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    const int fd = ::open(kScreenFile, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) ::_exit(126);
    child_setup(fd);
    std::vector<char*> args;
    for (auto& s : res.command) args.push_back(const_cast<char*>(s.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("waiting for LAMMPS failed");
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  res.screen.clear();
  try {
    res.screen = io::read_file(screen);
  } catch (const IoError&) {
  }
}

bool mpi_start_failed(const std::string& screen) {
  if (screen.find("LAMMPS (") != std::string::npos) return false;
  for (const char* m : {"ompi_rte_init failed", "orte_init failed", "Unable to start a daemon on the local node"})
    if (screen.find(m) != std::string::npos) return true;
  return false;
}

RunResult run_lammps(const std::string& dir, const RunOptions& opt, const std::string& input) {
  if (opt.ranks < 1 || opt.ranks > 4096) throw InputError("--ranks", std::to_string(opt.ranks), "1 .. 4096");
  const auto lmp = opt.lmp.empty() ? find_lmp() : std::optional<std::string>(opt.lmp);
  if (!lmp) throw Error("LAMMPS not found: no `lmp` on the PATH (install the Debian package lammps, or set DUSTCAKE_LMP)");
  if (!std::filesystem::exists(dir + "/" + input)) throw IoError("no LAMMPS input " + dir + "/" + input);
  RunResult res;
  res.command = lammps_command(opt, *lmp, input);
  if (opt.ranks > 1 && !which(res.command[0])) throw Error("mpirun not found on the PATH (install openmpi-bin)");
  const std::string screen = dir + "/" + kScreenFile;
  // Open MPI may fail to start (mpi_start_failed) before LAMMPS has read its input: then nothing of the run happened,
  // and it is launched again, at most kStartAttempts times in all, after a pause of 1 s, then 2 s.
  constexpr int kStartAttempts = 3;
  for (int attempt = 1;; ++attempt) {
    launch_lammps(dir, res, screen);
    if (res.exit_code == 0 || attempt == kStartAttempts || !mpi_start_failed(res.screen)) break;
    ++res.start_retries;
    std::this_thread::sleep_for(std::chrono::seconds(attempt));
  }
  const std::string err = lammps_error_text(res.screen);
  if (res.exit_code != 0 || !err.empty()) {
    std::string cmd;
    for (const auto& s : res.command) {
      if (!cmd.empty()) cmd += ' ';
      cmd += s;
    }
    std::string msg = "LAMMPS failed (exit " + std::to_string(res.exit_code) + ") running `" + cmd + "` in " + dir;
    if (!err.empty()) {
      msg += ": " + err;
    } else if (res.exit_code == 127) {
      msg += ": could not execute " + res.command[0];
    } else {
      // No ERROR line: show the tail of the screen output.
      const auto tail = res.screen.size() > 600 ? res.screen.substr(res.screen.size() - 600) : res.screen;
      msg += "; last output: " + tail;
    }
    throw Error(msg);
  }
  return res;
}

}  // namespace dustcake::lammps
