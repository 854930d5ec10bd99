#include "dustcake/experiments/common.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/tangential.hpp"

namespace dustcake::experiments {

aggregate::Aggregate equal_grains(const std::vector<Eigen::Vector3d>& x, double r, const std::string& material) {
  aggregate::Aggregate a;
  a.position = x;
  a.radius.assign(x.size(), r);
  a.material.assign(x.size(), 0);
  a.materials = {material};
  return a;
}

std::unique_ptr<nbody::System> make_system(const aggregate::Aggregate& grains, const std::vector<Material>& materials,
                                           const nbody::ModelConfig& model, double dt_fraction) {
  nbody::EngineOptions opt;
  opt.model = model;
  opt.dt_fraction = dt_fraction;
  auto sys = std::make_unique<nbody::System>(grains, materials, opt);
  sys->refresh_forces();
  return sys;
}

long grain_contacts(const nbody::System& sys) {
  long cc = 0;
  for (const auto& c : sys.contacts())
    if (!c.wall()) ++cc;
  return cc;
}

double grain_volume(const std::vector<double>& radius) {
  double vol = 0;
  for (double r : radius) vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return vol;
}

void store_model(Checkpoint& c, const nbody::ModelConfig& m) {
  for (nbody::Kind k : nbody::kKinds) c.set("model." + std::string(nbody::to_string(k)), m[k]);
  c.set("model.twisting_modulus", std::string(contact::to_string(m.pair_options.twisting_modulus)));
  c.set("model.rolling_critical", std::string(contact::to_string(m.pair_options.rolling_critical)));
  c.set("model.hertz_prefactor", std::string(contact::to_string(m.pair_options.hertz_prefactor)));
  c.set("model.sticking_energy", std::string(contact::to_string(m.pair_options.sticking_energy)));
  c.set("model.damping_decay", m.damping_decay);
  c.set("model.damping_periods", m.damping_periods);
}

nbody::ModelConfig load_model(const Checkpoint& c) {
  nbody::ModelConfig m;
  for (nbody::Kind k : nbody::kKinds) m[k] = c.string("model." + std::string(nbody::to_string(k)));
  m.pair_options.twisting_modulus = contact::parse_twisting_modulus(c.string("model.twisting_modulus"));
  m.pair_options.rolling_critical = contact::parse_rolling_critical(c.string("model.rolling_critical"));
  m.pair_options.hertz_prefactor = contact::parse_hertz_prefactor(c.string("model.hertz_prefactor"));
  m.pair_options.sticking_energy = contact::parse_sticking_energy(c.string("model.sticking_energy"));
  m.damping_decay = c.scalar("model.damping_decay");
  m.damping_periods = c.scalar("model.damping_periods");
  return m;
}

aggregate::Aggregate snapshot(const nbody::System& sys, const aggregate::Aggregate& base, const std::vector<int>& keep) {
  aggregate::Aggregate a;
  a.materials = base.materials;
  std::vector<int> index(sys.size(), -1);
  for (int i : keep) {
    index[static_cast<std::size_t>(i)] = static_cast<int>(a.size());
    a.position.push_back(sys.positions()[static_cast<std::size_t>(i)]);
    a.radius.push_back(sys.radii()[static_cast<std::size_t>(i)]);
    a.material.push_back(base.material[static_cast<std::size_t>(i)]);
  }
  struct C {
    int i, j;
    Eigen::Vector3d n1, n2;
    double twist;
  };
  std::vector<C> cs;
  const nbody::TangentialModel& twisting = sys.model().twisting();
  for (const auto& c : sys.contacts()) {
    if (c.wall()) continue;
    const int i = index[static_cast<std::size_t>(c.i)], j = index[static_cast<std::size_t>(c.j)];
    if (i < 0 || j < 0) continue;
    const double phi = twisting.angle(c.s);
    if (i < j)
      cs.push_back({i, j, c.s.n1, c.s.n2, phi});
    else
      cs.push_back({j, i, c.s.n2, c.s.n1, phi});
  }
  std::sort(cs.begin(), cs.end(), [](const C& p, const C& q) { return std::tie(p.i, p.j) < std::tie(q.i, q.j); });
  for (const auto& c : cs) {
    a.contacts.emplace_back(c.i, c.j);
    a.contact_n1.push_back(c.n1);
    a.contact_n2.push_back(c.n2);
    a.contact_twist.push_back(c.twist);
  }
  a.provenance = base.provenance;
  return a;
}

Hull2 convex_hull(std::vector<Eigen::Vector2d> p) {
  Hull2 h;
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) {
    h.vertices = p;
    if (p.size() == 2) h.perimeter = 2.0 * (p[1] - p[0]).norm();
    return h;
  }
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> H(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(H[k - 2], H[k - 1], p[i]) <= 0) --k;
    H[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(H[k - 2], H[k - 1], p[i - 1]) <= 0) --k;
    H[k++] = p[i - 1];
  }
  H.resize(k - 1);
  h.vertices = H;
  for (std::size_t i = 0; i < H.size(); ++i) {
    const auto& a = H[i];
    const auto& b = H[(i + 1) % H.size()];
    h.area += 0.5 * (a.x() * b.y() - b.x() * a.y());
    h.perimeter += (b - a).norm();
  }
  return h;
}

CrossSection cross_section(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                           const std::vector<int>& which) {
  CrossSection cs;
  if (which.empty()) return cs;
  std::vector<Eigen::Vector2d> p;
  double rm = 0;
  for (int i : which) {
    p.emplace_back(x[static_cast<std::size_t>(i)].x(), x[static_cast<std::size_t>(i)].y());
    rm += r[static_cast<std::size_t>(i)];
    cs.centroid += p.back();
  }
  const double n = static_cast<double>(which.size());
  rm /= n;
  cs.centroid /= n;
  double rho2 = 0;
  for (const auto& q : p) rho2 += (q - cs.centroid).squaredNorm();
  rho2 /= n;
  const Hull2 h = convex_hull(p);
  cs.hull = h.area + h.perimeter * rm + std::numbers::pi * rm * rm;
  const double R = std::sqrt(2.0 * rho2) + rm;
  cs.gyration = std::numbers::pi * R * R;
  return cs;
}

}  // namespace dustcake::experiments
