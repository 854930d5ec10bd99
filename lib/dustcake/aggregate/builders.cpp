// Aggregate builders. See builders.hpp and docs/aggregates.md for the algorithms and their citations.
#include "dustcake/aggregate/builders.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "dustcake/aggregate/cell_grid.hpp"
#include "dustcake/aggregate/rng.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"

namespace dustcake::aggregate {

using Eigen::Vector3d;

std::string_view to_string(Kind k) {
  switch (k) {
    case Kind::pca: return "pca";
    case Kind::bpca: return "bpca";
    case Kind::bcca: return "bcca";
    case Kind::rbd: return "rbd";
    case Kind::simple_cubic: return "sc";
    case Kind::fcc: return "fcc";
    case Kind::chain: return "chain";
    case Kind::random_chain: return "random-chain";
  }
  return "?";
}

std::string kind_names() { return "pca, bpca, bcca, rbd, sc (simple-cubic), fcc (ccp), chain, random-chain"; }

Kind parse_kind(std::string_view s) {
  if (s == "pca") return Kind::pca;
  if (s == "bpca") return Kind::bpca;
  if (s == "bcca") return Kind::bcca;
  if (s == "rbd") return Kind::rbd;
  if (s == "sc" || s == "simple-cubic") return Kind::simple_cubic;
  if (s == "fcc" || s == "ccp") return Kind::fcc;
  if (s == "chain") return Kind::chain;
  if (s == "random-chain") return Kind::random_chain;
  throw InputError("aggregate kind", std::string(s), kind_names());
}

double contact_distance(const Material& m, double r1, double r2) {
  return r1 + r2 - contact::pair_properties(m, r1, m, r2).jkr.delta0;
}

namespace {

constexpr std::size_t max_grains = 50'000'000;

/// The monodisperse scales of one build.
struct Mono {
  Material mat;
  double r = 0;        ///< monomer radius [m]
  double delta0 = 0;   ///< sphere-sphere equilibrium overlap [m]
  double dc = 0;       ///< bonded centre distance 2 r - delta0 [m]
  double touch = 0;    ///< 2 r: closer than this without a bond is an unintended overlap [m]
  double delta0_flat = 0;  ///< sphere-flat equilibrium overlap [m]
  double z_flat = 0;   ///< height of a grain bonded to a flat at z = 0: r - delta0_flat [m]
  double volume = 0;   ///< (4/3) pi r^3 [m^3]
};

Mono make_mono(const BuildOptions& opt) {
  Mono m;
  m.mat = find_material(opt.material);
  require_in_range("radius", opt.radius, 1e-9, 1e-2, "m");
  m.r = opt.radius;
  const auto ss = contact::pair_properties(m.mat, m.r, contact::Geometry::sphere_sphere);
  const auto sf = contact::pair_properties(m.mat, m.r, contact::Geometry::sphere_flat);
  m.delta0 = ss.jkr.delta0;
  m.dc = 2.0 * m.r - m.delta0;
  m.touch = 2.0 * m.r;
  m.delta0_flat = sf.jkr.delta0;
  m.z_flat = m.r - m.delta0_flat;
  m.volume = 4.0 / 3.0 * std::numbers::pi * m.r * m.r * m.r;
  return m;
}

Aggregate empty_aggregate(const BuildOptions& opt, const Mono& m) {
  Aggregate a;
  a.materials = {opt.material};
  a.set_provenance("format", "dustcake-aggregate");
  a.set_provenance("builder", std::string(to_string(opt.kind)));
  a.set_provenance("seed", std::to_string(opt.seed));
  a.set_provenance("radius_m", format_number(m.r));
  a.set_provenance("material", opt.material);
  a.set_provenance("delta0_m", format_number(m.delta0));
  a.set_provenance("contact_distance_m", format_number(m.dc));
  a.set_provenance("dustcake_version", version_string);
  a.set_provenance("git_sha", git_sha);
  return a;
}

int add_grain(Aggregate& a, const Vector3d& x, double r) {
  a.position.push_back(x);
  a.radius.push_back(r);
  a.material.push_back(0);
  return static_cast<int>(a.position.size() - 1);
}

void add_contact(Aggregate& a, int i, int j) { a.contacts.emplace_back(std::min(i, j), std::max(i, j)); }

/// Calls progress about 200 times per build.
struct Progress {
  const BuildOptions& opt;
  std::size_t total, every, next = 0;
  Progress(const BuildOptions& o, std::size_t n) : opt(o), total(n), every(std::max<std::size_t>(1, n / 200)) {}
  void operator()(std::size_t done) {
    if (!opt.progress || done < next) return;
    next = done + every;
    opt.progress(done, total);
  }
  void finish() {
    if (opt.progress) opt.progress(total, total);
  }
};

// ---------------------------------------------------------------------------------------------------------
// Particle-cluster aggregation (PCA of PD08 sec. 4.3.1; BPCA of Kozasa, Blum & Mukai 1992). A monomer comes
// in along a straight line from a uniformly random direction u; its line is offset from the cluster's centre
// of mass by an impact parameter b in [0, b_max] (b_max = R_max + (2 r0 - delta0), R_max the largest centre
// distance from the centre of mass) at a uniform azimuth. It sticks where it first comes within 2 r0 - delta0
// of a grain (hit and stick, no restructuring); misses are redrawn. BPCA: b = b_max sqrt(U) (uniform flux);
// PCA: b = b_max U (the literal reading of "random impact parameter", or sqrt(U) with Impact::area).
Aggregate build_particle_cluster(const BuildOptions& opt, const Mono& m, std::size_t n, bool area) {
  Rng rng(opt.seed);
  Aggregate a = empty_aggregate(opt, m);
  a.set_provenance("impact_parameter", area ? "area" : "linear");
  a.set_provenance("growth_order", "true");
  a.position.reserve(n);
  GrowGrid grid(m.touch);
  add_grain(a, Vector3d::Zero(), m.r);
  grid.insert(0, Vector3d::Zero());
  Vector3d sum = Vector3d::Zero();
  double rmax = 0.0;  // upper bound on max |x_i - cm|
  std::vector<std::uint32_t> stamp(n, 0);
  std::uint32_t sid = 0;
  std::size_t misses = 0, rejected = 0;
  Progress progress(opt, n);
  while (a.size() < n) {
    const Vector3d cm = sum / static_cast<double>(a.size());
    const Vector3d u = rng.direction();
    Vector3d e1, e2;
    orthonormal_basis(u, e1, e2);
    const double b_max = rmax + m.dc;
    const double U = rng.uniform();
    const double b = area ? b_max * std::sqrt(U) : b_max * U;
    const double psi = 2.0 * std::numbers::pi * rng.uniform();
    const double back = rmax + 2.0 * m.touch;
    const Vector3d p0 = cm - back * u + b * (std::cos(psi) * e1 + std::sin(psi) * e2);
    if (++sid == 0) {
      std::fill(stamp.begin(), stamp.end(), 0u);
      sid = 1;
    }
    const RayHit hit = ray_cast(grid, a.position, p0, u, 2.0 * back, m.dc, stamp, sid);
    if (hit.j < 0) {
      ++misses;
      continue;
    }
    const Vector3d x = p0 + hit.t * u;
    bool overlap = false;
    grid.for_each_near(x, [&](int k) {
      if (k != hit.j && (a.position[static_cast<std::size_t>(k)] - x).squaredNorm() < m.touch * m.touch) overlap = true;
    });
    if (overlap) {
      ++rejected;
      continue;
    }
    const int id = add_grain(a, x, m.r);
    add_contact(a, hit.j, id);
    grid.insert(id, x);
    sum += x;
    const Vector3d cm_new = sum / static_cast<double>(a.size());
    rmax = std::max(rmax + (cm_new - cm).norm(), (x - cm_new).norm());
    if ((a.size() & (a.size() - 1)) == 0) {  // exact recomputation at powers of two
      rmax = 0.0;
      for (const auto& y : a.position) rmax = std::max(rmax, (y - cm_new).norm());
    }
    progress(a.size());
  }
  progress.finish();
  a.set_provenance("misses", std::to_string(misses));
  a.set_provenance("rejected_overlaps", std::to_string(rejected));
  return a;
}

// ---------------------------------------------------------------------------------------------------------
// Ballistic cluster-cluster aggregation (BCCA; Kozasa et al. 1992, Mukai et al. 1992): 2^k monomers are
// paired into clusters of equal size, level by level. At each merge the second cluster is rotated at random
// and shot along a random direction u at the first with an impact parameter uniform over the disk of radius
// R_A + R_B + (2 r0 - delta0); it sticks at the first contact. The collision search projects the target
// onto the plane normal to u (2-d cell grid), so a merge costs O(N_A + N_B).
struct Cluster {
  std::vector<Vector3d> x;  // relative to the cluster's centre of mass
  double R = 0;             // max |x|
};

void recentre(Cluster& c) {
  Vector3d cm = Vector3d::Zero();
  for (const auto& y : c.x) cm += y;
  cm /= static_cast<double>(c.x.size());
  c.R = 0.0;
  for (auto& y : c.x) {
    y -= cm;
    c.R = std::max(c.R, y.norm());
  }
}

Aggregate build_bcca(const BuildOptions& opt, const Mono& m, std::size_t n) {
  if (n == 0 || (n & (n - 1)) != 0)
    throw InputError("grains", std::to_string(n), "a power of two for bcca (e.g. 1024, 4096, 16384)");
  Rng rng(opt.seed);
  Aggregate a = empty_aggregate(opt, m);
  a.set_provenance("growth_order", "true");
  std::vector<Cluster> clusters(n);
  for (auto& c : clusters) c.x = {Vector3d::Zero()};
  std::size_t misses = 0, rejected = 0, merged = 0;
  Progress progress(opt, n * static_cast<std::size_t>(std::max(1.0, std::log2(static_cast<double>(n)))));
  std::vector<int> head, next;
  const double h = m.touch;
  for (std::size_t size = 1; size < n; size *= 2) {
    std::vector<Cluster> up(clusters.size() / 2);
    for (std::size_t q = 0; q < up.size(); ++q) {
      Cluster& A = clusters[2 * q];
      Cluster& B = clusters[2 * q + 1];
      const std::size_t base = 2 * q * size;
      for (;;) {
        const Eigen::Matrix3d rot = rng.rotation();
        const Vector3d u = rng.direction();
        Vector3d e1, e2;
        orthonormal_basis(u, e1, e2);
        const double b_max = A.R + B.R + m.dc;
        const double b = b_max * std::sqrt(rng.uniform());
        const double psi = 2.0 * std::numbers::pi * rng.uniform();
        const Vector3d s0 = b * (std::cos(psi) * e1 + std::sin(psi) * e2) - (A.R + B.R + 2.0 * m.touch) * u;
        // 2-d grid of A projected on (e1, e2).
        const double ext = A.R + h;
        const long nc = static_cast<long>(std::ceil(2.0 * ext / h)) + 1;
        head.assign(static_cast<std::size_t>(nc * nc), -1);
        next.assign(A.x.size(), -1);
        auto col = [&](double p, double q2) {
          return std::array<long, 2>{static_cast<long>(std::floor((p + ext) / h)),
                                     static_cast<long>(std::floor((q2 + ext) / h))};
        };
        for (std::size_t i = 0; i < A.x.size(); ++i) {
          const auto c = col(A.x[i].dot(e1), A.x[i].dot(e2));
          const std::size_t k = static_cast<std::size_t>(c[1] * nc + c[0]);
          next[i] = head[k];
          head[k] = static_cast<int>(i);
        }
        auto for_near = [&](const Vector3d& p, auto&& f) {
          const auto c = col(p.dot(e1), p.dot(e2));
          for (long dy = -1; dy <= 1; ++dy) {
            const long y = c[1] + dy;
            if (y < 0 || y >= nc) continue;
            for (long dx = -1; dx <= 1; ++dx) {
              const long x = c[0] + dx;
              if (x < 0 || x >= nc) continue;
              for (int id = head[static_cast<std::size_t>(y * nc + x)]; id >= 0; id = next[static_cast<std::size_t>(id)])
                f(id);
            }
          }
        };
        std::vector<Vector3d> xb(B.x.size());
        for (std::size_t i = 0; i < B.x.size(); ++i) xb[i] = s0 + rot * B.x[i];
        double best = std::numeric_limits<double>::infinity();
        int ia = -1, ib = -1;
        const double dc2 = m.dc * m.dc;
        for (std::size_t i = 0; i < xb.size(); ++i) {
          const Vector3d& p = xb[i];
          for_near(p, [&](int k) {
            const Vector3d w = A.x[static_cast<std::size_t>(k)] - p;
            const double tc = w.dot(u);
            const double b2 = w.squaredNorm() - tc * tc;
            if (b2 >= dc2) return;
            const double t = tc - std::sqrt(dc2 - b2);
            if (t >= 0.0 && t < best) {
              best = t;
              ia = k;
              ib = static_cast<int>(i);
            }
          });
        }
        if (ia < 0) {
          ++misses;
          continue;
        }
        bool overlap = false;
        for (std::size_t i = 0; i < xb.size() && !overlap; ++i) {
          xb[i] += best * u;
          for_near(xb[i], [&](int k) {
            if (k == ia && static_cast<int>(i) == ib) return;
            if ((A.x[static_cast<std::size_t>(k)] - xb[i]).squaredNorm() < m.touch * m.touch) overlap = true;
          });
        }
        if (overlap) {
          ++rejected;
          continue;
        }
        add_contact(a, static_cast<int>(base) + ia, static_cast<int>(base + A.x.size()) + ib);
        Cluster& C = up[q];
        C.x = std::move(A.x);
        C.x.insert(C.x.end(), xb.begin(), xb.end());
        recentre(C);
        break;
      }
      merged += 2 * size;
      progress(merged);
    }
    clusters = std::move(up);
  }
  progress.finish();
  for (const auto& y : clusters[0].x) add_grain(a, y, m.r);
  a.set_provenance("misses", std::to_string(misses));
  a.set_provenance("rejected_overlaps", std::to_string(rejected));
  return a;
}

// ---------------------------------------------------------------------------------------------------------
// Random ballistic deposition (RBD): monomers fall along -z at uniformly random (x, y) on a square substrate
// of edge L (periodic or open lateral boundaries) and stick where they first touch a grain (centre distance
// 2 r0 - delta0) or the substrate (centre at r0 - delta0_flat above z = 0). This is the lab's dust-cake
// recipe (Blum & Schraepler 2004: single monomers shot from one direction, hit and stick).
Aggregate build_rbd(const BuildOptions& opt, const Mono& m, std::size_t n, double L) {
  const double h0 = m.touch;
  const long nc = static_cast<long>(std::floor(L / h0));
  if (nc < 3)
    throw InputError("substrate width", format_number(L) + " m", ">= 3 grain diameters (" + format_number(3 * h0) + " m)");
  const double h = L / static_cast<double>(nc);  // >= 2 r0
  Rng rng(opt.seed);
  Aggregate a = empty_aggregate(opt, m);
  a.set_provenance("substrate_width_m", format_number(L));
  a.set_provenance("periodic", opt.periodic ? "true" : "false");
  a.set_provenance("growth_order", "false");
  a.position.reserve(n);
  std::vector<std::vector<int>> cols(static_cast<std::size_t>(nc * nc));
  const bool per = opt.periodic;
  auto wrap = [&](double d) { return per ? d - L * std::round(d / L) : d; };
  std::size_t rejected = 0;
  Progress progress(opt, n);
  const double dc2 = m.dc * m.dc, t2 = m.touch * m.touch;
  while (a.size() < n) {
    const double x = L * rng.uniform(), y = L * rng.uniform();
    const long cx = std::min(nc - 1, static_cast<long>(x / h)), cy = std::min(nc - 1, static_cast<long>(y / h));
    double z = m.z_flat;
    int j = -1;
    auto visit = [&](auto&& f) {
      for (long dy = -1; dy <= 1; ++dy) {
        long yy = cy + dy;
        if (per) yy = (yy + nc) % nc;
        else if (yy < 0 || yy >= nc) continue;
        for (long dx = -1; dx <= 1; ++dx) {
          long xx = cx + dx;
          if (per) xx = (xx + nc) % nc;
          else if (xx < 0 || xx >= nc) continue;
          for (int k : cols[static_cast<std::size_t>(yy * nc + xx)]) f(k);
        }
      }
    };
    visit([&](int k) {
      const Vector3d& p = a.position[static_cast<std::size_t>(k)];
      const double dx = wrap(p.x() - x), dy = wrap(p.y() - y);
      const double rho2 = dx * dx + dy * dy;
      if (rho2 >= dc2) return;
      const double zk = p.z() + std::sqrt(dc2 - rho2);
      if (zk > z) {
        z = zk;
        j = k;
      }
    });
    bool overlap = j >= 0 && z < m.r;  // resting on a grain but touching the substrate unbonded
    visit([&](int k) {
      if (k == j) return;
      const Vector3d& p = a.position[static_cast<std::size_t>(k)];
      const double dx = wrap(p.x() - x), dy = wrap(p.y() - y), dz = p.z() - z;
      if (dx * dx + dy * dy + dz * dz < t2) overlap = true;
    });
    if (overlap) {
      ++rejected;
      continue;
    }
    const int id = add_grain(a, Vector3d(x, y, z), m.r);
    if (j >= 0) add_contact(a, j, id);
    else a.substrate_contacts.push_back(id);
    cols[static_cast<std::size_t>(cy * nc + cx)].push_back(id);
    progress(a.size());
  }
  progress.finish();
  a.substrate_z = 0.0;
  double zmax = 0.0;
  for (const auto& p : a.position) zmax = std::max(zmax, p.z());
  a.box_lo = Vector3d(0, 0, 0);
  a.box_hi = Vector3d(L, L, zmax + m.r);
  a.periodic = {per, per, false};
  a.set_provenance("rejected_overlaps", std::to_string(rejected));
  return a;
}

// ---------------------------------------------------------------------------------------------------------
// Lattices with nearest neighbours at 2 r0 - delta0 (bonded at equilibrium).
Aggregate build_lattice(const BuildOptions& opt, const Mono& m, std::array<long, 3> cells, bool fcc) {
  Aggregate a = empty_aggregate(opt, m);
  a.set_provenance("growth_order", "false");
  const double ac = fcc ? std::numbers::sqrt2 * m.dc : m.dc;  // cubic cell edge
  std::vector<Vector3d> basis = {Vector3d(0, 0, 0)};
  if (fcc) basis = {Vector3d(0, 0, 0), Vector3d(0, 0.5, 0.5), Vector3d(0.5, 0, 0.5), Vector3d(0.5, 0.5, 0)};
  if (opt.periodic)
    for (long c : cells)
      if (c < 3) throw InputError("lattice cells per side", std::to_string(c), ">= 3 for a periodic lattice");
  const Vector3d shift = opt.periodic ? Vector3d::Zero()
                                      : Vector3d(-0.5 * ac * static_cast<double>(cells[0] - 1),
                                                 -0.5 * ac * static_cast<double>(cells[1] - 1),
                                                 -0.5 * ac * static_cast<double>(cells[2] - 1));
  for (long k = 0; k < cells[2]; ++k)
    for (long j = 0; j < cells[1]; ++j)
      for (long i = 0; i < cells[0]; ++i)
        for (const auto& bv : basis)
          add_grain(a, shift + ac * (Vector3d(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)) + bv), m.r);
  a.set_provenance("lattice_cells", std::to_string(cells[0]) + "x" + std::to_string(cells[1]) + "x" + std::to_string(cells[2]));
  a.set_provenance("lattice_constant_m", format_number(ac));
  if (opt.periodic) {
    a.box_lo = Vector3d::Zero();
    a.box_hi = ac * Vector3d(static_cast<double>(cells[0]), static_cast<double>(cells[1]), static_cast<double>(cells[2]));
    a.periodic = {true, true, true};
  }
  a.set_provenance("periodic", opt.periodic ? "true" : "false");
  a.contacts = touching_pairs(a);
  return a;
}

Aggregate build_chain(const BuildOptions& opt, const Mono& m, std::size_t n, bool random) {
  Aggregate a = empty_aggregate(opt, m);
  a.set_provenance("growth_order", "true");
  if (!random) {
    for (std::size_t i = 0; i < n; ++i) {
      add_grain(a, Vector3d(m.dc * static_cast<double>(i), 0, 0), m.r);
      if (i > 0) add_contact(a, static_cast<int>(i - 1), static_cast<int>(i));
    }
    return a;
  }
  // Self-avoiding random chain: each grain bonds to the previous one in a uniformly random direction; a
  // direction that would bring it within 2 r0 of any other grain is redrawn.
  Rng rng(opt.seed);
  HashGrid grid(m.touch);  // a random chain is dilute: a dense grid over its extent would not fit in memory
  add_grain(a, Vector3d::Zero(), m.r);
  grid.insert(0, Vector3d::Zero());
  std::size_t rejected = 0;
  Progress progress(opt, n);
  while (a.size() < n) {
    const int prev = static_cast<int>(a.size() - 1);
    Vector3d x;
    bool ok = false;
    for (int attempt = 0; attempt < 10000 && !ok; ++attempt) {
      x = a.position[static_cast<std::size_t>(prev)] + m.dc * rng.direction();
      ok = true;
      grid.for_each_near(x, [&](int k) {
        if (k != prev && (a.position[static_cast<std::size_t>(k)] - x).squaredNorm() < m.touch * m.touch) ok = false;
      });
      if (!ok) ++rejected;
    }
    if (!ok) throw DomainError("random chain trapped after " + std::to_string(a.size()) + " grains (seed " + std::to_string(opt.seed) + ")");
    const int id = add_grain(a, x, m.r);
    add_contact(a, prev, id);
    grid.insert(id, x);
    progress(a.size());
  }
  progress.finish();
  a.set_provenance("rejected_overlaps", std::to_string(rejected));
  return a;
}

Vector3d centroid(const Aggregate& a) {
  Vector3d c = Vector3d::Zero();
  for (const auto& p : a.position) c += p;
  return a.size() ? Vector3d(c / static_cast<double>(a.size())) : c;
}

/// Half-extents of a shape's bounding box.
Vector3d half_extent(const CutShape& s) {
  if (s.kind == "cylinder") return Vector3d(0.5 * s.diameter, 0.5 * s.diameter, 0.5 * s.height);
  return 0.5 * s.size;
}

void validate_cut(const CutShape& s) {
  if (s.kind == "cylinder") {
    require_positive("cut cylinder diameter", s.diameter, "m");
    require_positive("cut cylinder height", s.height, "m");
  } else if (s.kind == "box") {
    require_positive("cut box x size", s.size.x(), "m");
    require_positive("cut box y size", s.size.y(), "m");
    require_positive("cut box z size", s.size.z(), "m");
  } else {
    throw InputError("cut shape", s.kind, "cylinder or box");
  }
}

}  // namespace

