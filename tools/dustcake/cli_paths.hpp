#pragma once
// The files one command reads and writes, checked before any work (docs/cli.md "Outputs never replace inputs"):
// an output that is one of the inputs (the same file: std::filesystem::equivalent, i.e. device and inode, so
// links and other spellings count; or the same lexically normalised absolute path) is refused, two outputs that
// are the same file are refused, and every output must be writable (its directory exists and is writable, it is
// not a directory). Every command lists its files in one `Files` and calls check() first:
//
//   Files().in("AGGREGATE", o.file).out("--output", o.output).out("--h5", o.h5).check();
//
// Empty paths (an option not given) are skipped.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "dustcake/core/error.hpp"

namespace dustcake::cli {

class Files {
 public:
  /// A file the command reads.
  Files& in(std::string option, const std::string& path) {
    if (!path.empty()) m_in.push_back({std::move(option), path, Kind::file});
    return *this;
  }
  /// A file the command writes (replaced atomically).
  Files& out(std::string option, const std::string& path) {
    if (!path.empty()) m_out.push_back({std::move(option), path, Kind::file});
    return *this;
  }
  /// A directory the command writes into (created if absent): its nearest existing ancestor must be a writable
  /// directory, and it may not be an input file.
  Files& out_dir(std::string option, const std::string& path) {
    if (!path.empty()) m_out.push_back({std::move(option), path, Kind::dir});
    return *this;
  }

  /// Throws InputError naming the option and the path.
  void check() const {
    for (const auto& o : m_out) {
      for (const auto& i : m_in)
        if (same_file(o.path, i.path))
          throw InputError(o.option, o.path, "a path that is not the input " + i.option + " (" + i.path +
                                                 "): an output never replaces an input");
      writable(o);
    }
    for (std::size_t a = 0; a < m_out.size(); ++a)
      for (std::size_t b = a + 1; b < m_out.size(); ++b)
        if (same_file(m_out[a].path, m_out[b].path))
          throw InputError(m_out[b].option, m_out[b].path,
                           "a path different from " + m_out[a].option + " (both would write the same file)");
  }

  /// The same file: equivalent() where both exist, else the same normalised absolute path.
  static bool same_file(const std::string& a, const std::string& b) {
    namespace fs = std::filesystem;
    std::error_code ea, eb, eq;
    const bool xa = fs::exists(a, ea), xb = fs::exists(b, eb);
    if (xa && xb) {
      const bool same = fs::equivalent(a, b, eq);
      if (!eq) return same;
    }
    return norm(a) == norm(b);
  }

 private:
  enum class Kind { file, dir };
  struct Entry {
    std::string option, path;
    Kind kind;
  };

  static std::filesystem::path norm(const std::string& p) {
    std::error_code ec;
    auto abs = std::filesystem::absolute(p, ec);
    if (ec) abs = p;
    // weakly_canonical resolves the existing part (symlinked directories), normal form for the rest.
    auto w = std::filesystem::weakly_canonical(abs, ec);
    return (ec ? abs : w).lexically_normal();
  }

  /// An output file: not a directory; its directory exists and is writable. An output directory: not a file;
  /// the nearest existing ancestor is a writable directory.
  static void writable(const Entry& e) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path p(e.path);
    if (e.kind == Kind::file) {
      if (fs::is_directory(p, ec)) throw InputError(e.option, e.path, "a file path (this is a directory)");
      fs::path dir = p.parent_path();
      if (dir.empty()) dir = ".";
      if (!fs::is_directory(dir, ec))
        throw InputError(e.option, e.path, "a path in an existing directory (" + dir.string() + " does not exist)");
      if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw InputError(e.option, e.path, "a path in a writable directory (" + dir.string() + " is not writable)");
      return;
    }
    if (fs::exists(p, ec) && !fs::is_directory(p, ec))
      throw InputError(e.option, e.path, "a directory (this is a file)");
    fs::path anc = p;
    while (!anc.empty() && !fs::exists(anc, ec)) anc = anc.parent_path();
    if (anc.empty()) anc = ".";
    if (!fs::is_directory(anc, ec))
      throw InputError(e.option, e.path, "a directory path (" + anc.string() + " is a file)");
    if (::access(anc.c_str(), W_OK | X_OK) != 0)
      throw InputError(e.option, e.path, "a writable directory (" + anc.string() + " is not writable)");
  }

  std::vector<Entry> m_in, m_out;
};

/// A viewer-frames path (--trajectory): .xyz/.extxyz (extended XYZ, OVITO) or .pvd (ParaView collection).
inline void check_trajectory_path(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext != ".xyz" && ext != ".extxyz" && ext != ".pvd")
    throw InputError(option, path, "a .xyz/.extxyz (OVITO) or .pvd (ParaView) path");
}

}  // namespace dustcake::cli
