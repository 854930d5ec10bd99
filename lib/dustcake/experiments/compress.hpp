#pragma once
// Uniaxial compression of a cake between two walls, the PD08 set-up (PD08 sec. 4.3.1; physics.md sec. 8;
// docs/experiments.md "Compression between walls"). The cake's axis is z. The lower wall is fixed, the upper
// one moves down at a constant speed; sides free. Walls are either PD08 wall grains (two spheres of radius
// 1e-4 m, i.e. diameter 2e-2 cm, prescribed bodies) or true flat walls (nbody::Wall).
//
// Every step the normal force on both walls is recorded. The sample written every `sample_travel` of wall
// travel carries
//   F      = (F_z(top) - F_z(bottom)) / 2            mean of the two walls' normal forces [N]
//   F_filt = max of F over the last `filter_steps` steps  (PD08's max-of-ten filter; 1 = off)
//   F_mean = mean of F over the sample interval
//   P      = F_filt / S  (or F_mean / S with Pressure::mean), S = S0 (initial, default) or S(t) (current)
//   phi    = grain volume in the inner cylinder / its volume (exact partial volumes,
//            aggregate::sphere_cylinder_volume), radius R_in (default: cut radius - r0 = 6 um for the
//            PD08 cake), axis fixed, height = D - 2 R_wall (wall grains) or the wall distance (flat walls);
//            error = |phi(R_in) - phi(R_in - r0)|
//   S(t)   = cross-section, convex hull of the projected grain centres grown by r0 (common.hpp), and the
//            second-moment equivalent disc; growth = S(t) / S_hull(0).
// The curve starts when the walls have `start_contacts` contacts together (PD08: the 5th wall contact).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

enum class WallKind { grains, flat };
WallKind parse_wall_kind(const std::string&);  ///< "grains" | "flat"
std::string to_string(WallKind);

enum class AreaMode { initial, current };
AreaMode parse_area_mode(const std::string&);  ///< "initial" | "current"
std::string to_string(AreaMode);

/// PD08's pressure filter: the maximum of the last N values pushed (a ring buffer; fewer than N pushed: the
/// maximum of those, 0 before the first).
class MaxFilter {
 public:
  explicit MaxFilter(int n);
  void push(double v);
  double max() const;
  int size() const { return static_cast<int>(m_buf.size()); }
  const std::vector<double>& buffer() const { return m_buf; }
  long pushed() const { return m_pushed; }
  void restore(std::vector<double> buf, long pushed);

 private:
  std::vector<double> m_buf;
  long m_pushed = 0;
};

struct CompressSetup {
  WallKind walls = WallKind::grains;
  double wall_radius = 1e-4;     ///< PD08 wall grains: diameter 2e-2 cm [m]
  double wall_speed = 0.05;      ///< speed of the upper wall [m/s]
  double wall_gap = 0;           ///< initial gap between each wall and the nearest grain surface [m]
  nbody::ModelConfig model;      ///< default: the `default` preset, the paper's model (set by the constructor)
  double dt_fraction = 1.0 / 50.0;
  double inner_radius = 0;       ///< 0 = cut radius - r0 (cut cylinder) or hull-equivalent radius - r0 [m]
  int filter_steps = 10;         ///< max-of-N filter of the wall force; 1 = off
  AreaMode area = AreaMode::initial;
  bool mean_pressure = false;    ///< P from F_mean instead of F_filt
  int start_contacts = 5;        ///< wall contacts (both walls) that start the curve
  double max_pressure = 3e4;     ///< stop when P_mean reaches this [Pa]
  double max_compression = 0.8;  ///< stop when the height has shrunk by this fraction [1]
  double sample_travel = 0;      ///< wall travel between samples; 0 = initial height / 500 [m]
  double max_time = 0;           ///< stop after this simulated time; 0 = no limit [s]
  std::vector<double> snapshot_filling_factors;  ///< keep the cake when phi first reaches each of these
  CompressSetup();
};

struct CompressSample {
  double time = 0;            ///< [s]
  double travel = 0;          ///< upper-wall travel [m]
  double height = 0;          ///< D - 2 R_wall or the flat-wall distance [m]
  double force_top = 0, force_bottom = 0;  ///< normal forces on the walls at the sample step (> 0 compressive) [N]
  double force_filtered = 0;  ///< max-of-N filtered F [N]
  double force_mean = 0;      ///< mean F over the sample interval [N]
  double pressure = 0;        ///< the reported pressure (per setup) [Pa]
  double pressure_initial_area = 0, pressure_current_area = 0;  ///< F_filt / S0, F_filt / S(t) [Pa]
  double pressure_mean = 0;   ///< F_mean / S (per area mode) [Pa]
  double filling_factor = 0, filling_factor_narrow = 0, filling_factor_error = 0;  ///< [1]
  double area_hull = 0, area_gyration = 0;      ///< [m^2]
  double growth_hull = 0, growth_gyration = 0;  ///< over the values at the start [1]
  long wall_contacts = 0, contacts = 0;
  double coordination = 0;    ///< 2 (grain-grain contacts) / N [1]
};

