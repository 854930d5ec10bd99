#include "dustcake/aggregate/stats.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "dustcake/aggregate/rng.hpp"

#include "dustcake/aggregate/overlap.hpp"
#include "dustcake/core/error.hpp"

namespace dustcake::aggregate {

using Eigen::Vector3d;

PowerFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  PowerFit f;
  f.x = x;
  f.y = y;
  const std::size_t n = x.size();
  if (n < 3) return f;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double dn = static_cast<double>(n);
  const double den = dn * sxx - sx * sx;
  if (!(den > 0)) return f;
  f.slope = (dn * sxy - sx * sy) / den;
  const double b = (sy - f.slope * sx) / dn;
  f.prefactor = std::exp(b);
  double ss = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = std::log(y[k]) - (f.slope * std::log(x[k]) + b);
    ss += e * e;
  }
  f.slope_stderr = std::sqrt(ss / (dn - 2.0) * dn / den);
  return f;
}

double cylinder_filling_factor(const Aggregate& a, const Vector3d& c, double R, double z_lo, double z_hi) {
  require_positive("inner cylinder radius", R, "m");
  if (!(z_hi > z_lo)) throw InputError("inner cylinder height", format_number(z_hi - z_lo) + " m", "> 0 m");
  double v = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& p = a.position[i];
    const double d = std::hypot(p.x() - c.x(), p.y() - c.y());
    v += sphere_cylinder_volume(a.radius[i], d, p.z(), R, z_lo, z_hi);
  }
  return v / (std::numbers::pi * R * R * (z_hi - z_lo));
}

double slab_filling_factor(const Aggregate& a, double z_lo, double z_hi, double area) {
  double v = 0;
  for (std::size_t i = 0; i < a.size(); ++i) v += sphere_slab_volume(a.radius[i], a.position[i].z(), z_lo, z_hi);
  return v / (area * (z_hi - z_lo));
}

namespace {
double gyration(const Aggregate& a, std::size_t n) {
  Vector3d cm = Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) cm += a.position[i];
  cm /= static_cast<double>(n);
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += (a.position[i] - cm).squaredNorm();
  return std::sqrt(s / static_cast<double>(n));
}
}  // namespace

std::vector<std::pair<double, double>> prefix_gyration(const Aggregate& a, std::size_t n_min) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t n = n_min; n <= a.size(); n *= 2) out.emplace_back(static_cast<double>(n), gyration(a, n));
  if (!out.empty() && out.back().first != static_cast<double>(a.size()))
    out.emplace_back(static_cast<double>(a.size()), gyration(a, a.size()));
  return out;
}

std::vector<std::pair<double, double>> block_gyration(const Aggregate& a, std::size_t n_min) {
  std::vector<std::pair<double, double>> out;
  const std::size_t n = a.size();
  for (std::size_t m = n_min; m <= n; m *= 2) {
    double lsum = 0;
    std::size_t blocks = 0;
    for (std::size_t b = 0; b + m <= n; b += m, ++blocks) {
      Vector3d cm = Vector3d::Zero();
      for (std::size_t i = b; i < b + m; ++i) cm += a.position[i];
      cm /= static_cast<double>(m);
      double q = 0;
      for (std::size_t i = b; i < b + m; ++i) q += (a.position[i] - cm).squaredNorm();
      lsum += 0.5 * std::log(q / static_cast<double>(m));
    }
    out.emplace_back(static_cast<double>(m), std::exp(lsum / static_cast<double>(blocks)));
  }
  return out;
}

