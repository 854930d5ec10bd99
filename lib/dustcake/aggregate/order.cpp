#include "dustcake/aggregate/order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>

#include "dustcake/core/error.hpp"

namespace dustcake::aggregate {

GrainOrder parse_grain_order(const std::string& s, const std::string& what) {
  if (s == "input") return GrainOrder::input;
  if (s == "morton" || s == "spatial") return GrainOrder::morton;
  throw InputError(what, s, "input, morton (or spatial)");
}

const char* grain_order_name(GrainOrder o) { return o == GrainOrder::morton ? "morton" : "input"; }

namespace {
// The 21 low bits of v spread to every third bit (bit b to bit 3b).
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<int> grain_order(const Aggregate& a, GrainOrder o) {
  const std::size_t n = a.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (o == GrainOrder::input || n < 2) return order;
  // Coordinates: wrapped into the box in periodic directions; one cube (the largest extent) over all axes, so
  // that the curve's cells are cubes whatever the aggregate's shape.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  std::vector<Eigen::Vector3d> x(a.position);
  for (auto& p : x)
    for (int d = 0; d < 3; ++d) {
      if (a.periodic[static_cast<std::size_t>(d)]) {
        const double L = a.box_hi[d] - a.box_lo[d];
        p[d] -= L * std::floor((p[d] - a.box_lo[d]) / L);
      }
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  for (int d = 0; d < 3; ++d)
    if (a.periodic[static_cast<std::size_t>(d)]) {
      lo[d] = a.box_lo[d];
      hi[d] = a.box_hi[d];
    }
  const double edge = (hi - lo).maxCoeff();
  if (!std::isfinite(edge)) throw InputError("grain positions", "not finite", "finite centres for a spatial order");
  const double scale = edge > 0.0 ? 2097151.0 / edge : 0.0;  // 2^21 - 1 cells
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t k = 0;
    for (int d = 0; d < 3; ++d) {
      const double q = std::clamp(std::floor((x[i][d] - lo[d]) * scale), 0.0, 2097151.0);
      k |= spread3(static_cast<std::uint64_t>(q)) << d;
    }
    key[i] = k;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int p, int q) { return key[static_cast<std::size_t>(p)] < key[static_cast<std::size_t>(q)]; });
  return order;
}

Aggregate renumbered(const Aggregate& a, const std::vector<int>& order, const std::string& name) {
  const std::size_t n = a.size();
  if (order.size() != n) throw InputError("grain order", std::to_string(order.size()) + " entries", std::to_string(n));
  std::vector<int> inv(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const int o = order[k];
    if (o < 0 || static_cast<std::size_t>(o) >= n || inv[static_cast<std::size_t>(o)] >= 0)
      throw InputError("grain order", "entry " + std::to_string(k) + " = " + std::to_string(o),
                       "a permutation of 0 .. " + std::to_string(n - 1));
    inv[static_cast<std::size_t>(o)] = static_cast<int>(k);
  }
  Aggregate b = a;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t o = static_cast<std::size_t>(order[k]);
    b.position[k] = a.position[o];
    if (a.radius.size() == n) b.radius[k] = a.radius[o];
    if (a.material.size() == n) b.material[k] = a.material[o];
  }
  const std::size_t nc = a.contacts.size();
  const bool state = a.contact_n1.size() == nc && a.contact_n2.size() == nc && a.contact_twist.size() == nc;
  struct C {
    int i, j;
    std::size_t src;
    bool swap;
  };
  std::vector<C> cs(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto [i, j] = a.contacts[c];
    if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= n || static_cast<std::size_t>(j) >= n)
      throw InputError("aggregate contact", std::to_string(i) + "-" + std::to_string(j), "grain indices below " + std::to_string(n));
    const int ni = inv[static_cast<std::size_t>(i)], nj = inv[static_cast<std::size_t>(j)];
    cs[c] = ni <= nj ? C{ni, nj, c, false} : C{nj, ni, c, true};
  }
  std::stable_sort(cs.begin(), cs.end(), [](const C& p, const C& q) { return std::tie(p.i, p.j) < std::tie(q.i, q.j); });
  for (std::size_t c = 0; c < nc; ++c) {
    b.contacts[c] = {cs[c].i, cs[c].j};
    if (state) {
      const std::size_t s = cs[c].src;
      b.contact_n1[c] = cs[c].swap ? a.contact_n2[s] : a.contact_n1[s];
      b.contact_n2[c] = cs[c].swap ? a.contact_n1[s] : a.contact_n2[s];
      b.contact_twist[c] = a.contact_twist[s];
    }
  }
  for (int& i : b.substrate_contacts) {
    if (i < 0 || static_cast<std::size_t>(i) >= n)
      throw InputError("substrate contact", std::to_string(i), "grain indices below " + std::to_string(n));
    i = inv[static_cast<std::size_t>(i)];
  }
  std::sort(b.substrate_contacts.begin(), b.substrate_contacts.end());
  bool identity = true;
  for (std::size_t k = 0; k < n && identity; ++k) identity = order[k] == static_cast<int>(k);
  if (!identity) {
    b.set_provenance("grain_order", name);
    b.set_provenance("growth_order", "false");
  }
  return b;
}

}  // namespace dustcake::aggregate
