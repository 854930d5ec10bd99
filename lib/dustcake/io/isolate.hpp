#pragma once
// Runs a function in a forked child process (POSIX), so that a crash or a hang inside a third-party library
// -- libhdf5 1.10 on a corrupt file it parses without bounds checks -- becomes a result for the caller instead
// of killing it. Used by the table reader for HDF5 files without a content checksum (tables/io.hpp).
// The child runs only `f` and leaves with _exit; the caller must not hold locks that `f` needs.
#include <functional>
#include <string>

namespace dustcake::io {

struct Isolated {
  bool ok = false;         ///< f returned normally
  int signal = 0;          ///< the signal that killed the child (0: none)
  bool timed_out = false;  ///< killed after `timeout_s` seconds
  std::string error;       ///< what f threw (its what()), when it threw
  /// "signal 11 (Segmentation fault)", "timed out after 60 s", the error, or "ok".
  std::string describe() const;
};

Isolated run_isolated(const std::function<void()>& f, unsigned timeout_s = 60);

}  // namespace dustcake::io
