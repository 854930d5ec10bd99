#pragma once
// Neighbour search for the N-body engine: candidate pairs (i < j) whose surfaces are closer than `skin`,
// |x_i - x_j| < r_i + r_j + skin. A cell list (cells of side 2 r_max,small + skin) handles the ordinary
// grains; grains much larger than the rest (PD08 wall grains, radius > 4x the median) are paired by a direct
// loop with everything. Below a tiny N the O(N^2) loop is used. Results are sorted by (i, j), so they do not
// depend on the method or on thread count. Positions in [m].
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace dustcake::nbody {

using PairList = std::vector<std::pair<int, int>>;

/// O(N^2) reference (the oracle for the tests).
PairList find_pairs_brute_force(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin);
/// Cell list (any N).
PairList find_pairs_cell_list(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin);
/// Brute force for N < kBruteForceBelow, else the cell list.
inline constexpr std::size_t kBruteForceBelow = 16;
PairList find_pairs(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin);

}  // namespace dustcake::nbody
