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
#include <Eigen/Core>
#include <array>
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
inline constexpr const char* kRecordOut = "record.out";      ///< fix print every step: step time x0 y0 z0 vx0 vy0 vz0 ...
inline constexpr const char* kResponseDump = "response.dump"; ///< write_dump at the end: id response_time
/// fix print every sample: step time lx ly lz vol pressure pxx pyy pzz strain ex ey ez contact_sum
inline constexpr const char* kIsotropicOut = "isotropic.out";
inline constexpr const char* kLogFile = "log.lammps";
inline constexpr const char* kScreenFile = "screen.txt";

/// collide, compress, wave: the decks of `dustcake lammps export`. release, response, isotropic, deform: the
/// matched protocols of the embedded engine's experiments (lammps/engine.hpp, `--engine lammps`).
enum class Experiment { collide, compress, wave, release, response, isotropic, deform };
std::string_view to_string(Experiment);
/// "collide" | "compress" | "wave" | "release" | "response" | "isotropic" | "deform"
Experiment parse_experiment(std::string_view);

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
  double timestep = 0;              ///< > 0: this timestep instead [s] (the embedded engine's, for matched runs)
  TouchPolicy touch = TouchPolicy::fix;
  std::string wall_material;        ///< material of walls (empty: the first grain material)
  double wall_radius = 1e-4;        ///< radius of the wall grains standing in for walls [m] (PD08: diameter 2e-2 cm)
  double skin_fraction = 0.05;      ///< neighbour skin as a fraction of the smallest diameter (>= 10 delta_p)
  std::string command_line;         ///< recorded in the header
  /// Non-empty: the deck runs dustcake's own model with the DUSTCAKE package (`pair_style dustcake` + these
  /// arguments, `pair_coeff I I MATERIAL ...` per type; wall grains prescribed, moved by fix nve/noforce;
  /// contact counts from DUSTCAKE_EVENTS; grains written where they are, no trap-2 fix; the listed contacts
  /// in kContactsFile). Empty: pair_style granular with the mapping above.
  std::string dustcake_style;
  /// Package decks (build_isotropic_deck): non-empty, the run continues from this restart file (`read_restart`,
  /// `reset_timestep 0`) instead of a data file: grains, box, groups, pair style, coefficients and the contact
  /// history come from it; no data file is written. The fork decks of the live state (lammps::run_isotropic).
  std::string restart_file;
  /// Package decks: define `fix dcresume all dustcake/resume`, so that restarts the run writes carry the forces and
  /// a run read from one continues as the run that wrote it (lammps/DUSTCAKE/fix_dustcake_resume.h). Set in the
  /// compression that writes the fork restarts and in every fork deck (restart_file).
  bool resume_fix = false;
};

/// Listed contacts of a package deck (`pair_style dustcake ... contacts FILE`): "id1 id2" per line.
inline constexpr const char* kContactsFile = "contacts.txt";

/// An exported deck, in memory.
struct Deck {
  Experiment experiment = Experiment::collide;
  std::string data;    ///< grains.data text
  std::string input;   ///< in.dustcake text
  std::string contacts;  ///< kContactsFile text (package decks with listed contacts; empty otherwise)
  std::vector<std::pair<std::string, std::string>> meta;  ///< dustcake.meta (key value), read by the parsers
  GrainSet grains;
  std::vector<GranularCoefficients> coefficients;  ///< per type pair, in pair_coeff order
  std::vector<std::string> warnings;
  double timestep = 0;  ///< [s]
  long steps = 0;
};

Deck build_collide_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const CollideSpec& spec,
                        const DeckOptions& opt = {});
/// One impact as dustcake's embedded engine runs it (experiments::simulate_collision), for pair_style dustcake
/// (package decks only, DeckOptions::dustcake_style): the grains of `agg` where they are with `velocity` (grain 1
/// the projectile; a sphere target: grain 2); `wall_grain`: one prescribed wall grain of radius
/// DeckOptions::wall_radius, at rest at `wall_grain_position`, appended as the last atom; `flat_wall`: a fix
/// wall/dustcake through the origin with normal +x, of the first grain's material. Every step a row of kImpactOut:
/// step, the position and velocity of every atom (x<k> y<k> z<k> vx<k> vy<k> vz<k>, k = 0, 1, ...) and grain 1's
/// JKR contacts now, formed and broken (f_DUSTCAKE_EVENTS: contacts, formed, broken; the last two cumulative).
/// fix halt ends the run at the embedded bounce rule (a contact broke, none is left); the reader applies the
/// stick rule (lammps::run_collision).
inline constexpr const char* kImpactOut = "impact.out";
struct ImpactSpec {
  std::vector<Eigen::Vector3d> velocity;  ///< per grain of the aggregate [m/s]
  bool flat_wall = false;
  bool wall_grain = false;
  Eigen::Vector3d wall_grain_position{0, 0, 0};  ///< [m]
  long steps = 0;                                ///< at most (> 0)
};
Deck build_impact_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const ImpactSpec& spec,
                       const DeckOptions& opt);
