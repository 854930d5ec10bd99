#include "dustcake/lammps/data_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <sstream>
#include <unordered_map>

#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/lammps/format.hpp"

namespace dustcake::lammps {

namespace {
constexpr std::array<Keyword<TouchPolicy>, 3> kTouchPolicies{
    {{TouchPolicy::fix, "fix"}, {TouchPolicy::warn, "warn"}, {TouchPolicy::error, "error"}}};
}  // namespace

std::string_view to_string(TouchPolicy p) { return keyword_of(kTouchPolicies, p); }
TouchPolicy parse_touch_policy(std::string_view s) { return parse_keyword(kTouchPolicies, s, "--touching"); }

namespace {

double pair_delta0(const GrainSet& g, int i, int j, const MappingOptions& mapping) {
  const auto& mi = g.materials[g.types[g.type[i] - 1].material];
  const auto& mj = g.materials[g.types[g.type[j] - 1].material];
  return contact::pair_properties(mi, g.radius[i], mj, g.radius[j], mapping.pair).jkr.delta0;
}

// Pairs with centre distance below `reach(i, j)`, found on a uniform grid (cell = largest diameter + margin).
std::vector<std::pair<int, int>> near_pairs(const GrainSet& g, double margin) {
  const int n = static_cast<int>(g.position.size());
  const double rmax = *std::max_element(g.radius.begin(), g.radius.end());
  const double cell = 2.0 * rmax + margin;
  auto key = [&](const Eigen::Vector3d& x) {
    return std::array<long long, 3>{static_cast<long long>(std::floor((x.x() - g.lo.x()) / cell)),
                                    static_cast<long long>(std::floor((x.y() - g.lo.y()) / cell)),
                                    static_cast<long long>(std::floor((x.z() - g.lo.z()) / cell))};
  };
  auto hash = [](const std::array<long long, 3>& k) {
    return static_cast<long long>((k[0] * 73856093LL) ^ (k[1] * 19349663LL) ^ (k[2] * 83492791LL));
  };
  std::unordered_map<long long, std::vector<int>> grid;
  for (int i = 0; i < n; ++i) grid[hash(key(g.position[i]))].push_back(i);
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < n; ++i) {
    const auto k = key(g.position[i]);
    std::set<int> seen;  // hash collisions may list a cell twice
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(hash({k[0] + dx, k[1] + dy, k[2] + dz}));
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (j <= i || !seen.insert(j).second) continue;
            const double r = (g.position[j] - g.position[i]).norm();
            if (r < g.radius[i] + g.radius[j] + margin) out.emplace_back(i, j);
          }
        }
  }
  return out;
}

void update_box(GrainSet& g) {
  g.lo = g.position[0] - Eigen::Vector3d::Constant(g.radius[0]);
  g.hi = g.position[0] + Eigen::Vector3d::Constant(g.radius[0]);
  for (std::size_t i = 1; i < g.position.size(); ++i) {
    g.lo = g.lo.cwiseMin(g.position[i] - Eigen::Vector3d::Constant(g.radius[i]));
    g.hi = g.hi.cwiseMax(g.position[i] + Eigen::Vector3d::Constant(g.radius[i]));
  }
}

}  // namespace

double equilibrium_distance(const GrainSet& g, int i, int j, const MappingOptions& mapping) {
  return g.radius[i] + g.radius[j] - pair_delta0(g, i, j, mapping);
}

