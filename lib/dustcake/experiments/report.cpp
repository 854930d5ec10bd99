#include "dustcake/experiments/report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/plot.hpp"

namespace dustcake::experiments {

Json model_json(const nbody::ModelConfig& c, double dt_fraction, const std::string& preset) {
  Json o = Json::object();
  for (nbody::Kind k : nbody::kKinds) o[std::string(nbody::to_string(k))] = c[k];
  o["twisting_modulus"] = std::string(contact::to_string(c.pair_options.twisting_modulus));
  o["rolling_critical"] = std::string(contact::to_string(c.pair_options.rolling_critical));
  o["hertz_prefactor"] = std::string(contact::to_string(c.pair_options.hertz_prefactor));
  o["dt_fraction_of_period"] = dt_fraction;
  o["preset"] = preset;
  return o;
}

// ------------------------------------------------------------------------------------------- collide
Json collide_analytic_json(const CollideSetup& s) {
  const auto pair = collision_pair(s);
  const auto& j = pair.jkr;
  Json a = Json::object();
  a["hysteresis_cycle_m_per_s"] = contact::v_crit_energy(pair.E_cycle, pair.mu);
  a["breaking_energy_m_per_s"] = contact::v_crit_energy(pair.E_break, pair.mu);
  if (pair.asperity_epsilon > 0.0)
    a["asperity_calibrated_m_per_s"] = contact::v_crit_asperity(
        pair.asperity_epsilon, pair.mu, j, contact::StickingEnergy::hysteresis_cycle, pair.options.hertz_prefactor);
  a["dominik_tielens_1997_m_per_s"] = contact::v_crit_dominik_tielens(j.gamma, j.E_star, j.R, s.material.density);
  a["chokshi_1993_m_per_s"] = contact::v_crit_chokshi(j.gamma, j.E_star, j.R, s.material.density);
  return a;
}

Json collision_json(const CollisionResult& r, const EngineFeatures& f) {
  Json js = Json::object();
  js["velocity_m_per_s"] = r.velocity;
  js["verdict"] = r.stuck ? "stick" : "bounce";
  js["restitution"] = r.restitution;
  js["contact_time_s"] = r.contact_time;
  js["energy_balance_error"] = f.energy_balance ? Json(r.energy_balance_error) : Json();
  return js;
}

// ------------------------------------------------------------------------------------------- chain
Json chain_criteria_json(const ChainResult& r) {
  Json c = Json::object();
  for (auto a : {Arrival::velocity_peak, Arrival::half_max, Arrival::threshold}) {
    Json e = Json::object();
    e["arrival_time_s"] = r.time(a);
    e["sound_speed_m_per_s"] = r.speed(a);
    c[to_string(a)] = e;
  }
  return c;
}

// ------------------------------------------------------------------------------------------- vibrate
std::string vibrate_csv(const VibrateSetup& s, const VibrateResult& ru, const VibrateResult& rd) {
  std::ostringstream os;
  os.precision(10);
  os << "# dustcake vibrate: " << s.material.name << ", r0 = " << s.radius << " m, amplitude " << s.amplitude
     << " delta0, T = " << ru.period << " s; energies in J relative to U(delta0); damped run: "
     << s.model[nbody::Kind::damping] << "\n";
  os << "t_s,t_over_T,E_kin_undamped_J,E_pot_undamped_J,E_total_undamped_J,E_kin_damped_J,E_pot_damped_J,"
        "E_total_damped_J,E_dissipated_damped_J\n";
  const std::size_t n = std::min(ru.t.size(), rd.t.size());
  for (std::size_t k = 0; k < n; ++k) {
    os << ru.t[k] << "," << ru.t[k] / ru.period << "," << ru.kinetic[k] << "," << ru.potential[k] << ","
       << ru.total[k] << "," << rd.kinetic[k] << "," << rd.potential[k] << "," << rd.total[k] << ",";
    if (std::isfinite(rd.dissipated[k])) os << rd.dissipated[k];
    os << "\n";
  }
  return os.str();
}

void plot_vibration(const VibrateSetup& s, const VibrateResult& ru, const VibrateResult& rd, const std::string& path) {
  io::PlotSpec p;
  p.title = "Vibrating pair (PD08 Fig. 4.2): " + s.material.name;
  p.xlabel = "t / T";
  p.ylabel = "energy / E0";
  io::Series a, b, c;
  a.label = "total, undamped";
  b.label = "total, damping " + s.model[nbody::Kind::damping];
  // The kinetic energy oscillates at 2/T and would alias at a few samples per period; the plot shows the
  // totals and the 5 % level that PD08's damping reaches after 100 periods instead.
  c.label = "5 % of E0 (PD08: reached after 100 T)";
  c.dashed = true;
  c.color = "#555555";
  for (std::size_t k = 0; k < ru.t.size(); ++k) {
    a.x.push_back(ru.t[k] / ru.period);
    a.y.push_back(ru.total[k] / ru.E0);
  }
  if (!ru.t.empty()) {
    c.x = {0.0, ru.t.back() / ru.period};
    c.y = {0.05, 0.05};
  }
  for (std::size_t k = 0; k < rd.t.size(); ++k) {
    b.x.push_back(rd.t[k] / rd.period);
    b.y.push_back(rd.total[k] / rd.E0);
  }
  p.series = {a, b, c};
  io::write_svg(p, path);
}

// ------------------------------------------------------------------------------------------- wave AGGREGATE
ReferenceSpeeds reference_speeds(const Material& mat, double r0, const contact::PairOptions& options) {
  // PD08 eqs. 4.29 and 4.33, n -> infinity.
  const auto pair = contact::pair_properties(mat, r0, contact::Geometry::sphere_sphere, options);
  const double m = contact::sphere_mass(r0, mat.density);
  ReferenceSpeeds s;
  s.chain = contact::chain_sound_speed(0, r0, pair.jkr.delta0, pair.jkr.k_n, m);
  s.rolling = contact::chain_sound_speed(
      0, r0, pair.jkr.delta0, contact::rolling_spring_constant(contact::RollingSpring::pd08, mat.surface_energy), m);
  return s;
}

Json pulse_json(const PulseResult& r) {
  Json j = Json::object();
  j["paired_control"] = true;
  j["pulse_measured"] = r.measured;
  j["pulse_speed_m_per_s"] = r.speed;
  j["pulse_speed_sigma_m_per_s"] = r.speed_sigma;
  j["pulse_intercept_s"] = r.intercept;
  j["pulse_note"] = r.note;
  j["pulse_bins_arrived"] = r.bins_arrived;
  j["pulse_bins_outliers"] = r.outliers;
  Json bins = Json::array();
  for (const auto& b : r.bins) {
    if (!b.grains) continue;
    Json x = Json::object();
    x["distance_m"] = b.distance;
    if (b.time >= 0)
      x["arrival_time_s"] = b.time;
    else
      x["arrival_time_s"] = nullptr;
    x["grains"] = b.grains;
    x["arrived"] = b.arrived;
    x["fitted"] = b.fitted;
    bins.push_back(x);
  }
  j["pulse_bins"] = bins;
  return j;
}

Json wave_run_json(const std::string& file, std::size_t grains, double phi, double force, const WaveResult& r,
                   const ReferenceSpeeds& ref) {
  Json j = Json::object();
  j["file"] = file;
  j["grains"] = static_cast<unsigned long>(grains);
  j["filling_factor"] = phi;
  j["force_N"] = force;
  j["threshold"] = r.threshold;
  j["pushed_grains"] = r.pushed;
  j["isolated_grains"] = r.isolated;
  j["responded_grains"] = r.responded;
  j["timed_grains"] = static_cast<unsigned long>(r.grains.size());
  j["length_m"] = r.length;
  j["far_mean_speed_m_per_s"] = r.far_mean_speed;
  j["front_speed_m_per_s"] = r.front_speed;
  j["far_max_response_time_s"] = r.far_max_time;
  j["rolling_speed_analytic_m_per_s"] = ref.rolling;
  j["chain_speed_analytic_m_per_s"] = ref.chain;
  j["steps"] = r.steps;
  j["dt_s"] = r.dt;
  Json prof = Json::array();
  for (const auto& b : r.profile) {
    if (!b.grains) continue;
    Json p = Json::object();
    p["distance_m"] = b.distance;
    p["speed_m_per_s"] = b.mean_speed;
    p["response_time_s"] = b.mean_time;
    p["grains"] = b.grains;
    prof.push_back(p);
  }
  j["profile"] = prof;
  return j;
}

std::string wave_csv_header() { return "file,force_N,grain,distance_m,response_time_s,speed_m_per_s\n"; }

std::string wave_csv_rows(const std::string& file, double force, const WaveResult& r) {
  std::ostringstream csv;
  csv.precision(10);
  for (const auto& g : r.grains)
    csv << file << "," << force << "," << g.index << "," << g.distance << "," << g.time << "," << g.speed << "\n";
  return csv.str();
}

// ------------------------------------------------------------------------------------------- compress (walls)
Json wall_json(const WallRun& r, const Json& engine_keys) {
  const auto& s = r.info.setup;
  Json j = Json::object();
  j["grains"] = static_cast<unsigned long>(r.info.grains);
  j["walls"] = to_string(s.walls);
  j["wall_speed_m_per_s"] = s.wall_speed;
  j["wall_radius_m"] = s.wall_radius;
  j["area_mode"] = to_string(s.area);
  j["pressure_from"] = s.mean_pressure ? "mean" : "max-filter";
  j["filter_steps"] = s.filter_steps;
  j["model"] = r.info.model;
  j["dt_s"] = r.info.dt;
  j["steps"] = r.info.steps;
  j["simulated_time_s"] = static_cast<double>(r.info.steps) * r.info.dt;
  j["monomer_radius_m"] = r.info.monomer_radius;
  j["inner_radius_m"] = r.info.inner_radius;
  j["initial_height_m"] = r.info.initial_height;
  j["initial_area_m2"] = r.info.initial_area;
  j["stop_reason"] = r.info.stop_reason;
  for (const auto& [k, v] : engine_keys.as_object()) j[k] = v;
  const auto& v = r.samples;
  if (!v.empty()) {
    j["filling_factor_initial"] = v.front().filling_factor;
    j["filling_factor_final"] = v.back().filling_factor;
    double pmax = 0;
    for (const auto& x : v) pmax = std::max(pmax, x.pressure);
    j["pressure_max_Pa"] = pmax;
    j["cross_section_growth_hull"] = v.back().growth_hull;
    j["cross_section_growth_gyration"] = v.back().growth_gyration;
  }
  Json curve = Json::array();
  for (const auto& x : v) {
    Json p = Json::object();
    p["pressure_Pa"] = x.pressure;
    p["filling_factor"] = x.filling_factor;
    p["filling_factor_error"] = x.filling_factor_error;
    p["pressure_mean_Pa"] = x.pressure_mean;
    p["cross_section_growth"] = x.growth_hull;
    curve.push_back(p);
  }
  j["curve"] = curve;
  j["complete"] = r.complete;
  return j;
}

std::string wall_csv(const WallRun& r) {
  const auto& s = r.info.setup;
  std::ostringstream os;
  os.precision(10);
  os << "dustcake compress (engine " << r.info.engine << "): " << r.info.grains << " grains, walls "
     << to_string(s.walls) << ", speed " << s.wall_speed << " m/s, S0 " << r.info.initial_area << " m^2, inner radius "
     << r.info.inner_radius << " m, filter " << s.filter_steps << " steps, area " << to_string(s.area);
  if (r.info.engine == "lammps") os << "; contacts counted as overlaps";
  return compress_csv(r.samples, os.str());
}

void plot_walls(const WallRun& r, const std::string& path) {
  const auto& s = r.info.setup;
  io::PlotSpec spec;
  spec.title = "Compression (" + r.info.engine + " engine): " + std::to_string(r.info.grains) + " grains, " +
               to_string(s.walls) + " walls, " + format_number(s.wall_speed) + " m/s";
  spec.xlabel = "pressure P [Pa]";
  spec.ylabel = "filling factor (inner cylinder)";
  spec.logx = true;
  io::Series filt, mean;
  filt.label = "P (max-of-" + std::to_string(s.filter_steps) + " filter)";
  filt.line = false;
  filt.markers = true;
  mean.label = "P (interval mean)";
  for (const auto& x : r.samples) {
    filt.x.push_back(x.pressure);
    filt.y.push_back(x.filling_factor);
    filt.y_lo.push_back(std::min(x.filling_factor, x.filling_factor_narrow));
    filt.y_hi.push_back(std::max(x.filling_factor, x.filling_factor_narrow));
    mean.x.push_back(x.pressure_mean);
    mean.y.push_back(x.filling_factor);
  }
  spec.series = {filt, mean};
  io::write_svg(spec, path);
}

// ------------------------------------------------------------------------------------------- compress --periodic
std::string isotropic_csv_header() { return "time_s,edge_m,volume_m3,pressure_Pa,filling_factor,coordination\n"; }

std::string isotropic_csv_row(const IsotropicSample& x) {
  std::ostringstream csv;
  csv.precision(10);
  csv << x.time << "," << x.edge << "," << x.volume << "," << x.pressure << "," << x.filling_factor << ","
      << x.coordination << "\n";
  return csv.str();
}

std::string isotropic_csv(const IsotropicResult& r, double edge_speed) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "# dustcake compress --periodic: " << r.grains << " grains, edge speed " << edge_speed << " m/s, dt " << r.dt
      << " s, virial pressure" << r.note << "\n";
  csv << isotropic_csv_header();
  for (const auto& x : r.samples) csv << isotropic_csv_row(x);
  return csv.str();
}

