// Fault injection for every file writer: a write that fails half-way (RLIMIT_FSIZE: the kernel refuses to
// grow a file past the limit with EFBIG, as a full disk refuses with ENOSPC) must give one IoError naming the
// file and the system's reason, print nothing (no HDF5 error stack), keep the previous file byte-identical,
// leave no file at the final name when there was none, and leave no temporary. Runs everywhere (no root,
// no tmpfs); the real full disk is tests/cli/scripts/full_disk.sh. Also: stale temporaries of killed runs
// are removed, and an interrupt removes the temporary in flight.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/plot.hpp"
#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/io.hpp"

using namespace dustcake;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dustcake_faults_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// While alive, files of this process cannot grow beyond `bytes` (writes past it fail with EFBIG).
struct FileSizeLimit {
  rlimit old{};
  void (*old_handler)(int) = nullptr;
  explicit FileSizeLimit(rlim_t bytes) {
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
    old_handler = ::signal(SIGXFSZ, SIG_IGN);  // else the kernel kills the process
    rlimit lim = old;
    lim.rlim_cur = bytes;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &lim) == 0);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::signal(SIGXFSZ, old_handler);
  }
};

/// Runs f with stderr captured; returns what was printed.
std::string captured_stderr(const std::function<void()>& f) {
  const fs::path p = fs::temp_directory_path() / ("dustcake_faults_stderr_" + std::to_string(::getpid()));
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 2);
  ::close(fd);
  try {
    f();
  } catch (...) {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    throw;
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::ifstream in(p);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(p);
  return s;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int temporaries_in(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

/// The checks of one writer. `write_small` writes a valid small file at the path (the previous file),
/// `write_big` one larger than `limit` bytes.
void check_writer(const std::string& name, const std::function<void(const std::string&)>& write_small,
                  const std::function<void(const std::string&)>& write_big, rlim_t limit) {
  CAPTURE(name);
  const fs::path dir = scratch(name);
  const std::string fresh = (dir / ("new_" + name)).string(), kept = (dir / ("old_" + name)).string();
  write_small(kept);
  const std::string before = bytes_of(kept);
  REQUIRE(before.size() > 0);
  REQUIRE(before.size() < limit);
  for (const std::string& path : {fresh, kept}) {
    std::string message;
    const std::string printed = captured_stderr([&] {
      FileSizeLimit lim(limit);
      try {
        write_big(path);
        message = "no error";
      } catch (const IoError& e) {
        message = e.what();
      }
    });
    CAPTURE(message);
    CHECK(message.find("cannot write") != std::string::npos);
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find("File too large") != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
    CHECK(printed.empty());
  }
  CHECK_FALSE(fs::exists(fresh));
  CHECK(bytes_of(kept) == before);
  CHECK(temporaries_in(dir) == 0);
}

aggregate::Aggregate cake(int grains, std::uint64_t seed) {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = grains;
  o.seed = seed;
  return aggregate::build(o);
}

experiments::Checkpoint checkpoint_of(int grains) {
  experiments::CompressSetup s;
  s.walls = experiments::WallKind::flat;
  s.wall_speed = 2.0;
  s.start_contacts = 1;
  experiments::Compression c(cake(grains, 5), s);
  c.advance(20);
  return c.checkpoint();
}

}  // namespace

TEST_CASE("write faults: every writer fails cleanly, keeps the previous file and leaves nothing") {
  check_writer("text.csv", [](const std::string& p) { io::write_file_atomic(p, std::string(1000, 'a')); },
               [](const std::string& p) { io::write_file_atomic(p, std::string(200000, 'b')); }, 20000);
  check_writer("aggregate.h5", [](const std::string& p) { aggregate::write_hdf5(cake(20, 1), p); },
               [](const std::string& p) { aggregate::write_hdf5(cake(3000, 2), p); }, 60000);
  check_writer("aggregate.xyz", [](const std::string& p) { aggregate::write_xyz(cake(20, 1), p); },
               [](const std::string& p) { aggregate::write_xyz(cake(3000, 2), p); }, 60000);
  check_writer("table.h5", [](const std::string& p) { tables::write_hdf5(tables::synthetic_demo_table(1, "x"), p); },
               [](const std::string& p) {
                 tables::Table t = tables::synthetic_demo_table(2, std::string(400000, 'c'));  // a long command line
                 tables::write_hdf5(t, p);
               },
               200000);
  check_writer("table.csv", [](const std::string& p) { tables::write_csv(tables::synthetic_demo_table(1, "x"), p); },
               [](const std::string& p) { tables::write_csv(tables::synthetic_demo_table(2, std::string(400000, 'c')), p); },
               200000);
  const auto small_ck = checkpoint_of(20), big_ck = checkpoint_of(1500);
  check_writer("checkpoint.h5", [&](const std::string& p) { experiments::write_checkpoint(p, small_ck); },
               [&](const std::string& p) { experiments::write_checkpoint(p, big_ck); }, 150000);
  check_writer("plot.svg",
               [](const std::string& p) {
                 io::PlotSpec s;
                 io::Series a;
                 a.x = {1, 2};
                 a.y = {1, 2};
                 s.series.push_back(a);
                 io::write_svg(s, p);
               },
               [](const std::string& p) {
                 io::PlotSpec s;
                 io::Series big;
                 for (int i = 0; i < 20000; ++i) {
                   big.x.push_back(i);
                   big.y.push_back(i * i);
                 }
                 s.series.push_back(big);
                 io::write_svg(s, p);
               },
               50000);
}

TEST_CASE("write faults: an unwritable directory names the file and the reason, nothing is created") {
  const fs::path dir = scratch("missing");
  const std::string p = (dir / "no" / "such" / "dir" / "t.h5").string();
  CHECK_THROWS_WITH_AS(tables::write_hdf5(tables::synthetic_demo_table(1, "x"), p),
                       doctest::Contains("No such file or directory"), IoError);
  CHECK_THROWS_WITH_AS(aggregate::write_hdf5(cake(10, 1), p), doctest::Contains(p.c_str()), IoError);
  CHECK_THROWS_WITH_AS(experiments::write_checkpoint(p, checkpoint_of(10)), doctest::Contains("cannot write"), IoError);
  CHECK(fs::is_empty(dir));
}

TEST_CASE("temporaries: stale NAME.tmp.PID files of dead processes are removed by the next write") {
  const fs::path dir = scratch("stale");
  const std::string target = (dir / "table.h5").string();
  // A process that has surely exited: a child we waited for.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  REQUIRE(child > 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  const std::string dead = target + ".tmp." + std::to_string(child);
  const std::string alive = target + ".tmp." + std::to_string(::getppid());  // our parent runs
  const std::string other = (dir / "other.h5").string() + ".tmp." + std::to_string(child);  // another target
  const std::string not_pid = target + ".tmp.backup";
  for (const auto& p : {dead, alive, other, not_pid}) std::ofstream(p) << "x";
  tables::write_hdf5(tables::synthetic_demo_table(1, "x"), target);
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(alive));
  CHECK(fs::exists(other));  // only the target's own temporaries are judged
  CHECK(fs::exists(not_pid));
  CHECK(fs::exists(target));
  // The public helper reports what it removed (the other target's stale file).
  CHECK(io::remove_stale_temporaries((dir / "other.h5").string()) == 1);
  CHECK_FALSE(fs::exists(other));
}

