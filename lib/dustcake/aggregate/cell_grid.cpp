#include "dustcake/aggregate/cell_grid.hpp"

#include <algorithm>

namespace dustcake::aggregate {

void GrowGrid::rebuild(const std::array<long, 3>& lo, const std::array<long, 3>& n) {
  m_lo = lo;
  m_n = n;
  m_head.assign(static_cast<std::size_t>(n[0] * n[1] * n[2]), -1);
  std::fill(m_next.begin(), m_next.end(), -1);
  for (const auto& [id, x] : m_items) {
    const auto c = cell(x);
    const std::size_t k = static_cast<std::size_t>(((c[2] - m_lo[2]) * m_n[1] + (c[1] - m_lo[1])) * m_n[0] +
                                                   (c[0] - m_lo[0]));
    m_next[static_cast<std::size_t>(id)] = m_head[k];
    m_head[k] = id;
  }
}

void GrowGrid::insert(int id, const Eigen::Vector3d& x) {
  if (static_cast<std::size_t>(id) >= m_next.size()) m_next.resize(std::max<std::size_t>(2 * m_next.size(), id + 1), -1);
  m_items.emplace_back(id, x);
  const auto c = cell(x);
  bool inside = m_n[0] > 0;
  for (int d = 0; d < 3 && inside; ++d) inside = c[d] >= m_lo[d] && c[d] < m_lo[d] + m_n[d];
  if (!inside) {
    // Grow to cover the old range and the new cell, with the extent doubled (amortised O(1) rebuilds).
    std::array<long, 3> lo{}, n{};
    for (int d = 0; d < 3; ++d) {
      long a = m_n[0] > 0 ? std::min(m_lo[d], c[d]) : c[d] - 4;
      long b = m_n[0] > 0 ? std::max(m_lo[d] + m_n[d], c[d] + 1) : c[d] + 4;
      const long w = b - a, pad = std::max(4L, w / 2);
      lo[d] = a - pad;
      n[d] = w + 2 * pad;
    }
    rebuild(lo, n);  // includes the new item
    return;
  }
  const std::size_t k = static_cast<std::size_t>(((c[2] - m_lo[2]) * m_n[1] + (c[1] - m_lo[1])) * m_n[0] +
                                                 (c[0] - m_lo[0]));
  m_next[static_cast<std::size_t>(id)] = m_head[k];
  m_head[k] = id;
}

RayHit ray_cast(const GrowGrid& grid, const std::vector<Eigen::Vector3d>& pos, const Eigen::Vector3d& p0,
                const Eigen::Vector3d& u, double t_max, double dist, std::vector<std::uint32_t>& stamp,
                std::uint32_t stamp_id) {
  RayHit best;
  const double h = grid.cell_size();
  const double d2 = dist * dist;
  auto c = grid.cell(p0);
  std::array<long, 3> step{};
  std::array<double, 3> t_next{}, t_delta{};
  for (int d = 0; d < 3; ++d) {
    if (u[d] > 0) {
      step[d] = 1;
      t_next[d] = ((static_cast<double>(c[d]) + 1.0) * h - p0[d]) / u[d];
      t_delta[d] = h / u[d];
    } else if (u[d] < 0) {
      step[d] = -1;
      t_next[d] = (static_cast<double>(c[d]) * h - p0[d]) / u[d];
      t_delta[d] = -h / u[d];
    } else {
      step[d] = 0;
      t_next[d] = std::numeric_limits<double>::infinity();
      t_delta[d] = std::numeric_limits<double>::infinity();
    }
  }
  double t_enter = 0.0;
  auto test = [&](int id) {
    auto& s = stamp[static_cast<std::size_t>(id)];
    if (s == stamp_id) return;
    s = stamp_id;
    // Sphere of radius `dist` about the centre: t = w.u - sqrt(dist^2 - b^2) with b the miss distance.
    const Eigen::Vector3d w = pos[static_cast<std::size_t>(id)] - p0;
    const double tc = w.dot(u);
    const double b2 = w.squaredNorm() - tc * tc;
    if (b2 >= d2) return;
    const double t = tc - std::sqrt(d2 - b2);
    if (t >= 0.0 && t <= t_max && t < best.t) {
      best.t = t;
      best.j = id;
    }
  };
  for (;;) {
    grid.for_each_near_cell(c, test);
    // Every hit point lies in a cell adjacent to its grain's cell; once the next cell starts beyond the best
    // hit, all cells holding earlier points have been searched.
    const int a = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2) : (t_next[1] < t_next[2] ? 1 : 2);
    t_enter = t_next[a];
    if (t_enter > t_max || t_enter > best.t) break;
    c[a] += step[a];
    t_next[a] += t_delta[a];
  }
  return best;
}

}  // namespace dustcake::aggregate
