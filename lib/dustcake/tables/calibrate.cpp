#include "dustcake/tables/calibrate.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <atomic>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#endif

#include "dustcake/core/error.hpp"
#include "dustcake/core/units.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/tables/assemble.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"
#include "dustcake/tables/laws.hpp"

namespace dustcake::tables {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(line);
  while (std::getline(is, cur, ',')) out.push_back(trim(cur));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Target

CalibrationTarget calibration_target_from_csv_text(const std::string& text, const std::string& source) {
  CalibrationTarget t;
  t.name = source;
  t.description = "CSV file " + source;
  std::istringstream is(text);
  std::string line;
  int lineno = 0;
  int iphi = -1, isig = -1;
  std::size_t ncol = 0;
  std::string sigma_unit = "Pa";
  while (std::getline(is, line)) {
    ++lineno;
    const std::string l = trim(line);
    if (l.empty() || l[0] == '#') continue;
    const auto cols = split_csv(l);
    const std::string where = source + " line " + std::to_string(lineno);
    if (iphi < 0) {  // the header
      for (std::size_t k = 0; k < cols.size(); ++k) {
        std::string name = cols[k];
        std::string unit;
        const auto br = name.find('[');
        if (br != std::string::npos) {
          const auto close = name.find(']', br);
          if (close == std::string::npos)
            throw InputError(where + " header", "\"" + cols[k] + "\"", "a unit in square brackets, e.g. Sigma [kPa]");
          unit = trim(name.substr(br + 1, close - br - 1));
          name = trim(name.substr(0, br));
        }
        const std::string n = lower(name);
        if (n == "phi") iphi = static_cast<int>(k);
        if (n == "sigma") {
          isig = static_cast<int>(k);
          if (!unit.empty()) {
            const auto u = units::parse_unit(unit, where + " Sigma unit");
            if (!(u.dimension == units::dim::pressure))
              throw InputError(where + " Sigma unit", "\"" + unit + "\"", "a pressure unit (Pa, kPa, dyn/cm^2, ...)");
            sigma_unit = unit;
          }
        }
      }
      if (iphi < 0 || isig < 0)
        throw InputError(where + " header", "\"" + l + "\"", "a header naming the columns phi and Sigma, e.g. phi,Sigma [Pa]");
      ncol = cols.size();
      continue;
    }
    if (cols.size() < ncol)
      throw InputError(where, "\"" + l + "\"", std::to_string(ncol) + " comma-separated columns as in the header");
    const std::string& ps = cols[static_cast<std::size_t>(iphi)];
    std::string ss = cols[static_cast<std::size_t>(isig)];
    if (ps.empty() || ss.empty()) throw InputError(where, "\"" + l + "\"", "a value in both the phi and the Sigma column");
    // A bare number is in the header's unit (default Pa); a number with a unit suffix is converted.
    bool bare = true;
    {
      std::size_t pos = 0;
      try {
        (void)std::stod(ss, &pos);
      } catch (const std::exception&) {
        throw InputError(where + " Sigma", "\"" + ss + "\"", "a number with an optional pressure unit (300 Pa, 2.5kPa)");
      }
      bare = trim(ss.substr(pos)).empty();
    }
    if (bare) ss += " " + sigma_unit;
    const double phi = units::parse_quantity(ps, units::dim::dimensionless, where + " phi");
    const double sig = units::parse_quantity(ss, units::dim::pressure, where + " Sigma");
    require_in_range(where + " phi", phi, 0.0, 1.0);
    require_positive(where + " Sigma", sig, "Pa");
    if (!t.phi.empty() && !(phi > t.phi.back()))
      throw InputError(where + " phi", format_number(phi), "> the previous row's " + format_number(t.phi.back()) +
                                                               " (phi strictly increasing)");
    t.phi.push_back(phi);
    t.sigma.push_back(sig);
  }
  if (iphi < 0) throw InputError(source, "no header", "a header naming the columns phi and Sigma, then >= 3 rows");
  if (t.phi.size() < 3)
    throw InputError(source, std::to_string(t.phi.size()) + " data rows", ">= 3 rows of phi, Sigma");
  return t;
}

CalibrationTarget calibration_target_from_csv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("calibrate: cannot read the target file " + path + ": " + std::strerror(errno));
  std::ostringstream os;
  os << f.rdbuf();
  if (f.bad()) throw IoError("calibrate: cannot read the target file " + path);
  return calibration_target_from_csv_text(os.str(), path);
}