Deck build_compress_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                         const CompressSpec& spec, const DeckOptions& opt = {});
Deck build_wave_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const WaveSpec& spec,
                     const DeckOptions& opt = {});

/// Release from rest (the embedded `wave chain` and `vibrate` protocols): the grains start at rest where the
/// aggregate puts them (e.g. a chain at equilibrium with its first grain displaced), and every step the positions
/// and velocities of the grains `record` (0-based) are printed to kRecordOut, columns x<k> y<k> z<k> vx<k> vy<k>
/// vz<k> for the k-th recorded grain.
struct ReleaseSpec {
  std::vector<int> record{0};  ///< 0-based indices of the recorded grains
  double duration = 0;         ///< simulated time [s] (> 0)
};
Deck build_release_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const ReleaseSpec& spec,
                        const DeckOptions& opt = {});

/// Push and time the response (the embedded `wave AGGREGATE` protocol, experiments/wave.hpp): constant force
/// `force_per_grain` on each grain of `pushed`; the response time of each grain of `watched` is the first time
/// its displacement (or velocity) along `direction` reaches `threshold`, linearly interpolated inside the step
/// as the embedded engine does (fix store/state keeps the previous step's value). The run stops when all
/// watched grains responded (fix halt) or after `duration`. Output: kResponseDump (id response_time; 0 = none).
struct ResponseSpec {
  std::vector<int> pushed;                    ///< 0-based
  std::vector<int> watched;                   ///< 0-based
  Eigen::Vector3d force_per_grain{0, 0, 0};   ///< [N]
  Eigen::Vector3d direction{0, 0, 1};         ///< unit vector
  bool velocity_criterion = false;            ///< velocity instead of displacement along direction
  double threshold = 1e-10;                   ///< [m] or [m/s]
  double duration = 0;                        ///< simulated time limit [s] (> 0)
  /// The paired zero-push control (WaveSetup::paired_control; package decks): the grains are written twice, copy
  /// B (atom IDs N+1 .. 2N) on the same positions with the same listed contacts as copy A (IDs 1 .. N), and the
  /// two copies do not interact (`neigh_modify exclude group`); the push acts on copy A only, and a watched
  /// grain's response is its displacement (velocity) along `direction` minus its twin's, the sum over each
  /// (i, i + N) pair of +-d (compute reduce/chunk): exactly the embedded engine's pushed-minus-control signal.
  bool twins = false;
  /// Periodic directions of a laterally periodic slab (package decks): boundary p there, box box_lo .. box_hi;
  /// positions inside it. Open directions: the grains' bounding box + padding.
  std::array<bool, 3> periodic{false, false, false};
  Eigen::Vector3d box_lo{0, 0, 0}, box_hi{0, 0, 0};
  /// The stop rule by depth bins (WavePlan::bin_of, one per watched grain, in `watched` order): stop once every
  /// bin has ceil(n/2) of its n grains responded. Empty: stop when every watched grain responded.
  std::vector<int> bin_of;
  bool halt = true;                           ///< false: run the whole duration (WaveSetup::duration given)
};
Deck build_response_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                         const ResponseSpec& spec, const DeckOptions& opt = {});

