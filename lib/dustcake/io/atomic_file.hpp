#pragma once
// Atomic file output: write to "<path>.tmp.<pid>" in the same directory, then rename over the target, so a
// reader never sees a half-written file and an interrupted run leaves the old file (or none).
#include <string>

namespace dustcake::io {

/// Writes `content` to `path` atomically. Throws IoError naming the path on failure.
void write_file_atomic(const std::string& path, const std::string& content);

/// For writers that need a file name (HDF5): construct, write to tmp_path(), then commit().
/// If commit() is never called (exception), the destructor removes the temporary.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& tmp_path() const { return m_tmp; }
  const std::string& path() const { return m_path; }
  void commit();  ///< fsync-free rename(tmp, path); throws IoError on failure

 private:
  std::string m_path, m_tmp;
  bool m_done = false;
};

/// Reads a whole file; throws IoError naming the path.
std::string read_file(const std::string& path);

}  // namespace dustcake::io
