#pragma once
// LAMMPS input decks (for the Debian `lmp`, LAMMPS 29 Sep 2021 - Update 2) for three experiments:
//   collide   two grains approaching head-on at a relative speed, or an aggregate hitting a wall grain
//   compress  a cake between a fixed wall grain (below) and a wall grain moving down at constant speed (PD08's
//             setup: wall grains of diameter 2e-2 cm); wall forces are the per-atom forces on the wall grains.
//             Flat `fix wall/gran[/region]` walls are not used: in this version their JKR contacts never break
//             (a receding grain runs past -delta_c to NaN, trap 11) and they form E* = E/(2(1-nu)) (trap 10).
//   wave      a constant force pushes the grains of the bottom layer along +z; a dump of per-grain
//             displacements from which dustcake computes arrival times
// Every deck handles the traps of that version (docs/lammps.md, "Traps"): `pair_coeff * *` plus explicit
// `pair_coeff i j` for every type pair (1), touching pairs at R_i + R_j - delta0 (2), no compute pair/local (3),
// no limit_damping (4), no accelerator suffixes (5), x_gamma_t = 0 (7), skin >> delta_p with neigh_modify
// every 1 check yes (8), newton off with comm_style tiled + balance rcb (9).
// Output files have fixed names in the deck directory; see kFile* below and docs/lammps.md, "Outputs".
#include <map>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/lammps/data_file.hpp"
#include "dustcake/lammps/mapping.hpp"

namespace dustcake::lammps {

inline constexpr const char* kInputFile = "in.dustcake";
inline constexpr const char* kDataFile = "grains.data";
inline constexpr const char* kMetaFile = "dustcake.meta";
inline constexpr const char* kCollideOut = "collide.out";    ///< fix print: step time sep v_n f_n
inline constexpr const char* kCompressOut = "compress.out";  ///< fix print: step time z_bottom z_top F_bottom F_top
inline constexpr const char* kWaveDump = "wave.dump";        ///< dump custom: id z dz |d|
inline constexpr const char* kLogFile = "log.lammps";
inline constexpr const char* kScreenFile = "screen.txt";

enum class Experiment { collide, compress, wave };
std::string_view to_string(Experiment);
Experiment parse_experiment(std::string_view);  ///< "collide" | "compress" | "wave"

enum class CollideTarget {
  pair,  ///< exactly two grains, head-on along their line of centres, centre-of-mass frame
  wall,  ///< the whole aggregate moves along -z onto a flat wall below it
};

struct CollideSpec {
  double velocity = 0.1;       ///< relative normal speed at the start [m/s]
  CollideTarget target = CollideTarget::pair;
  double wall_gap = 0;         ///< wall: initial surface gap of the closest grain (0: 1 % of the smallest radius) [m]
  double duration = 0;         ///< simulated time (0: 2 x approach time + 40 periods) [s]
  int output_every = 0;        ///< steps between output rows (0: about 10 per period)
};

struct CompressSpec {
  double speed = 0.05;         ///< piston speed [m/s] (PD08: 0.05 m/s)
  double strain = 0.5;         ///< fraction of the initial height the piston travels [1]
  int output_every = 10;       ///< steps between output rows (PD08 records the maximum of each 10 steps)
};

struct WaveSpec {
  double push_force = 0;       ///< force on each grain of the pushed layer along +z (0: Fc of the pair) [N]
  double threshold = 0.1;      ///< arrival when the displacement exceeds threshold x delta0 [1]
  double duration = 0;         ///< simulated time (0: 3 x height / chain sound speed) [s]
  int dump_every = 0;          ///< steps between dump frames (0: about 5 per period)
};

struct DeckOptions {
  MappingOptions mapping;
  double dt_fraction = 1.0 / 50.0;  ///< timestep = dt_fraction x the shortest normal period T = 2 pi sqrt(mu/k_n)
  TouchPolicy touch = TouchPolicy::fix;
  std::string wall_material;        ///< material of walls (empty: the first grain material)
  double wall_radius = 1e-4;        ///< radius of the wall grains standing in for walls [m] (PD08: diameter 2e-2 cm)
  double skin_fraction = 0.05;      ///< neighbour skin as a fraction of the smallest diameter (>= 10 delta_p)
  std::string command_line;         ///< recorded in the header
};

/// An exported deck, in memory.
struct Deck {
  Experiment experiment = Experiment::collide;
  std::string data;    ///< grains.data text
  std::string input;   ///< in.dustcake text
  std::vector<std::pair<std::string, std::string>> meta;  ///< dustcake.meta (key value), read by the parsers
  GrainSet grains;
  std::vector<GranularCoefficients> coefficients;  ///< per type pair, in pair_coeff order
  std::vector<std::string> warnings;
  double timestep = 0;  ///< [s]
  long steps = 0;
};

Deck build_collide_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const CollideSpec& spec,
                        const DeckOptions& opt = {});
Deck build_compress_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                         const CompressSpec& spec, const DeckOptions& opt = {});
Deck build_wave_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const WaveSpec& spec,
                     const DeckOptions& opt = {});

/// Writes in.dustcake, grains.data and dustcake.meta into `dir` (created if missing), each atomically.
void write_deck(const Deck& deck, const std::string& dir);

/// Reads dustcake.meta of a deck directory. Throws IoError.
std::map<std::string, std::string> read_meta(const std::string& dir);

/// Built-in shapes: two equal grains along z with a surface gap, and a straight chain of n grains along z
/// at the equilibrium distance 2 r - delta0 (the pair's delta0).
aggregate::Aggregate two_grains(const std::string& material, double radius, double gap);
aggregate::Aggregate chain(const std::string& material, double radius, int n, const MappingOptions& mapping = {});
/// A simple-cubic block of nx x ny x nz grains at the equilibrium distance (for scaling runs and compress).
aggregate::Aggregate cubic_block(const std::string& material, double radius, int nx, int ny, int nz,
                                 const MappingOptions& mapping = {});

}  // namespace dustcake::lammps
