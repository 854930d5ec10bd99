#include <algorithm>
#include <cstdint>

#include "dustcake/core/error.hpp"
#include "dustcake/nbody/periodic.hpp"

namespace dustcake::nbody {

PairList find_pairs_brute_force_periodic(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                                         double skin, const PeriodicBox& box) {
  PairList out;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double c = r[static_cast<std::size_t>(i)] + r[static_cast<std::size_t>(j)] + skin;
      if (fm::norm2(box.image_of(x[static_cast<std::size_t>(i)], x[static_cast<std::size_t>(j)])) < c * c)
        out.emplace_back(i, j);
    }
  return out;
}

PairList find_pairs_periodic(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin,
                             const PeriodicBox& box) {
  const std::size_t n = x.size();
  PairList out;
  if (n < 2) return out;
  double rmax = 0;
  for (double v : r) rmax = std::max(rmax, v);
  const double h = 2.0 * rmax + skin;
  // Grid over the box in periodic directions, over the grains' extent otherwise.
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[static_cast<std::size_t>(k)]) {
      lo[k] = box.lo[k];
      hi[k] = box.hi[k];
      if (!(hi[k] - lo[k] > 2.0 * h))
        throw InputError("periodic box edge " + std::to_string(k), std::to_string(hi[k] - lo[k]) + " m",
                         "> twice the interaction range 2 (2 r_max + skin) = " + std::to_string(2.0 * h) + " m");
    } else {
      lo[k] = hi[k] = x[0][k];
      for (const auto& p : x) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
  }
  std::array<std::int64_t, 3> nc{};
  for (int k = 0; k < 3; ++k) {
    nc[static_cast<std::size_t>(k)] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor((hi[k] - lo[k]) / h)));
    if (!box.periodic[static_cast<std::size_t>(k)]) nc[static_cast<std::size_t>(k)] += 1;
  }
  for (int k = 0; k < 3; ++k)
    if (box.periodic[static_cast<std::size_t>(k)] && nc[static_cast<std::size_t>(k)] < 3)
      return find_pairs_brute_force_periodic(x, r, skin, box);
  if (static_cast<double>(nc[0]) * static_cast<double>(nc[1]) * static_cast<double>(nc[2]) > 8.0 * static_cast<double>(n) + 1e6)
    return find_pairs_brute_force_periodic(x, r, skin, box);  // very sparse: a grid would be mostly empty
  // Cell size per direction: periodic directions divide the box exactly.
  Eigen::Vector3d cs;
  for (int k = 0; k < 3; ++k)
    cs[k] = box.periodic[static_cast<std::size_t>(k)] ? (hi[k] - lo[k]) / static_cast<double>(nc[static_cast<std::size_t>(k)]) : h;
  auto cell_of = [&](const Eigen::Vector3d& p0, std::array<std::int64_t, 3>& c) {
    const Eigen::Vector3d p = box.wrap(p0);
    for (int k = 0; k < 3; ++k)
      c[static_cast<std::size_t>(k)] = std::clamp<std::int64_t>(static_cast<std::int64_t>((p[k] - lo[k]) / cs[k]), 0,
                                                                nc[static_cast<std::size_t>(k)] - 1);
  };
  const std::int64_t ncell = nc[0] * nc[1] * nc[2];
  std::vector<std::int64_t> cell(n), start(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::int64_t, 3> c{};
    cell_of(x[i], c);
    cell[i] = (c[2] * nc[1] + c[1]) * nc[0] + c[0];
    ++start[static_cast<std::size_t>(cell[i]) + 1];
  }
  for (std::int64_t c = 0; c < ncell; ++c) start[static_cast<std::size_t>(c) + 1] += start[static_cast<std::size_t>(c)];
  std::vector<int> members(n);
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[i])]++)] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::int64_t, 3> c{};
    cell_of(x[i], c);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          std::array<std::int64_t, 3> q{c[0] + dx, c[1] + dy, c[2] + dz};
          bool skip = false;
          for (std::size_t k = 0; k < 3; ++k) {
            if (box.periodic[k])
              q[k] = (q[k] % nc[k] + nc[k]) % nc[k];
            else if (q[k] < 0 || q[k] >= nc[k])
              skip = true;
          }
          if (skip) continue;
          const std::int64_t cc = (q[2] * nc[1] + q[1]) * nc[0] + q[0];
          for (std::int64_t m = start[static_cast<std::size_t>(cc)]; m < start[static_cast<std::size_t>(cc) + 1]; ++m) {
            const int j = members[static_cast<std::size_t>(m)];
            if (j <= static_cast<int>(i)) continue;
            const double lim = r[i] + r[static_cast<std::size_t>(j)] + skin;
            if (fm::norm2(box.image_of(x[i], x[static_cast<std::size_t>(j)])) < lim * lim)
              out.emplace_back(static_cast<int>(i), j);
          }
        }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace dustcake::nbody
