// The package's lmp for the pair-dustcake tests (pkg_run.hpp), kept out of the header so that the source tree's path
// (DUSTCAKE_SOURCE_DIR) is compiled into this file only.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "dustcake_test_source_dir.hpp"
#include "lammps_pkg/pkg_run.hpp"

namespace dustcake::test {

std::optional<std::string> pkg_lmp() {
  if (const char* e = std::getenv("DUSTCAKE_PKG_LMP")) {
    if (std::filesystem::exists(e)) return std::string(e);
    return std::nullopt;
  }
  const std::string p = std::string(DUSTCAKE_SOURCE_DIR) + "/build/lammps/lmp";
  if (std::filesystem::exists(p)) return p;
  return std::nullopt;
}

}  // namespace dustcake::test