Json isotropic_json(const BoxRun& run, double edge_speed, const Json& engine_keys) {
  const IsotropicResult& r = run.result;
  Json j = Json::object();
  j["mode"] = "periodic";
  j["grains"] = static_cast<unsigned long>(r.grains);
  j["edge_speed_m_per_s"] = edge_speed;
  j["dt_s"] = r.dt;
  j["steps"] = r.steps;
  j["stop_reason"] = r.stop_reason;
  Json curve = Json::array();
  for (const auto& x : r.samples) {
    Json p = Json::object();
    p["pressure_Pa"] = x.pressure;
    p["filling_factor"] = x.filling_factor;
    p["coordination"] = x.coordination;
    curve.push_back(p);
  }
  j["curve"] = curve;
  j["initial_filling_factor"] = r.initial_filling_factor;
  for (const auto& [k, v] : engine_keys.as_object()) j[k] = v;
  j["complete"] = run.complete;
  Json probes = Json::array();
  for (const auto& p : r.probes) probes.push_back(probe_json(p));
  j["probes"] = probes;
  return j;
}

void plot_isotropic(const IsotropicResult& r, double edge_speed, const std::string& title, const std::string& path) {
  io::PlotSpec spec;
  spec.title = title + ": " + std::to_string(r.grains) + " grains";
  spec.xlabel = "pressure P [Pa]";
  spec.ylabel = "filling factor";
  spec.logx = true;
  io::Series ser;
  ser.label = "edge speed " + format_number(edge_speed) + " m/s";
  for (const auto& x : r.samples) {
    ser.x.push_back(x.pressure);
    ser.y.push_back(x.filling_factor);
  }
  spec.series = {ser};
  io::write_svg(spec, path);
}

