#pragma once
// A synthetic table for testing readers and the CLI: model curves with made-up parameters plus noisy
// "samples" from a fixed seed. Its material is named "synthetic-demo" and every quantity's method says
// "synthetic"; it is NOT physics and is never shipped as data.
#include <cstdint>

#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

Table synthetic_demo_table(std::uint64_t seed = 12345, const std::string& command_line = "");

}  // namespace dustcake::tables