/// A diagonal deformation of a periodic box (the embedded `compress --periodic` and the deformation runs,
/// experiments/isotropic.hpp and deform.hpp): boundary p p p, box [box_lo, box_hi]; every edge follows
/// `fix deform 1 x erate e_x y erate e_y z erate e_z remap x`, L_k(t) = L_k0 (1 + e_k t), exactly the embedded
/// law (isotropic compression: e_k = -v/L0, the mean edge L0 - v t). Every `sample_steps` steps a row of
/// kIsotropicOut: box edges and volume at that step, then averaged over the sample's steps (fix ave/time): the
/// virial pressure of `compute pressure` (kinetic + pair virial sum r_ij.F_ij of pair granular), its diagonal
/// pxx pyy pzz, the mean-edge strain L/L0 - 1 and the axis strains L_k/L_k0 - 1; and the sum of compute
/// contact/atom. fix halt stops the run when the sample pressure reaches max_pressure (0: no halt). The
/// aggregate must be open here (no periodic flags; lammps::prepare_periodic prepares periodic ones).
struct IsotropicSpec {
  Eigen::Vector3d box_lo{0, 0, 0}, box_hi{0, 0, 0};  ///< [m]
  Eigen::Vector3d erate{0, 0, 0};  ///< engineering strain rate per axis [1/s]
  long sample_steps = 200;
  long steps = 0;             ///< maximum number of steps
  double max_pressure = 1e6;  ///< [Pa]; 0 = no halt
  Experiment experiment = Experiment::isotropic;  ///< isotropic (compression) or deform (the header tag)
  /// Steps between frames of kDeformFramesDump (id x y z, box bounds; from step 0); 0: no dump.
  long frame_every = 0;
  /// Package decks: a restart file fork_restart_name(step) at the end of each of these steps (`restart v_dcfork`,
  /// one run: the live state of the forks; sorted, > 0). Needs DeckOptions::resume_fix.
  std::vector<long> restart_steps;
  /// With restart_steps: at each of them also the probe's frame, the grains (fork_frame_name: id x y z, box) and
  /// the JKR contacts pair_style dustcake holds (fork_contacts_name: compute dustcake/contacts, atom-ID pairs), for
  /// the snapshot at the probe (ProbeResult::snapshot, the pulse's start).
  bool restart_frames = false;
  /// Ramp and hold (deformation decks; > 0: experiments::DeformPlan::hold_steps): the ramp (fix deform, at most
  /// `steps`) ends at the first sample's last step where |hold_strain_axis's strain| >= hold_strain (fix halt, checked
  /// every sample: -1 the mean-edge strain (lx+ly+lz)/3/L0 - 1, else axis k's l_k/L_k0 - 1, the reader's arithmetic);
  /// then `unfix` fix deform, the box held as it is for hold_steps more steps (a second `run`), sampled as before
  /// into kDeformHoldOut (the same columns; strains against the ramp's start box; with the package a fresh
  /// `compute dustcake/box` whose reference box is the ramp's end box and rate 0: every step's edge ratio 1).
  long hold_steps = 0;
  int hold_strain_axis = -1;
  double hold_strain = 0;
};
/// The held samples of a ramp-and-hold deck (IsotropicSpec::hold_steps): kIsotropicOut's columns.
inline constexpr const char* kDeformHoldOut = "hold.out";
/// The restart the compression writes at `step` for the forks (in its deck directory).
std::string fork_restart_name(long step);
/// The probe's frame at `step` (IsotropicSpec::restart_frames): grains, and contacts.
std::string fork_frame_name(long step);
std::string fork_contacts_name(long step);
inline constexpr const char* kDeformFramesDump = "deform_frames.dump";
Deck build_isotropic_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                          const IsotropicSpec& spec, const DeckOptions& opt = {});

/// Compression between two wall grains placed as the embedded `compress` places them (experiments/compress.hpp):
/// bottom wall grain fixed at (axis, z_bottom), top one at (axis, z_top) moving down at `speed`. Every step a row
/// of kCompressOut: step time z_bottom z_top F_bottom F_top wall_contacts (wall surfaces, forces > 0
/// compressive, contacts by compute contact/atom, or the package's JKR contacts). A frame of kFramesDump (id x y z
/// contacts) at exactly the steps the embedded sampling rule picks (experiments::wall_sample_due): the curve
/// starts at the first step > 0 with >= start_contacts wall contacts, a sample there, then one at the first step
/// whose wall travel (speed x time) reaches the previous target + sample_travel; before the start, frames with no
/// atoms (dump_modify thresh). The run is a bound on the embedded one: fix halt stops it when the mean of
/// (F_bottom + F_top)/2 over the last halt_every steps, divided by halt_area, reaches 2 halt_pressure (0: no
/// halt), so the reader (lammps::run_compress) applies the embedded stop rule itself, at its sample.
inline constexpr const char* kFramesDump = "frames.dump";
struct WallsSpec {
  double axis_x = 0, axis_y = 0;     ///< [m]
  double z_bottom = 0, z_top = 0;    ///< wall-grain centres [m]
  double speed = 0.05;               ///< [m/s]
  long steps = 0;
  double sample_travel = 0;          ///< wall travel between samples [m] (> 0)
  int start_contacts = 5;            ///< wall contacts that start the curve (>= 0; 0: at step 1)
  long halt_every = 100;             ///< steps of the halt's force mean (and between its checks)
  double halt_pressure = 0, halt_area = 0;  ///< [Pa], [m^2]
  /// Package decks: the engine's flat walls (fix wall/dustcake) instead of wall grains: the planes z = z_bottom
  /// (normal +z, fixed) and z = z_top (normal -z, moving down), of the first grain's material; z_bottom, z_top the
  /// planes (columns z_bottom, z_top: the planes at that step), wall contacts the JKR contacts with the planes.
  bool flat = false;
};
Deck build_walls_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const WallsSpec& spec,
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
