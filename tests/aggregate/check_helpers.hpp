#pragma once
// Brute-force oracles for the aggregate tests: O(N^2) geometry checks independent of the builders' grids.
#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"

namespace dustcake::test {

struct GeometryReport {
  double max_contact_error = 0;   ///< max |d - (r_i + r_j - delta0)| over contacts [m]
  double min_free_gap = 1e300;    ///< min (d - r_i - r_j) over non-contact pairs [m] (must be >= 0)
  std::size_t free_touching = 0;  ///< non-contact pairs with d < r_i + r_j
  std::size_t duplicate_contacts = 0;
  bool connected = false;         ///< contacts (+ substrate) connect every grain
};

inline GeometryReport brute_force_geometry(const aggregate::Aggregate& a, double delta0) {
  GeometryReport g;
  std::set<std::pair<int, int>> bonded;
  for (auto c : a.contacts) {
    if (!bonded.insert(c).second) ++g.duplicate_contacts;
    const double d = a.separation(c.first, c.second).norm();
    const double want = a.radius[c.first] + a.radius[c.second] - delta0;
    g.max_contact_error = std::max(g.max_contact_error, std::abs(d - want));
  }
  const int n = static_cast<int>(a.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (bonded.count({i, j})) continue;
      const double gap = a.separation(i, j).norm() - a.radius[i] - a.radius[j];
      g.min_free_gap = std::min(g.min_free_gap, gap);
      if (gap < 0) ++g.free_touching;
    }
  // Union-find connectivity; substrate grains are all joined through the substrate.
  std::vector<int> p(static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  };
  for (auto c : a.contacts) p[find(c.first)] = find(c.second);
  for (int i : a.substrate_contacts) p[find(i)] = find(n);
  std::set<int> roots;
  for (int i = 0; i < n; ++i) roots.insert(find(i));
  g.connected = roots.size() <= 1;
  return g;
}

}  // namespace dustcake::test
