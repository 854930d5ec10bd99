#include "dustcake/tables/smooth.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dustcake/core/error.hpp"

namespace dustcake::tables {

std::vector<double> isotonic_regression(const std::vector<double>& y, const std::vector<double>& w) {
  if (y.size() != w.size()) throw InputError("isotonic regression weights", std::to_string(w.size()), std::to_string(y.size()));
  // Blocks of pooled points: (weighted mean, total weight, count).
  std::vector<double> mean, weight;
  std::vector<std::size_t> count;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!(w[i] > 0 && std::isfinite(w[i]))) throw InputError("isotonic regression weight", format_number(w[i]), "> 0 and finite");
    mean.push_back(y[i]);
    weight.push_back(w[i]);
    count.push_back(1);
    while (mean.size() > 1 && mean[mean.size() - 2] > mean.back()) {
      const std::size_t k = mean.size() - 1;
      const double W = weight[k - 1] + weight[k];
      mean[k - 1] = (weight[k - 1] * mean[k - 1] + weight[k] * mean[k]) / W;
      weight[k - 1] = W;
      count[k - 1] += count[k];
      mean.pop_back();
      weight.pop_back();
      count.pop_back();
    }
  }
  std::vector<double> out;
  out.reserve(y.size());
  for (std::size_t b = 0; b < mean.size(); ++b) out.insert(out.end(), count[b], mean[b]);
  return out;
}

SmoothResult monotone_smooth(const std::vector<double>& phi, const std::vector<double>& value,
                             const std::vector<double>& sigma_ln, const SmoothOptions& opt) {
  const std::size_t n = phi.size();
  if (n == 0 || value.size() != n || sigma_ln.size() != n)
    throw InputError("monotone smooth sizes", std::to_string(value.size()) + ", " + std::to_string(sigma_ln.size()),
                     std::to_string(n) + " each, n >= 1");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(phi[i] > 0) || (i > 0 && !(phi[i] > phi[i - 1])))
      throw InputError("monotone smooth phi[" + std::to_string(i) + "]", format_number(phi[i]), "> 0, strictly increasing");
    if (!(value[i] > 0 && std::isfinite(value[i])))
      throw InputError("monotone smooth value[" + std::to_string(i) + "]", format_number(value[i]), "> 0 and finite");
    if (!(sigma_ln[i] > 0 && std::isfinite(sigma_ln[i])))
      throw InputError("monotone smooth sigma_ln[" + std::to_string(i) + "]", format_number(sigma_ln[i]), "> 0 and finite");
  }
  std::vector<double> x(n), u(n), w(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::log(phi[i]);
    u[i] = std::log(value[i]);
    w[i] = 1.0 / (sigma_ln[i] * sigma_ln[i]);
  }
  auto score = [&](const std::vector<double>& v, SmoothResult& r) {
    r.chi2_per_point = 0;
    r.max_pull = 0;
    r.outside_band = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double p = std::fabs(v[i] - u[i]) / sigma_ln[i];
      r.chi2_per_point += p * p;
      r.max_pull = std::max(r.max_pull, p);
      if (p > opt.band_z) ++r.outside_band;
    }
    r.chi2_per_point /= static_cast<double>(n);
    return r.outside_band == 0 && r.chi2_per_point <= opt.max_chi2_per_point;
  };
  SmoothResult best;
  std::vector<double> v;
  bool found = false;
  if (n >= 3) {
    // Second divided differences on the non-uniform x, weighted by the local interval (a discrete int v''^2 dx).
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n - 2), static_cast<Eigen::Index>(n));
    for (std::size_t j = 1; j + 1 < n; ++j) {
      const double h0 = x[j] - x[j - 1], h1 = x[j + 1] - x[j], c = std::sqrt(0.5 * (h0 + h1));
      const auto r = static_cast<Eigen::Index>(j - 1);
      D(r, static_cast<Eigen::Index>(j - 1)) = c * 2.0 / (h0 * (h0 + h1));
      D(r, static_cast<Eigen::Index>(j)) = -c * 2.0 / (h0 * h1);
      D(r, static_cast<Eigen::Index>(j + 1)) = c * 2.0 / (h1 * (h0 + h1));
    }
    const Eigen::MatrixXd P = D.transpose() * D;
    Eigen::VectorXd W(static_cast<Eigen::Index>(n)), U(static_cast<Eigen::Index>(n));
    double wsum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      W(static_cast<Eigen::Index>(i)) = w[i];
      U(static_cast<Eigen::Index>(i)) = u[i];
      wsum += w[i];
    }
    const double scale = wsum / std::max(P.trace(), 1e-300);  // lambda in units where both terms are comparable
    // The ladder: 10^8 .. 10^-8 in quarter decades (the largest lambda that stays in the band wins).
    for (int k = 32; k >= -32 && !found; --k) {
      const double lam = std::pow(10.0, 0.25 * k);
      Eigen::MatrixXd A = lam * scale * P;
      A.diagonal() += W;
      const Eigen::VectorXd s = A.ldlt().solve(W.cwiseProduct(U));
      std::vector<double> sv(s.data(), s.data() + n);
      sv = isotonic_regression(sv, w);
      SmoothResult r;
      if (score(sv, r)) {
        best = r;
        best.lambda = lam;
        v = sv;
        found = true;
      }
    }
  }
  if (!found) {
    v = isotonic_regression(u, w);
    score(v, best);
    best.lambda = 0;
  }
  best.value.resize(n);
  for (std::size_t i = 0; i < n; ++i) best.value[i] = std::exp(v[i]);
  std::ostringstream os;
  os.precision(3);
  os << "monotone smooth in (ln phi, ln q) of " << n << " binned means (curvature penalty lambda = " << best.lambda
     << ", the largest keeping every point within " << opt.band_z << " sigma and chi2/point <= " << opt.max_chi2_per_point
     << "; then isotonic regression): chi2/point = " << best.chi2_per_point << ", max pull " << best.max_pull;
  if (best.outside_band > 0)
    os << "; " << best.outside_band << " point(s) outside the band: the data fall with phi by more than their errors";
  best.method = os.str();
  return best;
}

}  // namespace dustcake::tables
