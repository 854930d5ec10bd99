#pragma once
// Atomic file output: write to "<path>.tmp.<pid>" in the same directory, fsync, then rename over the
// target, so a reader never sees a half-written file and an interrupted run leaves the old file (or none).
//
// Temporary files of killed runs: a run killed with SIGKILL (or a crash) cannot remove its temporary.
// Every atomic write therefore first removes the stale temporaries of the same target, "<path>.tmp.<pid>"
// whose process <pid> no longer exists (once per target and process). Temporaries of live processes are
// left alone. install_interrupt_cleanup() makes SIGINT/SIGTERM/SIGHUP remove the temporaries in flight
// before the process dies.
#include <string>

namespace dustcake::io {

/// Writes `content` to `path` atomically (checked write, fsync, rename). Throws IoError naming the path
/// and the system's reason ("No space left on device") on failure; the temporary is removed then.
void write_file_atomic(const std::string& path, const std::string& content);

/// For writers that need a file name: construct, write to tmp_path(), then commit().
/// If commit() is never called (exception), the destructor removes the temporary.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& tmp_path() const { return m_tmp; }
  const std::string& path() const { return m_path; }
  void commit();  ///< fsync(tmp) + rename(tmp, path); throws IoError on failure

 private:
  std::string m_path, m_tmp;
  int m_slot = -1;
  bool m_done = false;
};

/// The temporary name of `path` for this process: "<path>.tmp.<pid>".
std::string temporary_name(const std::string& path);

/// Removes "<path>.tmp.<pid>" files of processes that no longer exist; returns how many were removed.
/// Called by every atomic write (once per target); public for tests and for work directories.
int remove_stale_temporaries(const std::string& path);

/// Installs handlers of SIGINT, SIGTERM and SIGHUP that unlink the temporaries of atomic writes in flight,
/// then re-raise the signal with its previous disposition. Idempotent; for programs (the CLI), not libraries.
void install_interrupt_cleanup();

/// Reads a whole file; throws IoError naming the path and the reason.
std::string read_file(const std::string& path);

}  // namespace dustcake::io