// ------------------------------------------------------------------------------------------- probes, strength
Json probe_json(const ProbeResult& p) {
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

std::string probe_csv(const ProbeResult& p, const std::string& comment) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "# " << comment << "\n";
  csv << "time_s,edge_m,strain,volume_m3,pressure_Pa,filling_factor,coordination\n";
  for (const auto& x : p.curve)
    csv << x.time << "," << x.edge << "," << x.strain << "," << x.volume << "," << x.pressure << "," << x.filling_factor
        << "," << x.coordination << "\n";
  return csv.str();
}

Json moduli_json(const ModulusResult& r) {
  Json j = Json::object();
  j["filling_factor"] = r.filling_factor;
  j["pressure_Pa"] = r.pressure;
  j["amplitude"] = r.amplitude;
  j["strain_rate_per_s"] = r.strain_rate;
  j["duration_s"] = r.duration;
  j["bulk_modulus_Pa"] = r.bulk.modulus;
  j["bulk_modulus_sigma_Pa"] = r.bulk.sigma;
  j["shear_modulus_Pa"] = r.shear.modulus;
  j["shear_modulus_sigma_Pa"] = r.shear.sigma;
  j["p_wave_modulus_Pa"] = r.uniaxial.modulus;
  j["bulk_drift_Pa"] = r.bulk.drift;
  j["shear_drift_Pa"] = r.shear.drift;
  j["bulk_modulus_halved_Pa"] = r.bulk_half.modulus;
  j["shear_modulus_halved_Pa"] = r.shear_half.modulus;
  j["bulk_change"] = r.bulk_change;
  j["shear_change"] = r.shear_change;
  j["converged"] = r.converged;
  j["steps"] = r.steps;
  return j;
}

