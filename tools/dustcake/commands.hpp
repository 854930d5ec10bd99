#pragma once
// One setup function per subcommand (cmd_<name>.cpp). Each binds its options and installs a callback that
// calls library code; main() only calls the setups. Callbacks throw dustcake::Error on bad input.
#include <CLI/CLI.hpp>

#include <string>
#include <utility>

#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"

namespace dustcake::cli {

/// A runtime failure (exit 1) whose --json error object carries more than the message: the keys of `details` join
/// {error, kind, exit_code} in that one object on stdout (e.g. a refused miluphcuda snippet: the build's summary, the
/// candidates, the phi ranges whose snippet passes).
class DetailedError : public DomainError {
 public:
  DetailedError(const std::string& message, Json details) : DomainError(message), m_details(std::move(details)) {}
  const Json& details() const noexcept { return m_details; }

 private:
  Json m_details;
};

void setup_analytic(CLI::App& app);
void setup_materials(CLI::App& app);
void setup_aggregate(CLI::App& app);
void setup_compress(CLI::App& app);  // cmd_compress.cpp (experiments)
/// Records argv for the provenance of files written by `aggregate build`.
void set_command_line(int argc, char** argv);
void setup_table(CLI::App& app);
/// `table build` (cmd_table_build.cpp): attaches to the table group.
void setup_table_build(CLI::App& table);
void setup_collide(CLI::App& app);
/// Returns the `wave` subcommand group (its `chain` subcommand is set up here); further wave experiments
/// attach to it.
CLI::App* setup_wave(CLI::App& app);
void setup_vibrate(CLI::App& app);
/// `wave AGGREGATE` (cmd_wave_aggregate.cpp, experiments): attaches to the wave group.
void setup_wave_aggregate(CLI::App* wave);
void setup_lammps(CLI::App& app);
void setup_plot(CLI::App& app);
void setup_tensile(CLI::App& app);  // cmd_tensile.cpp (experiments)
void setup_validate(CLI::App& app);  // cmd_validate.cpp (lib/dustcake/validate)
void setup_calibrate(CLI::App& app);  // cmd_calibrate.cpp (tables/calibrate.hpp)

}  // namespace dustcake::cli
