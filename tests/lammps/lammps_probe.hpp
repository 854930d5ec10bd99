#pragma once
// Helpers for probing the real LAMMPS binary (`lmp`, LAMMPS 29 Sep 2021 - Update 2) with tiny scripts.
// Each probe writes its script into a fresh temporary directory, runs it through dustcake's own runner and
// reads back a `print ... append probe.out` table ("# col ..." title, one row per print).
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/format.hpp"
#include "dustcake/lammps/output.hpp"
#include "dustcake/lammps/runner.hpp"

namespace dustcake::test {

inline bool lmp_available() { return lammps::find_lmp().has_value(); }

/// A fresh empty directory for one probe.
inline std::string probe_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("dustcake-lammps-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

/// Preamble: si units, spheres, a fixed box of half-width L, `ntypes` types, newton off.
inline std::string probe_preamble(int ntypes, double L) {
  using lammps::fmt;
  return "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
         "region box block " + fmt(-L) + " " + fmt(L) + " " + fmt(-L) + " " + fmt(L) + " " + fmt(-L) + " " + fmt(L) +
         " units box\ncreate_box " + std::to_string(ntypes) + " box\n";
}

inline std::string probe_atom(int type, double x, double y, double z) {
  using lammps::fmt;
  return "create_atoms " + std::to_string(type) + " single " + fmt(x) + " " + fmt(y) + " " + fmt(z) + " units box\n";
}

/// Writes `script` as in.probe, runs lmp on it and returns the table printed to probe.out.
inline lammps::Table run_probe(const std::string& name, const std::string& script) {
  const std::string dir = probe_dir(name);
  io::write_file_atomic(dir + "/in.probe", script);
  lammps::run_lammps(dir, {}, "in.probe");
  auto t = lammps::read_print_file(dir + "/probe.out");
  std::filesystem::remove_all(dir);
  return t;
}

}  // namespace dustcake::test

/// Skips the rest of a test case (with a message) when there is no `lmp`; CI installs it.
#define DUSTCAKE_REQUIRE_LMP()                                           \
  do {                                                                   \
    if (!::dustcake::test::lmp_available()) {                            \
      MESSAGE("lmp (LAMMPS) not found on the PATH: probe skipped");      \
      return;                                                            \
    }                                                                    \
  } while (0)