Json strength_json(const StrengthResult& r) {
  Json j = Json::object();
  j["mode"] = to_string(r.mode);
  j["axis"] = std::string(1, "xyz"[r.axis]);
  j["peak_stress_Pa"] = r.peak_stress;
  j["peak_strain"] = r.peak_strain;
  j["peak_passed"] = r.peak_passed;
  j["modulus_Pa"] = r.modulus;
  j["filling_factor"] = r.record.filling_factor;
  j["pressure_Pa"] = r.record.pressure;
  j["coordination"] = r.record.coordination;
  j["dt_s"] = r.record.dt;
  j["steps"] = r.record.steps;
  j["sample_steps"] = r.plan.sample_steps;
  j["stop_reason"] = r.record.stop_reason;
  j["samples"] = static_cast<unsigned long>(r.record.samples.size());
  return j;
}

std::string strength_csv(const StrengthResult& r, const std::string& comment) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "# " << comment << "\n";
  csv << "time_s,strain_x,strain_y,strain_z,stress_xx_Pa,stress_yy_Pa,stress_zz_Pa,pressure_Pa,response_Pa,"
         "filling_factor,coordination\n";
  for (const auto& x : r.record.samples)
    csv << x.time << "," << x.axis_strain.x() << "," << x.axis_strain.y() << "," << x.axis_strain.z() << ","
        << x.stress.x() << "," << x.stress.y() << "," << x.stress.z() << "," << x.pressure << ","
        << tensile_response(r.plan, x) << "," << x.filling_factor << "," << x.coordination << "\n";
  return csv.str();
}

