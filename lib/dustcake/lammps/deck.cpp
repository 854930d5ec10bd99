#include "dustcake/lammps/deck.hpp"

#include "dustcake/aggregate/builders.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/format.hpp"

namespace dustcake::lammps {

namespace {
constexpr std::array<Keyword<Experiment>, 7> kExperiments{{{Experiment::collide, "collide"},
                                                           {Experiment::compress, "compress"},
                                                           {Experiment::wave, "wave"},
                                                           {Experiment::release, "release"},
                                                           {Experiment::response, "response"},
                                                           {Experiment::isotropic, "isotropic"},
                                                           {Experiment::deform, "deform"}}};
}  // namespace

std::string_view to_string(Experiment e) { return keyword_of(kExperiments, e); }
// The message names the decks of `lammps export`; the others are written by the experiment commands.
Experiment parse_experiment(std::string_view s) { return parse_keyword(kExperiments, s, "--experiment", "compress, wave or collide"); }

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Common {
  Deck deck;
  int n_grains = 0;           // grains proper; wall grains (if any) follow them
  int wall_type = 0;          // LAMMPS type of the wall grains (0: none)
  double wall_radius = 0;     // [m]
  Eigen::Vector3d lo, hi;     // bounding box of the grains proper [m]
  double period = inf;        // shortest normal period of any pair [s]
  double skin = 0;
  double r_min = 0, r_max = 0;
  bool pkg = false;            // pair_style dustcake (DeckOptions::dustcake_style)
  std::string boundary = "m m m";
  bool fixed_box = false;          // use box_lo/box_hi (periodic decks) instead of the grains' box + padding
  Eigen::Vector3d box_lo{0, 0, 0}, box_hi{0, 0, 0};
  std::array<bool, 3> periodic_dims{false, false, false};  // box_lo/box_hi in these directions only (a slab)
  std::ostringstream header, setup;
  const GranularCoefficients& coeff(int ti, int tj) const {  // 1-based types
    if (ti > tj) std::swap(ti, tj);
    const int nt = static_cast<int>(deck.grains.types.size());
    int k = 0;
    for (int i = 1; i <= nt; ++i)
      for (int j = i; j <= nt; ++j, ++k)
        if (i == ti && j == tj) return deck.coefficients[k];
    throw Error("internal: no coefficients for type pair");
  }
};

void add_meta(Deck& d, const std::string& k, const std::string& v) { d.meta.emplace_back(k, v); }
void add_meta(Deck& d, const std::string& k, double v) { d.meta.emplace_back(k, fmt(v)); }

// Grains, types, coefficients for every type pair, timestep, header and the common setup. With n_walls > 0,
// wall grains (PD08's setup: huge spheres, default diameter 2e-2 cm) of one extra type are appended; their
// positions are set by the experiment. They replace fix wall/gran, whose JKR contacts never break in this
// version (trap 11, tests/lammps/test_probes.cpp).
void make_common(Common& c, const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                 const DeckOptions& opt, Experiment exp, int n_walls) {
  require_in_range("--dt-fraction", opt.dt_fraction, 0.0, 0.2, "", false, true);
  require_in_range("--skin", opt.skin_fraction, 0.0, 1.0, "", false, true);
  Deck& d = c.deck;
  d.experiment = exp;
  c.pkg = !opt.dustcake_style.empty();
  if (c.pkg) {
    // pair_style dustcake forms contacts at touching (delta >= 0, no trap 2) and the listed ones from the
    // contacts file (down to rupture), as the engine does: grains are written where they are.
    aggregate::Aggregate open = agg;
    open.contacts.clear();
    open.contact_n1.clear();
    open.contact_n2.clear();
    open.contact_twist.clear();
    d.grains = prepare_grains(open, materials, TouchPolicy::warn, opt.mapping);
    std::ostringstream cf;
    if (!agg.contacts.empty()) {
      cf << "# listed contacts of the aggregate: atom IDs (formed at set-up down to the rupture overlap)\n";
      for (const auto& [i, j] : agg.contacts) cf << std::min(i, j) + 1 << ' ' << std::max(i, j) + 1 << "\n";
    }
    d.contacts = cf.str();
  } else {
    d.grains = prepare_grains(agg, materials, opt.touch, opt.mapping);
  }
  GrainSet& g = d.grains;
  c.n_grains = static_cast<int>(g.position.size());
  c.lo = g.lo;
  c.hi = g.hi;
  c.r_min = *std::min_element(g.radius.begin(), g.radius.end());
  c.r_max = *std::max_element(g.radius.begin(), g.radius.end());
  if (n_walls > 0) {
    require_in_range("--wall-radius", opt.wall_radius, 10.0 * c.r_max, 1e-2, "m", true, true);
    const Material wm = opt.wall_material.empty() ? g.materials[g.types[0].material] : find_material(opt.wall_material);
    g.materials.push_back(wm);
    g.types.push_back({static_cast<int>(g.materials.size()) - 1, opt.wall_radius});
    c.wall_type = static_cast<int>(g.types.size());
    c.wall_radius = opt.wall_radius;
    for (int k = 0; k < n_walls; ++k) {
      g.position.push_back(Eigen::Vector3d::Zero());
      g.radius.push_back(opt.wall_radius);
      g.density.push_back(wm.density);
      g.type.push_back(c.wall_type);
    }
  }
  const int nt = static_cast<int>(g.types.size());
  double dp_max = 0;
  for (int i = 0; i < nt; ++i)
    for (int j = i; j < nt; ++j) {
      const auto& ti = g.types[i];
      const auto& tj = g.types[j];
      d.coefficients.push_back(map_pair(g.materials[ti.material], ti.radius, g.materials[tj.material], tj.radius, opt.mapping));
      const bool wall_wall = c.wall_type > 0 && i + 1 == c.wall_type && j + 1 == c.wall_type;
      if (!wall_wall) c.period = std::min(c.period, d.coefficients.back().pair.period);
      dp_max = std::max(dp_max, d.coefficients.back().delta_pulloff);
    }
  if (opt.timestep < 0 || opt.timestep > 0.2 * c.period)
    throw InputError("timestep", fmt_short(opt.timestep) + " s", "0 (automatic) .. 0.2 x the shortest normal period " +
                                                                     fmt_short(c.period) + " s");
  d.timestep = opt.timestep > 0 ? opt.timestep : opt.dt_fraction * c.period;
  c.skin = opt.skin_fraction * 2.0 * c.r_min;
  if (c.skin < 10.0 * dp_max)
    throw InputError("--skin", fmt_short(opt.skin_fraction), ">= " + fmt_short(10.0 * dp_max / (2.0 * c.r_min)) +
                                                                  " (skin must be >= 10 delta_p, trap 8)");

  // Warnings: grains, mapping (deduplicated).
  std::vector<std::string> w = g.warnings;
  auto add = [&](const std::vector<std::string>& v) {
    for (const auto& s : v)
      if (std::find(w.begin(), w.end(), s) == w.end()) w.push_back(s);
  };
  for (const auto& co : d.coefficients) add(co.warnings);
  if (!g.radii_exact) w.push_back("radius-dependent coefficients (k_s, mu_s, mu_roll, k_twist, mu_twist, damping) are "
                                  "evaluated at each type's mean radius");
  if (c.wall_type > 0)
    w.push_back("walls are wall grains of radius " + fmt_short(c.wall_radius) + " m (type " + std::to_string(c.wall_type) +
                ", PD08's setup), not flat: R_eff = r R_w/(r + R_w), and a flat sample face sees a sagitta rho^2/(2 R_w); "
                "fix wall/gran is not used because its JKR contacts never break in this LAMMPS (trap 11)");
  d.warnings = w;

  auto& h = c.header;
  h << "# dustcake " << version_string << " (" << git_sha << "): LAMMPS deck, experiment '" << to_string(exp) << "'\n";
  h << "# For LAMMPS 29 Sep 2021 - Update 2 (Debian lmp; GRANULAR package, pair_style granular). Run: lmp -in "
    << kInputFile << "  or  mpirun -np N lmp -in " << kInputFile << "\n";
  if (!opt.command_line.empty()) h << "# Command: " << opt.command_line << "\n";
  h << "# Grains: " << c.n_grains << (c.wall_type ? " + " + std::to_string(n_walls) + " wall grains" : std::string())
    << ", types: " << nt << ", contacts: " << g.bonds.size();
  if (!g.bonds.empty()) h << " (overlap " << fmt_short(g.min_bond_overlap) << " .. " << fmt_short(g.max_bond_overlap) << " m)";
  h << "\n#\n";
  int k = 0;
  for (int i = 0; i < nt; ++i)
    for (int j = i; j < nt; ++j) {
      const auto& co = d.coefficients[k++];
      h << mapping_comment(co, "type pair " + std::to_string(i + 1) + "-" + std::to_string(j + 1) + " (" +
                                   g.materials[g.types[i].material].name + " r = " + fmt_short(g.types[i].radius) +
                                   " m, " + g.materials[g.types[j].material].name + " r = " +
                                   fmt_short(g.types[j].radius) + " m)");
    }
  h << "#\n# WARNINGS (what cannot be carried over from dustcake's model):\n";
  for (const auto& s : w) h << "#   - " << s << "\n";
  h << "#\n# Traps of this LAMMPS version handled here: (1) pair_coeff * * plus explicit i j for every type pair;\n"
       "# (2) touching pairs written at R_i + R_j - delta0; (3) no compute pair/local; (4) no limit_damping;\n"
       "# (5) no /omp /gpu /kk suffix; (6) contact history is not in the data file: contacts start unstretched;\n"
       "# (7) x_gamma_t = 0; (8) skin = " << fmt_short(c.skin) << " m >> delta_p, neigh_modify every 1 check yes;\n"
       "# (9) newton off with comm_style tiled and balance rcb; (10, 11) no fix wall/gran: wall grains instead.\n";
  h << "# Timestep " << fmt_short(d.timestep) << " s = " << fmt_short(d.timestep / c.period) << " x shortest normal period "
    << fmt_short(c.period) << " s" << (opt.timestep > 0 ? " (the embedded engine's timestep)" : "") << ".\n\n";

  auto& s = c.setup;
  const int ngt = c.wall_type ? c.wall_type - 1 : nt;  // grain types 1..ngt
  const std::string grain_types = ngt == 1 ? "1" : "1*" + std::to_string(ngt);
  if (c.pkg) {
    // The DUSTCAKE package: dustcake's own contact model (lammps/DUSTCAKE/README.md). Brick communication (the
    // package is tested with it), no load balancing: the engine's step on LAMMPS, to round-off.
    // Only the binning of radii applies here (the trap-2 notes of prepare_grains are about pair granular).
    d.warnings.clear();
    for (const auto& x : g.warnings)
      if (x.find("classes") != std::string::npos) d.warnings.push_back(x);
    h.str("");
    h << "# dustcake " << version_string << " (" << git_sha << "): LAMMPS deck, experiment '" << to_string(exp) << "'\n";
    h << "# For LAMMPS 29 Sep 2021 with the DUSTCAKE package (pair_style dustcake: dustcake's own contact model;\n"
         "# build/lammps/lmp of scripts/build-lammps.sh). Run: lmp -in " << kInputFile << "  or  mpirun -np N lmp -in "
      << kInputFile << "\n";
    if (!opt.command_line.empty()) h << "# Command: " << opt.command_line << "\n";
    h << "# Grains: " << c.n_grains << (c.wall_type ? " + " + std::to_string(n_walls) + " prescribed wall grains" : std::string())
      << ", types: " << nt << ", listed contacts: " << agg.contacts.size()
      << (agg.contacts.empty() ? "" : std::string(" (") + kContactsFile + ")") << "\n";
    for (const auto& x : d.warnings) h << "#   - " << x << "\n";
    h << "# Timestep " << fmt_short(d.timestep) << " s" << (opt.timestep > 0 ? " (the embedded engine's timestep)" : "")
      << ".\n\n";
    if (!opt.restart_file.empty()) {
      // A fork of the live state: atoms (masses, velocities, spins), box, groups, timestep, pair_style dustcake
      // with its coefficients and the contact history come from the restart; the steps count from 0 again (the
      // time goes on: LAMMPS's time is the restart's step x dt). fix dustcake/resume (below) brings the forces.
      if (exp != Experiment::isotropic && exp != Experiment::deform)
        throw Error("internal: a restart deck is a periodic-box deck");
      d.contacts.clear();
      s << "read_restart " << opt.restart_file << "\nreset_timestep 0\ncomm_modify vel yes\n";
    } else {
      s << "units si\natom_style sphere\natom_modify map array\ndimension 3\nboundary " << c.boundary
        << "\nnewton off\ncomm_modify vel yes\n";
      s << "read_data " << kDataFile << "\n\n";
      // Masses as the engine's (4/3 pi r^3 rho of the material, contact::sphere_mass) where a type has one radius.
      if (g.radii_exact)
        for (int t = 0; t < nt; ++t)
          if (!(c.wall_type && t + 1 == c.wall_type))
            s << "set type " << t + 1 << " mass "
              << fmt(contact::sphere_mass(g.types[t].radius, g.materials[g.types[t].material].density)) << "\n";
      s << "group grains type " << grain_types << "\n";
      if (c.wall_type) s << "group walls type " << c.wall_type << "\n";
      s << "pair_style dustcake " << opt.dustcake_style << (c.wall_type ? " prescribed walls" : "")
        << (d.contacts.empty() ? "" : std::string(" contacts ") + kContactsFile) << "\n";
      for (int t = 0; t < nt; ++t) {
        const Material& m = g.materials[g.types[t].material];
        s << "pair_coeff " << t + 1 << ' ' << t + 1 << ' ' << m.name << " asperity_epsilon " << fmt(m.asperity_epsilon)
          << " xi_crit " << fmt(m.xi_crit) << "\n";
      }
    }
    // (After read_restart with the ID it had in the run that wrote the restart: its per-atom data, the forces,
    // come back.)
    if (opt.resume_fix || !opt.restart_file.empty()) s << "fix dcresume all dustcake/resume\n";
    s << "\nneighbor " << fmt(c.skin) << " bin\nneigh_modify delay 0 every 1 check yes\n";
    s << "fix integrate grains nve/sphere\n";
    if (c.wall_type) s << "fix wallmove walls nve/noforce\n";  // prescribed: x += dt v, as the engine
    s << "timestep " << fmt(d.timestep) << "\n";
    s << "thermo_style custom step time atoms ke\nthermo_modify norm no\n";
  } else {
    s << "units si\natom_style sphere\natom_modify map array\ndimension 3\nboundary " << c.boundary << "\nnewton off\n"
         "comm_style tiled\ncomm_modify vel yes\n";
    s << "read_data " << kDataFile << "\n";
    s << "\n";
    s << "pair_style granular\n";
    s << "pair_coeff * * " << d.coefficients[0].coefficient_args() << "\n";
    k = 0;
    for (int i = 0; i < nt; ++i)
      for (int j = i; j < nt; ++j) s << "pair_coeff " << i + 1 << ' ' << j + 1 << ' ' << d.coefficients[k++].coefficient_args() << "\n";
    // With wall grains the bins are as large as the wall grains (a few bins: O(N^2) neighbour builds, and every
    // rank ghosts everything). `neighbor multi` would bin per size, but its stencils for the wall-grain collection
    // in small-grain bins take ~1 s per build, and reduce/multi comm needs newton on (trap 9). docs/scaling.md.
    s << "\nneighbor " << fmt(c.skin) << " bin\nneigh_modify delay 0 every 1 check yes\n";
    s << "balance 1.1 rcb\n";  // after pair and neighbor settings, so the comm cutoff is known
    s << "group grains type " << grain_types << "\n";
    if (c.wall_type) s << "group walls type " << c.wall_type << "\n";
    s << "fix integrate grains nve/sphere\n";
    s << "timestep " << fmt(d.timestep) << "\n";
    s << "thermo_style custom step time atoms ke\nthermo_modify norm no\n";
  }

  add_meta(d, "experiment", std::string(to_string(exp)));
  add_meta(d, "n_grains", std::to_string(c.n_grains));
  add_meta(d, "timestep", d.timestep);
  add_meta(d, "period", c.period);
  if (c.pkg) add_meta(d, "pair_style", "dustcake");
  if (c.wall_type) add_meta(d, "wall_radius", c.wall_radius);
}

// z of the centre of a wall grain below (sign -1) or above (+1) the grains, on the vertical axis through
// (x, y), such that the closest grain is at centre distance r_i + R_w + s_gap (s_gap < 0: overlap).
double wall_centre_z(const Common& c, double x, double y, int sign, double s_gap) {
  const auto& g = c.deck.grains;
  double best = sign < 0 ? inf : -inf;
  for (int i = 0; i < c.n_grains; ++i) {
    const double D = g.radius[i] + c.wall_radius + s_gap;
    const double rho2 = std::pow(g.position[i].x() - x, 2) + std::pow(g.position[i].y() - y, 2);
    if (rho2 >= D * D) continue;
    const double z = g.position[i].z() + sign * std::sqrt(D * D - rho2);
    best = sign < 0 ? std::min(best, z) : std::max(best, z);
  }
  return best;
}

std::string data_comment(const Common& c) {
  return "LAMMPS data file written by dustcake " + std::string(version_string) + " (" + git_sha +
         "): units si, atom_style sphere, experiment " + std::string(to_string(c.deck.experiment));
}

void finish(Common& c, const std::string& body, long steps, int thermo_every) {
  Deck& d = c.deck;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  // Grains with their surfaces, wall grains by their centres only: the bins of the small-grain collection span
  // the whole box (neighbor multi), so a box around the full wall spheres would hold ~1e7 bins.
  for (std::size_t i = 0; i < d.grains.position.size(); ++i) {
    const double r = static_cast<int>(i) < c.n_grains ? d.grains.radius[i] : 0.0;
    lo = lo.cwiseMin(d.grains.position[i] - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(d.grains.position[i] + Eigen::Vector3d::Constant(r));
  }
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(2.0 * c.r_max);
  lo -= pad;
  hi += pad;
  if (c.fixed_box) {
    lo = c.box_lo;
    hi = c.box_hi;
  }
  for (int k = 0; k < 3; ++k)
    if (c.periodic_dims[static_cast<std::size_t>(k)]) {
      lo[k] = c.box_lo[k];
      hi[k] = c.box_hi[k];
    }
  d.steps = steps;
  d.data = data_file_text(d.grains, lo, hi, data_comment(c));
  std::ostringstream in;
  in << c.header.str() << c.setup.str() << "thermo " << std::max(1, thermo_every) << "\n\n" << body;
  d.input = in.str();
  add_meta(d, "steps", std::to_string(steps));
}

// The top wall grain (atom `wt`) moving down at `speed`: prescribed, moved by fix nve/noforce at its velocity with
// the package; fix move (and load balancing) with pair granular.
void move_piston(std::ostringstream& b, const Common& c, int wt, double speed) {
  b << "group piston id " << wt << "\n";
  if (c.pkg) {
    b << "velocity piston set 0 0 " << fmt(-speed) << " units box\n";
  } else {
    b << "fix piston piston move linear 0 0 " << fmt(-speed) << "\n";
    b << "fix bal all balance 1000 1.1 rcb\n";
  }
}

long steps_for(double duration, double dt) {
  const double s = std::ceil(duration / dt);
  if (!(s >= 1) || s > 2e9) throw InputError("duration", fmt_short(duration) + " s", "1 .. 2e9 timesteps of " + fmt_short(dt) + " s");
  return static_cast<long>(s);
}

}  // namespace

Deck build_collide_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const CollideSpec& spec,
                        const DeckOptions& opt) {
  require_in_range("--velocity", spec.velocity, 0.0, 1e4, "m/s");
  Common c;
  const bool wall = spec.target == CollideTarget::wall;
  if (!wall && agg.size() != 2)
    throw InputError("collide grains", std::to_string(agg.size()), "exactly 2 for a grain-grain collision (use --target wall otherwise)");
  make_common(c, agg, materials, opt, Experiment::collide, wall ? 1 : 0);
  Deck& d = c.deck;
  GrainSet& g = d.grains;
  std::ostringstream b;
  const int every = spec.output_every > 0 ? spec.output_every : std::max(1, static_cast<int>(std::lround(c.period / d.timestep / 10)));
  double approach = 0;
  if (!wall) {
    const Eigen::Vector3d dx = g.position[1] - g.position[0];
    const double rs = g.radius[0] + g.radius[1];
    const double gap = dx.norm() - rs;
    if (!(gap > 0))
      throw InputError("collide grains", "surface gap " + fmt_short(gap) + " m", "> 0 (grains must start apart)");
    const Eigen::Vector3d n = dx / dx.norm();
    const double m1 = contact::sphere_mass(g.radius[0], g.density[0]);
    const double m2 = contact::sphere_mass(g.radius[1], g.density[1]);
    // Centre-of-mass frame: v2 - v1 = -v n (approaching).
    const Eigen::Vector3d v1 = spec.velocity * m2 / (m1 + m2) * n, v2 = -spec.velocity * m1 / (m1 + m2) * n;
    approach = gap / spec.velocity;
    b << "# Head-on collision of grains 1 and 2 at relative speed " << fmt_short(spec.velocity) << " m/s\n";
    b << "group g1 id 1\ngroup g2 id 2\n";
    b << "velocity g1 set " << fmt(v1.x()) << ' ' << fmt(v1.y()) << ' ' << fmt(v1.z()) << " units box\n";
    b << "velocity g2 set " << fmt(v2.x()) << ' ' << fmt(v2.y()) << ' ' << fmt(v2.z()) << " units box\n";
    b << "variable dx equal x[2]-x[1]\nvariable dy equal y[2]-y[1]\nvariable dz equal z[2]-z[1]\n";
    b << "variable r equal sqrt(v_dx*v_dx+v_dy*v_dy+v_dz*v_dz)\n";
    b << "variable sep equal v_r-" << fmt(rs) << "\n";
    b << "variable vn equal ((vx[2]-vx[1])*v_dx+(vy[2]-vy[1])*v_dy+(vz[2]-vz[1])*v_dz)/v_r\n";
    b << "variable fn equal (fx[2]*v_dx+fy[2]*v_dy+fz[2]*v_dz)/v_r\n";
    const auto& co = c.coeff(g.type[0], g.type[1]);
    add_meta(d, "target", "pair");
    add_meta(d, "radius_sum", rs);
    add_meta(d, "delta_pulloff", co.delta_pulloff);
    add_meta(d, "delta0", co.pair.jkr.delta0);
  } else {
    // A wall grain below the aggregate's centroid axis, the closest grain `gap` away; the aggregate moves down.
    const double gap = spec.wall_gap > 0 ? spec.wall_gap : 0.01 * c.r_min;
    const double xc = 0.5 * (c.lo.x() + c.hi.x()), yc = 0.5 * (c.lo.y() + c.hi.y());
    const double zc = wall_centre_z(c, xc, yc, -1, gap);
    const int wid = c.n_grains + 1;
    g.position[wid - 1] = {xc, yc, zc};
    approach = gap / spec.velocity;
    const auto& co = c.coeff(g.type[0], c.wall_type);
    b << "# Aggregate onto a wall grain (R_w = " << fmt_short(c.wall_radius) << " m, atom " << wid << ", frozen) at "
      << fmt_short(spec.velocity) << " m/s\n";
    b << "velocity grains set 0 0 " << fmt(-spec.velocity) << " units box\n";
    b << "compute rad all property/atom radius\n";
    b << "variable wd atom sqrt((x-" << fmt(xc) << ")^2+(y-" << fmt(yc) << ")^2+(z-" << fmt(zc) << ")^2)-c_rad-"
      << fmt(c.wall_radius) << "\n";
    b << "compute wd grains reduce min v_wd\n";
    b << "variable sep equal c_wd\n";
    b << "variable vn equal vcm(grains,z)\nvariable fn equal fcm(grains,z)\n";
    add_meta(d, "target", "wall");
    add_meta(d, "delta_pulloff", co.delta_pulloff);
    add_meta(d, "delta0", co.pair.jkr.delta0);
  }
  const double duration = spec.duration > 0 ? spec.duration : 2.0 * approach + 40.0 * c.period;
  const long steps = steps_for(duration, d.timestep);
  if (c.pkg) {
    // The package's own contact count (its rupture rule, not LAMMPS's delta_p) decides stick or bounce.
    b << "compute pk all pair dustcake\n";
    b << "fix out all print " << every << " \"$(step) $(time) $(v_sep) $(v_vn) $(v_fn) $(c_pk[16])\" file " << kCollideOut
      << " screen no title \"# step time sep v_n f_n contacts\"\n";
  } else {
    b << "fix out all print " << every << " \"$(step) $(time) $(v_sep) $(v_vn) $(v_fn)\" file " << kCollideOut
      << " screen no title \"# step time sep v_n f_n\"\n";
  }
  b << "run " << steps << "\n";
  add_meta(d, "v_in", spec.velocity);
  add_meta(d, "output_every", std::to_string(every));
  finish(c, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

Deck build_impact_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const ImpactSpec& spec,
                       const DeckOptions& opt) {
  if (opt.dustcake_style.empty()) throw Error("internal: the matched impact deck runs pair_style dustcake");
  if (spec.velocity.size() != agg.size() || agg.size() < 1 || agg.size() > 2 || (spec.flat_wall && spec.wall_grain))
    throw Error("internal: an impact deck has one or two grains, a velocity each, and one target");
  if (spec.steps < 1) throw InputError("impact steps", std::to_string(spec.steps), ">= 1");
  Common c;
  make_common(c, agg, materials, opt, Experiment::collide, spec.wall_grain ? 1 : 0);
  Deck& d = c.deck;
  GrainSet& g = d.grains;
  if (spec.wall_grain) g.position[static_cast<std::size_t>(c.n_grains)] = spec.wall_grain_position;
  const int atoms = static_cast<int>(g.position.size());
  std::ostringstream b;
  b << "# One impact as dustcake's embedded engine runs it (experiments::simulate_collision): "
    << (spec.flat_wall ? "grain 1 onto the flat wall x = 0 (fix wall/dustcake)"
                       : spec.wall_grain ? "grain 1 onto the prescribed wall grain " + std::to_string(atoms)
                                         : std::string("grains 1 and 2"))
    << "\n";
  for (int k = 0; k < c.n_grains; ++k) {
    const Eigen::Vector3d& v = spec.velocity[static_cast<std::size_t>(k)];
    b << "group g" << k + 1 << " id " << k + 1 << "\nvelocity g" << k + 1 << " set " << fmt(v.x()) << ' ' << fmt(v.y())
      << ' ' << fmt(v.z()) << " units box\n";
  }
  if (spec.flat_wall)
    b << "fix wall1 all wall/dustcake point 0 0 0 normal 1 0 0 material " << g.materials[g.types[0].material].name << "\n";
  b << "fix out all print 1 \"$(step)";
  for (int k = 1; k <= atoms; ++k)
    for (const char* q : {"x", "y", "z", "vx", "vy", "vz"}) b << " $(" << q << "[" << k << "]:%.17g)";
  b << " $(f_DUSTCAKE_EVENTS[1][1]) $(f_DUSTCAKE_EVENTS[1][2]) $(f_DUSTCAKE_EVENTS[1][3])\" file " << kImpactOut
    << " screen no title \"# step";
  for (int k = 0; k < atoms; ++k)
    for (const char* q : {"x", "y", "z", "vx", "vy", "vz"}) b << ' ' << q << k;
  b << " contacts formed broken\"\n";
  b << "variable dcdone equal (f_DUSTCAKE_EVENTS[1][3]>0)*(f_DUSTCAKE_EVENTS[1][1]==0)\n";
  b << "fix halt all halt 1 v_dcdone > 0.5 error continue\n";
  b << "run " << spec.steps << "\n";
  add_meta(d, "target", spec.flat_wall ? "flat" : spec.wall_grain ? "wall-grain" : "sphere");
  finish(c, b.str(), spec.steps, static_cast<int>(std::max<long>(1, spec.steps / 20)));
  return c.deck;
}

Deck build_compress_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                         const CompressSpec& spec, const DeckOptions& opt) {
  require_in_range("--speed", spec.speed, 0.0, 1e3, "m/s");
  require_in_range("--strain", spec.strain, 0.0, 1.0);
  if (spec.output_every < 1) throw InputError("--output-every", std::to_string(spec.output_every), ">= 1");
  Common c;
  make_common(c, agg, materials, opt, Experiment::compress, 2);
  Deck& d = c.deck;
  GrainSet& g = d.grains;
  // PD08: two wall grains on the sample axis, the lower one fixed (here at the equilibrium overlap with the
  // closest grain), the upper one moving down at constant speed, starting just clear of the highest grain.
  const double xc = 0.5 * (c.lo.x() + c.hi.x()), yc = 0.5 * (c.lo.y() + c.hi.y());
  const auto& cw = c.coeff(1, c.wall_type);
  const double zcb = wall_centre_z(c, xc, yc, -1, -cw.pair.jkr.delta0);
  const double zct = wall_centre_z(c, xc, yc, +1, 1e-3 * c.r_min);
  const int wb = c.n_grains + 1, wt = c.n_grains + 2;
  g.position[wb - 1] = {xc, yc, zcb};
  g.position[wt - 1] = {xc, yc, zct};
  const double Rw = c.wall_radius;
  const double height = (zct - Rw) - (zcb + Rw);
  const double area = (c.hi.x() - c.lo.x()) * (c.hi.y() - c.lo.y());
  const long steps = steps_for(spec.strain * height / spec.speed, d.timestep);
  std::ostringstream b;
  b << "# Uniaxial compression between wall grains " << wb << " (fixed, below) and " << wt << " (piston, moving down at "
    << fmt_short(spec.speed) << " m/s for " << fmt_short(spec.strain) << " of the gap " << fmt_short(height) << " m)\n";
  move_piston(b, c, wt, spec.speed);
  // Forces of the grains on the walls: the cake pushes the bottom wall down (fz < 0) and the piston up (fz > 0);
  // both reported as compressive forces > 0. Per-atom forces are right in tension too (unlike pair/local, trap 3).
  b << "variable zb equal z[" << wb << "]+" << fmt(Rw) << "\nvariable zt equal z[" << wt << "]-" << fmt(Rw) << "\n";
  b << "variable Fb equal -fz[" << wb << "]\nvariable Ft equal fz[" << wt << "]\n";
  b << "fix out all print " << spec.output_every << " \"$(step) $(time) $(v_zb) $(v_zt) $(v_Fb) $(v_Ft)\" file "
    << kCompressOut << " screen no title \"# step time z_bottom z_top F_bottom F_top\"\n";
  b << "run " << steps << "\n";
  add_meta(d, "speed", spec.speed);
  add_meta(d, "strain", spec.strain);
  add_meta(d, "area", area);
  add_meta(d, "height0", height);
  add_meta(d, "output_every", std::to_string(spec.output_every));
  finish(c, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

Deck build_wave_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const WaveSpec& spec,
                     const DeckOptions& opt) {
  require_in_range("--threshold", spec.threshold, 0.0, 100.0);
  Common c;
  make_common(c, agg, materials, opt, Experiment::wave, 0);
  Deck& d = c.deck;
  const GrainSet& g = d.grains;
  const auto& p11 = d.coefficients[0].pair;
  const double F = spec.push_force > 0 ? spec.push_force : p11.jkr.Fc;
  const double z_push = g.lo.z() + 0.5 * c.r_min;  // grains whose bottom lies below this are pushed
  const double height = g.hi.z() - g.lo.z();
  const double m = contact::sphere_mass(g.types[0].radius, g.density[0]);
  const double c_chain = contact::chain_sound_speed(0, g.types[0].radius, p11.jkr.delta0, p11.jkr.k_n, m);
  const double duration = spec.duration > 0 ? spec.duration : 3.0 * height / c_chain + 10.0 * c.period;
  const long steps = steps_for(duration, d.timestep);
  const int every = spec.dump_every > 0 ? spec.dump_every : std::max(1, static_cast<int>(std::lround(c.period / d.timestep / 5)));
  std::ostringstream b;
  b << "# Sound wave: constant force " << fmt_short(F) << " N along +z on each grain with z - r < " << fmt_short(z_push)
    << " m; per-grain displacements dumped every " << every << " steps\n";
  // The pushed layer by ids (an atom-style variable on radius would need a current compute before the run).
  int npushed = 0;
  for (std::size_t i = 0; i < g.position.size(); ++i)
    if (g.position[i].z() - g.radius[i] < z_push) {
      if (npushed % 50 == 0) b << (npushed ? "\n" : "") << "group pushed id";
      b << ' ' << i + 1;
      ++npushed;
    }
  b << "\n";
  b << "fix push pushed addforce 0 0 " << fmt(F) << "\n";
  b << "compute d all displace/atom\n";
  b << "dump w all custom " << every << ' ' << kWaveDump << " id z c_d[3] c_d[4]\n";
  b << "dump_modify w sort id format float %.17g\n";
  b << "run " << steps << "\n";
  add_meta(d, "push_force", F);
  add_meta(d, "n_pushed", std::to_string(npushed));
  add_meta(d, "z_push", z_push);
  add_meta(d, "z_min", g.lo.z());
  add_meta(d, "threshold_m", spec.threshold * p11.jkr.delta0);
  add_meta(d, "chain_sound_speed", c_chain);
  add_meta(d, "dump_every", std::to_string(every));
  finish(c, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

namespace {
// "group NAME id a b c ..." (50 ids a line; LAMMPS appends to a group named again).
std::string group_by_ids(const std::string& name, const std::vector<int>& idx0) {
  std::ostringstream b;
  for (std::size_t k = 0; k < idx0.size(); ++k) {
    if (k % 50 == 0) b << (k ? "\n" : "") << "group " << name << " id";
    b << ' ' << idx0[k] + 1;
  }
  b << "\n";
  return b.str();
}
}  // namespace

Deck build_release_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const ReleaseSpec& spec,
                        const DeckOptions& opt) {
  if (spec.record.empty()) throw InputError("recorded grains", "none", "at least one");
  for (int r : spec.record)
    if (r < 0 || r >= static_cast<int>(agg.size()))
      throw InputError("recorded grain", std::to_string(r), "0 .. " + std::to_string(agg.size() - 1));
  Common c;
  make_common(c, agg, materials, opt, Experiment::release, 0);
  Deck& d = c.deck;
  const long steps = steps_for(spec.duration, d.timestep);
  std::ostringstream b, values, title;
  for (std::size_t k = 0; k < spec.record.size(); ++k) {
    const int id = spec.record[k] + 1;
    for (const char* q : {"x", "y", "z", "vx", "vy", "vz"}) {
      values << " $(" << q << "[" << id << "]:%.17g)";
      title << ' ' << q << k;
    }
  }
  b << "# Release from rest; positions and velocities of " << spec.record.size() << " grain(s) every step\n";
  b << "fix out all print 1 \"$(step) $(time:%.17g)" << values.str() << "\" file " << kRecordOut
    << " screen no title \"# step time" << title.str() << "\"\n";
  b << "run " << steps << "\n";
  std::string ids;
  for (int r : spec.record) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(r + 1);
  }
  add_meta(d, "record_ids", ids);
  finish(c, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

Deck build_response_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                         const ResponseSpec& spec, const DeckOptions& opt) {
  if (spec.pushed.empty()) throw InputError("pushed grains", "none", "at least one");
  if (spec.watched.empty()) throw InputError("watched grains", "none", "at least one");
  require_in_range("threshold", spec.threshold, 0.0, 1.0, spec.velocity_criterion ? "m/s" : "m");
  const double dn = spec.direction.norm();
  if (!(std::abs(dn - 1.0) < 1e-9)) throw InputError("direction", fmt_short(dn), "a unit vector");
  for (int i : spec.pushed)
    if (i < 0 || i >= static_cast<int>(agg.size())) throw InputError("pushed grain", std::to_string(i), "a grain index");
  for (int i : spec.watched)
    if (i < 0 || i >= static_cast<int>(agg.size())) throw InputError("watched grain", std::to_string(i), "a grain index");
  if (!spec.bin_of.empty() && spec.bin_of.size() != spec.watched.size())
    throw Error("internal: response deck: bin_of does not match the watched grains");
  const bool lateral = spec.periodic[0] || spec.periodic[1] || spec.periodic[2];
  if ((spec.twins || lateral) && opt.dustcake_style.empty())
    throw InputError(spec.twins ? "paired zero-push control" : "periodic slab", "on pair_style granular",
                     "a package deck (pair_style dustcake)");
  Common c;
  if (lateral) {
    std::string bd;
    for (std::size_t k = 0; k < 3; ++k) bd += std::string(k ? " " : "") + (spec.periodic[k] ? "p" : "m");
    c.boundary = bd;
    c.periodic_dims = spec.periodic;
    c.box_lo = spec.box_lo;
    c.box_hi = spec.box_hi;
    for (std::size_t i = 0; i < agg.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (spec.periodic[static_cast<std::size_t>(k)] &&
            !(agg.position[i][k] >= spec.box_lo[k] && agg.position[i][k] < spec.box_hi[k]))
          throw InputError("grain " + std::to_string(i + 1), "outside the periodic box", "positions inside [box_lo, box_hi)");
  }
  const int N = static_cast<int>(agg.size());
  if (spec.twins) {
    // Copy B: the same grains and listed contacts, IDs N+1 .. 2N.
    aggregate::Aggregate two = agg;
    for (int i = 0; i < N; ++i) {
      two.position.push_back(agg.position[static_cast<std::size_t>(i)]);
      two.radius.push_back(agg.radius[static_cast<std::size_t>(i)]);
      if (!agg.material.empty()) two.material.push_back(agg.material[static_cast<std::size_t>(i)]);
    }
    for (const auto& [i, j] : agg.contacts) two.contacts.emplace_back(i + N, j + N);
    two.contact_n1.clear();
    two.contact_n2.clear();
    two.contact_twist.clear();
    make_common(c, two, materials, opt, Experiment::response, 0);
  } else {
    make_common(c, agg, materials, opt, Experiment::response, 0);
  }
  Deck& d = c.deck;
  const long steps = steps_for(spec.duration, d.timestep);
  const Eigen::Vector3d& n = spec.direction;
  const Eigen::Vector3d& F = spec.force_per_grain;
  std::ostringstream b;
  b << "# Push: force (" << fmt_short(F.x()) << ", " << fmt_short(F.y()) << ", " << fmt_short(F.z()) << ") N on each of "
    << spec.pushed.size() << " grains; response of " << spec.watched.size() << " grains: "
    << (spec.velocity_criterion ? "velocity" : "displacement") << " along (" << fmt_short(n.x()) << ", "
    << fmt_short(n.y()) << ", " << fmt_short(n.z()) << ") >= " << fmt_short(spec.threshold) << "\n";
  b << group_by_ids("pushed", spec.pushed);
  b << group_by_ids("watched", spec.watched);
  if (spec.twins) {
    b << "# The paired zero-push control: copy B (IDs " << N + 1 << " .. " << 2 * N << ") is copy A unpushed; the copies do\n"
         "# not interact, and the response is copy A's signal minus its twin's (per twin pair, +d - d: reduce/chunk).\n";
    b << "group copyA id 1:" << N << "\ngroup copyB id " << N + 1 << ":" << 2 * N << "\n";
    b << "neigh_modify exclude group copyA copyB\n";
  }
  b << "fix push pushed addforce " << fmt(F.x()) << ' ' << fmt(F.y()) << ' ' << fmt(F.z()) << "\n";
  const std::string y = spec.twins ? "d" : "y";  // the grain's own signal; with twins y is the difference
  if (spec.velocity_criterion) {
    b << "variable " << y << " atom vx*" << fmt(n.x()) << "+vy*" << fmt(n.y()) << "+vz*" << fmt(n.z()) << "\n";
  } else {
    b << "compute d all displace/atom\n";
    b << "variable " << y << " atom c_d[1]*" << fmt(n.x()) << "+c_d[2]*" << fmt(n.y()) << "+c_d[3]*" << fmt(n.z()) << "\n";
  }
  if (spec.twins) {
    b << "variable twin atom id-(id>" << N << ")*" << N << "\n";
    b << "variable sd atom v_d*(1-2*(id>" << N << "))\n";
    b << "compute tw all chunk/atom v_twin compress no\n";
    b << "compute ysum all reduce/chunk tw sum v_sd\n";
    b << "compute yt all chunk/spread/atom tw c_ysum\n";
    b << "variable y atom c_yt\n";
  }
  // Response time, kept per atom by fix store/state (t = 0: not yet). ta is evaluated before fix yp stores this
  // step's y, so f_yp is the previous step's value: linear interpolation inside the step, as the embedded engine.
  // (No ternary() in this version: the guard (y == y_prev) keeps the unused branch finite.)
  b << "variable thr equal " << fmt(spec.threshold) << "\n";
  b << "variable hit atom (f_ta==0)*(v_y>=v_thr)\n";
  b << "variable tnew atom time-dt+dt*(v_thr-f_yp)/(v_y-f_yp+(v_y==f_yp))\n";
  b << "variable ta atom v_hit*v_tnew+(1-v_hit)*f_ta\n";
  b << "fix ta all store/state 1 v_ta\n";
  b << "fix yp all store/state 1 v_y\n";
  b << "variable done atom f_ta>0\n";
  b << "compute ndone watched reduce sum v_done\n";
  b << "variable waiting equal " << spec.watched.size() << "-c_ndone\n";
  b << "thermo_style custom step time c_ndone ke\n";
  if (!spec.bin_of.empty()) {
    // The stop rule of the embedded engine (WavePlan::bin_of): every depth bin has its lower median responded.
    // Per watched atom its bin + 1 (others 0: in no chunk), the responded counted per bin.
    std::map<int, std::vector<int>> by_bin;
    for (std::size_t k = 0; k < spec.watched.size(); ++k) {
      if (spec.bin_of[k] < 0) throw Error("internal: response deck: negative depth bin");
      by_bin[spec.bin_of[k]].push_back(spec.watched[k] + 1);
    }
    // (the bin numbers set per atom into a custom property, read by the variable through fix store/state: this
    // LAMMPS's variables do not read i_ properties)
    b << "fix dcbin all property/atom i_dcbin\n";
    for (const auto& [bin, ids] : by_bin)
      for (int id : ids) b << "set atom " << id << " i_dcbin " << bin + 1 << "\n";
    b << "fix dcbins all store/state 0 i_dcbin\nvariable dcbin atom f_dcbins\n";
    b << "compute bins all chunk/atom v_dcbin compress no\n";
    b << "compute nbin all reduce/chunk bins sum v_done\n";
    b << "variable binwait equal 0";
    for (const auto& [bin, ids] : by_bin)
      b << "+(c_nbin[" << bin + 1 << "]<" << (ids.size() + 1) / 2 << ")";
    b << "\n";
    if (spec.halt) b << "fix halt all halt 1 v_binwait == 0 error continue\n";
  } else if (spec.halt) {
    b << "fix halt all halt 1 v_waiting == 0 error continue\n";
  }
  b << "run " << steps << "\n";
  b << "write_dump watched custom " << kResponseDump << " id f_ta modify sort id format float %.17g\n";
  add_meta(d, "threshold", spec.threshold);
  add_meta(d, "watched", std::to_string(spec.watched.size()));
  finish(c, b.str(), steps, std::max<long>(1, steps / 20));
  return c.deck;
}

Deck build_isotropic_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                          const IsotropicSpec& spec, const DeckOptions& opt) {
  // A held box (every rate 0) only for a fork's zero-strain control (a restart deck): no fix deform.
  const bool held = !(spec.erate.cwiseAbs().maxCoeff() > 0);
  if (held && opt.restart_file.empty()) throw InputError("strain rate", "0 on every axis", "non-zero");
  require_in_range("strain rate", spec.erate.cwiseAbs().maxCoeff(), 0.0, 1e12, "1/s", held);
  if (spec.sample_steps < 1) throw InputError("sample steps", std::to_string(spec.sample_steps), ">= 1");
  if (spec.steps < 1) throw InputError("steps", std::to_string(spec.steps), ">= 1");
  const Eigen::Vector3d L = spec.box_hi - spec.box_lo;
  if (!(L.minCoeff() > 0)) throw InputError("periodic box", "empty", "box_hi > box_lo in x, y and z");
  Common c;
  c.boundary = "p p p";
  c.fixed_box = true;
  c.box_lo = spec.box_lo;
  c.box_hi = spec.box_hi;
  make_common(c, agg, materials, opt, spec.experiment, 0);
  Deck& d = c.deck;
  const bool from_restart = !opt.restart_file.empty();
  if (!from_restart)  // (a restart deck's grains and box are the restart's; box_lo/box_hi give its edges only)
    for (std::size_t i = 0; i < d.grains.position.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (d.grains.position[i][k] < spec.box_lo[k] || d.grains.position[i][k] >= spec.box_hi[k])
          throw InputError("grain " + std::to_string(i + 1), "outside the periodic box", "positions inside [box_lo, box_hi)");
  if (!spec.restart_steps.empty()) {
    if (!c.pkg || !opt.resume_fix)
      throw Error("internal: fork restarts need a package deck with fix dustcake/resume");
    for (std::size_t k = 0; k < spec.restart_steps.size(); ++k)
      if (spec.restart_steps[k] < 1 || spec.restart_steps[k] > spec.steps ||
          (k > 0 && spec.restart_steps[k] <= spec.restart_steps[k - 1]))
        throw InputError("fork restart steps", std::to_string(spec.restart_steps[k]), "increasing, in 1 .. the run's steps");
  }
  const double L0 = L.mean();
  const long S = spec.sample_steps;
  const Eigen::Vector3d& e = spec.erate;
  const bool hold = spec.hold_steps > 0;
  if (spec.hold_steps < 0) throw InputError("deformation hold steps", std::to_string(spec.hold_steps), ">= 0 (0 = no hold)");
  if (hold) {
    if (held) throw InputError("deformation hold steps", std::to_string(spec.hold_steps), "0 for a held box (no ramp to hold)");
    if (spec.experiment != Experiment::deform)
      throw Error("internal: a ramp and hold is a deformation deck (Experiment::deform)");
    if (spec.hold_strain_axis < -1 || spec.hold_strain_axis > 2)
      throw InputError("hold strain axis", std::to_string(spec.hold_strain_axis), "-1 (mean edge), 0, 1 or 2");
    require_in_range("hold strain", spec.hold_strain, 0.0, 1.0, "", false);
    if (spec.max_pressure > 0) throw Error("internal: a ramp and hold has no pressure halt");
    // The hold's run must continue the ramp's (its set-up would recompute the forces at the positions the ramp's
    // last fix deform remapped, and rewrite the contact history): fix dustcake/resume carries them over.
    if (!c.pkg || !opt.resume_fix)
      throw Error("internal: a ramp and hold needs a package deck with fix dustcake/resume (DeckOptions::resume_fix)");
    if (spec.hold_steps > 2000000000L) throw InputError("deformation hold steps", std::to_string(spec.hold_steps), "<= 2e9");
    if (spec.hold_steps % S != 0)
      throw InputError("deformation hold steps", std::to_string(spec.hold_steps),
                       "a whole number of samples of " + std::to_string(S) + " steps");
  }
  std::ostringstream b;
  b << "# Box deformation: L_k(t) = L_k0 (1 + e_k t), e = (" << fmt_short(e.x()) << ", " << fmt_short(e.y()) << ", "
    << fmt_short(e.z()) << ") 1/s, L0 = " << fmt_short(L0) << " m\n";
  if (held)
    b << "# (held: no fix deform, the box and the positions stay as they are)\n";
  else
    b << "fix shrink all deform 1 x erate " << fmt(e.x()) << " y erate " << fmt(e.y()) << " z erate " << fmt(e.z())
      << " remap x\n";
  if (!c.pkg) b << "fix bal all balance 1000 1.1 rcb\n";
  // compute pressure: (2 KE_trans + sum r_ij . F_ij) / (3 V) and its diagonal, the pair virial of pair granular
  // (ev_tally_xyz with the full contact force), i.e. the embedded engine's System::virial_pressure/_stress.
  b << "compute p all pressure thermo_temp\n";
  b << "variable e equal (lx+ly+lz)/" << fmt(3.0 * L0) << "-1\n";
  b << "variable ex equal lx/" << fmt(L.x()) << "-1\nvariable ey equal ly/" << fmt(L.y()) << "-1\nvariable ez equal lz/"
    << fmt(L.z()) << "-1\n";
  if (c.pkg) {
    // The engine's virial (System::virial_stress after scale_periodic_box): the step's pair forces times the
    // separations AFTER the step's box change, sum m v_k^2 + f_k sum r_ij,k F_ij,k over V, with f_k the edge
    // ratio of the step, L_k(n)/L_k(n-1) (fix deform runs before fix ave/time). compute pressure alone takes the
    // separations before it: a difference of v dt/L per sample. compute dustcake/box (the package) combines the
    // two pressure computes with f_k = (n==0)+(n>0)*l_k/(L_k0*(1+e_k*(n-1)*dt)), n = elaplong, and gives the
    // strains: the arithmetic of equal-style variables, without their parsing every step (a quarter of a
    // 250-grain run's time; docs/lammps.md, "Speed of a table build").
    b << "compute pk all pressure thermo_temp ke\ncompute pv all pressure NULL virial\n";
    b << "compute dcbox all dustcake/box pk pv " << fmt(L.x()) << ' ' << fmt(L.y()) << ' ' << fmt(L.z()) << ' '
      << fmt(e.x()) << ' ' << fmt(e.y()) << ' ' << fmt(e.z()) << ' ' << fmt(3.0 * L0) << "\n";
    b << "fix pav all ave/time 1 " << S << ' ' << S;
    for (int k = 1; k <= 8; ++k) b << " c_dcbox[" << k << "]";
    b << "\n";
  } else {
    b << "fix pav all ave/time 1 " << S << ' ' << S << " c_p c_p[1] c_p[2] c_p[3] v_e v_ex v_ey v_ez\n";
  }
  // Contacts: with the package the JKR contacts (stretched ones included, the engine's coordination); with pair
  // granular the overlapping pairs.
  b << (c.pkg ? "compute csum all reduce sum f_DUSTCAKE_EVENTS[1]\n" : "compute cn all contact/atom\ncompute csum all reduce sum c_cn\n");
  b << "variable pav equal f_pav[1]\n";
  b << "fix out all print " << S << " \"$(step) $(time:%.17g) $(lx:%.17g) $(ly:%.17g) $(lz:%.17g) $(vol:%.17g)";
  for (int k = 1; k <= 8; ++k) b << " $(f_pav[" << k << "]:%.17g)";
  b << " $(c_csum)" << (c.pkg ? " $(c_dcbox[1]:%.17g)" : "") << "\" file " << kIsotropicOut
    << " screen no title \"# step time lx ly lz vol pressure pxx pyy pzz strain ex ey ez contact_sum"
    << (c.pkg ? " pressure_now" : "") << "\"\n";
  if (spec.max_pressure > 0)
    b << "fix halt all halt " << S << " v_pav >= " << fmt(spec.max_pressure) << " error continue\n";
  if (!spec.restart_steps.empty()) {
    // The live state of the forks: a restart at the end of each listed step (the next one from the variable; past
    // the last, a step the run never reaches), with the forces (fix dustcake/resume).
    b << "variable dcfork equal ";
    long prev = 0;
    for (long st : spec.restart_steps) {
      b << "(step>=" << prev << ")*(step<" << st << ")*" << st << "+";
      prev = st;
    }
    b << "(step>=" << prev << ")*" << 2 * spec.steps + 1 << "\n";
    b << "restart v_dcfork fork.*.restart\n";
    if (spec.restart_frames) {  // the frame of the probe's snapshot, at the same steps
      b << "compute dccon all dustcake/contacts\n";
      b << "dump dcfr all custom 1 fork.*.frame id x y z\ndump_modify dcfr sort id format float %.17g every v_dcfork\n";
      b << "dump dccn all local 1 fork.*.contacts c_dccon[1] c_dccon[2]\ndump_modify dccn format float %.17g every v_dcfork\n";
    }
  }
  if (spec.frame_every > 0) {  // the grains for the viewer frames and the final state (Engine::deform hooks)
    b << "dump fr all custom " << spec.frame_every << ' ' << kDeformFramesDump << " id x y z\n";
    b << "dump_modify fr sort id format float %.17g\n";
  }
  if (hold) {
    // The ramp's end: the first sample's last step with |strain| >= hold_strain (the reader's control strain, in
    // its arithmetic; fix deform runs before fix halt, so the box is the step's).
    b << "variable dcctl equal abs(";
    if (spec.hold_strain_axis < 0)
      b << "(lx+ly+lz)/3/" << fmt(L0) << "-1)\n";
    else
      b << "l" << "xyz"[spec.hold_strain_axis] << "/" << fmt(L[spec.hold_strain_axis]) << "-1)\n";
    b << "fix rampend all halt " << S << " v_dcctl >= " << fmt(spec.hold_strain) << " error continue\n";
  }
  b << "run " << spec.steps << "\n";
  if (hold) {
    // The hold: fix deform removed, the box held as the ramp left it. The averages and the rows restart in
    // kDeformHoldOut (a fresh fix ave/time: the ramp's would carry its partial sample over). With the package a
    // fresh compute dustcake/box of rate 0 on the ramp's end box (its edge ratio f_k = l_k / L_k(end) = 1 exactly,
    // the embedded hold's), its mean-edge strain on 3 L0 of the ramp's start; the axis strains against the start
    // box from v_ex v_ey v_ez (compute dustcake/box's own would be against its reference box, the ramp's end).
    b << "# Ramp and hold: the box held for " << spec.hold_steps << " steps from the ramp's end (fix dcresume: the "
         "hold's first step uses the ramp's last forces, the contact history as the ramp left it)\n";
    b << "unfix rampend\nunfix shrink\nunfix out\nunfix pav\n";
    b << "compute dchold all dustcake/box pk pv $(lx:%.17g) $(ly:%.17g) $(lz:%.17g) 0 0 0 " << fmt(3.0 * L0) << "\n";
    b << "fix hav all ave/time 1 " << S << ' ' << S;
    for (int k = 1; k <= 5; ++k) b << " c_dchold[" << k << "]";
    b << " v_ex v_ey v_ez\n";
    b << "fix hout all print " << S << " \"$(step) $(time:%.17g) $(lx:%.17g) $(ly:%.17g) $(lz:%.17g) $(vol:%.17g)";
    for (int k = 1; k <= 8; ++k) b << " $(f_hav[" << k << "]:%.17g)";
    b << " $(c_csum) $(c_dchold[1]:%.17g)\" file " << kDeformHoldOut
      << " screen no title \"# step time lx ly lz vol pressure pxx pyy pzz strain ex ey ez contact_sum pressure_now\"\n";
    b << "run " << spec.hold_steps << "\n";
    add_meta(d, "hold_steps", std::to_string(spec.hold_steps));
    add_meta(d, "hold_strain", spec.hold_strain);
  }
  add_meta(d, "erate", fmt(e.x()) + " " + fmt(e.y()) + " " + fmt(e.z()));
  add_meta(d, "sample_steps", std::to_string(S));
  add_meta(d, "max_pressure", spec.max_pressure);
  finish(c, b.str(), spec.steps + spec.hold_steps, static_cast<int>(std::max<long>(1, (spec.steps + spec.hold_steps) / 20)));
  if (from_restart) {
    c.deck.data.clear();  // the grains are the restart's
    add_meta(c.deck, "restart", opt.restart_file);
  }
  return c.deck;
}

std::string fork_restart_name(long step) { return "fork." + std::to_string(step) + ".restart"; }
std::string fork_frame_name(long step) { return "fork." + std::to_string(step) + ".frame"; }
std::string fork_contacts_name(long step) { return "fork." + std::to_string(step) + ".contacts"; }

Deck build_walls_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const WallsSpec& spec,
                      const DeckOptions& opt) {
  require_in_range("--speed", spec.speed, 0.0, 1e3, "m/s");
  if (spec.steps < 1) throw InputError("steps", std::to_string(spec.steps), ">= 1");
  if (spec.halt_every < 1) throw InputError("halt interval", std::to_string(spec.halt_every), ">= 1 steps");
  if (!(spec.sample_travel > 0)) throw InputError("sample travel", fmt_short(spec.sample_travel) + " m", "> 0");
  if (spec.start_contacts < 0) throw InputError("--start-contacts", std::to_string(spec.start_contacts), ">= 0");
  if (spec.flat && opt.dustcake_style.empty())
    throw Error("internal: flat walls (fix wall/dustcake) are package decks (pair_style granular's never break, trap 11)");
  Common c;
  make_common(c, agg, materials, opt, Experiment::compress, spec.flat ? 0 : 2);
  Deck& d = c.deck;
  GrainSet& g = d.grains;
  const int wb = c.n_grains + 1, wt = c.n_grains + 2;
  const double Rw = c.wall_radius;
  std::ostringstream b;
  if (spec.flat) {
    // The engine's flat walls: the planes through the axis at z_bottom (normal +z, fixed) and z_top (normal -z,
    // moving down); wall forces from the fixes, wall contacts = the pair's contacts less the grains' halves.
    const std::string m = agg.materials.at(static_cast<std::size_t>(agg.material.empty() ? 0 : agg.material[0]));
    b << "# Compression between flat walls (fix wall/dustcake) at z = " << fmt_short(spec.z_bottom) << " m (fixed) and "
      << fmt_short(spec.z_top) << " m (moving down at " << fmt_short(spec.speed)
      << " m/s), placed as dustcake's embedded compress places them\n";
    b << "fix wallb all wall/dustcake point " << fmt(spec.axis_x) << ' ' << fmt(spec.axis_y) << ' ' << fmt(spec.z_bottom)
      << " normal 0 0 1 material " << m << "\n";
    b << "fix wallt all wall/dustcake point " << fmt(spec.axis_x) << ' ' << fmt(spec.axis_y) << ' ' << fmt(spec.z_top)
      << " normal 0 0 -1 velocity 0 0 " << fmt(-spec.speed) << " material " << m << "\n";
    b << "variable cn atom f_DUSTCAKE_EVENTS[1]\n";
    b << "variable zb equal " << fmt(spec.z_bottom) << "\nvariable zt equal " << fmt(spec.z_top) << "-" << fmt(spec.speed)
      << "*time\n";
    b << "variable Fb equal -f_wallb[3]\nvariable Ft equal f_wallt[3]\n";
    b << "compute pk all pair dustcake\ncompute cnsum grains reduce sum v_cn\n";
    b << "variable wc equal 2*c_pk[16]-c_cnsum\n";
  } else {
    g.position[wb - 1] = {spec.axis_x, spec.axis_y, spec.z_bottom};
    g.position[wt - 1] = {spec.axis_x, spec.axis_y, spec.z_top};
    b << "# Compression between wall grains " << wb << " (fixed) and " << wt << " (moving down at " << fmt_short(spec.speed)
      << " m/s), placed as dustcake's embedded compress places them\n";
    move_piston(b, c, wt, spec.speed);
    // Contacts per grain: JKR contacts, stretched ones included, with the package (the engine's count);
    // overlapping pairs with pair granular.
    b << (c.pkg ? "variable cn atom f_DUSTCAKE_EVENTS[1]\n" : "compute cn all contact/atom\n");
    b << "variable zb equal z[" << wb << "]+" << fmt(Rw) << "\nvariable zt equal z[" << wt << "]-" << fmt(Rw) << "\n";
    b << "variable Fb equal -fz[" << wb << "]\nvariable Ft equal fz[" << wt << "]\n";
    // Wall contacts: grains within delta_p of a wall grain's surface (LAMMPS keeps a contact until delta_p; compute
    // contact/atom would count overlaps only and miss the stretched contacts of grains stuck to a receding wall).
    double dpw = 0;
    for (int t = 1; t < c.wall_type; ++t) dpw = std::max(dpw, c.coeff(t, c.wall_type).delta_pulloff);
    if (c.pkg) {  // the wall grains' own JKR contacts
      b << "compute nwc walls reduce sum f_DUSTCAKE_EVENTS[1]\n";
    } else {
      b << "compute wrad all property/atom radius\n";
      b << "variable dwb atom sqrt((x-x[" << wb << "])^2+(y-y[" << wb << "])^2+(z-z[" << wb << "])^2)-c_wrad-" << fmt(Rw) << "\n";
      b << "variable dwt atom sqrt((x-x[" << wt << "])^2+(y-y[" << wt << "])^2+(z-z[" << wt << "])^2)-c_wrad-" << fmt(Rw) << "\n";
      b << "variable inw atom (v_dwb<" << fmt(dpw) << ")+(v_dwt<" << fmt(dpw) << ")\n";
      b << "compute nwc grains reduce sum v_inw\n";
    }
    b << "variable wc equal c_nwc\n";
  }
  b << "fix out all print 1 \"$(step) $(time:%.17g) $(v_zb:%.17g) $(v_zt:%.17g) $(v_Fb:%.17g) $(v_Ft:%.17g) $(v_wc)\" file "
    << kCompressOut << " screen no title \"# step time z_bottom z_top F_bottom F_top wall_contacts\"\n";
  // Frames at the embedded sample steps (experiments::wall_sample_due). dcstart latches the start (its running
  // mean of the hit flag is > 0 from the start step s0 on); dcpre counts the steps 0 .. s0-1 before it, so
  // s0 = its running mean x (step + 1). At a sample step the next one is the first whose travel reaches
  // tr0 + (m + 1) ds, m = the ds completed since the start; before the start a frame every step, written
  // without atoms. With ds < 2 speed dt (a sample every step or nearly) every step has a frame.
  const double vdt = spec.speed * d.timestep, ds = spec.sample_travel;
  b << "variable dchit equal (step>0)*(v_wc>=" << spec.start_contacts << ")\n";
  b << "fix dcstart all ave/time 1 1 1 v_dchit ave running\n";
  b << "variable dcpre equal f_dcstart==0\n";
  b << "fix dcpre all ave/time 1 1 1 v_dcpre ave running\n";
  b << "variable dcgo atom f_dcstart>0\n";
  if (ds < 2.0 * vdt) {
    b << "dump fr grains custom 1 " << kFramesDump;
  } else {
    b << "variable dcs0 equal round(f_dcpre*(step+1))\n";
    // start_contacts 0: started before step 1 with target 0 (the embedded next_travel), not the travel of step 1
    if (spec.start_contacts == 0) b << "variable dctr0 equal 0\n";
    else b << "variable dctr0 equal " << fmt(spec.speed) << "*(v_dcs0*dt)\n";
    b << "variable dcm equal floor((" << fmt(spec.speed) << "*time-v_dctr0)/" << fmt(ds) << ")\n";
    b << "variable dck equal ceil((v_dctr0+(v_dcm+1)*" << fmt(ds) << ")/(" << fmt(spec.speed) << "*dt))\n";
    b << "variable dcnext equal (f_dcstart==0)*(step+1)+(f_dcstart>0)*((v_dck>step)*v_dck+(v_dck<=step)*(step+1))\n";
    b << "dump fr grains custom 1 " << kFramesDump;
  }
  b << " id x y z " << (c.pkg ? "v_cn" : "c_cn") << "\n";
  b << "dump_modify fr sort id format float %.17g thresh v_dcgo == 1" << (ds < 2.0 * vdt ? "" : " every v_dcnext") << "\n";
  if (spec.halt_pressure > 0 && spec.halt_area > 0) {
    b << "variable F equal 0.5*(v_Fb+v_Ft)\n";
    // A bound on the embedded stop (the interval mean of the sample reaching halt_pressure): the mean over the
    // last halt_every steps at twice the pressure; the reader stops at the embedded rule's sample.
    b << "fix fav all ave/time 1 " << spec.halt_every << ' ' << spec.halt_every << " v_F\n";
    b << "variable Pm equal f_fav/" << fmt(spec.halt_area) << "\n";
    b << "fix halt all halt " << spec.halt_every << " v_Pm >= " << fmt(2.0 * spec.halt_pressure) << " error continue\n";
  }
  b << "run " << spec.steps << "\n";
  add_meta(d, "speed", spec.speed);
  add_meta(d, "sample_travel", spec.sample_travel);
  add_meta(d, "start_contacts", std::to_string(spec.start_contacts));
  finish(c, b.str(), spec.steps, static_cast<int>(std::max<long>(1, spec.steps / 20)));
  return c.deck;
}

void write_deck(const Deck& deck, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create directory " + dir + ": " + ec.message());
  if (!deck.data.empty()) io::write_file_atomic(dir + "/" + kDataFile, deck.data);  // (restart decks have none)
  std::string meta = "# dustcake LAMMPS deck metadata (key value, SI)\n";
  for (const auto& [k, v] : deck.meta) meta += k + " " + v + "\n";
  io::write_file_atomic(dir + "/" + kMetaFile, meta);
  if (!deck.contacts.empty()) io::write_file_atomic(dir + "/" + kContactsFile, deck.contacts);
  io::write_file_atomic(dir + "/" + kInputFile, deck.input);
}

std::map<std::string, std::string> read_meta(const std::string& dir) {
  const std::string text = io::read_file(dir + "/" + kMetaFile);
  std::map<std::string, std::string> m;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto sp = line.find(' ');
    if (sp == std::string::npos) continue;
    m[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return m;
}

aggregate::Aggregate two_grains(const std::string& material, double radius, double gap) {
  require_in_range("--radius", radius, 0.0, 1e-2, "m");
  require_in_range("--gap", gap, 0.0, 1.0, "m");
  aggregate::Aggregate a;
  a.position = {{0, 0, 0}, {0, 0, 2.0 * radius + gap}};
  a.radius = {radius, radius};
  a.material = {0, 0};
  a.materials = {material};
  a.provenance = {{"builder", "two-grains"}, {"gap", fmt(gap)}};
  return a;
}

aggregate::Aggregate chain(const std::string& material, double radius, int n, const MappingOptions& mapping) {
  if (n < 2 || n > 1000000) throw InputError("--chain", std::to_string(n), "2 .. 1000000 grains");
  require_in_range("--radius", radius, 0.0, 1e-2, "m");
  const Material m = find_material(material);
  const double d = 2.0 * radius - contact::pair_properties(m, radius, contact::Geometry::sphere_sphere, mapping.pair).jkr.delta0;
  aggregate::Aggregate a;
  for (int i = 0; i < n; ++i) {
    a.position.push_back({0, 0, i * d});
    a.radius.push_back(radius);
    a.material.push_back(0);
    if (i > 0) a.contacts.emplace_back(i - 1, i);
  }
  a.materials = {material};
  a.provenance = {{"builder", "chain"}, {"n", std::to_string(n)}};
  return a;
}

aggregate::Aggregate cubic_block(const std::string& material, double radius, int nx, int ny, int nz,
                                 const MappingOptions& mapping) {
  const Material m = find_material(material);
  const double d = 2.0 * radius - contact::pair_properties(m, radius, contact::Geometry::sphere_sphere, mapping.pair).jkr.delta0;
  return aggregate::bonded_cubic_block(nx, ny, nz, d, radius, material);
}

}  // namespace dustcake::lammps
