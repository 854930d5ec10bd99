#pragma once
// Number formatting for LAMMPS files: full precision ("%.17g", round-trips every double) for values LAMMPS
// reads, and a short form for comments.
#include <cstdio>
#include <string>

namespace dustcake::lammps {

/// "%.17g": every double written this way reads back bit-identical.
inline std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
/// "%.6g" for human-readable comments.
inline std::string fmt_short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace dustcake::lammps