namespace {
Json dissipation_json(const nbody::Dissipation& d) {
  Json j = Json::object();
  j["rolling"] = d.rolling;
  j["sliding"] = d.sliding;
  j["twisting"] = d.twisting;
  j["damping"] = d.damping;
  j["asperity"] = d.asperity;
  j["onset"] = d.onset;
  j["breaking"] = d.breaking;
  return j;
}
}  // namespace

Json relaxation_json(const RelaxationResult& r) {
  Json j = Json::object();
  j["filling_factor"] = r.filling_factor;
  j["pressure_Pa"] = r.pressure;
  j["coordination"] = r.coordination;
  j["settle_drift_Pa"] = r.settle_drift;
  j["dt_s"] = r.dt;
  j["grains"] = r.grains;
  j["steps"] = r.steps;
  j["rise_time_s"] = r.setup.rise_time;
  j["hold_time_s"] = r.setup.hold_time;
  j["period_s"] = r.setup.period;
  j["settle_time_s"] = r.setup.settle_time;
  j["affine_bulk_modulus_Pa"] = r.affine_bulk;
  j["affine_shear_modulus_Pa"] = r.affine_shear;
  Json curves = Json::array();
  for (const auto& c : r.curves) {
    Json k = Json::object();
    k["mode"] = c.mode == DeformMode::isotropic ? std::string("bulk") : std::string("shear");
    k["amplitude"] = c.amplitude;
    if (r.setup.period > 0) {
      k["storage_modulus_Pa"] = c.storage;
      k["loss_modulus_Pa"] = c.loss;
    } else {
      k["instant_modulus_Pa"] = c.instant;
      k["final_modulus_Pa"] = c.final;
      k["half_time_s"] = c.half_time;
      k["released_energy_J"] = c.released;
    }
    k["excess_dissipation_J"] = c.excess.empty() ? Json::object() : dissipation_json(c.excess.back());
    Json s = Json::object();
    s["rolling"] = c.slips_rolling.empty() ? 0.0 : c.slips_rolling.back();
    s["sliding"] = c.slips_sliding.empty() ? 0.0 : c.slips_sliding.back();
    s["twisting"] = c.slips_twisting.empty() ? 0.0 : c.slips_twisting.back();
    k["slipped_contacts"] = s;
    curves.push_back(k);
  }
  j["curves"] = curves;
  const auto& cs = r.control.samples;
  if (!cs.empty()) {
    j["control_pressure_change_Pa"] = cs.back().stress.mean() - cs.front().stress.mean();
    j["control_dissipation_J"] = dissipation_json(cs.back().dissipated);
    Json s = Json::object();
    s["rolling"] = cs.back().slipped_rolling;
    s["sliding"] = cs.back().slipped_sliding;
    s["twisting"] = cs.back().slipped_twisting;
    j["control_slipped_contacts"] = s;
  }
  return j;
}

