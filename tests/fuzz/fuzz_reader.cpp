// libFuzzer target for the table reader: arbitrary bytes -> file -> dustcake_table_open_ex -> evaluations.
// The reader must reject or load every input without crashing, leaking or reading out of bounds.
// Built with clang by tests/fuzz/CMakeLists.txt (scripts/fuzz.sh); the same function is replayed on
// deterministic mutations of good files by dustcake_fuzz_replay in the normal (GCC) test run.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "dustcake/reader/dustcake_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/dustcake_fuzz_input_" + std::to_string(::getpid());
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  int err = 0;
  char msg[256];
  dustcake_table* t = dustcake_table_open_ex(path.c_str(), &err, msg, sizeof msg);
  if (t) {
    // A loaded table must evaluate to finite numbers or flagged infinities, never NaN without an error.
    const int nq = dustcake_table_n_quantities(t);
    for (int q = 0; q < nq; ++q)
      for (double phi : {1e-4, 0.01, 0.1, 0.2, 0.33, 0.5, 0.7, 0.99, 2.0}) {
        double v = 0, d = 0;
        const int rc = dustcake_table_eval(t, q, phi, &v, &d);
        if (rc >= 0 && std::isnan(v)) __builtin_trap();
        double s = 0;
        dustcake_table_sigma(t, q, phi, &s);
      }
    dustcake_table_close(t);
  } else if (err >= 0) {
    __builtin_trap();  // a failed open must report an error code
  }
  return 0;
}
