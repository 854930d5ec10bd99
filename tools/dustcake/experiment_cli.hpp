#pragma once
// Options shared by the experiment subcommands (compress, wave AGGREGATE): engine sub-models, checkpoints,
// the command line for provenance.
#include <CLI/CLI.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "dustcake/nbody/registry.hpp"

namespace dustcake::cli {

struct ModelCli {
  std::string damping = "pd08", rolling = "wada", sliding = "wada", twisting = "wada", asperity = "pd08";
  std::string twisting_modulus = "half-shear", rolling_critical = "material";
  double dt_fraction = 1.0 / 50.0;
  void add(CLI::App* app) {
    app->add_option("--damping", damping, "Damping sub-model: " + nbody::keywords_of(nbody::Kind::damping))->capture_default_str();
    app->add_option("--rolling", rolling, "Rolling sub-model: " + nbody::keywords_of(nbody::Kind::rolling))->capture_default_str();
    app->add_option("--sliding", sliding, "Sliding sub-model: " + nbody::keywords_of(nbody::Kind::sliding))->capture_default_str();
    app->add_option("--twisting", twisting, "Twisting sub-model: " + nbody::keywords_of(nbody::Kind::twisting))->capture_default_str();
    app->add_option("--asperity", asperity, "Asperity sub-model: " + nbody::keywords_of(nbody::Kind::asperity))->capture_default_str();
    app->add_option("--twisting-modulus", twisting_modulus, "half-shear (G/2) or effective (G*)")->capture_default_str();
    app->add_option("--rolling-critical", rolling_critical, "material (xi_crit) or krijt2014 (a0/12)")->capture_default_str();
    app->add_option("--dt-fraction", dt_fraction, "Time step as a fraction of the shortest contact period")->capture_default_str();
  }
  nbody::ModelConfig config() const;
};

/// The command line of this process (for provenance), from /proc/self/cmdline.
inline std::string process_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  for (auto& c : s)
    if (c == '\0') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace dustcake::cli