TEST_CASE("temporaries: SIGTERM during an atomic write removes the temporary (install_interrupt_cleanup)") {
  const fs::path dir = scratch("interrupt");
  const std::string target = (dir / "out.h5").string();
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGTERM, SIG_DFL);  // doctest's crash handler is not the program's default
    io::install_interrupt_cleanup();
    io::AtomicOutput out(target);
    std::ofstream(out.tmp_path()) << "half-written";
    ::raise(SIGTERM);  // killed mid-write
    ::_exit(0);        // not reached
  }
  REQUIRE(child > 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);  // the signal still ends the process as before
  CHECK(temporaries_in(dir) == 0);
  CHECK_FALSE(fs::exists(target));
}

TEST_CASE("read faults: truncated or corrupt files are one IoError each, and HDF5 prints nothing") {
  const fs::path dir = scratch("reads");
  const std::string ck = (dir / "ck.h5").string(), agg = (dir / "agg.h5").string(), tab = (dir / "t.h5").string();
  experiments::write_checkpoint(ck, checkpoint_of(20));
  aggregate::write_hdf5(cake(30, 1), agg);
  tables::write_hdf5(tables::synthetic_demo_table(1, "x"), tab);
  for (const std::string& p : {ck, agg, tab}) {
    const std::string good = bytes_of(p);
    for (const std::size_t keep : {good.size() / 3, good.size() - 8}) {
      {
        std::ofstream o(p, std::ios::binary | std::ios::trunc);
        o << good.substr(0, keep);
      }
      std::string message;
      const std::string printed = captured_stderr([&] {
        try {
          if (p == ck) (void)experiments::read_checkpoint(p);
          else if (p == agg) (void)aggregate::read_hdf5(p);
          else (void)tables::read_table(p);
          message = "no error";
        } catch (const IoError& e) {
          message = e.what();
        }
      });
      CAPTURE(p);
      CAPTURE(message);
      CHECK(message != "no error");
      CHECK(message.find(p) != std::string::npos);
      CHECK(printed.empty());
    }
  }
}
