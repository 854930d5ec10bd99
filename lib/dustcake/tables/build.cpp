#include "dustcake/tables/build.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#endif

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/lammps/runner.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/grid.hpp"
#include "dustcake/tables/io.hpp"

namespace dustcake::tables {

namespace {

constexpr double reference_strain_rate = 3.5e3;  // [1/s], silica-pd08 at 0.6 um: the quasi-static rate within 10 %
                                                 // (docs/validation.md "Size, seeds and rate"; docs/tables.md)
constexpr double reference_radius = 0.6e-6;     // [m]
constexpr double cake_filling_factor = 0.15;    // W chosen so the cake is about a cube at this phi
constexpr double grid_phi_min = 0.01, grid_phi_max = 0.74;
constexpr double bin_width = 0.01;
constexpr double sigma_ln_floor = 0.01;         // smallest relative error given to a bin in the fits
// Part of every run key with the dustcake version: bump it when the set-up or the content of a run changes, so
// that old run files are recomputed. (The git sha is recorded in each file but not keyed, so that a rebuild
// after an unrelated commit still resumes.)
constexpr int campaign_revision = 4;
constexpr double probe_max_strain = 0.02;  // expansion probes stop at this linear strain (cost: ~5 % of a run each)
// Window of the unloading modulus: the elastic (affine normal) response of a cake lasts ~1e-4 of linear strain,
// then rolling relaxes the network and -dP/dlnV turns negative; the probes' default 2e-3 measures that relaxation.
constexpr double probe_modulus_strain = 1e-4;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string fmt(double v) { return format_exact(v); }

std::string radius_tag(double r0) {
  std::ostringstream os;
  os << std::llround(r0 * 1e9) << "nm";
  return os.str();
}

std::string safe_name(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

}  // namespace

std::string to_string(Quality q) {
  switch (q) {
    case Quality::quick: return "quick";
    case Quality::standard: return "standard";
    case Quality::high: return "high";
  }
  return "?";
}

Quality parse_quality(const std::string& s) {
  if (s == "quick") return Quality::quick;
  if (s == "standard") return Quality::standard;
  if (s == "high") return Quality::high;
  throw InputError("--quality", "\"" + s + "\"", "one of quick, standard, high");
}

QualityPreset quality_preset(Quality q) {
  switch (q) {
    case Quality::quick: return {2, 250, "a few minutes on 2 cores (tests, trying materials)"};
    case Quality::standard: return {3, 400, "the shipped tables: ~25 min per material on 2 idle cores"};
    case Quality::high: return {8, 10000, "a cluster (many cores; --engine lammps once available)"};
  }
  return {};
}

double rolling_sound_speed(const Material& m, double r0) {
  const auto p = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double k_roll = contact::rolling_spring_constant(contact::RollingSpring::pd08, m.surface_energy);
  return contact::chain_sound_speed(0, r0, p.jkr.delta0, k_roll, contact::sphere_mass(r0, m.density));
}

double campaign_strain_rate(const Material& m, double r0) {
  const Material ref = find_material("silica-pd08");
  const double rate_ref = rolling_sound_speed(ref, reference_radius) / reference_radius;
  return reference_strain_rate * (rolling_sound_speed(m, r0) / r0) / rate_ref;
}

const std::vector<double>& campaign_probe_phi() {
  static const std::vector<double> v{0.2, 0.25, 0.3, 0.35, 0.4};
  return v;
}

double campaign_sound_force(const Material& m, double r0) {
  const Material ref = find_material("silica-pd08");
  const double fc_ref = contact::pair_properties(ref, reference_radius, contact::Geometry::sphere_sphere).jkr.Fc;
  return 5e-8 * contact::pair_properties(m, r0, contact::Geometry::sphere_sphere).jkr.Fc / fc_ref;
}

double campaign_cake_width(std::size_t grains, double r0) {
  return std::cbrt(static_cast<double>(grains) * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0 / cake_filling_factor);
}

CompressionEngine compression_engine(const std::string& name, int ranks) {
  if (name == "embedded") {
    if (ranks != 1)
      throw InputError("--ranks", std::to_string(ranks), "1 with --engine embedded (use --threads for concurrent seeds)");
    return [](const aggregate::Aggregate& a, const experiments::IsotropicSetup& s, const experiments::IsotropicObserver& o) {
      return experiments::run_isotropic(a, s, false, o);
    };
  }
  if (name == "lammps") {
    if (ranks < 1) throw InputError("--ranks", std::to_string(ranks), ">= 1");
    // The strength points on LAMMPS (lammps::run_isotropic, the same box, rate and stopping rules). LAMMPS has
    // no asperity model (dropped) and the expansion probes and snapshots need the embedded engine, so a LAMMPS
    // table has compressive strength (and coordination) only; docs/tables.md. Each run's deck directory is kept
    // in the system temporary directory (its path is in the run's stop reason on error).
    return [ranks](const aggregate::Aggregate& a, const experiments::IsotropicSetup& s0, const experiments::IsotropicObserver&) {
      experiments::IsotropicSetup s = s0;
      s.model.asperity = "none";
      s.probe_phi.clear();
      s.snapshot_phi.clear();
      lammps::RunOptions ro;
      ro.ranks = ranks;
      std::string tmpl = (std::filesystem::temp_directory_path() / "dustcake-table-lammps-XXXXXX").string();
      if (!mkdtemp(tmpl.data())) throw IoError("cannot create a LAMMPS run directory from " + tmpl);
      return lammps::run_isotropic(a, s, ro, tmpl);
    };
  }
  throw InputError("--engine", "\"" + name + "\"", "embedded or lammps");
}

// ---------------------------------------------------------------------------------------------------------
// Run files

std::string run_to_text(const RunRecord& r, const std::string& key) {
  std::ostringstream os;
  os << "# dustcake table build run\n"
     << "# key: " << key << "\n"
     << "# git_sha: " << git_sha << "\n"
     << "# seed: " << r.seed << "\n"
     << "# grains: " << r.grains << "\n"
     << "# steps: " << r.steps << "\n"
     << "# dt: " << fmt(r.dt) << "\n"
     << "# edge_speed: " << fmt(r.edge_speed) << "\n"
     << "# initial_edge: " << fmt(r.initial_edge) << "\n"
     << "# wall_seconds: " << fmt(r.wall_seconds) << "\n"
     << "# stop_reason: " << r.stop_reason << "\n"
     << "time_s,edge_m,volume_m3,filling_factor,pressure_Pa,coordination\n";
  for (const auto& x : r.samples)
    os << fmt(x.time) << "," << fmt(x.edge) << "," << fmt(x.volume) << "," << fmt(x.filling_factor) << ","
       << fmt(x.pressure) << "," << fmt(x.coordination) << "\n";
  for (const auto& q : r.probes)
    os << "# probe: " << fmt(q.phi) << " " << fmt(q.pressure) << " " << fmt(q.bulk_modulus) << " "
       << fmt(q.bulk_modulus_sigma) << " " << fmt(q.tensile_strength) << " " << fmt(q.tensile_strain) << " "
       << fmt(q.coordination) << " " << fmt(q.sound_speed) << " " << q.sound_responded << "\n";
  os << "# end\n";
  return os.str();
}

bool run_from_text(const std::string& text, const std::string& key, RunRecord& r) {
  std::istringstream is(text);
  std::string line;
  std::map<std::string, std::string> meta;
  bool header = false, end = false;
  RunRecord out;
  try {
    while (std::getline(is, line)) {
      if (line == "# end") {
        end = true;
        break;
      }
      if (line.rfind("# probe: ", 0) == 0) {
        std::istringstream ps(line.substr(9));
        ProbeRecord q;
        std::string f[9];
        for (auto& v : f)
          if (!(ps >> v)) return false;
        q.phi = std::stod(f[0]);
        q.pressure = std::stod(f[1]);
        q.bulk_modulus = std::stod(f[2]);
        q.bulk_modulus_sigma = std::stod(f[3]);
        q.tensile_strength = std::stod(f[4]);
        q.tensile_strain = std::stod(f[5]);
        q.coordination = std::stod(f[6]);
        q.sound_speed = std::stod(f[7]);
        q.sound_responded = std::stoi(f[8]);
        out.probes.push_back(q);
        continue;
      }
      if (line.rfind("# ", 0) == 0) {
        const auto c = line.find(": ");
        if (c != std::string::npos) meta[line.substr(2, c - 2)] = line.substr(c + 2);
        continue;
      }
      if (!header) {
        header = true;
        continue;
      }
      experiments::IsotropicSample x;
      std::istringstream ls(line);
      std::string f[6];
      for (auto& v : f)
        if (!std::getline(ls, v, ',')) return false;
      x.time = std::stod(f[0]);
      x.edge = std::stod(f[1]);
      x.volume = std::stod(f[2]);
      x.filling_factor = std::stod(f[3]);
      x.pressure = std::stod(f[4]);
      x.coordination = std::stod(f[5]);
      out.samples.push_back(x);
    }
    if (!end || meta["key"] != key) return false;
    out.seed = std::stoull(meta.at("seed"));
    out.grains = std::stoull(meta.at("grains"));
    out.steps = std::stol(meta.at("steps"));
    out.dt = std::stod(meta.at("dt"));
    out.edge_speed = std::stod(meta.at("edge_speed"));
    out.initial_edge = std::stod(meta.at("initial_edge"));
    out.wall_seconds = std::stod(meta.at("wall_seconds"));
    out.stop_reason = meta.at("stop_reason");
  } catch (const std::exception&) {
    return false;
  }
  r = std::move(out);
  return true;
}

// ---------------------------------------------------------------------------------------------------------
// Binning

std::vector<StrengthBin> bin_strength(const std::vector<RunRecord>& runs, double dphi) {
  require_positive("bin width", dphi);
  // Per run and bin: mean pressure, mean phi, count.
  struct Acc {
    double p = 0, phi = 0;
    long n = 0;
    double p2 = 0, c = 0, c2 = 0;
  };
  std::map<long, std::vector<Acc>> per;  // bin -> per run
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const auto& x : runs[k].samples) {
      const long b = static_cast<long>(std::floor(x.filling_factor / dphi));
      auto& v = per[b];
      v.resize(runs.size());
      v[k].p += x.pressure;
      v[k].p2 += x.pressure * x.pressure;
      v[k].phi += x.filling_factor;
      v[k].c += x.coordination;
      v[k].c2 += x.coordination * x.coordination;
      ++v[k].n;
    }
  std::vector<StrengthBin> out;
  for (const auto& [b, v] : per) {
    StrengthBin sb;
    std::vector<double> means, cmeans;
    double phi = 0;
    for (const auto& a : v)
      if (a.n > 0) {
        means.push_back(a.p / static_cast<double>(a.n));
        cmeans.push_back(a.c / static_cast<double>(a.n));
        phi += a.phi / static_cast<double>(a.n);
        sb.samples += a.n;
      }
    sb.seeds = static_cast<int>(means.size());
    sb.phi = phi / sb.seeds;
    double m = 0;
    for (double x : means) m += x;
    m /= sb.seeds;
    sb.pressure = m;
    double cm = 0;
    for (double x : cmeans) cm += x;
    cm /= sb.seeds;
    sb.coordination = cm;
    if (sb.seeds >= 2) {
      double s2 = 0, c2 = 0;
      for (double x : means) s2 += (x - m) * (x - m);
      for (double x : cmeans) c2 += (x - cm) * (x - cm);
      sb.sigma = std::sqrt(s2 / (sb.seeds - 1) / sb.seeds);
      sb.coordination_sigma = std::sqrt(c2 / (sb.seeds - 1) / sb.seeds);
    } else {
      // One seed: the standard error of the samples in the bin (correlated samples: understated).
      for (const auto& a : v)
        if (a.n > 1) {
          const double mu = a.p / static_cast<double>(a.n);
          const double var = std::max(0.0, a.p2 / static_cast<double>(a.n) - mu * mu) * static_cast<double>(a.n) /
                             static_cast<double>(a.n - 1);
          sb.sigma = std::sqrt(var / static_cast<double>(a.n));
          const double cmu = a.c / static_cast<double>(a.n);
          const double cvar = std::max(0.0, a.c2 / static_cast<double>(a.n) - cmu * cmu) * static_cast<double>(a.n) /
                              static_cast<double>(a.n - 1);
          sb.coordination_sigma = std::sqrt(cvar / static_cast<double>(a.n));
        }
    }
    out.push_back(sb);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Campaign

namespace {

struct Plan {
  Material material;
  double r0 = 0;
  Quality quality = Quality::standard;
  int seeds = 0;
  std::size_t grains = 0;
  double strain_rate = 0, width = 0;
  std::string work_dir;
};

/// The PD08 model (experiments::pd08_model); without the plastic asperities for materials that have no
/// asperity_epsilon (all but silica-pd08).
nbody::ModelConfig campaign_model(const Material& m) {
  nbody::ModelConfig mc = experiments::pd08_model();
  if (!(m.asperity_epsilon > 0)) mc.asperity = "none";
  return mc;
}

std::string model_text(const nbody::ModelConfig& m) {
  return "normal=" + m.normal + ",damping=" + m.damping + ",rolling=" + m.rolling + ",sliding=" + m.sliding +
         ",twisting=" + m.twisting + ",asperity=" + m.asperity;
}

std::string run_key(const BuildConfig& c, const Plan& p, std::uint64_t seed) {
  std::ostringstream os;
  os << "material=" << p.material.name << ";radius=" << fmt(p.r0) << ";quality=" << to_string(p.quality)
     << ";seed=" << seed << ";grains=" << p.grains << ";strain_rate=" << fmt(p.strain_rate)
     << ";model=" << model_text(campaign_model(p.material)) << ";max_phi=" << fmt(c.max_filling_factor) << ";max_pressure=" << fmt(c.max_pressure) << ";engine=" << c.engine
     << ";dustcake=" << version_string << ";campaign_revision=" << campaign_revision;
  return os.str();
}

std::string run_file(const Plan& p, std::uint64_t seed) {
  return (std::filesystem::path(p.work_dir) /
          (safe_name(p.material.name) + "_" + radius_tag(p.r0) + "_" + to_string(p.quality) + "_g" +
           std::to_string(p.grains) + "_s" + std::to_string(seed) + ".csv"))
      .string();
}

RunRecord compute_run(const BuildConfig& c, const Plan& p, std::uint64_t seed, const CompressionEngine& engine,
                      std::atomic<double>& fraction) {
  const double t0 = wall_now();
  aggregate::BuildOptions bo;
  bo.kind = aggregate::Kind::rbd;
  bo.grains = p.grains;
  bo.radius = p.r0;
  bo.material = c.material;
  bo.seed = seed;
  bo.periodic = true;
  bo.substrate_width = p.width;
  const aggregate::Aggregate agg = aggregate::build(bo);
  const nbody::PeriodicBox box = experiments::isotropic_initial_box(agg);
  const double L0 = box.length().mean();
  double vol = 0;
  for (double r : agg.radius) vol += contact::sphere_volume(r);
  experiments::IsotropicSetup s;
  s.model = campaign_model(p.material);
  s.edge_speed = p.strain_rate * L0;
  s.max_filling_factor = c.max_filling_factor;
  s.max_pressure = c.max_pressure;
  const double phi0 = vol / box.volume();
  for (double q : campaign_probe_phi())
    if (q > phi0 + 0.02 && q < c.max_filling_factor) s.probe_phi.push_back(q);
  s.probe.max_strain = probe_max_strain;
  s.probe.modulus_strain = probe_modulus_strain;
  // Progress: the edge shrinks linearly in time; it ends (at the latest) where phi = max_filling_factor.
  const double L_end = L0 * std::cbrt(vol / box.volume() / c.max_filling_factor);
  auto observer = [&](const experiments::IsotropicSample& x) {
    fraction.store(std::clamp((L0 - x.edge) / std::max(L0 - L_end, 1e-30), 0.0, 1.0));
  };
  const auto res = engine(agg, s, observer);
  RunRecord r;
  r.seed = seed;
  r.grains = res.grains;
  r.steps = res.steps;
  r.dt = res.dt;
  r.edge_speed = s.edge_speed;
  r.initial_edge = L0;
  r.stop_reason = res.stop_reason;
  r.samples = res.samples;
  experiments::WaveSetup ws;
  ws.model = s.model;
  const double force = campaign_sound_force(p.material, p.r0);
  for (const auto& pr : res.probes) {
    ProbeRecord q;
    q.phi = pr.filling_factor;
    q.pressure = pr.pressure;
    q.bulk_modulus = pr.bulk_modulus;
    q.bulk_modulus_sigma = pr.bulk_modulus_sigma;
    q.tensile_strength = pr.tensile_strength;
    q.tensile_strain = pr.tensile_strain;
    q.coordination = pr.coordination;
    const auto w = experiments::measure_sound_speed(pr.snapshot, force, ws);
    q.sound_speed = w.far_mean_speed;
    q.sound_responded = w.responded;
    r.probes.push_back(q);
  }
  r.wall_seconds = wall_now() - t0;
  return r;
}

double chi2_reduced(const FitRecord& f, const std::vector<double>& phi, const std::vector<double>& q,
                    const std::vector<double>& sl) {
  double chi2 = 0;
  int free_p = 0;
  for (const auto& par : f.parameters)
    if (!par.fixed) ++free_p;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double r = (std::log(fit_value(f, phi[i])) - std::log(q[i])) / sl[i];
    chi2 += r * r;
  }
  const int dof = static_cast<int>(phi.size()) - free_p;
  return dof > 0 ? chi2 / dof : 1.0;
}

/// Weighted fit (sigma_ln per bin) whose covariance is scaled by max(1, chi^2/dof): the band covers both the
/// seed-to-seed scatter and the misfit of the functional form.
void scale_covariance(FitRecord& f, const std::vector<double>& phi, const std::vector<double>& q,
                      const std::vector<double>& sl) {
  const double s = std::max(1.0, chi2_reduced(f, phi, q, sl));
  for (double& v : f.covariance) v *= s;
  f.extra_numbers.emplace_back("covariance_scale_chi2_reduced", s);
}

struct Subset {
  std::vector<double> phi, q, sl;
};

Subset subset(const std::vector<StrengthBin>& bins, double lo, double hi) {
  Subset s;
  for (const auto& b : bins)
    if (b.phi >= lo && b.phi <= hi) {
      s.phi.push_back(b.phi);
      s.q.push_back(b.pressure);
      s.sl.push_back(std::max(sigma_ln_floor, b.sigma / b.pressure));
    }
  return s;
}

Table assemble_table(const BuildConfig& c, const Plan& p, BuildResult& br) {
  br.bins = bin_strength(br.runs, bin_width);
  const auto& bins = br.bins;
  // Simulated range: bins reached by at least half of the seeds; from the top down as long as the mean pressure
  // is positive (log fits), then up from there to the first significant bin, mean above 2 sigma (below it the box
  // has not closed on the cake, or the virial pressure is noise about zero).
  std::size_t last = bins.size();
  while (last > 0 && 2 * bins[last - 1].seeds < p.seeds) --last;
  std::size_t first = last;
  while (first > 0 && bins[first - 1].pressure > 0) --first;
  // (two consecutive significant bins, so that one noise bin passing the 2-sigma test by chance is not enough)
  auto significant = [&](std::size_t i) { return i < last && bins[i].pressure > 2.0 * bins[i].sigma; };
  while (first < last && !(significant(first) && (first + 1 == last || significant(first + 1)))) ++first;
  std::vector<StrengthBin> used(bins.begin() + static_cast<std::ptrdiff_t>(first), bins.begin() + static_cast<std::ptrdiff_t>(last));
  if (used.size() < 6)
    throw DomainError("table build: only " + std::to_string(used.size()) +
                      " load-bearing phi bins (>= 6 needed for the fits); use more --grains or --seeds");
  const double lo = used.front().phi, hi = used.back().phi;
  br.valid_phi_min = lo;
  br.valid_phi_max = hi;
  Subset all = subset(used, lo, hi);

  FitOptions fo;
  fo.sigma_ln = all.sl;
  FitRecord sfree = fit_sirono_strength(all.phi, all.q, fo);
  sfree.name = "sirono_geretshauser_free";
  scale_covariance(sfree, all.phi, all.q, all.sl);
  FitOptions fs = miluphcuda_safe_fit_options();
  fs.sigma_ln = all.sl;
  FitRecord ssafe = fit_sirono_strength(all.phi, all.q, fs);
  scale_covariance(ssafe, all.phi, all.q, all.sl);
  ssafe.extra_text.emplace_back("note", "constrained to phi0 < 0.125 and phimax > 0.58 (miluphcuda_safe_fit_options) "
                                        "so that miluphcuda evaluates it without NaN; the table uses sirono_geretshauser_free");
  const double third = (hi - lo) / 3.0;
  Subset low = subset(used, lo, lo + third), high = subset(used, hi - third, hi);
  if (low.phi.size() < 3) low = subset(used, lo, used[std::min<std::size_t>(2, used.size() - 1)].phi);
  if (high.phi.size() < 3) high = subset(used, used[used.size() - 3].phi, hi);
  FitOptions fl;
  fl.sigma_ln = low.sl;
  FitRecord plow = fit_power_law(low.phi, low.q, "compressive_strength_low_density_power_law", "compressive_strength", "Pa", 0, fl);
  scale_covariance(plow, low.phi, low.q, low.sl);
  FitOptions fh;
  fh.sigma_ln = high.sl;
  FitRecord phigh = fit_power_law(high.phi, high.q, "compressive_strength_high_density_power_law", "compressive_strength", "Pa", 0, fh);
  scale_covariance(phigh, high.phi, high.q, high.sl);
  phigh.extra_text.emplace_back("note", "its exponent n continues the table above the simulated range");

  // Sigma on the table: clamp below the simulated range, the free Sirono fit inside, above it a power law
  // from the fit's value at the top with the high-density exponent n (>= 0).
  const double n_hi = std::max(0.0, phigh.value("n")), sn_hi = phigh.sigma("n");
  const double s_top = fit_value(sfree, hi), s_bot = fit_value(sfree, lo);
  auto sigma_value = [&](double phi) {
    if (phi < lo) return s_bot;
    if (phi <= hi) return fit_value(sfree, phi);
    return s_top * std::pow(phi / hi, n_hi);
  };
  GridOptions go;
  go.max_dlogq = 0.05;
  go.max_dphi = 0.02;
  std::vector<double> grid = merge_grids({refined_grid(sigma_value, grid_phi_min, grid_phi_max, go), {lo, hi}}, 1e-6);

  // 1-sigma band of ln Sigma inside the range: from the fit covariance (fit_sigma). When the Sirono form is
  // degenerate (phimax > 1: the data show no divergence and the form turns into a power law in phi - phi0, with
  // huge, correlated parameters), linear propagation of that covariance is meaningless; the band is then a
  // parametric bootstrap: 64 refits to the bin means perturbed by their sigma_ln x sqrt(max(1, chi2/dof))
  // (fixed seed), sd of ln Sigma over the refits.
  std::vector<double> inside;
  for (double phi : grid)
    if (phi >= lo && phi <= hi) inside.push_back(phi);
  std::vector<double> band(inside.size());
  bool degenerate = !(sfree.value("phimax") <= 1.0);
  for (std::size_t i = 0; i < inside.size(); ++i) {
    band[i] = fit_sigma(sfree, inside[i]) / fit_value(sfree, inside[i]);
    if (!(std::isfinite(band[i]) && band[i] < 1.0)) degenerate = true;
  }
  std::string band_method = "1-sigma band from the fit covariance (scaled by max(1, chi2/dof))";
  if (degenerate) {
    const double scale = std::sqrt(std::max(1.0, chi2_reduced(sfree, all.phi, all.q, all.sl)));
    std::mt19937_64 rng(20261213);
    std::normal_distribution<double> z(0.0, 1.0);
    std::vector<double> sum(inside.size(), 0.0), sum2(inside.size(), 0.0);
    int n_ok = 0;
    for (int rep = 0; rep < 64; ++rep) {
      std::vector<double> q = all.q;
      for (std::size_t i = 0; i < q.size(); ++i) q[i] *= std::exp(all.sl[i] * scale * z(rng));
      try {
        const FitRecord f = fit_sirono_strength(all.phi, q, fo);
        for (std::size_t i = 0; i < inside.size(); ++i) {
          const double v = std::log(fit_value(f, inside[i]));
          sum[i] += v;
          sum2[i] += v * v;
        }
        ++n_ok;
      } catch (const Error&) {
      }
    }
    if (n_ok < 16) throw DomainError("table build: the bootstrap of the Sirono fit failed (" + std::to_string(n_ok) + " of 64 refits)");
    for (std::size_t i = 0; i < inside.size(); ++i) {
      const double m = sum[i] / n_ok;
      band[i] = std::sqrt(std::max(0.0, sum2[i] / n_ok - m * m) * n_ok / (n_ok - 1));
    }
    band_method = "1-sigma band from a parametric bootstrap (" + std::to_string(n_ok) +
                  " refits to the bin means perturbed by their errors; the Sirono fit is degenerate, phimax = " +
                  format_number(sfree.value("phimax")) + " > 1, so its covariance is not used)";
    sfree.extra_text.emplace_back("band", band_method);
  }
  auto band_at = [&](double phi) {
    for (std::size_t i = 0; i < inside.size(); ++i)
      if (inside[i] == phi) return band[i];
    throw DomainError("table build: no band at phi = " + format_exact(phi));
  };
  const double srel_top = band_at(inside.back()), sig_bot = s_bot * band_at(inside.front());

  MaterialInfo mi;
  mi.name = p.material.name;
  mi.monomer_radius = p.r0;
  mi.matrix_density = p.material.density;
  mi.surface_energy = p.material.surface_energy;
  mi.youngs_modulus = p.material.youngs_modulus;
  mi.poisson_ratio = p.material.poisson_ratio;
  mi.xi_crit_rolling = p.material.xi_crit;
  mi.preparation = "RBD";
  mi.references = p.material.references;
  mi.references.push_back("Paszun, D. & Dominik, C. 2008, A&A 484, 859 (contact model, RBD cake)");
  Table t = make_table(mi, grid, c.command_line);
  t.spacing = "refined on Sigma: |d ln Sigma| <= 0.05, dphi <= 0.02, phi " + fmt(grid_phi_min) + " .. " + fmt(grid_phi_max) +
              ", plus the simulated range ends";

  Quantity qs;
  qs.name = "compressive_strength";
  qs.unit = "Pa";
  qs.symbol = "Sigma";
  qs.method = "N-body isotropic compression in a periodic box (virial pressure), " + std::to_string(p.seeds) + " seeds x " +
              std::to_string(p.grains) + " grains; weighted fit sirono_geretshauser_free to the phi-binned seed means, " +
              band_method + "; below the simulated range clamped, above it "
              "a power law with the exponent of compressive_strength_high_density_power_law; +inf above the grid";
  qs.interpolation = Interpolation::pchip_loglog;
  qs.valid_phi_min = lo;
  qs.valid_phi_max = hi;
  qs.below = RangePolicy::clamp;
  qs.above = RangePolicy::inf;
  for (double phi : grid) {
    if (phi < lo) {
      qs.values.push_back(s_bot);
      qs.sigma.push_back(sig_bot);
      qs.flags.push_back(static_cast<std::uint8_t>(PointFlag::extrapolated));
    } else if (phi <= hi) {
      qs.values.push_back(fit_value(sfree, phi));
      qs.sigma.push_back(qs.values.back() * band_at(phi));
      qs.flags.push_back(static_cast<std::uint8_t>(PointFlag::model));
    } else {
      const double v = sigma_value(phi), l = std::log(phi / hi);
      qs.values.push_back(v);
      qs.sigma.push_back(v * std::sqrt(srel_top * srel_top + sn_hi * sn_hi * l * l));
      qs.flags.push_back(static_cast<std::uint8_t>(PointFlag::extrapolated));
    }
  }
  t.add(qs);

  // Coordination number: bin means, linear in phi between them inside the range, clamped outside.
  {
    Quantity qc;
    qc.name = "coordination_number";
    qc.unit = "1";
    qc.symbol = "C";
    qc.method = "mean number of grain-grain contacts per grain in the compressed cakes (phi-binned seed means, "
                "linear between bins; clamped outside the simulated range)";
    qc.interpolation = Interpolation::pchip_linear;
    qc.valid_phi_min = lo;
    qc.valid_phi_max = hi;
    qc.below = RangePolicy::clamp;
    qc.above = RangePolicy::clamp;
    for (double phi : grid) {
      const double x = std::clamp(phi, lo, hi);
      std::size_t j = 0;
      while (j + 2 < used.size() && used[j + 1].phi < x) ++j;
      const auto& a = used[j];
      const auto& b = used[j + 1];
      const double w = std::clamp((x - a.phi) / (b.phi - a.phi), 0.0, 1.0);
      qc.values.push_back(a.coordination + w * (b.coordination - a.coordination));
      qc.sigma.push_back(a.coordination_sigma + w * (b.coordination_sigma - a.coordination_sigma));
      qc.flags.push_back(static_cast<std::uint8_t>(phi < lo || phi > hi ? PointFlag::extrapolated : PointFlag::interpolated));
    }
    t.add(qc);
  }

  // Analytic chain sound speeds (PD08 eqs. 4.29, 4.33; contact/waves.hpp), independent of phi.
  {
    const auto pp = contact::pair_properties(p.material, p.r0, contact::Geometry::sphere_sphere);
    const double m = contact::sphere_mass(p.r0, p.material.density);
    const double c_roll = rolling_sound_speed(p.material, p.r0);
    const double c_norm = contact::chain_sound_speed(0, p.r0, pp.jkr.delta0, pp.jkr.k_n, m);
    auto constant = [&](const std::string& name, double v, const std::string& method) {
      Quantity q;
      q.name = name;
      q.unit = "m s-1";
      q.symbol = name == "sound_speed_rolling" ? "c_roll" : "c_n";
      q.method = method;
      q.interpolation = Interpolation::pchip_loglog;
      q.valid_phi_min = grid.front();
      q.valid_phi_max = grid.back();
      q.below = RangePolicy::clamp;
      q.above = RangePolicy::clamp;
      q.values.assign(grid.size(), v);
      q.flags.assign(grid.size(), static_cast<std::uint8_t>(PointFlag::model));
      t.add(q);
    };
    constant("sound_speed_rolling", c_roll,
             "analytic: infinite chain with the PD08 rolling spring k = 6 pi gamma (PD08 eq. 4.33), independent of phi; "
             "the slow (rolling-dominated) bound");
    constant("sound_speed_normal", c_norm,
             "analytic: infinite chain with the JKR normal stiffness k_n (PD08 eq. 4.29), independent of phi; the fast bound");
  }

  t.fits = {sfree, ssafe, plow, phigh};

  // Expansion probes (experiments::ProbeResult): tensile strength, unloading bulk modulus and the sound speed of
  // the probe start states, each fitted with a power law in phi over the probe phis of all seeds.
  {
    SampleSet sT{"tensile_strength", {}, {}, {}}, sK{"bulk_modulus", {}, {}, {}}, sC{"sound_speed", {}, {}, {}};
    std::vector<double> kslw;
    for (const auto& r : br.runs)
      for (const auto& q : r.probes) {
        if (q.tensile_strength > 0) {
          sT.phi.push_back(q.phi);
          sT.value.push_back(q.tensile_strength);
          sT.seed.push_back(r.seed);
        }
        if (q.bulk_modulus > 2.0 * q.bulk_modulus_sigma) {  // significant and positive
          sK.phi.push_back(q.phi);
          sK.value.push_back(q.bulk_modulus);
          sK.seed.push_back(r.seed);
        }
        if (q.sound_speed > 0 && q.sound_responded > 0) {
          sC.phi.push_back(q.phi);
          sC.value.push_back(q.sound_speed);
          sC.seed.push_back(r.seed);
        }
      }
    auto distinct_phi = [](const SampleSet& ss) {
      std::vector<double> v = ss.phi;
      for (double& x : v) x = std::round(x * 100.0);
      std::sort(v.begin(), v.end());
      return std::unique(v.begin(), v.end()) - v.begin();
    };
    auto add_power = [&](const SampleSet& ss, const std::string& fit_name, const std::string& unit, const std::string& sym,
                         const std::string& method) -> const FitRecord* {
      if (ss.phi.size() < 3 || distinct_phi(ss) < 2) return nullptr;
      FitRecord f = fit_power_law(ss.phi, ss.value, fit_name, ss.quantity, unit);
      t.fits.push_back(f);
      Quantity q = quantity_from_fit(grid, f, ss.quantity, unit, sym, method, RangePolicy::extrapolate_loglog,
                                     RangePolicy::extrapolate_loglog);
      t.add(q);
      t.provenance.samples.push_back(ss);
      return &t.fits.back();
    };
    const std::string probe_text = "expansion probes of the compressed cakes at phi " + [] {
      std::string x;
      for (double v : campaign_probe_phi()) x += (x.empty() ? "" : ", ") + format_number(v);
      return x;
    }() + " (where reached; experiments::ProbeResult, box edge growing at the compression speed up to a linear strain " +
                                   format_number(probe_max_strain) + ")";
    add_power(sT, "tensile_strength_power_law", "Pa", "T",
              "max of -P over the isotropic expansion, " + probe_text +
                  "; power-law fit (1-sigma band from its covariance, scaled by the residual variance), extrapolated as a "
                  "power law outside the probed range");
    if (Quantity* q = t.find("tensile_strength")) q->sign_convention = "positive magnitude; tension is negative in miluphcuda";
    std::string kmethod = "unloading bulk modulus K = -dP/dlnV over the first " + format_number(probe_modulus_strain) +
                          " of linear strain of the expansion (probes with K < 2 sigma_K left out), " +
                          probe_text + "; power-law fit K = a (phi/phi_ref)^n (miluphcuda K_0 = a, rho_0 = phi_ref rho_s, "
                          "gamma_K = n), extrapolated as a power law";
    add_power(sK, "bulk_modulus_power_law", "Pa", "K", kmethod);
    std::string cmethod = "far-end mean speed of the wave experiment (experiments::measure_sound_speed: the probe start state "
                          "opened along z, a total force of " +
                          format_number(campaign_sound_force(p.material, p.r0)) +
                          " N = PD08's 5e-8 N scaled with Fc, on the bottom layer, displacement threshold 0.1 nm) at the "
                          "probe phis; power-law fit, extrapolated as a power law";
    if (t.find("bulk_modulus")) {
      std::string ck;
      for (const auto& r : br.runs)
        if (r.seed == 1)
          for (const auto& q : r.probes)
            if (q.bulk_modulus > 0)
              ck += (ck.empty() ? "" : ", ") + format_number(q.phi) + ": " +
                    format_number(std::sqrt(q.bulk_modulus / (q.phi * p.material.density))) + " m/s";
      if (!ck.empty()) cmethod += "; for comparison sqrt(K/rho) of seed 1 at phi " + ck;
    }
    add_power(sC, "sound_speed_power_law", "m s-1", "c_s", cmethod);
    // Shear strength: miluphcuda's von Mises form Y = sqrt(|T| Sigma) on the table grid.
    const Quantity* qt = t.find("tensile_strength");
    const Quantity* qsig = t.find("compressive_strength");
    if (qt && qsig) {
      Quantity y;
      y.name = "shear_strength";
      y.unit = "Pa";
      y.symbol = "Y";
      y.method = "Y = sqrt(|T| Sigma) (miluphcuda's von Mises form, src/plasticity.cu) from the tensile_strength and "
                 "compressive_strength of this table; 1-sigma from both (relative errors added in quadrature, halved)";
      y.interpolation = Interpolation::pchip_loglog;
      y.valid_phi_min = std::max(qt->valid_phi_min, qsig->valid_phi_min);
      y.valid_phi_max = std::min(qt->valid_phi_max, qsig->valid_phi_max);
      y.below = RangePolicy::clamp;
      y.above = RangePolicy::inf;
      for (std::size_t i = 0; i < grid.size(); ++i) {
        const double v = std::sqrt(qt->values[i] * qsig->values[i]);
        const double rt = qt->sigma.empty() ? 0 : qt->sigma[i] / qt->values[i];
        const double rs = qsig->sigma.empty() ? 0 : qsig->sigma[i] / qsig->values[i];
        y.values.push_back(v);
        y.sigma.push_back(0.5 * v * std::sqrt(rt * rt + rs * rs));
        const bool in = grid[i] >= y.valid_phi_min && grid[i] <= y.valid_phi_max;
        y.flags.push_back(static_cast<std::uint8_t>(in ? PointFlag::model : PointFlag::extrapolated));
      }
      if (y.valid_phi_min < y.valid_phi_max) t.add(y);
    }
  }
  t.provenance.seeds.clear();
  for (int k = 1; k <= p.seeds; ++k) t.provenance.seeds.push_back(static_cast<std::uint64_t>(k));
  SampleSet raw{"compressive_strength", {}, {}, {}};
  for (const auto& r : br.runs)
    for (const auto& x : r.samples)
      if (x.pressure > 0) {
        raw.phi.push_back(x.filling_factor);
        raw.value.push_back(x.pressure);
        raw.seed.push_back(r.seed);
      }
  t.provenance.samples.push_back(raw);
  std::ostringstream in;
  in << "dustcake table build recipe (docs/tables.md)\n"
     << "material: " << p.material.name << "\nmonomer_radius_m: " << fmt(p.r0) << "\nquality: " << to_string(p.quality)
     << "\nseeds: 1.." << p.seeds << "\ngrains: " << p.grains << "\nengine: " << c.engine
     << "\naggregate: RBD, laterally periodic, substrate width (N (4/3) pi r0^3 / 0.15)^(1/3) = " << fmt(p.width) << " m"
     << "\ncompression: periodic box (experiments::run_isotropic), virial pressure averaged over 200 steps per sample, "
        "edge speed = strain_rate x initial mean edge\nstrain_rate_per_s: " << fmt(p.strain_rate)
     << " (3.5e3 /s x (c_roll/r0) / (c_roll/r0 of silica-pd08 at 0.6 um))\nmax_filling_factor: " << fmt(c.max_filling_factor)
     << "\nmax_pressure_Pa: " << fmt(c.max_pressure) << "\nbinning: phi bins of " << fmt(bin_width)
     << ", per seed mean, then mean and standard error over seeds\nsimulated_phi_range: " << fmt(lo) << " " << fmt(hi)
     << "\nmodel: " << model_text(campaign_model(p.material))
     << " (experiments::pd08_model; plastic asperities only where the material has asperity_epsilon)\n";
  for (const auto& r : br.runs)
    in << "run seed=" << r.seed << " grains=" << r.grains << " steps=" << r.steps << " dt_s=" << fmt(r.dt)
       << " edge_speed_m_per_s=" << fmt(r.edge_speed) << " initial_edge_m=" << fmt(r.initial_edge)
       << " samples=" << r.samples.size() << " stop=\"" << r.stop_reason << "\"\n";
  int at_limit = 0;
  for (const auto& r : br.runs)
    for (const auto& q : r.probes) {
      in << "probe seed=" << r.seed << " phi=" << fmt(q.phi) << " pressure_Pa=" << fmt(q.pressure)
         << " bulk_modulus_Pa=" << fmt(q.bulk_modulus) << " +- " << fmt(q.bulk_modulus_sigma)
         << " tensile_strength_Pa=" << fmt(q.tensile_strength) << " tensile_strain=" << fmt(q.tensile_strain)
         << " coordination=" << fmt(q.coordination) << " sound_speed_m_per_s=" << fmt(q.sound_speed)
         << " responded=" << q.sound_responded << "\n";
      if (q.tensile_strain >= 0.95 * probe_max_strain) ++at_limit;
    }
  if (at_limit > 0)
    in << "note: " << at_limit << " probe(s) had their tension maximum at the end of the expansion (strain "
       << fmt(probe_max_strain) << "): their T is a lower bound\n";
  t.provenance.input = in.str();
  t.validate();
  return t;
}

}  // namespace

namespace {

Plan resolve_plan(const BuildConfig& c) {
  Plan p;
  p.material = find_material(c.material);
  p.r0 = c.radius > 0 ? c.radius : p.material.default_radius;
  require_in_range("--radius", p.r0, 1e-8, 1e-4, "m", true, true);
  p.quality = c.quality;
  const QualityPreset qp = quality_preset(c.quality);
  p.seeds = c.seeds > 0 ? c.seeds : qp.seeds;
  p.grains = c.grains > 0 ? c.grains : qp.grains;
  if (c.seeds < 0 || p.seeds > 1000) throw InputError("--seeds", std::to_string(c.seeds), "1 .. 1000");
  if (p.grains < 50 || p.grains > 10000000)
    throw InputError("--grains", std::to_string(p.grains), "50 .. 1e7 (fewer than 50 grains make a box narrower than 8 r0 at phi 0.5)");
  if (c.threads < 1 || c.threads > 256) throw InputError("--threads", std::to_string(c.threads), "1 .. 256");
  require_in_range("--max-filling-factor", c.max_filling_factor, 0.2, 0.74, "", true, true);
  require_in_range("--max-pressure", c.max_pressure, 1.0, 1e12, "Pa", true, true);
  p.strain_rate = c.strain_rate > 0 ? c.strain_rate : campaign_strain_rate(p.material, p.r0);
  p.width = campaign_cake_width(p.grains, p.r0);
  p.work_dir = c.work_dir;
  return p;
}

}  // namespace

BuildResult assemble_from_runs(const BuildConfig& c, std::vector<RunRecord> runs) {
  const Plan p = resolve_plan(c);
  BuildResult br;
  br.seeds = p.seeds;
  br.grains = p.grains;
  br.strain_rate = p.strain_rate;
  br.runs = std::move(runs);
  br.complete = true;
  br.table = assemble_table(c, p, br);
  return br;
}

BuildResult build_table(const BuildConfig& c, const CompressionEngine& engine) {
  const double t_start = wall_now();
  if (!engine) throw InputError("--engine", c.engine, "an available engine");
  if (c.work_dir.empty()) throw InputError("--work-dir", "(empty)", "a directory path");
  const Plan p = resolve_plan(c);
  if (c.require_resume && !std::filesystem::is_directory(p.work_dir))
    throw InputError("--resume", p.work_dir, "an existing work directory of an earlier build (none found)");
  std::filesystem::create_directories(p.work_dir);

  BuildResult br;
  br.seeds = p.seeds;
  br.grains = p.grains;
  br.strain_rate = p.strain_rate;
  br.runs.resize(static_cast<std::size_t>(p.seeds));
  std::vector<std::size_t> todo;
  for (int k = 0; k < p.seeds; ++k) {
    const auto seed = static_cast<std::uint64_t>(k + 1);
    const std::string file = run_file(p, seed), key = run_key(c, p, seed);
    RunRecord r;
    if (std::filesystem::exists(file)) {
      std::ifstream in(file, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      if (run_from_text(ss.str(), key, r)) {
        r.reused = true;
        r.file = file;
        br.runs[static_cast<std::size_t>(k)] = r;
        continue;
      }
    }
    todo.push_back(static_cast<std::size_t>(k));
  }

  // Concurrent runs, each single-threaded; a run's numbers depend only on its seed and set-up.
  const std::size_t n_todo = todo.size();
  std::vector<std::atomic<double>> frac(n_todo);  // value-initialised: 0
  std::vector<std::atomic<int>> state(n_todo);     // 0 waiting, 1 running, 2 done
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const std::size_t limit = c.stop_after_runs > 0 ? std::min<std::size_t>(n_todo, static_cast<std::size_t>(c.stop_after_runs)) : n_todo;
  auto worker = [&] {
#ifdef DUSTCAKE_WITH_OPENMP
    omp_set_num_threads(1);
#endif
    while (!failed) {
      const std::size_t i = next.fetch_add(1);
      if (i >= limit) return;
      state[i] = 1;
      try {
        const std::size_t k = todo[i];
        const auto seed = static_cast<std::uint64_t>(k + 1);
        RunRecord r = compute_run(c, p, seed, engine, frac[i]);
        r.file = run_file(p, seed);
        io::write_file_atomic(r.file, run_to_text(r, run_key(c, p, seed)));
        br.runs[k] = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
      frac[i] = 1;
      state[i] = 2;
    }
  };
  {
    experiments::Progress bar("table build " + p.material.name + " (" + std::to_string(limit) + " runs of " +
                                  std::to_string(p.grains) + " grains)",
                              c.progress && limit > 0);
    std::vector<std::thread> pool;
    const std::size_t nt = std::min<std::size_t>(static_cast<std::size_t>(c.threads), std::max<std::size_t>(limit, 1));
    for (std::size_t t = 0; t < nt && limit > 0; ++t) pool.emplace_back(worker);
    while (limit > 0) {
      int done = 0;
      double f = 0;
      std::string detail;
      for (std::size_t i = 0; i < limit; ++i) {
        f += frac[i].load();
        if (state[i] == 2) ++done;
        if (state[i] == 1) {
          std::ostringstream os;
          os.precision(2);
          os << " seed " << (todo[i] + 1) << ":" << std::fixed << 100.0 * frac[i].load() << "%";
          detail += os.str();
        }
      }
      bar.update(f / static_cast<double>(limit), std::to_string(done) + "/" + std::to_string(limit) + " done;" + detail);
      if (done == static_cast<int>(limit) || failed) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    for (auto& t : pool) t.join();
    bar.finish();
  }
  if (error) std::rethrow_exception(error);
  br.wall_seconds = wall_now() - t_start;
  if (limit < n_todo) {
    br.complete = false;
    br.runs.erase(std::remove_if(br.runs.begin(), br.runs.end(), [](const RunRecord& r) { return r.samples.empty(); }),
                  br.runs.end());
    return br;
  }
  br.complete = true;
  br.table = assemble_table(c, p, br);
  br.wall_seconds = wall_now() - t_start;
  return br;
}

}  // namespace dustcake::tables