/// The geometry of a wall compression, fixed before the first step (the same for both engines).
struct WallPlan {
  std::size_t grains = 0;     ///< cake grains (indices 0 .. grains-1)
  double r0 = 0;              ///< mean radius [m]
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();  ///< axis (x, y) of the inner cylinder and the wall grains [m]
  double inner_radius = 0;    ///< R_in [m]
  double S0 = 0;              ///< the area of P = F/S0 [m^2]
  double hull0 = 0, gyration0 = 0;  ///< cross-sections at t = 0 (common.hpp) [m^2]
  double z_bottom0 = 0, z_top0 = 0; ///< wall-grain centres (or flat-wall planes) at t = 0 [m]
};
WallPlan plan_walls(const aggregate::Aggregate& cake, const CompressSetup& s);

/// What the walls and grains look like at a sample step (either engine).
struct WallFrame {
  double time = 0;
  double z_lo = 0, z_hi = 0;              ///< inner faces of the walls (wall-grain surfaces on the axis, flat planes) [m]
  double force_top = 0, force_bottom = 0; ///< [N], > 0 compressive
  const std::vector<Eigen::Vector3d>* positions = nullptr;  ///< grain centres, the cake's first [m]
  const std::vector<double>* radii = nullptr;
  long contacts = 0, wall_contacts = 0;
};
/// The sampling rule of one step (either engine): pushes F = (F_top + F_bottom)/2 into the max-of-N filter and
/// the interval mean, starts the curve at start_contacts wall contacts, and says whether a sample is due (the
/// travel reached next_travel, which then advances by ds).
bool wall_sample_due(const CompressSetup& s, double ds, double F, double travel, long wall_contacts, MaxFilter& window,
                     double& sum_F, long& n_F, bool& started, double& next_travel);
/// The sample of a frame (pressures, inner-cylinder filling factor, cross-sections, coordination); resets the
/// interval mean.
CompressSample wall_sample(const CompressSetup& s, const WallPlan& plan, const WallFrame& f, const MaxFilter& window,
                           double& sum_F, long& n_F);
/// The inner-cylinder filling factor (exact partial volumes) with radius R_in and R_in - r0 between z_lo and z_hi.
std::pair<double, double> inner_filling_factor(const WallPlan& plan, const std::vector<Eigen::Vector3d>& x,
                                               const std::vector<double>& r, double z_lo, double z_hi);
/// The stopping rule after a sample: P_mean >= max_pressure, height <= (1 - max_compression) h0; "" = go on.
std::string wall_sample_stop(const CompressSetup& s, const CompressSample& x, double h0);
/// The stopping rule after a step: time >= max_time (> 0), height <= 4 r0; "" = go on.
std::string wall_step_stop(const CompressSetup& s, double time, double height, double r0);

struct CompressSnapshot {
  double filling_factor = 0, pressure = 0;
  aggregate::Aggregate cake;
};

/// The experiment as a resumable object: construct (from a cake or from a checkpoint), advance(), read.
class Compression {
 public:
  Compression(const aggregate::Aggregate& cake, const CompressSetup& setup);
  explicit Compression(const Checkpoint& ckpt);

  /// Steps until done() or `max_steps` more steps (<= 0: until done).
  void advance(long max_steps = 0);
  bool done() const { return m_done; }
  std::string stop_reason() const { return m_stop; }
  /// Fraction of the run (wall travel over the maximum travel, or pressure on a log scale) [0, 1].
  double progress() const;
  Checkpoint checkpoint() const;
  /// Called when a snapshot is taken (e.g. to write it at once, so a resumed run does not lose it).
  std::function<void(const CompressSnapshot&)> on_snapshot;