CalibrationTarget default_calibration_target() {
  const laws::Law l = laws::omnidirectional_sirono();
  CalibrationTarget t;
  t.name = l.name;
  t.description = l.formula + "; " + l.citation;
  t.radius = 0.75e-6;
  for (int k = 0; k <= 12; ++k) {
    const double phi = 0.15 + 0.025 * k;
    t.phi.push_back(phi);
    t.sigma.push_back(l.value(phi));
  }
  return t;
}

// ---------------------------------------------------------------------------------------------------------
// Optimiser

namespace {

struct Quadratic {
  bool ok = false;
  // S(du, dv) = a + g.d + 0.5 d^T H d over the varied dimensions (d relative to the centre)
  double a = 0;
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  double scale = 0;  // the largest objective among the fitted points
  /// Positive curvature in dimension d, significant against round-off: 0.5 H_dd h^2 > 1e-9 of the objective scale.
  bool curved(int d, double h) const { return h > 0 && 0.5 * H(d, d) * h * h > 1e-9 * scale; }
  /// Positive definite in both, the same test on the smaller eigenvalue of the step-scaled Hessian.
  bool definite(double hu, double hv) const {
    if (!curved(0, hu) || !curved(1, hv)) return false;
    Eigen::Matrix2d Hs = H;
    Hs(0, 0) *= hu * hu;
    Hs(1, 1) *= hv * hv;
    Hs(0, 1) *= hu * hv;
    Hs(1, 0) *= hu * hv;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Hs);
    return 0.5 * es.eigenvalues()(0) > 1e-9 * scale;
  }
  double eval(double du, double dv) const {
    const Eigen::Vector2d d(du, dv);
    return a + g.dot(d) + 0.5 * d.dot(H * d);
  }
};

/// Least-squares quadratic of the objective over the points within (hu, hv) of (u0, v0); dimensions with h = 0 are
/// fixed. Needs more points than parameters (1 + 2 per dimension + 1 cross term when both vary).
Quadratic fit_quadratic(const std::vector<GridPoint>& pts, double u0, double v0, double hu, double hv) {
  const bool vu = hu > 0, vv = hv > 0;
  std::vector<const GridPoint*> near;
  for (const auto& p : pts) {
    if (p.used < 3) continue;
    if (vu ? std::abs(p.u - u0) > 1.001 * hu : std::abs(p.u - u0) > 1e-12) continue;
    if (vv ? std::abs(p.v - v0) > 1.001 * hv : std::abs(p.v - v0) > 1e-12) continue;
    near.push_back(&p);
  }
  const int np = 1 + (vu ? 2 : 0) + (vv ? 2 : 0) + (vu && vv ? 1 : 0);
  Quadratic q;
  if (static_cast<int>(near.size()) < np || np == 1) return q;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(near.size()), np);
  Eigen::VectorXd b(static_cast<Eigen::Index>(near.size()));
  for (std::size_t i = 0; i < near.size(); ++i) {
    // scaled coordinates (x = du / hu) keep the normal equations well conditioned
    const double x = vu ? (near[i]->u - u0) / hu : 0, y = vv ? (near[i]->v - v0) / hv : 0;
    int k = 0;
    const auto r = static_cast<Eigen::Index>(i);
    A(r, k++) = 1;
    if (vu) {
      A(r, k++) = x;
      A(r, k++) = 0.5 * x * x;
    }
    if (vv) {
      A(r, k++) = y;
      A(r, k++) = 0.5 * y * y;
    }
    if (vu && vv) A(r, k++) = x * y;
    b(r) = near[i]->objective;
    q.scale = std::max(q.scale, near[i]->objective);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < np) return q;
  const Eigen::VectorXd c = qr.solve(b);
  int k = 0;
  q.a = c(k++);
  if (vu) {
    q.g(0) = c(k++) / hu;
    q.H(0, 0) = c(k++) / (hu * hu);
  }
  if (vv) {
    q.g(1) = c(k++) / hv;
    q.H(1, 1) = c(k++) / (hv * hv);
  }
  if (vu && vv) q.H(0, 1) = q.H(1, 0) = c(k++) / (hu * hv);
  q.ok = std::isfinite(q.a) && q.g.allFinite() && q.H.allFinite();
  return q;
}