Stats compute_stats(const Aggregate& a, const StatsOptions& opt) {
  Stats s;
  const std::size_t n = a.size();
  s.grains = n;
  s.contacts = a.contacts.size();
  s.substrate_contacts = a.substrate_contacts.size();
  if (n == 0) return s;
  for (std::size_t i = 0; i < n; ++i) {
    s.mean_radius += a.radius[i];
    s.grain_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(a.radius[i], 3);
    s.centre_of_mass += a.position[i];
  }
  s.mean_radius /= static_cast<double>(n);
  s.centre_of_mass /= static_cast<double>(n);
  const double r0 = s.mean_radius;

  // Coordination (grain-grain contacts).
  std::vector<std::size_t> z(n, 0);
  for (const auto& [i, j] : a.contacts) {
    ++z[static_cast<std::size_t>(i)];
    ++z[static_cast<std::size_t>(j)];
  }
  std::size_t zmax = 0;
  for (auto k : z) zmax = std::max(zmax, k);
  s.coordination_histogram.assign(zmax + 1, 0);
  for (auto k : z) ++s.coordination_histogram[k];
  s.coordination_mean = 2.0 * static_cast<double>(a.contacts.size()) / static_cast<double>(n);

  s.radius_of_gyration = gyration(a, n);
  s.characteristic_radius = std::sqrt(5.0 / 3.0) * s.radius_of_gyration;

  double bulk_lo = 0;  // bottom of the RBD bulk slab [m]
  // Whole filling factor: periodic box, else cut shape, else RBD bulk slab, else characteristic radius.
  // Deposits on a substrate (RBD): the substrate square is the lateral reference area, periodic or not.
  const bool lateral = (a.periodic[0] && a.periodic[1]) ||
                       (a.provenance_value("builder") == "rbd" && a.cut.kind.empty() && a.box_hi.x() > a.box_lo.x() &&
                        a.box_hi.y() > a.box_lo.y());
  if (a.periodic[0] && a.periodic[1] && a.periodic[2]) {
    s.reference_volume = (a.box_hi - a.box_lo).prod();
    s.filling_factor = s.grain_volume / s.reference_volume;
    s.filling_factor_method = "periodic-box";
  } else if (!a.cut.kind.empty()) {
    s.reference_volume = a.cut.volume();
    s.filling_factor = s.grain_volume / s.reference_volume;
    s.filling_factor_method = "cut-shape";
  } else if (lateral) {
    // RBD bulk: the slab from 10 r0 above the substrate to 10 r0 below z_top = 2 * (median height).
    std::vector<double> zs;
    for (const auto& p : a.position) zs.push_back(p.z());
    std::nth_element(zs.begin(), zs.begin() + static_cast<long>(n / 2), zs.end());
    const double z_top = a.substrate_z + 2.0 * (zs[n / 2] - a.substrate_z);
    const double lo = a.substrate_z + 10.0 * r0, hi = z_top - 10.0 * r0;
    bulk_lo = lo;
    const double area = (a.box_hi.x() - a.box_lo.x()) * (a.box_hi.y() - a.box_lo.y());
    if (hi > lo) {
      s.reference_volume = area * (hi - lo);
      s.filling_factor = slab_filling_factor(a, lo, hi, area);
      s.filling_factor_method = "rbd-bulk-slab";
    }
  } else if (s.characteristic_radius > 0) {
    s.reference_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(s.characteristic_radius, 3);
    s.filling_factor = s.grain_volume / s.reference_volume;
    s.filling_factor_method = "characteristic-radius";
  }

  // Mass-radius fit, N(<r) averaged over up to 128 centres, at 12 log-spaced radii from 4 r0 to r_hi.
  //  * Homogeneous material (periodic box, substrate deposit's bulk slab, cut): seeded random points whose
  //    r_hi-spheres lie inside the material (unbiased for homogeneous material: E N(<r) = n (4/3) pi r^3);
  //    r_hi = 0.45 of the shortest periodic edge, min(1/4 slab, 0.45 (periodic) or 1/4 (open) substrate
  //    width), or half the cut's smallest half-size.
  //  * Clusters: grains within R_g/2 of the centre of mass as centres (grain-centred), r_hi = 0.5 R_c.
  {
    const double r_lo = 4.0 * r0;
    double r_hi = 0.5 * s.characteristic_radius;
    std::vector<Vector3d> refs;
    auto wrap = [&](Vector3d v) {
      for (int k = 0; k < 3; ++k)
        if (a.periodic[static_cast<std::size_t>(k)]) {
          const double L = a.box_hi[k] - a.box_lo[k];
          v[k] -= L * std::round(v[k] / L);
        }
      return v;
    };
    std::function<bool(const Vector3d&)> eligible_region;
    Vector3d region_lo = a.box_lo, region_hi = a.box_hi;
    const bool all_periodic = a.periodic[0] && a.periodic[1] && a.periodic[2];
    if (all_periodic) {
      r_hi = 0.45 * (a.box_hi - a.box_lo).minCoeff();
      eligible_region = [](const Vector3d&) { return true; };
    } else if (!a.cut.kind.empty()) {
      const Vector3d he = a.cut.kind == "cylinder" ? Vector3d(0.5 * a.cut.diameter, 0.5 * a.cut.diameter, 0.5 * a.cut.height)
                                                   : Vector3d(0.5 * a.cut.size);
      r_hi = 0.5 * he.minCoeff();
      region_lo = a.cut.centre - he;
      region_hi = a.cut.centre + he;
      const CutShape cs = a.cut;
      eligible_region = [cs, he, r_hi](const Vector3d& p) {
        const Vector3d d = p - cs.centre;
        return cs.kind == "cylinder" ? std::hypot(d.x(), d.y()) <= he.x() - r_hi && std::abs(d.z()) <= he.z() - r_hi
                                     : (d.cwiseAbs() - he).maxCoeff() <= -r_hi;
      };
    } else if (lateral && s.filling_factor_method == "rbd-bulk-slab") {
      const double slab = s.reference_volume / ((a.box_hi.x() - a.box_lo.x()) * (a.box_hi.y() - a.box_lo.y()));
      const bool per = a.periodic[0] && a.periodic[1];
      const double w = std::min(a.box_hi.x() - a.box_lo.x(), a.box_hi.y() - a.box_lo.y());
      r_hi = std::min(0.25 * slab, per ? 0.45 * w : 0.25 * w);
      region_lo.z() = bulk_lo;
      region_hi.z() = bulk_lo + slab;
      const Vector3d blo = a.box_lo, bhi = a.box_hi;
      const double zl = bulk_lo;
      eligible_region = [=](const Vector3d& p) {
        bool ok = p.z() >= zl + r_hi && p.z() <= zl + slab - r_hi;
        if (!per)
          ok = ok && p.x() >= blo.x() + r_hi && p.x() <= bhi.x() - r_hi && p.y() >= blo.y() + r_hi && p.y() <= bhi.y() - r_hi;
        return ok;
      };
    }
    if (eligible_region) {
      // Homogeneous material: 128 seeded random points in the eligible region (unbiased: E N(<r) = n (4/3) pi r^3).
      Rng rng(20240607);
      const Vector3d lo = region_lo, hi = region_hi;
      for (int tries = 0; refs.size() < 128 && tries < 100000; ++tries) {
        const Vector3d p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(lo.z(), hi.z()));
        if (eligible_region(p)) refs.push_back(p);
      }
    } else {
      // Clusters: up to 128 grains within R_g/2 of the centre of mass as centres (grain-centred mass-radius).
      std::vector<int> core;
      for (std::size_t i = 0; i < n; ++i)
        if ((a.position[i] - s.centre_of_mass).norm() <= 0.5 * s.radius_of_gyration) core.push_back(static_cast<int>(i));
      const std::size_t stride = std::max<std::size_t>(1, core.size() / 128);
      for (std::size_t k = 0; k < core.size() && refs.size() < 128; k += stride)
        refs.push_back(a.position[static_cast<std::size_t>(core[k])]);
    }
    if (r_hi > 2.0 * r_lo && !refs.empty()) {
      std::vector<double> radii(12), counts(12, 0.0);
      for (int k = 0; k < 12; ++k) radii[static_cast<std::size_t>(k)] = r_lo * std::pow(r_hi / r_lo, k / 11.0);
      for (const auto& c : refs) {
        for (std::size_t i = 0; i < n; ++i) {
          const double d = wrap(a.position[i] - c).norm();
          for (int k = 11; k >= 0 && d <= radii[static_cast<std::size_t>(k)]; --k) counts[static_cast<std::size_t>(k)] += 1.0;
        }
      }
      std::vector<double> xs, ys;
      for (int k = 0; k < 12; ++k)
        if (counts[static_cast<std::size_t>(k)] > 0) {
          xs.push_back(radii[static_cast<std::size_t>(k)] / r0);
          ys.push_back(counts[static_cast<std::size_t>(k)] / static_cast<double>(refs.size()));
        }
      s.mass_radius_fit = fit_power_law(xs, ys);
    }
  }
  // Growth-order fit R_g(N): N = k0 (R_g / r0)^D over prefixes N = 16, 32, ... (PCA, BPCA, BCCA, chains).
  if (a.provenance_value("growth_order") == "true" && a.provenance_value("builder") == "bcca" && n >= 4 * opt.fit_n_min &&
      (n & (n - 1)) == 0) {
    std::vector<double> xs, ys;
    for (const auto& [nn, rg] : block_gyration(a, std::max<std::size_t>(2, opt.fit_n_min))) {
      xs.push_back(rg / r0);
      ys.push_back(nn);
    }
    s.fractal_fit = fit_power_law(xs, ys);
    s.fractal_dimension = s.fractal_fit.slope;
    s.fractal_dimension_method = "rg-hierarchical";
  } else if (a.provenance_value("growth_order") == "true" && n >= 4 * opt.fit_n_min) {
    std::vector<double> xs, ys;
    for (const auto& [nn, rg] : prefix_gyration(a, std::max<std::size_t>(2, opt.fit_n_min))) {
      xs.push_back(rg / r0);
      ys.push_back(nn);
    }
    s.fractal_fit = fit_power_law(xs, ys);
    s.fractal_dimension = s.fractal_fit.slope;
    s.fractal_dimension_method = "rg-prefix";
  } else if (std::isfinite(s.mass_radius_fit.slope)) {
    s.fractal_fit = s.mass_radius_fit;
    s.fractal_dimension = s.mass_radius_fit.slope;
    s.fractal_dimension_method = "mass-radius";
  }

  if (opt.inner_radius) {
    InnerCylinder ic;
    ic.radius = *opt.inner_radius;
    require_positive("inner cylinder radius", ic.radius, "m");
    if (!(ic.radius > r0)) throw InputError("inner cylinder radius", format_number(ic.radius) + " m",
                                            "> the grain radius " + format_number(r0) + " m");
    ic.axis_point = a.cut.kind.empty() ? s.centre_of_mass : a.cut.centre;
    double zlo = opt.inner_z_lo, zhi = opt.inner_z_hi;
    double cut_lo = 0, cut_hi = 0;
    if (a.cut.kind == "cylinder") {
      cut_lo = a.cut.centre.z() - 0.5 * a.cut.height;
      cut_hi = a.cut.centre.z() + 0.5 * a.cut.height;
    } else if (a.cut.kind == "box") {
      cut_lo = a.cut.centre.z() - 0.5 * a.cut.size.z();
      cut_hi = a.cut.centre.z() + 0.5 * a.cut.size.z();
    } else {
      cut_lo = a.position[0].z();
      cut_hi = cut_lo;
      for (std::size_t i = 0; i < n; ++i) {
        cut_lo = std::min(cut_lo, a.position[i].z() - a.radius[i]);
        cut_hi = std::max(cut_hi, a.position[i].z() + a.radius[i]);
      }
    }
    if (std::isnan(zlo)) zlo = cut_lo;
    if (std::isnan(zhi)) zhi = cut_hi;
    ic.z_lo = zlo;
    ic.z_hi = zhi;
    ic.filling_factor = cylinder_filling_factor(a, ic.axis_point, ic.radius, zlo, zhi);
    ic.filling_factor_narrow = cylinder_filling_factor(a, ic.axis_point, ic.radius - r0, zlo, zhi);
    ic.error = std::abs(ic.filling_factor - ic.filling_factor_narrow);
    s.inner = ic;
  }

  if (opt.profile_dz > 0) {
    double area = 0;
    if (lateral) {
      area = (a.box_hi.x() - a.box_lo.x()) * (a.box_hi.y() - a.box_lo.y());
    } else if (a.cut.kind == "box") {
      area = a.cut.size.x() * a.cut.size.y();
    } else if (a.cut.kind == "cylinder") {
      area = std::numbers::pi * 0.25 * a.cut.diameter * a.cut.diameter;
    } else {
      throw InputError("filling-factor profile", "requested", "an aggregate with periodic x, y (RBD) or a cut");
    }
    double zlo = a.position[0].z(), zhi = zlo;
    for (std::size_t i = 0; i < n; ++i) {
      zlo = std::min(zlo, a.position[i].z() - a.radius[i]);
      zhi = std::max(zhi, a.position[i].z() + a.radius[i]);
    }
    if (lateral) zlo = a.substrate_z;
    const std::size_t bins = static_cast<std::size_t>(std::ceil((zhi - zlo) / opt.profile_dz));
    if (bins > 100000) throw InputError("profile slab thickness", format_number(opt.profile_dz) + " m", "at most 1e5 slabs");
    std::vector<double> vol(bins, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double zc = a.position[i].z(), r = a.radius[i];
      const long b0 = std::max(0L, static_cast<long>(std::floor((zc - r - zlo) / opt.profile_dz)));
      const long b1 = std::min(static_cast<long>(bins) - 1, static_cast<long>(std::floor((zc + r - zlo) / opt.profile_dz)));
      for (long b = b0; b <= b1; ++b)
        vol[static_cast<std::size_t>(b)] += sphere_slab_volume(r, zc, zlo + static_cast<double>(b) * opt.profile_dz,
                                                               zlo + static_cast<double>(b + 1) * opt.profile_dz);
    }
    for (std::size_t b = 0; b < bins; ++b)
      s.profile.push_back({zlo + static_cast<double>(b) * opt.profile_dz, zlo + static_cast<double>(b + 1) * opt.profile_dz,
                           vol[b] / (area * opt.profile_dz)});
  }
  if (opt.radial_dr > 0) {
    double rmax = 0;
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) {
      d[i] = (a.position[i] - s.centre_of_mass).norm();
      rmax = std::max(rmax, d[i]);
    }
    const std::size_t bins = static_cast<std::size_t>(std::floor(rmax / opt.radial_dr)) + 1;
    if (bins > 100000) throw InputError("radial shell thickness", format_number(opt.radial_dr) + " m", "at most 1e5 shells");
    std::vector<double> cnt(bins, 0.0);
    for (double x : d) cnt[static_cast<std::size_t>(x / opt.radial_dr)] += 1.0;
    for (std::size_t b = 0; b < bins; ++b) {
      const double lo = static_cast<double>(b) * opt.radial_dr, hi = lo + opt.radial_dr;
      const double shell = 4.0 / 3.0 * std::numbers::pi * (hi * hi * hi - lo * lo * lo);
      s.radial_profile.push_back({lo, hi, cnt[b] * s.grain_volume / static_cast<double>(n) / shell});
    }
  }
  return s;
}

}  // namespace dustcake::aggregate