  const CompressSetup& setup() const { return m_setup; }
  const std::vector<CompressSample>& samples() const { return m_samples; }
  const std::vector<CompressSnapshot>& snapshots() const { return m_snapshots; }
  const nbody::System& system() const { return *m_sys; }
  long steps() const { return m_step; }
  double initial_height() const { return m_h0; }
  double initial_area() const { return m_S0; }       ///< S0 [m^2]
  double initial_hull_area() const { return m_A0; }  ///< hull cross-section at t = 0 [m^2]
  double inner_radius() const { return m_Rin; }
  /// Axis (x, y) of the inner cylinder and of the wall grains [m].
  Eigen::Vector2d axis() const { return m_axis; }
  /// Wall-grain centres (or flat-wall planes) at t = 0: bottom, top [m].
  std::pair<double, double> wall_z0() const { return {m_z_bot0, m_z_top0}; }
  double monomer_radius() const { return m_r0; }
  std::size_t grains() const { return m_free.size(); }
  /// The filling factor of the inner cylinder now (exact partial volumes) and with radius R_in - r0.
  std::pair<double, double> filling_factor() const;
  double height() const;
  /// Cake as an aggregate now (free grains, their contacts and pointers).
  aggregate::Aggregate cake() const;
  /// The run's geometry (as plan_walls gave it at the start).
  WallPlan plan() const;
  /// The inner faces of the walls now: bottom, top [m].
  std::pair<double, double> wall_faces() const;

 private:
  void build(const aggregate::Aggregate& cake);
  void step_once();
  void take_sample();
  double wall_force(int which) const;  ///< 0 bottom, 1 top; > 0 compressive [N]
  long wall_contact_count() const;

  CompressSetup m_setup;
  aggregate::Aggregate m_grains;  ///< cake + wall grains, initial positions, no contacts (for checkpoints)
  aggregate::Aggregate m_base;    ///< the input cake (provenance, materials)
  std::unique_ptr<nbody::System> m_sys;
  std::vector<int> m_free;        ///< cake grains
  int m_wall_grain[2] = {-1, -1};  ///< bottom, top (wall grains)
  Eigen::Vector2d m_axis = Eigen::Vector2d::Zero();
  double m_r0 = 0, m_Rin = 0, m_h0 = 0, m_S0 = 0, m_A0 = 0, m_ds = 0, m_vol_grains = 0;
  double m_z_top0 = 0, m_z_bot0 = 0;  ///< wall-grain centres or flat-wall planes at t = 0 [m]
  // running state
  long m_step = 0;
  bool m_started = false, m_done = false;
  std::string m_stop;
  MaxFilter m_window{1};  ///< last filter_steps values of F
  double m_sum_F = 0;
  long m_n_F = 0;
  double m_next_travel = 0;
  double m_last_P = 0;
  std::size_t m_next_snapshot = 0;
  std::vector<CompressSample> m_samples;
  std::vector<CompressSnapshot> m_snapshots;
};

struct RunControl {
  std::string checkpoint_path;   ///< "" = no checkpoints
  long checkpoint_steps = 0;     ///< every N steps (0 = off)
  double checkpoint_seconds = 0; ///< every N seconds of wall clock (0 = off)
  bool progress = true;          ///< progress line on stderr (only when it is a terminal)
  long stop_after_steps = 0;     ///< stop (as if interrupted) after this many steps of this call; 0 = off
  const Checkpoint* resume = nullptr;  ///< continue this checkpointed run instead (the set-up comes from it)
};

/// Runs to the end (or stop_after_steps), writing checkpoints as asked (and one at the end when a path is
/// set and the run was stopped early).
void run(Compression& c, const RunControl& rc);

/// CSV of the samples (header line with units, then one row per sample).
std::string compress_csv(const Compression& c);
/// The same CSV for samples from elsewhere (lammps::run_compress), with `comment` as its "# " line.
std::string compress_csv(const std::vector<CompressSample>& samples, const std::string& comment);
/// HDF5 of the curve: datasets per column + the run's parameters as attributes. Atomic.
void write_compress_hdf5(const Compression& c, const std::string& path, const std::string& command_line);

/// What the curve files record about a run: a Compression's (run_info), or a LAMMPS run's (lammps::run_compress).
struct CompressRunInfo {
  CompressSetup setup;
  std::string engine = "embedded";
  std::string model;           ///< description of the contact model
  double dt = 0;               ///< [s]
  std::size_t grains = 0;
  double monomer_radius = 0, inner_radius = 0, initial_height = 0, initial_area = 0, initial_hull_area = 0;
  long steps = 0;
  std::string stop_reason;
};
CompressRunInfo run_info(const Compression& c);
void write_compress_hdf5(const CompressRunInfo& info, const std::vector<CompressSample>& samples, const std::string& path,
                         const std::string& command_line);

}  // namespace dustcake::experiments