std::vector<std::pair<int, int>> touching_pairs(const Aggregate& a) {
  std::vector<std::pair<int, int>> out;
  const std::size_t n = a.size();
  if (n < 2) return out;
  double rmax = 0;
  for (double r : a.radius) rmax = std::max(rmax, r);
  const double h = 2.0 * rmax;
  // Cell coordinates; periodic directions are wrapped into nc cells (brute force if fewer than 3 fit).
  Vector3d lo = a.position[0], hi = a.position[0];
  for (const auto& p : a.position) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::array<long, 3> nc{};
  bool brute = n < 64;
  for (int d = 0; d < 3; ++d) {
    if (a.periodic[static_cast<std::size_t>(d)]) {
      lo[d] = a.box_lo[d];
      nc[static_cast<std::size_t>(d)] = static_cast<long>(std::floor((a.box_hi[d] - a.box_lo[d]) / h));
      if (nc[static_cast<std::size_t>(d)] < 3) brute = true;
    } else {
      nc[static_cast<std::size_t>(d)] = static_cast<long>(std::floor((hi[d] - lo[d]) / h)) + 1;
    }
  }
  auto close = [&](int i, int j) {
    const double s = a.radius[static_cast<std::size_t>(i)] + a.radius[static_cast<std::size_t>(j)];
    return a.separation(i, j).squaredNorm() < s * s;
  };
  if (brute) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (close(static_cast<int>(i), static_cast<int>(j))) out.emplace_back(static_cast<int>(i), static_cast<int>(j));
    return out;
  }
  auto cell_of = [&](const Vector3d& p) {
    std::array<long, 3> c{};
    for (int d = 0; d < 3; ++d) {
      const double hd = a.periodic[static_cast<std::size_t>(d)] ? (a.box_hi[d] - a.box_lo[d]) / static_cast<double>(nc[static_cast<std::size_t>(d)]) : h;
      long v = static_cast<long>(std::floor((p[d] - lo[d]) / hd));
      if (a.periodic[static_cast<std::size_t>(d)]) v = ((v % nc[static_cast<std::size_t>(d)]) + nc[static_cast<std::size_t>(d)]) % nc[static_cast<std::size_t>(d)];
      c[static_cast<std::size_t>(d)] = v;
    }
    return c;
  };
  auto key = [&](const std::array<long, 3>& c) { return (c[2] * (nc[1] + 2) + c[1]) * (nc[0] + 2) + c[0]; };
  std::vector<std::pair<long, int>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) keyed[i] = {key(cell_of(a.position[i])), static_cast<int>(i)};
  std::sort(keyed.begin(), keyed.end());
  std::unordered_map<long, std::pair<std::size_t, std::size_t>> range;
  for (std::size_t b = 0; b < n;) {
    std::size_t e = b;
    while (e < n && keyed[e].first == keyed[b].first) ++e;
    range[keyed[b].first] = {b, e};
    b = e;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell_of(a.position[i]);
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          std::array<long, 3> q{c[0] + dx, c[1] + dy, c[2] + dz};
          bool skip = false;
          for (int d = 0; d < 3; ++d) {
            auto& v = q[static_cast<std::size_t>(d)];
            const long m = nc[static_cast<std::size_t>(d)];
            if (a.periodic[static_cast<std::size_t>(d)]) v = (v + m) % m;
            else if (v < 0 || v >= m) skip = true;
          }
          if (skip) continue;
          const auto it = range.find(key(q));
          if (it == range.end()) continue;
          for (std::size_t k = it->second.first; k < it->second.second; ++k) {
            const int j = keyed[k].second;
            if (j > static_cast<int>(i) && close(static_cast<int>(i), j)) out.emplace_back(static_cast<int>(i), j);
          }
        }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Aggregate cut(const Aggregate& a, const CutShape& shape) {
  validate_cut(shape);
  // Periodic directions: positions are taken as the image nearest to the shape's centre, so the shape may sit
  // anywhere (across the boundary too). It must be narrower than the box, so that a kept grain has only one
  // image in it and every kept contact (shorter than the shape) joins the images kept.
  const Vector3d he = half_extent(shape);
  for (int d = 0; d < 3; ++d) {
    if (!a.periodic[static_cast<std::size_t>(d)]) continue;
    const double L = a.box_hi[d] - a.box_lo[d];
    if (2.0 * he[d] >= L)
      throw InputError("cut shape", shape.kind + " of width " + format_number(2.0 * he[d]) + " m along axis " + std::to_string(d),
                       "narrower than the periodic box (" + format_number(L) + " m)");
  }
  auto image = [&](const Vector3d& x) {
    Vector3d v = x;
    for (int d = 0; d < 3; ++d) {
      if (!a.periodic[static_cast<std::size_t>(d)]) continue;
      const double L = a.box_hi[d] - a.box_lo[d];
      v[d] = shape.centre[d] + (x[d] - shape.centre[d]) - L * std::round((x[d] - shape.centre[d]) / L);
    }
    return v;
  };
  Aggregate out;
  out.materials = a.materials;
  out.provenance = a.provenance;
  std::vector<int> map(a.size(), -1);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vector3d x = image(a.position[i]);
    if (!shape.contains(x)) continue;
    map[i] = static_cast<int>(out.position.size());
    out.position.push_back(x);
    out.radius.push_back(a.radius[i]);
    out.material.push_back(a.material[i]);
  }
  const bool state = !a.contact_n1.empty();
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const auto [i, j] = a.contacts[c];
    const int ni = map[static_cast<std::size_t>(i)], nj = map[static_cast<std::size_t>(j)];
    if (ni < 0 || nj < 0) continue;
    out.contacts.emplace_back(ni, nj);
    if (state) {
      out.contact_n1.push_back(a.contact_n1[c]);
      out.contact_n2.push_back(a.contact_n2[c]);
      out.contact_twist.push_back(a.contact_twist[c]);
    }
  }
  for (int i : a.substrate_contacts)
    if (map[static_cast<std::size_t>(i)] >= 0) out.substrate_contacts.push_back(map[static_cast<std::size_t>(i)]);
  out.substrate_z = a.substrate_z;
  out.cut = shape;
  out.set_provenance("growth_order", "false");
  out.set_provenance("cut", shape.kind);
  out.set_provenance("cut_centre_m", format_number(shape.centre.x()) + " " + format_number(shape.centre.y()) + " " +
                                         format_number(shape.centre.z()));
  if (shape.kind == "cylinder") {
    out.set_provenance("cut_diameter_m", format_number(shape.diameter));
    out.set_provenance("cut_height_m", format_number(shape.height));
  } else {
    out.set_provenance("cut_size_m", format_number(shape.size.x()) + " " + format_number(shape.size.y()) + " " +
                                         format_number(shape.size.z()));
  }
  out.set_provenance("parent_grains", std::to_string(a.size()));
  return out;
}

