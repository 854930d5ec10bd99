#pragma once
// Seeded, reproducible aggregate builders. Every builder is monodisperse (one radius r0, one
// material), places touching grains at the pair's JKR equilibrium overlap delta0 (centre distance
// 2 r0 - delta0, delta0 from contact::pair_properties) and records them as contacts. No two grains that are
// not in contact come closer than 2 r0 (trajectories that would end so are rejected and redrawn).
// Algorithms and citations: docs/aggregates.md.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/core/material.hpp"

namespace dustcake::aggregate {

enum class Kind {
  pca,           ///< particle-cluster, PD08 sec. 4.3.1 reading: random direction, impact parameter b uniform in [0, b_max]
  bpca,          ///< ballistic particle-cluster (Kozasa et al. 1992): uniform flux over the projected disk
  bcca,          ///< ballistic cluster-cluster (Kozasa et al. 1992; Mukai et al. 1992), 2^k monomers
  rbd,           ///< random ballistic deposition along -z onto a flat substrate (Blum & Schraepler 2004)
  simple_cubic,  ///< simple cubic lattice, spacing 2 r0 - delta0
  fcc,           ///< face-centred cubic ("cubic close packing"), nearest-neighbour distance 2 r0 - delta0
  chain,         ///< straight chain along x
  random_chain,  ///< self-avoiding random chain (each grain touches the previous one, random direction)
};
std::string_view to_string(Kind);
/// "pca" | "bpca" | "bcca" | "rbd" | "sc" (or "simple-cubic") | "fcc" (or "ccp") | "chain" | "random-chain";
/// throws InputError listing the kinds.
Kind parse_kind(std::string_view);
/// The accepted KIND words, comma separated (for help and messages).
std::string kind_names();

/// Distribution of the impact parameter b in [0, b_max] for PCA.
enum class Impact {
  linear,  ///< b = b_max U (the literal "random impact parameter" of PD08; concentrates rays near the axis)
  area,    ///< b = b_max sqrt(U): uniform over the disk (ballistic flux; what BPCA always uses)
};

struct BuildOptions {
  Kind kind = Kind::bpca;
  std::size_t grains = 0;           ///< number of grains; 0 = automatic (only with a cut: enough to fill it)
  double radius = 0.6e-6;           ///< monomer radius r0 [m]
  std::string material = "silica-pd08";  ///< built-in name or .toml path
  std::uint64_t seed = 1;
  Impact impact = Impact::linear;   ///< PCA only
  double substrate_width = 0;       ///< RBD: square substrate edge [m]; 0 = automatic (30 r0, or cut + 8 r0)
  bool periodic = false;            ///< RBD: periodic lateral boundaries; lattices: periodic in x, y, z
  std::optional<CutShape> cut;      ///< cut to this shape; NaN centre components = automatic centre
  /// With a cut: choose, among `cut_candidates` seeded cut centres, the one whose filling factor N v / V_cut is
  /// closest to this target (0 = off: one centre, the automatic one). Periodic RBD: candidates anywhere
  /// laterally and over the bulk in z; otherwise within +-3 r0 of the automatic centre.
  double target_filling_factor = 0;
  int cut_candidates = 64;
  /// Called now and then with (grains placed, grains wanted) during long builds.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Builds the aggregate described by `opt`. Provenance: builder, seed, grains, radius_m, material,
/// delta0_m, contact_distance_m and the builder's parameters (the CLI adds the command line).
/// Throws InputError for invalid options (naming option, value and allowed range).
Aggregate build(const BuildOptions& opt);

/// Keeps the grains whose centres lie in `shape` (boundary inclusive), with their contacts; records the cut.
/// In periodic directions each grain is taken as its image nearest to the shape's centre, so the shape may sit
/// anywhere, but it must be narrower than the box (else InputError); the result is not periodic.
/// Substrate contacts survive only for kept grains. Clears "growth_order" in the provenance.
Aggregate cut(const Aggregate& a, const CutShape& shape);

/// All pairs (i < j) whose centres are closer than r_i + r_j (touching or overlapping), minimum image in
/// periodic directions. O(N) with a cell grid.
std::vector<std::pair<int, int>> touching_pairs(const Aggregate& a);

/// An nx x ny x nz simple-cubic block of equal grains at centre spacing `spacing`, each bonded to its (up to
/// 6) lattice neighbours (contacts i < j, in lattice order), material index 0 = `material`. For benchmarks,
/// tests and the LAMMPS exporter; `build` with Kind::simple_cubic is the lattice builder with its statistics.
/// Throws InputError for a non-positive size, more than 1e7 grains or a non-positive spacing/radius.
Aggregate bonded_cubic_block(int nx, int ny, int nz, double spacing, double radius, const std::string& material);

/// Centre distance of two bonded grains at equilibrium, r1 + r2 - delta0, delta0 from
/// contact::pair_properties(material, r1, material, r2).jkr.delta0 [m].
double contact_distance(const Material& m, double r1, double r2);

}  // namespace dustcake::aggregate
