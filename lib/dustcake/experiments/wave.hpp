#pragma once
// Sound speed in an aggregate (PD08 sec. 4.3.2; docs/experiments.md "Sound speed in an aggregate"): a
// constant total force F along `direction` acts, shared equally, on the grains of the pushed layer (centres
// within `push_depth` of the rearmost centre plane); every other grain's response time is the first time its
// displacement along `direction` exceeds `threshold` (criterion displacement, the default) or its velocity
// along `direction` exceeds `threshold` (criterion velocity). Distance d_i = (x_i - x_rear) . direction
// from the rearmost centre plane; speed_i = d_i / t_i. The far-end speed is the
// mean of d_i / t_i over the responding grains in the last `far_fraction` of the extent. Grains without
// contacts are left out (they cannot respond). SI units.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::experiments {

class Engine;

enum class Response { displacement, velocity };
Response parse_response(const std::string&);  ///< "displacement" | "velocity"
std::string to_string(Response);

struct WaveSetup {
  double force = 5e-8;                            ///< total push force [N] (PD08: 5e-8 and 5e-6 N)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  double push_depth = 0;                          ///< pushed layer thickness; 0 = r0 [m]
  Response criterion = Response::displacement;
  double threshold = 0;                           ///< [m] or [m/s]; 0 = default (1e-10 m ~ delta0/2, or 1e-3 m/s)
  double duration = 0;                            ///< simulated time limit; 0 = until all respond, at most L / (1 m/s) [s]
  double far_fraction = 0.1;                      ///< far end = last 10 % of the extent [1]
  double bin = 0;                                 ///< distance bin of the speed profile; 0 = 2 r0 [m]
  double rolling_multiplier = 1;                  ///< extra factor on k_r (blocked rolling: large) [1]
  nbody::ModelConfig model;                       ///< default: the `default` preset (the paper's model)
  double dt_fraction = 1.0 / 50.0;
  /// Paired zero-push control: a second copy of the grains is stepped alongside without the push, and a grain's
  /// response is its displacement (velocity) along `direction` relative to its copy, i.e. the pushed signal alone
  /// (a relaxing sample moves both copies alike). Allows force = 0 (the control: no signal). On LAMMPS with the
  /// package only (lammps::run_push: the grains and their unpushed twins in one deck).
  bool paired_control = false;
  WaveSetup();
};

struct WaveGrain {
  int index = 0;
  double distance = 0;  ///< [m]
  double time = -1;     ///< response time (< 0: no response within the run) [s]
  double speed = 0;     ///< distance / time [m/s]
};

struct WaveBin {
  double distance = 0;  ///< bin centre [m]
  double mean_speed = 0, mean_time = 0;  ///< [m/s], [s]
  int grains = 0;
};

struct WaveResult {
  std::vector<WaveGrain> grains;  ///< all non-pushed grains with contacts
  std::vector<WaveBin> profile;   ///< speed versus distance
  double length = 0;              ///< largest distance [m]
  double far_mean_speed = 0;      ///< mean d/t over the far end [m/s]
  double far_max_time = 0;        ///< latest response at the far end [s]
  double front_speed = 0;         ///< slope of a least-squares fit d = c t + b over all responding grains [m/s]
  int responded = 0, pushed = 0, isolated = 0;
  double simulated_time = 0, dt = 0, threshold = 0;
  long steps = 0;
  double monomer_radius = 0;
};


/// The protocol of simulate_wave before any stepping, shared with the LAMMPS run (lammps::run_wave) so that
/// both engines push the same grains and time the same ones by the same threshold.
struct WavePlan {
  Eigen::Vector3d direction;          ///< unit push direction
  std::vector<int> pushed;            ///< grains of the pushed layer (each gets force / pushed.size())
  std::vector<Material> materials;    ///< the aggregate's, with rolling_multiplier applied
  WaveResult result;                  ///< grains (watched, distances), length, pushed, isolated, threshold, r0
  double t_max = 0;                   ///< simulated time limit [s]
  bool paired_control = false;        ///< WaveSetup::paired_control
  /// Optional stop rule (no --duration): per watched grain its depth bin (>= 0); the run stops once in every bin
  /// the lower median (ceil(n/2) of its n grains) has responded. Empty: until every grain responded.
  std::vector<int> bin_of;
};
WavePlan plan_wave(const aggregate::Aggregate& agg, const WaveSetup& s);
/// The statistics of simulate_wave (responded, far-end mean, front fit, profile) from res.grains' times.
void finish_wave(WaveResult& res, const WaveSetup& s);