Aggregate build(const BuildOptions& opt) {
  const Mono m = make_mono(opt);
  if (opt.grains > max_grains)
    throw InputError("grains", std::to_string(opt.grains), "<= " + std::to_string(max_grains));
  if (opt.cut) validate_cut(*opt.cut);
  const bool lattice = opt.kind == Kind::simple_cubic || opt.kind == Kind::fcc;
  if (opt.periodic && opt.kind != Kind::rbd && !lattice)
    throw InputError("periodic boundaries", "requested for " + std::string(to_string(opt.kind)),
                     "only for rbd (lateral) and the sc/fcc lattices");
  if (opt.substrate_width != 0 && opt.kind != Kind::rbd)
    throw InputError("substrate width", format_number(opt.substrate_width) + " m for " + std::string(to_string(opt.kind)),
                     "rbd only");
  if (opt.target_filling_factor != 0) {
    require_in_range("filling factor", opt.target_filling_factor, 0.0, 1.0);
    if (!opt.cut) throw InputError("filling factor", format_number(opt.target_filling_factor), "only together with a cut");
    require_in_range("cut candidates", opt.cut_candidates, 1, 100000, "", true, true);
  }
  std::size_t n = opt.grains;
  const Vector3d he = opt.cut ? half_extent(*opt.cut) : Vector3d::Zero();
  double L = opt.substrate_width;
  // Automatic RBD substrate: 30 r0, or the cut's width + 4 r0.
  if (opt.kind == Kind::rbd && L == 0) L = opt.cut ? 2.0 * std::max(he.x(), he.y()) + 4.0 * m.r : 30.0 * m.r;
  if (opt.kind == Kind::rbd) require_positive("substrate width", L, "m");
  std::array<long, 3> cells{};
  if (opt.kind == Kind::simple_cubic || opt.kind == Kind::fcc) {
    const double ac = opt.kind == Kind::fcc ? std::numbers::sqrt2 * m.dc : m.dc;
    const double per_cell = opt.kind == Kind::fcc ? 4.0 : 1.0;
    if (opt.cut && n == 0) {
      for (int d = 0; d < 3; ++d) cells[static_cast<std::size_t>(d)] = static_cast<long>(std::ceil(2.0 * he[d] / ac)) + 2;
    } else {
      if (n == 0) throw InputError("grains", "0", ">= 1 (or give a cut to size the lattice automatically)");
      const long c = std::max(1L, std::lround(std::cbrt(static_cast<double>(n) / per_cell)));
      cells = {c, c, c};
    }
    n = static_cast<std::size_t>(cells[0] * cells[1] * cells[2] * static_cast<long>(per_cell));
    if (n > max_grains) throw InputError("grains", std::to_string(n), "<= " + std::to_string(max_grains));
  }
  if (n == 0) {
    if (!opt.cut) throw InputError("grains", "0", ">= 1 (or give a cut to size the aggregate automatically)");
    // Enough grains that the cut lies well inside the homogeneous part (see docs/aggregates.md).
    const double v = m.volume;
    if (opt.kind == Kind::rbd) {
      // Bottom boundary layer (10 r0) and rough top (20 r0), plus margin; with a target three cake heights, so
      // that the candidate cuts sample independent material.
      const double H = (opt.target_filling_factor > 0 ? 6.0 : 2.0) * he.z() + 40.0 * m.r;
      n = static_cast<std::size_t>(std::ceil(0.16 * L * L * H / v));
    } else if (opt.kind == Kind::pca || opt.kind == Kind::bpca) {
      const double Rs = he.norm();  // bounding sphere of the shape
      const double Rc = 1.6 * Rs + 4.0 * m.r;
      n = static_cast<std::size_t>(std::ceil(0.13 * std::pow(Rc / m.r, 3)));
    } else {
      throw InputError("grains", "automatic", "an explicit --grains for " + std::string(to_string(opt.kind)) + " with a cut");
    }
  }
  Aggregate a;
  switch (opt.kind) {
    case Kind::pca: a = build_particle_cluster(opt, m, n, opt.impact == Impact::area); break;
    case Kind::bpca: a = build_particle_cluster(opt, m, n, true); break;
    case Kind::bcca: a = build_bcca(opt, m, n); break;
    case Kind::rbd: a = build_rbd(opt, m, n, L); break;
    case Kind::simple_cubic: a = build_lattice(opt, m, cells, false); break;
    case Kind::fcc: a = build_lattice(opt, m, cells, true); break;
    case Kind::chain: a = build_chain(opt, m, n, false); break;
    case Kind::random_chain: a = build_chain(opt, m, n, true); break;
  }
  a.set_provenance("grains", std::to_string(a.size()));
  if (!opt.cut) return a;

  // Cut. Automatic centre: the substrate's middle at the median grain height (RBD), the box centre (periodic
  // lattices) or the centroid.
  CutShape shape = *opt.cut;
  Vector3d auto_c = centroid(a);
  if (opt.kind == Kind::rbd) {
    std::vector<double> z;
    z.reserve(a.size());
    for (const auto& p : a.position) z.push_back(p.z());
    std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
    auto_c = Vector3d(0.5 * L, 0.5 * L, z[z.size() / 2]);
  } else if (a.any_periodic()) {
    auto_c = 0.5 * (a.box_lo + a.box_hi);
  }
  for (int d = 0; d < 3; ++d)
    if (std::isnan(shape.centre[d])) shape.centre[d] = auto_c[d];
  if (opt.target_filling_factor == 0) return cut(a, shape);
  // Choose, among seeded candidate centres, the one whose filling factor is closest to the target. The first
  // candidate is the automatic centre. For a laterally periodic deposit the others are uniform over the box in
  // x, y (any lateral position is valid, see cut()) and over the bulk in z (10 r0 above the substrate to 20 r0
  // below twice the median height, minus the shape's half-height). Otherwise they are displaced uniformly by up
  // to 3 r0 in x, y and z.
  Rng rng(opt.seed ^ 0x9e3779b97f4a7c15ULL);
  CutShape best_shape = shape;
  double best_err = std::numeric_limits<double>::infinity(), sum = 0, sum2 = 0;
  const bool lateral = a.periodic[0] && a.periodic[1] && !a.periodic[2];
  double z_lo = shape.centre.z(), z_hi = shape.centre.z();
  if (lateral) {
    const double z_top = 2.0 * (auto_c.z() - a.substrate_z) + a.substrate_z;
    z_lo = std::min(shape.centre.z(), a.substrate_z + 10.0 * m.r + he.z());
    z_hi = std::max(shape.centre.z(), z_top - 20.0 * m.r - he.z());
  }
  int evaluated = 0;
  for (int c = 0; c < opt.cut_candidates; ++c) {
    CutShape s = shape;
    if (c > 0 && lateral) {
      s.centre = Vector3d(rng.uniform(a.box_lo.x(), a.box_hi.x()), rng.uniform(a.box_lo.y(), a.box_hi.y()), rng.uniform(z_lo, z_hi));
    } else if (c > 0) {
      s.centre += 3.0 * m.r * Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    }
    ++evaluated;
    std::size_t k = 0;
    for (const auto& p : a.position) {
      Vector3d x = p;
      for (int d = 0; d < 3; ++d)
        if (a.periodic[static_cast<std::size_t>(d)]) {
          const double L = a.box_hi[d] - a.box_lo[d];
          x[d] -= L * std::round((x[d] - s.centre[d]) / L);
        }
      k += s.contains(x) ? 1 : 0;
    }
    const double phi = static_cast<double>(k) * m.volume / s.volume();
    sum += phi;
    sum2 += phi * phi;
    if (std::abs(phi - opt.target_filling_factor) < best_err) {
      best_err = std::abs(phi - opt.target_filling_factor);
      best_shape = s;
    }
  }
  Aggregate out = cut(a, best_shape);
  const double mean = sum / evaluated;
  out.set_provenance("cut_target_filling_factor", format_number(opt.target_filling_factor));
  out.set_provenance("cut_candidates", std::to_string(evaluated));
  out.set_provenance("cut_candidates_phi_mean", format_number(mean));
  out.set_provenance("cut_candidates_phi_std",
                     format_number(std::sqrt(std::max(0.0, sum2 / evaluated - mean * mean))));
  return out;
}

Aggregate bonded_cubic_block(int nx, int ny, int nz, double spacing, double radius, const std::string& material) {
  if (nx < 1 || ny < 1 || nz < 1 || static_cast<long>(nx) * ny * nz > 10000000L)
    throw InputError("block size", std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz),
                     "1 .. 1e7 grains");
  require_positive("block spacing", spacing, "m");
  require_positive("block grain radius", radius, "m");
  Aggregate a;
  auto id = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        a.position.emplace_back(i * spacing, j * spacing, k * spacing);
        a.radius.push_back(radius);
        a.material.push_back(0);
        if (i > 0) a.contacts.emplace_back(id(i - 1, j, k), id(i, j, k));
        if (j > 0) a.contacts.emplace_back(id(i, j - 1, k), id(i, j, k));
        if (k > 0) a.contacts.emplace_back(id(i, j, k - 1), id(i, j, k));
      }
  a.materials = {material};
  a.provenance = {{"builder", "cubic-block"}};
  return a;
}

}  // namespace dustcake::aggregate