std::string relaxation_csv(const RelaxationResult& r, const std::string& comment) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "# " << comment << "\n";
  csv << "run,mode,amplitude,time_s,modulus_Pa,plus_modulus_Pa,excess_rolling_J,excess_sliding_J,excess_twisting_J,"
         "excess_damping_J,excess_events_J,slipped_rolling,slipped_sliding,slipped_twisting,pressure_Pa,contacts\n";
  for (const auto& c : r.curves) {
    const char* mode = c.mode == DeformMode::isotropic ? "bulk" : "shear";
    for (std::size_t k = 0; k < c.time.size(); ++k) {
      const auto& d = c.excess[k];
      csv << "pair," << mode << "," << c.amplitude << "," << c.time[k] << "," << c.modulus[k] << "," << c.plus[k] << ","
          << d.rolling << "," << d.sliding << "," << d.twisting << "," << d.damping << ","
          << d.asperity + d.onset + d.breaking + d.event << "," << c.slips_rolling[k] << "," << c.slips_sliding[k] << ","
          << c.slips_twisting[k] << ",,\n";
    }
  }
  for (const auto& x : r.control.samples) {
    const auto& d = x.dissipated;
    csv << "control,,0," << x.time << ",,," << d.rolling << "," << d.sliding << "," << d.twisting << "," << d.damping << ","
        << d.asperity + d.onset + d.breaking + d.event << "," << x.slipped_rolling << "," << x.slipped_sliding << ","
        << x.slipped_twisting << "," << x.stress.mean() << "," << x.contacts << "\n";
  }
  return csv.str();
}

}  // namespace dustcake::experiments