/// The embedded engine's push: plan.result with the response times, dt, steps and simulated time filled in.
WaveResult simulate_push(const aggregate::Aggregate& agg, const WavePlan& plan, const WaveSetup& s);
/// The experiment on the embedded engine.
WaveResult simulate_wave(const aggregate::Aggregate& agg, const WaveSetup& s);
/// The experiment on `engine`.
WaveResult wave(Engine& engine, const aggregate::Aggregate& agg, const WaveSetup& s, const std::string& run);

/// Sound speed versus filling factor: each cake (e.g. compression snapshots) probed with the same set-up.
struct WavePhiPoint {
  double filling_factor = 0;  ///< of the cake (stats' filling factor, as given) [1]
  WaveResult result;
};

/// A periodic aggregate opened along `axis` (0, 1, 2 = x, y, z): that direction becomes open and the contacts
/// whose minimum image crosses its boundary are cut; the other directions keep their periodicity and the
/// positions (wrapped into [box_lo, box_hi)) are kept, so the result is a slab of thickness box edge with free
/// faces at box_lo and box_hi along `axis`. Throws InputError unless periodic along `axis`.
aggregate::Aggregate open_slab(const aggregate::Aggregate& periodic, int axis = 2);

/// Sound speed of a periodic snapshot (compress --periodic --snapshot / ProbeResult::snapshot): the wave
/// experiment (simulate_wave, with `base`'s settings, force `force` along +z) on open_slab(snapshot, 2), a slab
/// laterally periodic in x and y with free faces in z. The far-end speed is WaveResult::far_mean_speed [m/s],
/// the grains that responded WaveResult::responded. Grains start at rest (velocities are not in a snapshot).
WaveResult measure_sound_speed(const aggregate::Aggregate& periodic_snapshot, double force,
                               const WaveSetup& base = WaveSetup());
/// The same on `engine`.
WaveResult measure_sound_speed(Engine& engine, const aggregate::Aggregate& periodic_snapshot, double force,
                               const WaveSetup& base, const std::string& run);

// ----------------------------------------------------------------------------------- the controlled pulse speed
/// The pulse speed of a periodic snapshot that a relaxing sample cannot fool (docs/experiments.md "Pulse speed"):
/// the snapshot opened along z (open_slab), pushed on its bottom layer with a paired zero-push control
/// (WaveSetup::paired_control: the arrival is defined on the pushed signal, pushed minus control), the watched
/// grains binned in depth (bins of `bin`, default 2 r0); per bin the arrival time is the lower median of its grains'
/// arrivals (defined once half of them arrived, and unchanged by any longer run), and the speed is the inverse
/// slope of a time-of-flight line t = d / c + b over the bins (the offset b absorbs the threshold's delay): a
/// Theil-Sen line, then least squares over the bins within 3 robust sigma of it (a bin reached late through a
/// poorly connected corner is an outlier, counted). The run stops once every bin's median arrived (or at `wave.duration` / the default L / (1 m/s)), so
/// the result does not depend on the duration once it is long enough; bins whose median did not arrive are left
/// out and counted; the last bin (the far free face, where the reflection doubles the displacement) is not fitted.
struct PulseSetup {
  WaveSetup wave;                ///< force, threshold, criterion, model; paired_control is set by the measurement
  double bin = 0;                ///< depth bin width; 0 = 2 r0 [m]
  int min_bins = 3;              ///< fewer arrived bins: no speed
  PulseSetup();
};
struct PulseBin {
  double distance = 0;           ///< mean depth of the bin's grains [m]
  double time = -1;              ///< lower-median arrival (< 0: not arrived) [s]
  int grains = 0, arrived = 0;
  bool fitted = false;           ///< in the time-of-flight fit (the far-face bin is not)
};
struct PulseResult {
  double speed = 0, speed_sigma = 0;  ///< 1 / slope of the time-of-flight line and its 1-sigma [m/s]
  double intercept = 0;               ///< b [s]
  bool measured = false;              ///< >= min_bins bins arrived and slope > 2 sigma
  std::string note;                   ///< why not measured ("" when measured)
  std::vector<PulseBin> bins;
  int bins_arrived = 0;               ///< bins whose median arrived (the far-face bin not counted)
  int outliers = 0;                   ///< of those, bins off the robust time-of-flight line (not fitted)
  double force = 0;                   ///< [N]
  WaveResult wave;                    ///< the per-grain arrivals on the pushed signal (finish_wave statistics)
};
/// The analysis of a paired-control push (bins, medians, the time-of-flight fit).
PulseResult finish_pulse(WaveResult w, const PulseSetup& s, double bin);
/// The measurement on `engine` (needs EngineFeatures::paired_control).
PulseResult measure_pulse(Engine& engine, const aggregate::Aggregate& periodic_snapshot, const PulseSetup& s,
                          const std::string& run);
PulseResult measure_pulse(const aggregate::Aggregate& periodic_snapshot, const PulseSetup& s = PulseSetup());

}  // namespace dustcake::experiments
