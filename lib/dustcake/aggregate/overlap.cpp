#include "dustcake/aggregate/overlap.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "dustcake/core/error.hpp"

namespace dustcake::aggregate {

namespace {
/// Volume of the part of a sphere of radius r below the height s relative to its centre (s in [-r, r]).
double below(double r, double s) {
  const double h = std::clamp(s, -r, r) + r;  // cap height from the bottom
  return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
}
}  // namespace

double sphere_slab_volume(double r, double zc, double z_lo, double z_hi) {
  if (!(z_hi > z_lo)) return 0.0;
  return std::max(0.0, below(r, z_hi - zc) - below(r, z_lo - zc));
}

double disc_disc_area(double a, double b, double d) {
  if (a <= 0 || b <= 0) return 0.0;
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) {
    const double m = std::min(a, b);
    return std::numbers::pi * m * m;
  }
  // Lens: a^2 acos(.) + b^2 acos(.) - (1/2) sqrt((-d+a+b)(d+a-b)(d-a+b)(d+a+b)).
  const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
  const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
  const double k = (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b);
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt(std::max(0.0, k));
}

double sphere_cylinder_volume(double r, double d, double zc, double R, double z_lo, double z_hi) {
  const double lo = std::max(-r, z_lo - zc), hi = std::min(r, z_hi - zc);
  if (!(hi > lo)) return 0.0;
  if (d >= R + r) return 0.0;
  if (d + r <= R) return sphere_slab_volume(r, zc, z_lo, z_hi);  // inside the wall: only the slab cuts it
  struct P {
    double r, d, R;
  } p{r, d, R};
  gsl_function F;
  F.function = [](double z, void* vp) {
    const auto* q = static_cast<const P*>(vp);
    return disc_disc_area(std::sqrt(std::max(0.0, q->r * q->r - z * z)), q->R, q->d);
  };
  F.params = &p;
  std::vector<double> pts = {lo};
  for (double rho : {std::abs(R - d), R + d}) {
    if (rho < r) {
      const double z = std::sqrt(r * r - rho * rho);
      for (double zz : {-z, z})
        if (zz > lo && zz < hi) pts.push_back(zz);
    }
  }
  pts.push_back(hi);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const double full = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(200);
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  double result = 0, err = 0;
  int status = GSL_SUCCESS;
  if (pts.size() < 2) {
    result = 0.0;
  } else {
    status = gsl_integration_qagp(&F, pts.data(), pts.size(), 1e-14 * full, 1e-11, 200, w, &result, &err);
  }
  gsl_set_error_handler(old);
  gsl_integration_workspace_free(w);
  if (status != GSL_SUCCESS && err > 1e-9 * full)
    throw DomainError("sphere-cylinder volume did not converge (r = " + format_number(r) + " m, d = " + format_number(d) +
                      " m, R = " + format_number(R) + " m)");
  return std::clamp(result, 0.0, full);
}

}  // namespace dustcake::aggregate
