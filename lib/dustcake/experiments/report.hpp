#pragma once
// The serialisers of the experiments' results, written once for every engine: the JSON objects of --json (SI;
// keys carry units), the CSV files and the SVG plots the commands write. The commands parse, plan, call the
// experiment on an Engine and hand the result to these.
#include <string>
#include <vector>

#include "dustcake/core/json.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/relax.hpp"

namespace dustcake::experiments {

// ----------------------------------------------------------------------------------- the model and the engine
/// {normal, damping, rolling, sliding, twisting, asperity, twisting_modulus, rolling_critical, hertz_prefactor,
///  dt_fraction_of_period, preset}: the six keywords, the closed-form conventions, the time step, and the preset
/// the keywords started from ("" = none given).
Json model_json(const nbody::ModelConfig& c, double dt_fraction, const std::string& preset);

// ----------------------------------------------------------------------------------- collide
/// The closed forms beside a collision experiment: {hysteresis_cycle, breaking_energy, asperity_calibrated (eps > 0),
/// dominik_tielens_1997, chokshi_1993}_m_per_s.
Json collide_analytic_json(const CollideSetup& s);
/// One impact: {velocity_m_per_s, verdict, restitution, contact_time_s, energy_balance_error (null when the
/// engine books no energies)}.
Json collision_json(const CollisionResult& r, const EngineFeatures& f);

// ----------------------------------------------------------------------------------- chain
/// {velocity-peak, half-max, threshold: {arrival_time_s, sound_speed_m_per_s}}.
Json chain_criteria_json(const ChainResult& r);

// ----------------------------------------------------------------------------------- vibrate
/// The undamped and damped runs side by side: t, t/T, then K, U, K + U of each, and the damped run's dissipated
/// energy (J, relative to U(delta0)).
std::string vibrate_csv(const VibrateSetup& damped, const VibrateResult& undamped, const VibrateResult& damped_run);
/// The totals over E0 of both runs and the 5 % level PD08's damping reaches after 100 periods (SVG, atomic).
void plot_vibration(const VibrateSetup& damped, const VibrateResult& undamped, const VibrateResult& damped_run,
                    const std::string& path);

// ----------------------------------------------------------------------------------- wave AGGREGATE
/// The analytic reference speeds of a material and radius: the chain (PD08 eq. 4.29, n -> inf, k_n) and the
/// rolling speed (eq. 4.33 with the PD08 rolling spring 6 pi gamma) [m/s].
struct ReferenceSpeeds {
  double chain = 0, rolling = 0;
};
ReferenceSpeeds reference_speeds(const Material& m, double r0, const contact::PairOptions& options);
/// One pushed cake: {file, grains, filling_factor, force_N, threshold, pushed/isolated/responded/timed_grains,
/// length_m, far_mean_speed_m_per_s, front_speed_m_per_s, far_max_response_time_s, rolling/chain
/// _speed_analytic_m_per_s, steps, dt_s, profile: [{distance_m, speed_m_per_s, response_time_s, grains}]}.
Json wave_run_json(const std::string& file, std::size_t grains, double filling_factor, double force,
                   const WaveResult& r, const ReferenceSpeeds& ref);
/// The controlled pulse speed (measure_pulse): {paired_control: true, pulse_measured, pulse_speed_m_per_s,
/// pulse_speed_sigma_m_per_s, pulse_intercept_s, pulse_note, pulse_bins_arrived, pulse_bins_outliers, pulse_bins: [{distance_m,
/// arrival_time_s (null: not arrived), grains, arrived, fitted}]}, merged into wave_run_json's object.
Json pulse_json(const PulseResult& r);
/// Per-grain rows "file,force_N,grain,distance_m,response_time_s,speed_m_per_s" (the header: wave_csv_header()).
std::string wave_csv_header();
std::string wave_csv_rows(const std::string& file, double force, const WaveResult& r);

// ----------------------------------------------------------------------------------- compress (walls)
/// The summary of a wall compression: {grains, walls, wall_speed_m_per_s, wall_radius_m, area_mode, pressure_from,
/// filter_steps, model, dt_s, steps, simulated_time_s, monomer_radius_m, inner_radius_m, initial_height_m,
/// initial_area_m2, stop_reason, <engine keys>, filling_factor_initial/final, pressure_max_Pa,
/// cross_section_growth_hull/_gyration, curve: [{pressure_Pa, filling_factor, filling_factor_error,
/// pressure_mean_Pa, cross_section_growth}], complete}. `engine_keys` are inserted after stop_reason.
Json wall_json(const WallRun& r, const Json& engine_keys);
/// The curve CSV of compress_csv with the run's one-line description.
std::string wall_csv(const WallRun& r);
/// phi(P): the filtered and the interval-mean pressure, phi's inner-cylinder band (SVG, atomic).
void plot_walls(const WallRun& r, const std::string& path);

// ----------------------------------------------------------------------------------- compress --periodic
/// time_s,edge_m,volume_m3,pressure_Pa,filling_factor,coordination, with a comment line (the result's note
/// appended).
std::string isotropic_csv(const IsotropicResult& r, double edge_speed);
/// The same columns, one row (the live log of a long run).
std::string isotropic_csv_header();
std::string isotropic_csv_row(const IsotropicSample& x);
/// {mode: periodic, grains, edge_speed_m_per_s, dt_s, steps, stop_reason, curve: [{pressure_Pa, filling_factor,
/// coordination}], initial_filling_factor, <engine keys>, complete, probes: [probe_json]}.
Json isotropic_json(const BoxRun& r, double edge_speed, const Json& engine_keys);
void plot_isotropic(const IsotropicResult& r, double edge_speed, const std::string& title, const std::string& path);

// ----------------------------------------------------------------------------------- probes, tension, shear
/// {filling_factor, pressure_Pa, bulk_modulus_Pa, bulk_modulus_sigma_Pa, tensile_strength_Pa, tensile_strain,
///  coordination, edge_speed_m_per_s, modulus_samples, sample_steps, steps, stop_reason}.
Json probe_json(const ProbeResult& p);
/// The expansion curve: time_s,edge_m,strain,volume_m3,pressure_Pa,filling_factor,coordination after a comment.
std::string probe_csv(const ProbeResult& p, const std::string& comment);
/// {mode, axis, peak_stress_Pa, peak_strain, peak_passed, modulus_Pa, filling_factor, pressure_Pa, coordination,
///  dt_s, steps, stop_reason, samples}.
Json strength_json(const StrengthResult& r);
/// The moduli probes: {filling_factor, pressure_Pa, amplitude, strain_rate_per_s, duration_s, bulk_modulus_Pa,
/// bulk_modulus_sigma_Pa, shear_modulus_Pa, shear_modulus_sigma_Pa, p_wave_modulus_Pa, bulk_drift_Pa,
/// shear_drift_Pa, bulk_modulus_halved_Pa, shear_modulus_halved_Pa, bulk_change, shear_change, converged, steps}.
Json moduli_json(const ModulusResult& r);
/// time_s,strain_x,strain_y,strain_z,stress_xx_Pa,stress_yy_Pa,stress_zz_Pa,pressure_Pa,response_Pa,
/// filling_factor,coordination after a comment.
std::string strength_csv(const StrengthResult& r, const std::string& comment);

// ----------------------------------------------------------------------------------- stress relaxation (relax.hpp)
/// {filling_factor, pressure_Pa, coordination, settle_drift_Pa, dt_s, grains, steps, rise_time_s, hold_time_s,
///  period_s, settle_time_s, curves: [{mode, amplitude, instant_modulus_Pa, final_modulus_Pa, half_time_s,
///  released_energy_J, storage_modulus_Pa, loss_modulus_Pa, excess_dissipation_J: {rolling, sliding, twisting,
///  damping, asperity, onset, breaking}, slipped_contacts: {rolling, sliding, twisting}}]}: the last sample's
/// dissipation and slips (beyond the control's).
Json relaxation_json(const RelaxationResult& r);
/// One row per curve and sample: mode, amplitude, time, modulus (+/-), one-sided modulus, the excess dissipation per
/// channel, the excess slipped contacts per channel; then the control's rows (its pressure and contacts).
std::string relaxation_csv(const RelaxationResult& r, const std::string& comment);

}  // namespace dustcake::experiments
