#include "dustcake/lammps/runner.hpp"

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

}  // namespace

std::optional<std::string> find_lmp() {
  if (const char* e = std::getenv("DUSTCAKE_LMP"); e && *e) return which(e);
  return which("lmp");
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

RunResult run_lammps(const std::string& dir, const RunOptions& opt, const std::string& input) {
  if (opt.ranks < 1 || opt.ranks > 4096) throw InputError("--ranks", std::to_string(opt.ranks), "1 .. 4096");
  const auto lmp = opt.lmp.empty() ? find_lmp() : std::optional<std::string>(opt.lmp);
  if (!lmp) throw Error("LAMMPS not found: no `lmp` on the PATH (install the Debian package lammps, or set DUSTCAKE_LMP)");
  if (!std::filesystem::exists(dir + "/" + input)) throw IoError("no LAMMPS input " + dir + "/" + input);
  RunResult res;
  res.command = lammps_command(opt, *lmp, input);
  if (opt.ranks > 1 && !which(res.command[0])) throw Error("mpirun not found on the PATH (install openmpi-bin)");
  const std::string screen = dir + "/" + kScreenFile;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot start LAMMPS: fork failed");
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    const int fd = ::open(kScreenFile, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) ::_exit(126);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::close(fd);
    const int nul = ::open("/dev/null", O_RDONLY);
    if (nul >= 0) ::dup2(nul, 0);
    ::setenv("OMP_NUM_THREADS", "1", 0);
    if (::geteuid() == 0) {
      ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
      ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    }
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
  try {
    res.screen = io::read_file(screen);
  } catch (const IoError&) {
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
