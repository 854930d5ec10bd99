#pragma once
// Helpers shared by the experiment subcommands (compress, wave AGGREGATE). Engine sub-model options are
// nbody_options.hpp's ModelOptions.
#include <CLI/CLI.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "dustcake/core/json.hpp"
#include "dustcake/experiments/isotropic.hpp"


namespace dustcake::cli {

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

/// The JSON object of one expansion probe (compress --periodic --probe-phi, tensile).
inline Json probe_json(const experiments::ProbeResult& p) {
  Json q = Json::object();
  q["filling_factor"] = p.filling_factor;
  q["pressure_Pa"] = p.pressure;
  q["bulk_modulus_Pa"] = p.bulk_modulus;
  q["bulk_modulus_sigma_Pa"] = p.bulk_modulus_sigma;
  q["tensile_strength_Pa"] = p.tensile_strength;
  q["tensile_strain"] = p.tensile_strain;
  q["coordination"] = p.coordination;
  q["edge_speed_m_per_s"] = p.edge_speed;
  q["modulus_samples"] = p.modulus_samples;
  q["sample_steps"] = p.sample_steps;
  q["steps"] = p.steps;
  q["stop_reason"] = p.stop_reason;
  return q;
}

}  // namespace dustcake::cli