/// fit_quadratic over the box of one grid step around (u0, v0), widened to two and three steps where the points in
/// it do not determine the model (too few, or all on one line in a direction).
Quadratic fit_local(const std::vector<GridPoint>& pts, double u0, double v0, double hu, double hv) {
  for (double k : {1.0, 2.0, 3.0}) {
    const Quadratic q = fit_quadratic(pts, u0, v0, k * hu, k * hv);
    if (q.ok) return q;
  }
  return {};
}

double grid_step(const std::vector<double>& g) {
  if (g.size() < 2) return 0;
  return (g.back() - g.front()) / static_cast<double>(g.size() - 1);
}

void check_grid(const std::vector<double>& g, const std::string& name) {
  if (g.empty()) throw InputError(name, "empty", ">= 1 value");
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(g[i])) throw InputError(name, format_number(g[i]), "finite values");
    if (i > 0 && !(g[i] > g[i - 1]))
      throw InputError(name, format_number(g[i]), "> the previous value " + format_number(g[i - 1]) + " (strictly increasing)");
  }
}

}  // namespace

LogGridResult minimise_log_grid(const ResidualFunction& f, const LogGridOptions& o,
                                const std::function<void(const GridPoint&)>& on_point) {
  check_grid(o.u_grid, "rolling grid");
  check_grid(o.v_grid, "sliding grid");
  if (o.refine < 0) throw InputError("refine", std::to_string(o.refine), ">= 0");
  if (o.max_extend < 0) throw InputError("max_extend", std::to_string(o.max_extend), ">= 0");
  LogGridResult res;
  auto find = [&](double u, double v) -> const GridPoint* {
    for (const auto& p : res.points)
      if (std::abs(p.u - u) < 1e-9 && std::abs(p.v - v) < 1e-9) return &p;
    return nullptr;
  };
  auto evaluate = [&](double u, double v, const std::string& stage) {
    if (find(u, v)) return;
    GridPoint p;
    p.u = u;
    p.v = v;
    p.stage = stage;
    p.residual = f(u, v);
    for (double r : p.residual)
      if (std::isfinite(r)) {
        p.objective += r * r;
        ++p.used;
      }
    res.points.push_back(p);
    if (on_point) on_point(res.points.back());
  };
  // Objective comparison: a trial with fewer finite residuals than the most any trial had is worse than every
  // trial with the full count (its objective is over fewer points).
  auto best = [&]() -> const GridPoint& {
    int most = 0;
    for (const auto& p : res.points) most = std::max(most, p.used);
    const GridPoint* b = nullptr;
    for (const auto& p : res.points)
      if (p.used == most && p.used >= 3 && (!b || p.objective < b->objective)) b = &p;
    if (!b) throw DomainError("calibrate: no trial gave >= 3 target points inside the simulated range");
    return *b;
  };
  std::vector<double> ug = o.u_grid, vg = o.v_grid;
  for (double u : ug)
    for (double v : vg) evaluate(u, v, "grid");
  const double hu = grid_step(ug), hv = grid_step(vg);
  // Extend past an edge where the best point lies.
  int ext_lo_u = 0, ext_hi_u = 0, ext_lo_v = 0, ext_hi_v = 0;
  for (;;) {
    const GridPoint& b = best();
    bool extended = false;
    if (hu > 0) {
      if (std::abs(b.u - ug.front()) < 1e-9 && ext_lo_u < o.max_extend && ug.front() - hu >= o.u_min - 1e-12) {
        ug.insert(ug.begin(), ug.front() - hu);
        ++ext_lo_u;
        for (double v : vg) evaluate(ug.front(), v, "extend");
        extended = true;
      } else if (std::abs(b.u - ug.back()) < 1e-9 && ext_hi_u < o.max_extend && ug.back() + hu <= o.u_max + 1e-12) {
        ug.push_back(ug.back() + hu);
        ++ext_hi_u;
        for (double v : vg) evaluate(ug.back(), v, "extend");
        extended = true;
      }
    }
    if (extended) continue;
    const GridPoint& b2 = best();
    if (hv > 0) {
      if (std::abs(b2.v - vg.front()) < 1e-9 && ext_lo_v < o.max_extend && vg.front() - hv >= o.v_min - 1e-12) {
        vg.insert(vg.begin(), vg.front() - hv);
        ++ext_lo_v;
        for (double u : ug) evaluate(u, vg.front(), "extend");
        extended = true;
      } else if (std::abs(b2.v - vg.back()) < 1e-9 && ext_hi_v < o.max_extend && vg.back() + hv <= o.v_max + 1e-12) {
        vg.push_back(vg.back() + hv);
        ++ext_hi_v;
        for (double u : ug) evaluate(u, vg.back(), "extend");
        extended = true;
      }
    }
    if (!extended) break;
  }
  // Refinement: step to the minimum of the local quadratic model (searched on a lattice inside one grid step of
  // the best point and inside the hard limits).
  for (int it = 0; it < o.refine; ++it) {
    const GridPoint b = best();
    const Quadratic q = fit_local(res.points, b.u, b.v, hu, hv);
    if (!q.ok) break;
    auto inside = [&](double du, double dv) {
      return std::abs(du) <= hu * (1 + 1e-12) && std::abs(dv) <= hv * (1 + 1e-12) && b.u + du >= o.u_min &&
             b.u + du <= o.u_max && b.v + dv >= o.v_min && b.v + dv <= o.v_max;
    };
    double bu = 0, bv = 0, bs = q.eval(0, 0);
    // The model's own minimum where it is positive definite and inside the step box (exact for a quadratic S) ...
    bool analytic = false;
    if (hu > 0 && hv > 0 && q.definite(hu, hv)) {
      const Eigen::Vector2d d = -q.H.inverse() * q.g;
      if (inside(d(0), d(1))) bu = d(0), bv = d(1), analytic = true;
    } else if (hu > 0 && hv == 0 && q.curved(0, hu)) {
      const double d = -q.g(0) / q.H(0, 0);
      if (inside(d, 0)) bu = d, analytic = true;
    } else if (hv > 0 && hu == 0 && q.curved(1, hv)) {
      const double d = -q.g(1) / q.H(1, 1);
      if (inside(0, d)) bv = d, analytic = true;
    }
    // ... else the lowest point of the model on a lattice over the box.
    constexpr int n = 40;
    for (int i = 0; i <= n && !analytic; ++i)
      for (int j = 0; j <= n; ++j) {
        const double du = hu * (2.0 * i / n - 1.0), dv = hv * (2.0 * j / n - 1.0);
        if (!inside(du, dv)) continue;
        const double s = q.eval(du, dv);
        if (s < bs) {
          bs = s;
          bu = du;
          bv = dv;
        }
      }
    if (find(b.u + bu, b.v + bv)) break;  // the model's minimum is a point already evaluated
    evaluate(b.u + bu, b.v + bv, "refine");
  }
  const GridPoint b = best();
  res.u = b.u;
  res.v = b.v;
  res.objective = b.objective;
  res.used = b.used;
  res.on_limit_u = hu > 0 && (std::abs(b.u - ug.front()) < 1e-9 || std::abs(b.u - ug.back()) < 1e-9);
  res.on_limit_v = hv > 0 && (std::abs(b.v - vg.front()) < 1e-9 || std::abs(b.v - vg.back()) < 1e-9);
  // Uncertainties: Gauss-Newton, cov = 2 s^2 H^-1, s^2 = S_min / (n - p).
  const int p = (hu > 0 ? 1 : 0) + (hv > 0 ? 1 : 0);
  res.sigma_u = hu > 0 ? inf : 0;
  res.sigma_v = hv > 0 ? inf : 0;
  res.u_constrained = hu == 0;
  res.v_constrained = hv == 0;
  const Quadratic q = fit_local(res.points, b.u, b.v, hu, hv);
  if (q.ok && b.used > p) {
    const double s2 = b.objective / static_cast<double>(b.used - p);
    if (hu > 0 && hv > 0) {
      if (q.definite(hu, hv)) {
        const Eigen::Matrix2d cov = 2.0 * s2 * q.H.inverse();
        res.sigma_u = std::sqrt(cov(0, 0));
        res.sigma_v = std::sqrt(cov(1, 1));
        res.correlation = cov(0, 1) / (res.sigma_u * res.sigma_v);
        res.u_constrained = res.v_constrained = true;
      } else {
        // Not positive definite. One factor curved, the other flat: the flat one is unconstrained (the curve does
        // not depend on it) and the curved one has its error with the other held. Both curved but not jointly (a
        // valley along a combination of the two): neither is constrained; the errors with the other held are
        // given (lower bounds).
        const bool cu = q.curved(0, hu), cv = q.curved(1, hv);
        if (cu) res.sigma_u = std::sqrt(2.0 * s2 / q.H(0, 0));
        if (cv) res.sigma_v = std::sqrt(2.0 * s2 / q.H(1, 1));
        res.u_constrained = cu && !cv;
        res.v_constrained = cv && !cu;
      }
    } else if (hu > 0 && q.curved(0, hu)) {
      res.sigma_u = std::sqrt(2.0 * s2 / q.H(0, 0));
      res.u_constrained = true;
    } else if (hv > 0 && q.curved(1, hv)) {
      res.sigma_v = std::sqrt(2.0 * s2 / q.H(1, 1));
      res.v_constrained = true;
    }
  }
  return res;
}

