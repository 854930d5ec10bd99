#pragma once
// Spatial grids for the builders' collision search.
//  * GrowGrid: a dense 3-d grid of cubic cells of edge h (h >= the largest collision distance), stored as
//    linked lists (head per cell, next per grain), that re-allocates itself when a grain lands outside.
//    Grains within a distance h of a point lie in the 27 cells around the point's cell.
//  * ray_cast(): the earliest hit of a straight trajectory against the grains in a GrowGrid, walking the
//    cells the trajectory crosses in order (Amanatides & Woo 1987) and stopping as soon as the next cell
//    starts beyond the best hit found so far.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace dustcake::aggregate {

class GrowGrid {
 public:
  explicit GrowGrid(double h) : m_h(h) {}
  double cell_size() const { return m_h; }
  /// Integer cell coordinates floor(x / h).
  std::array<long, 3> cell(const Eigen::Vector3d& x) const {
    return {static_cast<long>(std::floor(x.x() / m_h)), static_cast<long>(std::floor(x.y() / m_h)),
            static_cast<long>(std::floor(x.z() / m_h))};
  }
  void insert(int id, const Eigen::Vector3d& x);
  /// Calls f(id) for every grain in the 27 cells around cell c.
  template <class F>
  void for_each_near_cell(const std::array<long, 3>& c, F&& f) const {
    if (m_n[0] == 0) return;
    for (long dz = -1; dz <= 1; ++dz) {
      const long z = c[2] + dz - m_lo[2];
      if (z < 0 || z >= m_n[2]) continue;
      for (long dy = -1; dy <= 1; ++dy) {
        const long y = c[1] + dy - m_lo[1];
        if (y < 0 || y >= m_n[1]) continue;
        for (long dx = -1; dx <= 1; ++dx) {
          const long x = c[0] + dx - m_lo[0];
          if (x < 0 || x >= m_n[0]) continue;
          for (int id = m_head[static_cast<std::size_t>((z * m_n[1] + y) * m_n[0] + x)]; id >= 0;
               id = m_next[static_cast<std::size_t>(id)])
            f(id);
        }
      }
    }
  }
  template <class F>
  void for_each_near(const Eigen::Vector3d& x, F&& f) const {
    for_each_near_cell(cell(x), f);
  }

 private:
  void rebuild(const std::array<long, 3>& lo, const std::array<long, 3>& n);
  double m_h;
  std::array<long, 3> m_lo{0, 0, 0}, m_n{0, 0, 0};
  std::vector<int> m_head, m_next;
  std::vector<std::pair<int, Eigen::Vector3d>> m_items;
};

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  ///< path length to the hit [m]
  int j = -1;                                           ///< grain hit (-1: none)
};

/// Earliest t in [0, t_max] at which p0 + t u (|u| = 1) comes within `dist` (<= grid cell size) of one of the
/// grains in `grid` (centres `pos`). `stamp`/`stamp_id` avoid re-testing a grain (stamp sized >= pos.size()).
RayHit ray_cast(const GrowGrid& grid, const std::vector<Eigen::Vector3d>& pos, const Eigen::Vector3d& p0,
                const Eigen::Vector3d& u, double t_max, double dist, std::vector<std::uint32_t>& stamp,
                std::uint32_t stamp_id);

}  // namespace dustcake::aggregate
