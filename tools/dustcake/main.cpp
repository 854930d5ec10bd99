// dustcake command-line tool: thin subcommands over the library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dustcake: contact physics of micron-sized dust grains -> material tables for porous-dust SPH"};
  app.set_version_flag("--version", std::string("dustcake ") + dustcake::version_string + " (" + dustcake::git_sha + ")");
  app.require_subcommand(1);
  dustcake::cli::setup_analytic(app);
  dustcake::cli::setup_materials(app);
  dustcake::cli::setup_aggregate(app);
  dustcake::cli::setup_compress(app);
  dustcake::cli::set_command_line(argc, argv);
  dustcake::cli::setup_table(app);
  dustcake::cli::setup_collide(app);
  dustcake::cli::setup_wave_aggregate(dustcake::cli::setup_wave(app));
  dustcake::cli::setup_vibrate(app);
  dustcake::cli::setup_lammps(app);
  dustcake::cli::setup_plot(app);
  dustcake::cli::setup_tensile(app);
  dustcake::cli::setup_validate(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const dustcake::InputError& e) {
    std::cerr << "dustcake: error: " << e.what() << "\n";
    return 2;
  } catch (const dustcake::Error& e) {
    std::cerr << "dustcake: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dustcake: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