GrainSet prepare_grains(const aggregate::Aggregate& agg, const std::vector<Material>& materials, TouchPolicy policy,
                        const MappingOptions& mapping, int max_types) {
  const std::size_t n = agg.size();
  if (n == 0) throw InputError("aggregate", "0 grains", "at least one grain");
  if (agg.radius.size() != n) throw InputError("aggregate radii", std::to_string(agg.radius.size()), std::to_string(n) + " (one per grain)");
  if (!agg.material.empty() && agg.material.size() != n)
    throw InputError("aggregate materials", std::to_string(agg.material.size()), std::to_string(n) + " (one per grain)");
  if (materials.empty()) throw InputError("materials", "none", "at least one material");
  if (agg.any_periodic())
    throw InputError("aggregate", "periodic", "open boundaries (the LAMMPS exporter writes boundary m m m; periodic "
                                              "aggregates are not supported yet)");
  GrainSet g;
  g.materials = materials;
  g.position = agg.position;
  g.radius = agg.radius;
  for (std::size_t i = 0; i < n; ++i) {
    require_in_range("radius of grain " + std::to_string(i + 1), g.radius[i], 0.0, 1e-2, "m");
    if (!g.position[i].allFinite())
      throw InputError("position of grain " + std::to_string(i + 1), "non-finite", "finite coordinates in m");
  }

  // Types: one per distinct (material, radius); bin to one per material when there are too many.
  std::map<std::pair<int, double>, int> classes;
  std::vector<int> mat(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    mat[i] = agg.material.empty() ? 0 : agg.material[i];
    if (mat[i] < 0 || mat[i] >= static_cast<int>(materials.size()))
      throw InputError("material index of grain " + std::to_string(i + 1), std::to_string(mat[i]),
                       "0.." + std::to_string(materials.size() - 1));
    classes.emplace(std::make_pair(mat[i], g.radius[i]), 0);
  }
  g.type.resize(n);
  if (static_cast<int>(classes.size()) <= max_types) {
    int t = 0;
    for (auto& [k, v] : classes) {
      v = ++t;
      g.types.push_back({k.first, k.second});
    }
    for (std::size_t i = 0; i < n; ++i) g.type[i] = classes.at({mat[i], g.radius[i]});
  } else {
    g.radii_exact = false;
    std::map<int, std::pair<double, int>> sums;
    for (std::size_t i = 0; i < n; ++i) {
      sums[mat[i]].first += g.radius[i];
      sums[mat[i]].second += 1;
    }
    std::map<int, int> tmap;
    for (auto& [m, s] : sums) {
      g.types.push_back({m, s.first / s.second});
      tmap[m] = static_cast<int>(g.types.size());
    }
    for (std::size_t i = 0; i < n; ++i) g.type[i] = tmap.at(mat[i]);
    g.warnings.push_back(std::to_string(classes.size()) + " distinct (material, radius) classes > " +
                         std::to_string(max_types) +
                         ": one LAMMPS type per material, coefficients evaluated at the mean radius (approximate)");
  }
  g.density.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.density[i] = materials[mat[i]].density;
  update_box(g);

  // Bonds: listed contacts, plus unlisted pairs that touch (within delta0 of touching, not overlapping more).
  std::set<std::pair<int, int>> bonds;
  for (auto [i, j] : agg.contacts) {
    if (i == j || i < 0 || j < 0 || i >= static_cast<int>(n) || j >= static_cast<int>(n))
      throw InputError("contact", std::to_string(i) + "-" + std::to_string(j), "two distinct grain indices < " + std::to_string(n));
    bonds.insert({std::min(i, j), std::max(i, j)});
  }
  for (auto [i, j] : bonds) {
    const double r = (g.position[j] - g.position[i]).norm();
    const double gap = r - g.radius[i] - g.radius[j];
    if (gap > pair_delta0(g, i, j, mapping))
      throw InputError("contact " + std::to_string(i + 1) + "-" + std::to_string(j + 1),
                       "open by " + fmt_short(gap) + " m", "touching or overlapping grains (gap <= delta0)");
  }
  int detected = 0;
  for (auto [i, j] : near_pairs(g, 1e-9 * 2.0 * g.radius[0])) {
    if (bonds.count({i, j})) continue;
    const double r = (g.position[j] - g.position[i]).norm();
    const double rs = g.radius[i] + g.radius[j];
    if (r >= rs - pair_delta0(g, i, j, mapping) && r <= rs * (1 + 1e-9)) {
      bonds.insert({i, j});
      ++detected;
    }
  }
  if (detected > 0)
    g.warnings.push_back(std::to_string(detected) + " touching pairs not in the contact list were treated as contacts");
  g.bonds.assign(bonds.begin(), bonds.end());
  if (!agg.substrate_contacts.empty())
    g.warnings.push_back(std::to_string(agg.substrate_contacts.size()) +
                         " substrate contacts of the aggregate are not exported (no substrate in the deck)");

  // Which bonds are off equilibrium: touching or barely overlapping (delta < delta0 (1 - 1e-9)).
  std::vector<double> target(g.bonds.size());
  int off = 0, open = 0;
  for (std::size_t b = 0; b < g.bonds.size(); ++b) {
    auto [i, j] = g.bonds[b];
    target[b] = equilibrium_distance(g, i, j, mapping);
    const double r = (g.position[j] - g.position[i]).norm();
    const double d0 = g.radius[i] + g.radius[j] - target[b];
    if (r > target[b] + 1e-9 * d0) {
      ++off;
      if (r >= g.radius[i] + g.radius[j]) ++open;
    }
  }
  g.n_moved_bonds = off;
  if (off > 0) {
    const std::string what = std::to_string(off) + " of " + std::to_string(g.bonds.size()) +
                             " contacts are not at the equilibrium distance R_i + R_j - delta0 (" + std::to_string(open) +
                             " touch exactly or are open; LAMMPS forms no contact for r >= R_i + R_j)";
    if (policy == TouchPolicy::error) throw InputError("aggregate contacts", what, "contacts at R_i + R_j - delta0");
    if (policy == TouchPolicy::warn) {
      g.warnings.push_back(what + "; written as given (--touching warn)");
    } else {
      // Is the bond graph a forest? Then place each grain at the target distance from its BFS parent,
      // along the original bond direction: exact for every bond. Otherwise contract about the centroid.
      std::vector<std::vector<std::pair<int, double>>> adj(n);
      for (std::size_t b = 0; b < g.bonds.size(); ++b) {
        adj[g.bonds[b].first].push_back({g.bonds[b].second, target[b]});
        adj[g.bonds[b].second].push_back({g.bonds[b].first, target[b]});
      }
      std::vector<int> parent(n, -2);
      std::vector<Eigen::Vector3d> x = g.position;
      bool forest = true;
      std::size_t edges = 0;
      for (std::size_t s = 0; s < n && forest; ++s) {
        if (parent[s] != -2) continue;
        parent[s] = -1;
        std::queue<int> q;
        q.push(static_cast<int>(s));
        while (!q.empty() && forest) {
          const int u = q.front();
          q.pop();
          for (auto [v, t] : adj[u]) {
            if (v == parent[u]) continue;
            if (parent[v] != -2) {
              forest = false;
              break;
            }
            parent[v] = u;
            ++edges;
            const Eigen::Vector3d d = g.position[v] - g.position[u];
            x[v] = x[u] + d.normalized() * t;
            q.push(v);
          }
        }
      }
      if (forest && edges == g.bonds.size()) {
        g.position = x;
        g.warnings.push_back(what + "; moved to R_i + R_j - delta0 along their bonds (tree-like contact graph)");
      } else {
        // Uniform contraction s about the centroid, with s from the mean target/current ratio.
        double ratio = 0;
        int cnt = 0;
        for (std::size_t b = 0; b < g.bonds.size(); ++b) {
          auto [i, j] = g.bonds[b];
          const double r = (g.position[j] - g.position[i]).norm();
          if (r > target[b]) {
            ratio += target[b] / r;
            ++cnt;
          }
        }
        const double s = ratio / cnt;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (auto& p : g.position) c += p;
        c /= static_cast<double>(n);
        for (auto& p : g.position) p = c + s * (p - c);
        g.warnings.push_back(what + "; contact graph has loops: positions contracted about the centroid by " +
                             fmt_short(1 - s) + " (exact for equal grains)");
      }
      update_box(g);
    }
  }
  g.min_bond_overlap = g.bonds.empty() ? 0 : 1e300;
  g.max_bond_overlap = g.bonds.empty() ? 0 : -1e300;
  for (auto [i, j] : g.bonds) {
    const double d = g.radius[i] + g.radius[j] - (g.position[j] - g.position[i]).norm();
    g.min_bond_overlap = std::min(g.min_bond_overlap, d);
    g.max_bond_overlap = std::max(g.max_bond_overlap, d);
  }
  return g;
}

std::string data_file_text(const GrainSet& g, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                           const std::string& comment) {
  std::ostringstream os;
  std::string c = comment;
  std::replace(c.begin(), c.end(), '\n', ' ');
  os << c << "\n\n";
  os << g.position.size() << " atoms\n" << g.types.size() << " atom types\n\n";
  os << fmt(lo.x()) << ' ' << fmt(hi.x()) << " xlo xhi\n";
  os << fmt(lo.y()) << ' ' << fmt(hi.y()) << " ylo yhi\n";
  os << fmt(lo.z()) << ' ' << fmt(hi.z()) << " zlo zhi\n\n";
  os << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < g.position.size(); ++i) {
    os << i + 1 << ' ' << g.type[i] << ' ' << fmt(2.0 * g.radius[i]) << ' ' << fmt(g.density[i]) << ' '
       << fmt(g.position[i].x()) << ' ' << fmt(g.position[i].y()) << ' ' << fmt(g.position[i].z()) << "\n";
  }
  return os.str();
}

}  // namespace dustcake::lammps
