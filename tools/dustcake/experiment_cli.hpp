#pragma once
// Helpers shared by the experiment subcommands. Engine options: engine_options.hpp; model options: nbody_options.hpp.
#include <CLI/CLI.hpp>
#include <fstream>
#include <sstream>
#include <string>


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

}  // namespace dustcake::cli
