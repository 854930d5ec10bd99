#include "dustcake/nbody/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "dustcake/core/error.hpp"

namespace dustcake::nbody {

namespace {
inline bool close(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb, double skin) {
  const double c = ra + rb + skin;
  return (a - b).squaredNorm() < c * c;
}
}  // namespace

PairList find_pairs_brute_force(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin) {
  PairList out;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (close(x[i], x[j], r[i], r[j], skin)) out.emplace_back(i, j);
  return out;
}

PairList find_pairs_cell_list(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin) {
  const int n = static_cast<int>(x.size());
  PairList out;
  if (n < 2) return out;
  // Split off grains much larger than the typical one (wall grains): they would blow up the cell size.
  std::vector<double> sorted_r(r);
  std::nth_element(sorted_r.begin(), sorted_r.begin() + n / 2, sorted_r.end());
  const double median = sorted_r[n / 2];
  std::vector<int> small, large;
  for (int i = 0; i < n; ++i) (r[i] > 4.0 * median ? large : small).push_back(i);
  // Large grains against everything.
  for (int L : large)
    for (int j = 0; j < n; ++j)
      if (j != L && (r[j] <= 4.0 * median || j > L) && close(x[L], x[j], r[L], r[j], skin))
        out.emplace_back(std::min(L, j), std::max(L, j));
  if (!small.empty()) {
    double rmax = 0;
    Eigen::Vector3d lo = x[small[0]], hi = x[small[0]];
    for (int i : small) {
      rmax = std::max(rmax, r[i]);
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
    }
    double h = 2.0 * rmax + skin;
    if (!(h > 0.0) || !std::isfinite(h)) throw Error("cell list: invalid cell size");
    // Keep the grid size O(N): enlarge the cells for very sparse systems.
    auto dims = [&](double hh) {
      Eigen::Array3d e = ((hi - lo).array() / hh).floor() + 1.0;
      return e;
    };
    Eigen::Array3d d = dims(h);
    const double max_cells = 8.0 * static_cast<double>(small.size()) + 1000.0;
    while (d.prod() > max_cells) {
      h *= 1.5;
      d = dims(h);
    }
    const std::int64_t nx = static_cast<std::int64_t>(d[0]), ny = static_cast<std::int64_t>(d[1]),
                       nz = static_cast<std::int64_t>(d[2]);
    const std::int64_t ncell = nx * ny * nz;
    auto cell_of = [&](const Eigen::Vector3d& p, std::int64_t& cx, std::int64_t& cy, std::int64_t& cz) {
      cx = std::clamp<std::int64_t>(static_cast<std::int64_t>((p[0] - lo[0]) / h), 0, nx - 1);
      cy = std::clamp<std::int64_t>(static_cast<std::int64_t>((p[1] - lo[1]) / h), 0, ny - 1);
      cz = std::clamp<std::int64_t>(static_cast<std::int64_t>((p[2] - lo[2]) / h), 0, nz - 1);
    };
    // Counting sort of the small grains into cells (CSR): cell_start[c] .. cell_start[c+1].
    std::vector<std::int64_t> cell(small.size());
    std::vector<std::int64_t> start(ncell + 1, 0);
    for (std::size_t k = 0; k < small.size(); ++k) {
      std::int64_t cx, cy, cz;
      cell_of(x[small[k]], cx, cy, cz);
      cell[k] = (cz * ny + cy) * nx + cx;
      ++start[cell[k] + 1];
    }
    for (std::int64_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    std::vector<int> members(small.size());
    {
      std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
      for (std::size_t k = 0; k < small.size(); ++k) members[fill[cell[k]]++] = small[k];
    }
    for (std::size_t k = 0; k < small.size(); ++k) {
      const int i = small[k];
      std::int64_t cx, cy, cz;
      cell_of(x[i], cx, cy, cz);
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const std::int64_t z = cz + dz;
        if (z < 0 || z >= nz) continue;
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          const std::int64_t y = cy + dy;
          if (y < 0 || y >= ny) continue;
          for (std::int64_t dx = -1; dx <= 1; ++dx) {
            const std::int64_t xx = cx + dx;
            if (xx < 0 || xx >= nx) continue;
            const std::int64_t c = (z * ny + y) * nx + xx;
            for (std::int64_t m = start[c]; m < start[c + 1]; ++m) {
              const int j = members[m];
              if (j > i && close(x[i], x[j], r[i], r[j], skin)) out.emplace_back(i, j);
            }
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

PairList find_pairs(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin) {
  return x.size() < kBruteForceBelow ? find_pairs_brute_force(x, r, skin) : find_pairs_cell_list(x, r, skin);
}

}  // namespace dustcake::nbody