// ---------------------------------------------------------------------------------------------------------
// Calibration

Material calibrated_material(const Material& base, double rolling, double sliding, const std::string& name) {
  require_positive("rolling factor", rolling);
  require_positive("sliding factor", sliding);
  Material m = base;
  m.name = name.empty() ? base.name + "-calibrated" : name;
  m.rolling_multiplier = base.rolling_multiplier * rolling;
  m.sliding_multiplier = base.sliding_multiplier * sliding;
  std::ostringstream os;
  os << base.name << " with rolling_multiplier x " << format_number(rolling) << " and sliding_multiplier x "
     << format_number(sliding);
  m.description = os.str();
  m.validate();
  return m;
}

namespace {

/// Sigma of the binned curve at phi: log-linear between the bins of the simulated range; NaN outside it.
void model_at(const CompressionCurve& cc, double phi, double& value, double& sigma) {
  value = sigma = nan;
  const auto& u = cc.used;
  if (u.empty() || phi < u.front().phi || phi > u.back().phi) return;
  for (std::size_t i = 0; i + 1 < u.size(); ++i)
    if (phi <= u[i + 1].phi) {
      const double w = (phi - u[i].phi) / (u[i + 1].phi - u[i].phi);
      value = std::exp((1 - w) * std::log(u[i].pressure) + w * std::log(u[i + 1].pressure));
      sigma = value * ((1 - w) * u[i].sigma / u[i].pressure + w * u[i + 1].sigma / u[i + 1].pressure);
      return;
    }
  value = u.back().pressure;
  sigma = u.back().sigma;
}

}  // namespace

