// run_isolated: a crash, a hang or an exception in the child is a result for the caller; the table reader
// uses it so that libhdf5 crashing on a corrupt unsealed file is an IoError, not the end of the program.
#include <doctest/doctest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "dustcake_test_source_dir.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/isolate.hpp"
#include "dustcake/tables/io.hpp"

using namespace dustcake;

TEST_CASE("isolate: ok, exception, crash and hang of the child are told apart") {
  CHECK(io::run_isolated([] {}).ok);
  const auto e = io::run_isolated([] { throw IoError("broken file"); });
  CHECK_FALSE(e.ok);
  CHECK(e.signal == 0);
  CHECK(e.error == "broken file");
  const auto c = io::run_isolated([] { ::raise(SIGSEGV); });
  CHECK_FALSE(c.ok);
  CHECK(c.signal == SIGSEGV);
  CHECK(c.describe().find("signal 11") == 0);
  const auto h = io::run_isolated([] { ::pause(); }, 1);
  CHECK(h.timed_out);
  // The caller is untouched: we are still here, and state changed in the child stays there.
  int x = 1;
  CHECK(io::run_isolated([&] { x = 2; }).ok);
  CHECK(x == 1);
}

TEST_CASE("isolate: a corrupt unsealed table on which libhdf5 crashes is an IoError") {
  // The formerly shipped silica table (schema 1.0.0, written before seals; tests/data/tables-1.0.0/) with 29 bytes inserted into its dense link storage: libhdf5
  // 1.10.8 frees a wild pointer iterating /properties (SIGSEGV/SIGABRT without the isolation).
  const std::string shipped = std::string(DUSTCAKE_SOURCE_DIR) + "/tests/data/tables-1.0.0/silica-pd08/table.h5";
  std::string bytes = io::read_file(shipped);
  if (bytes.compare(0, 4, "\x89HDF") != 0 || bytes.size() != 542695) {
    MESSAGE("the shipped table was rewritten (sealed now?): this crash case no longer applies to it");
    return;
  }
  bytes.insert(127529, std::string(29, '\xc8'));
  const std::string p = "/tmp/dustcake_isolate_" + std::to_string(::getpid()) + ".h5";
  {
    std::ofstream o(p, std::ios::binary);
    o << bytes;
  }
  CHECK_THROWS_WITH_AS((void)tables::read_table(p), doctest::Contains("libhdf5 crashed parsing it"), IoError);
  std::remove(p.c_str());
}
