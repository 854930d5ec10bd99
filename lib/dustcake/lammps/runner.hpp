#pragma once
// Running LAMMPS on an exported deck: `lmp -in in.dustcake` for one rank, `mpirun -np N lmp -in in.dustcake`
// otherwise (as root with --allow-run-as-root and OMPI_ALLOW_RUN_AS_ROOT[_CONFIRM]=1, which Open MPI needs
// together). Screen output goes to screen.txt in the deck directory; when LAMMPS fails, its own "ERROR: ..."
// lines (and "Last command:") become the message of a dustcake::Error.
#include <optional>
#include <string>
#include <vector>

namespace dustcake::lammps {

struct RunOptions {
  int ranks = 1;            ///< MPI ranks (1: plain lmp, no mpirun)
  std::string lmp;          ///< LAMMPS binary (empty: $DUSTCAKE_LMP, else `lmp` on the PATH)
  std::string mpirun;       ///< MPI launcher (empty: `mpirun`)
  /// Parse-only (runs made elsewhere): the matched experiments (lammps/experiments.hpp) write and run nothing;
  /// they check that each run directory holds the deck they would write (its commands; comments may differ)
  /// and read its output.
  bool parse_only = false;
  /// The decks use pair_style dustcake (the DUSTCAKE package, lammps/DUSTCAKE/) instead of the stock
  /// pair_style granular mapping; `lmp` must then be a binary with the package (find_package_lmp).
  bool package = false;
};

struct RunResult {
  int exit_code = 0;
  double wall_seconds = 0;
  std::string screen;                 ///< LAMMPS's screen output (also in screen.txt)
  std::vector<std::string> command;   ///< the argv that ran
  int start_retries = 0;              ///< launches repeated because Open MPI failed to start (mpi_start_failed)
};

/// Whether a LAMMPS screen output is Open MPI failing to start, before LAMMPS itself ran: its MPI_Init (a
/// singleton start forks an `orted` daemon) reports "ompi_rte_init failed" / "orte_init failed" / "Unable to start a
/// daemon on the local node", and LAMMPS's banner ("LAMMPS (") never appeared. Seen once under a loaded CI machine
/// (18 Dec 2026, cli.table_build.lammps_run); nothing of the run had happened, so run_lammps launches it again.
bool mpi_start_failed(const std::string& screen);

/// Path of the LAMMPS binary ($DUSTCAKE_LMP or `lmp` on the PATH), or nothing when there is none.
std::optional<std::string> find_lmp();

/// Whether the binary has the DUSTCAKE package: `lmp -h` names pair_style dustcake (the full build lists it
/// among the pair styles; build/lammps/lmp of scripts/build-lammps.sh --mode debian says so in its first line).
bool has_package(const std::string& lmp);

/// A LAMMPS binary with the DUSTCAKE package, the first of: `explicit_lmp` (--lmp) if it has the package;
/// $DUSTCAKE_PKG_LMP (authoritative when set: nothing if it does not exist); build/lammps/lmp of the build tree
/// the running program is in (<exe>/../../lammps/lmp, or <exe>/../lammps/lmp); $DUSTCAKE_LMP or `lmp` on the
/// PATH if it has the package. Nothing when none is found.
std::optional<std::string> find_package_lmp(const std::string& explicit_lmp = "");

/// The message of the error raised when a model needs the package and there is none (how to build it).
std::string package_missing_message(const std::string& why);

/// The "ERROR..." lines of LAMMPS output (with its "Last command:" line), empty when there are none.
std::string lammps_error_text(const std::string& output);

/// The argv used to run `input` with the options (for messages and docs).
std::vector<std::string> lammps_command(const RunOptions& opt, const std::string& lmp, const std::string& input);

/// Runs LAMMPS in `dir` on `input`. Throws Error with LAMMPS's ERROR text when it exits non-zero or reports
/// an error, Error when lmp (or mpirun) is missing, InputError for bad ranks.
RunResult run_lammps(const std::string& dir, const RunOptions& opt = {}, const std::string& input = "in.dustcake");

}  // namespace dustcake::lammps