namespace {
/// exp(u), or the grid value it came from exactly (exp(log(5)) is 4.999999999999999).
double factor_of(double u, const std::vector<double>& grid) {
  for (double g : grid)
    if (std::abs(std::log(g) - u) < 1e-12) return g;
  return std::exp(u);
}
}  // namespace

CalibrationResult calibrate(const CalibrationConfig& c, const CalibrationTarget& target, experiments::Engine& engine) {
  const double t0 = wall_now();
  if (c.work_dir.empty()) throw InputError("work_dir", "\"\"", "a directory for the trial materials");
  if (c.grains < 16) throw InputError("--grains", std::to_string(c.grains), ">= 16");
  if (c.seeds < 1) throw InputError("--seeds", std::to_string(c.seeds), ">= 1");
  if (c.refine < 0) throw InputError("--refine", std::to_string(c.refine), ">= 0");
  if (c.threads < 1) throw InputError("--threads", std::to_string(c.threads), ">= 1");
  check_initial_structure(c.initial);
  for (double x : c.rolling_grid) require_in_range("--rolling-grid", x, 0.0, 1e4, "", false, true);
  for (double x : c.sliding_grid) require_in_range("--sliding-grid", x, 0.0, 1e4, "", false, true);
  if (target.phi.size() < 3 || target.phi.size() != target.sigma.size())
    throw InputError("target", std::to_string(target.phi.size()) + " points", ">= 3 (phi, Sigma) points");
  const Material base = find_material(c.material);
  const double r0 = c.radius > 0 ? c.radius : (target.radius > 0 ? target.radius : base.default_radius);
  require_positive("--radius", r0, "m");
  CalibrationResult out;
  out.material = base.name;
  out.radius = r0;
  out.initial = c.initial;
  out.grains = campaign_grains(c.initial, c.grains);
  out.seeds = c.seeds;
  out.seed = c.seed;
  out.strain_rate = c.strain_rate > 0 ? c.strain_rate : campaign_strain_rate(base, r0);
  out.target = target;
  out.command_line = c.command_line;
  std::filesystem::create_directories(c.work_dir);

  std::vector<aggregate::Aggregate> samples;
  for (int s = 0; s < c.seeds; ++s)
    samples.push_back(campaign_aggregate(c.initial, c.material, r0, c.grains, c.seed + static_cast<std::uint64_t>(s)));
  const double max_phi = std::min(0.62, target.phi.back() + 0.03);
  const double max_sigma = *std::max_element(target.sigma.begin(), target.sigma.end());
  const nbody::ModelConfig model = experiments::choose_model(engine, nbody::preset_for("default", base), {}).config;

  const std::size_t expected = c.rolling_grid.size() * c.sliding_grid.size() + static_cast<std::size_t>(c.refine);
  experiments::Progress bar("calibrate " + base.name + " (~" + std::to_string(expected * static_cast<std::size_t>(c.seeds)) +
                                " runs of " + std::to_string(out.grains) + " grains)",
                            c.progress);
  int trial = 0;
  std::vector<CompressionCurve> curves;  // per trial, for the report at the best point
  auto residuals = [&](double u, double v) {
    const double fr = factor_of(u, c.rolling_grid), fs = factor_of(v, c.sliding_grid);
    const Material m = calibrated_material(base, fr, fs, base.name + "-trial" + std::to_string(trial));
    const std::string path = (std::filesystem::path(c.work_dir) / (m.name + ".toml")).string();
    io::write_file_atomic(path, material_to_toml(m));
    std::vector<RunRecord> runs(static_cast<std::size_t>(c.seeds));
    const double done_before = static_cast<double>(out.runs);
    auto run_seed = [&](int s) {
      aggregate::Aggregate agg = samples[static_cast<std::size_t>(s)];
      for (auto& name : agg.materials)
        if (name == c.material || name == base.name) name = path;
      const nbody::PeriodicBox box = experiments::isotropic_initial_box(agg);
      const double L0 = box.length().mean();
      experiments::IsotropicSetup is;
      is.model = model;
      is.edge_speed = out.strain_rate * L0;
      is.max_filling_factor = max_phi;
      is.max_pressure = std::max(1e3 * max_sigma, 1e6);
      experiments::RunControl rc;
      rc.progress = false;
      experiments::BoxHooks hooks;
      double vol = 0;
      for (double r : agg.radius) vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      const double L_end = L0 * std::cbrt(vol / box.volume() / max_phi);
      if (s == 0)  // the progress line follows the first seed (the others run alongside)
        hooks.on_sample = [&](const experiments::IsotropicSample& x) {
          const double f = std::clamp((L0 - x.edge) / std::max(L0 - L_end, 1e-30), 0.0, 1.0);
          std::ostringstream d;
          d.precision(3);
          d << " trial " << (trial + 1) << ": f_r " << fr << ", f_s " << fs << ", phi " << x.filling_factor;
          bar.update(std::min(1.0, (done_before + f * c.seeds) /
                                       static_cast<double>(expected * static_cast<std::size_t>(c.seeds))),
                     d.str());
        };
      const auto r =
          engine.compress_box(agg, is, rc, hooks, "trial" + std::to_string(trial) + "_seed" + std::to_string(s + 1)).result;
      RunRecord& rec = runs[static_cast<std::size_t>(s)];
      rec.seed = c.seed + static_cast<std::uint64_t>(s);
      rec.grains = r.grains;
      rec.steps = r.steps;
      rec.samples = r.samples;
    };
    // Seeds run concurrently on up to `threads` threads (each simulation single-threaded, as in table build);
    // the result does not depend on the thread count.
    std::exception_ptr error;
    std::mutex error_mutex;
    std::atomic<int> next{0};
    auto worker = [&] {
#ifdef DUSTCAKE_WITH_OPENMP
      omp_set_num_threads(1);
#endif
      for (int s; (s = next.fetch_add(1)) < c.seeds;) {
        try {
          run_seed(s);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    };
    const int nt = std::max(1, std::min(c.threads, c.seeds));
    if (nt == 1) {
#ifdef DUSTCAKE_WITH_OPENMP
      const int omp_before = omp_get_max_threads();
      worker();
      omp_set_num_threads(omp_before);
#else
      worker();
#endif
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < nt; ++t) pool.emplace_back(worker);
      for (auto& t : pool) t.join();
    }
    if (error) std::rethrow_exception(error);
    for (const auto& rec : runs) out.steps += rec.steps;
    out.runs += c.seeds;
    std::vector<double> res(target.phi.size(), nan);
    CompressionCurve cc;
    try {
      cc = compression_curve(runs, c.seeds);
    } catch (const DomainError&) {
      cc = CompressionCurve{};  // fewer than 6 load-bearing bins: no residuals from this trial
    }
    for (std::size_t i = 0; i < target.phi.size(); ++i) {
      double mv, ms;
      model_at(cc, target.phi[i], mv, ms);
      if (std::isfinite(mv) && mv > 0) res[i] = std::log(mv / target.sigma[i]);
    }
    curves.push_back(std::move(cc));
    ++trial;
    return res;
  };
  LogGridOptions lo;
  for (double x : c.rolling_grid) lo.u_grid.push_back(std::log(x));
  for (double x : c.sliding_grid) lo.v_grid.push_back(std::log(x));
  lo.refine = c.refine;
  lo.u_min = lo.v_min = std::log(1e-2);
  lo.u_max = lo.v_max = std::log(1e4);
  auto on_point = [&](const GridPoint& p) {
    if (c.on_trial)
      c.on_trial(CalibrationTrial{factor_of(p.u, c.rolling_grid), factor_of(p.v, c.sliding_grid), p.objective, p.used, p.stage});
  };
  const LogGridResult g = minimise_log_grid(residuals, lo, on_point);
  bar.finish();

  out.rolling = factor_of(g.u, c.rolling_grid);
  out.sliding = factor_of(g.v, c.sliding_grid);
  out.rolling_sigma = out.rolling * g.sigma_u;
  out.sliding_sigma = out.sliding * g.sigma_v;
  out.correlation = g.correlation;
  out.rolling_constrained = g.u_constrained;
  out.sliding_constrained = g.v_constrained;
  out.rolling_on_limit = g.on_limit_u;
  out.sliding_on_limit = g.on_limit_v;
  std::size_t ib = 0;
  for (std::size_t k = 0; k < g.points.size(); ++k) {
    const auto& p = g.points[k];
    out.trials.push_back({factor_of(p.u, c.rolling_grid), factor_of(p.v, c.sliding_grid), p.objective, p.used, p.stage});
    if (std::abs(p.u - g.u) < 1e-12 && std::abs(p.v - g.v) < 1e-12) ib = k;
  }
  const CompressionCurve& cc = curves[ib];
  out.simulated_lo = cc.lo;
  out.simulated_hi = cc.hi;
  for (std::size_t i = 0; i < target.phi.size(); ++i) {
    double mv, ms;
    model_at(cc, target.phi[i], mv, ms);
    out.model.push_back(mv);
    out.model_sigma.push_back(ms);
    out.residual.push_back(g.points[ib].residual[i]);
  }
  out.rms_residual = std::sqrt(g.objective / std::max(g.used, 1));
  auto flag = [&](const char* name, double f, double sf, bool constrained, bool on_limit) {
    if (!constrained)
      out.warnings.push_back(std::string(name) + " factor is not constrained by the target (the objective has no "
                                                 "positive curvature in it over the grid)");
    else if (sf > f)
      out.warnings.push_back(std::string(name) + " factor's 1-sigma (" + format_number(sf) + ") exceeds its value (" +
                             format_number(f) + "): not a result");
    if (on_limit)
      out.warnings.push_back(std::string(name) + " factor " + format_number(f) +
                             " lies on the edge of the searched grid (extended as far as allowed)");
  };
  if (c.rolling_grid.size() > 1) flag("rolling", out.rolling, out.rolling_sigma, out.rolling_constrained, out.rolling_on_limit);
  if (c.sliding_grid.size() > 1) flag("sliding", out.sliding, out.sliding_sigma, out.sliding_constrained, out.sliding_on_limit);
  out.wall_seconds = wall_now() - t0;
  return out;
}

}  // namespace dustcake::tables
