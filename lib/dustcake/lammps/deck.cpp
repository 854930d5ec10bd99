#include "dustcake/lammps/deck.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/format.hpp"

namespace dustcake::lammps {

std::string_view to_string(Experiment e) {
  switch (e) {
    case Experiment::collide: return "collide";
    case Experiment::compress: return "compress";
    case Experiment::wave: return "wave";
  }
  return "?";
}
Experiment parse_experiment(std::string_view s) {
  if (s == "collide") return Experiment::collide;
  if (s == "compress") return Experiment::compress;
  if (s == "wave") return Experiment::wave;
  throw InputError("--experiment", std::string(s), "compress, wave or collide");
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Common {
  Deck deck;
  GranularCoefficients wall;  // valid when has_wall
  bool has_wall = false;
  double period = inf;        // shortest normal period of any pair (incl. wall) [s]
  double skin = 0;
  double r_min = 0, r_max = 0;
  std::ostringstream header, setup;
};

void add_meta(Deck& d, const std::string& k, const std::string& v) { d.meta.emplace_back(k, v); }
void add_meta(Deck& d, const std::string& k, double v) { d.meta.emplace_back(k, fmt(v)); }

// Grains, types, coefficients for every type pair (and the wall), timestep, header and the common setup.
void make_common(Common& c, const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                 const DeckOptions& opt, Experiment exp, bool need_wall) {
  require_in_range("--dt-fraction", opt.dt_fraction, 0.0, 0.2, "", false, true);
  require_in_range("--skin", opt.skin_fraction, 0.0, 1.0, "", false, true);
  Deck& d = c.deck;
  d.experiment = exp;
  d.grains = prepare_grains(agg, materials, opt.touch, opt.mapping);
  const GrainSet& g = d.grains;
  c.r_min = *std::min_element(g.radius.begin(), g.radius.end());
  c.r_max = *std::max_element(g.radius.begin(), g.radius.end());
  const int nt = static_cast<int>(g.types.size());
  double dp_max = 0;
  for (int i = 0; i < nt; ++i)
    for (int j = i; j < nt; ++j) {
      const auto& ti = g.types[i];
      const auto& tj = g.types[j];
      d.coefficients.push_back(map_pair(g.materials[ti.material], ti.radius, g.materials[tj.material], tj.radius, opt.mapping));
      c.period = std::min(c.period, d.coefficients.back().pair.period);
      dp_max = std::max(dp_max, d.coefficients.back().delta_pulloff);
    }
  if (need_wall) {
    const Material wm = opt.wall_material.empty() ? g.materials[g.types[0].material] : find_material(opt.wall_material);
    // One coefficient set for all grains (fix wall/gran has no per-type coefficients): evaluated for type 1.
    c.wall = map_pair(g.materials[g.types[0].material], g.types[0].radius, wm, inf, opt.mapping);
    c.has_wall = true;
    c.period = std::min(c.period, c.wall.pair.period);
    dp_max = std::max(dp_max, c.wall.delta_pulloff);
    if (nt > 1)
      c.wall.warnings.push_back("wall coefficients evaluated for type 1 (r = " + fmt_short(g.types[0].radius) +
                                " m); fix wall/gran takes one set for all types");
  }
  d.timestep = opt.dt_fraction * c.period;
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
  if (c.has_wall) add(c.wall.warnings);
  if (!g.radii_exact) w.push_back("radius-dependent coefficients (k_s, mu_s, mu_roll, k_twist, mu_twist, damping) are "
                                  "evaluated at each type's mean radius");
  d.warnings = w;

  auto& h = c.header;
  h << "# dustcake " << version_string << " (" << git_sha << "): LAMMPS deck, experiment '" << to_string(exp) << "'\n";
  h << "# For LAMMPS 29 Sep 2021 - Update 2 (Debian lmp; GRANULAR package, pair_style granular). Run: lmp -in "
    << kInputFile << "  or  mpirun -np N lmp -in " << kInputFile << "\n";
  if (!opt.command_line.empty()) h << "# Command: " << opt.command_line << "\n";
  h << "# Grains: " << g.position.size() << ", types: " << nt << ", contacts: " << g.bonds.size();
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
  if (c.has_wall) h << mapping_comment(c.wall, "walls (flat, type 1 grain)");
  h << "#\n# WARNINGS (what cannot be carried over from dustcake's model):\n";
  for (const auto& s : w) h << "#   - " << s << "\n";
  h << "#\n# Traps of this LAMMPS version handled here: (1) pair_coeff * * plus explicit i j for every type pair;\n"
       "# (2) touching pairs written at R_i + R_j - delta0; (3) no compute pair/local; (4) no limit_damping;\n"
       "# (5) no /omp /gpu /kk suffix; (6) contact history is not in the data file: contacts start unstretched;\n"
       "# (7) x_gamma_t = 0; (8) skin = " << fmt_short(c.skin) << " m >> delta_p, neigh_modify every 1 check yes;\n"
       "# (9) newton off with comm_style tiled and balance rcb.\n";
  h << "# Timestep " << fmt_short(d.timestep) << " s = " << fmt_short(opt.dt_fraction) << " x shortest normal period "
    << fmt_short(c.period) << " s.\n\n";

  auto& s = c.setup;
  s << "units si\natom_style sphere\natom_modify map array\ndimension 3\nboundary m m m\nnewton off\n"
       "comm_style tiled\ncomm_modify vel yes\n";
  s << "read_data " << kDataFile << "\n";
  s << "balance 1.1 rcb\n\n";
  s << "pair_style granular\n";
  s << "pair_coeff * * " << d.coefficients[0].coefficient_args() << "\n";
  k = 0;
  for (int i = 0; i < nt; ++i)
    for (int j = i; j < nt; ++j) s << "pair_coeff " << i + 1 << ' ' << j + 1 << ' ' << d.coefficients[k++].coefficient_args() << "\n";
  s << "\nneighbor " << fmt(c.skin) << " bin\nneigh_modify delay 0 every 1 check yes\n";
  s << "fix integrate all nve/sphere\n";
  s << "timestep " << fmt(d.timestep) << "\n";
  s << "thermo_style custom step time atoms ke\nthermo_modify norm no\n";

  add_meta(d, "experiment", std::string(to_string(exp)));
  add_meta(d, "n_grains", std::to_string(g.position.size()));
  add_meta(d, "timestep", d.timestep);
  add_meta(d, "period", c.period);
}

std::string data_comment(const Common& c) {
  return "LAMMPS data file written by dustcake " + std::string(version_string) + " (" + git_sha +
         "): units si, atom_style sphere, experiment " + std::string(to_string(c.deck.experiment));
}

void finish(Common& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::string& body, long steps,
            int thermo_every) {
  Deck& d = c.deck;
  d.steps = steps;
  d.data = data_file_text(d.grains, lo, hi, data_comment(c));
  std::ostringstream in;
  in << c.header.str() << c.setup.str() << "thermo " << std::max(1, thermo_every) << "\n\n" << body;
  d.input = in.str();
  add_meta(d, "steps", std::to_string(steps));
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
  make_common(c, agg, materials, opt, Experiment::collide, wall);
  Deck& d = c.deck;
  const GrainSet& g = d.grains;
  std::ostringstream b;
  const int every = spec.output_every > 0 ? spec.output_every : std::max(1, static_cast<int>(std::lround(c.period / d.timestep / 10)));
  Eigen::Vector3d lo = g.lo, hi = g.hi;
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
    add_meta(d, "target", "pair");
    add_meta(d, "radius_sum", rs);
    add_meta(d, "delta_pulloff", d.coefficients[d.coefficients.size() == 1 ? 0 : 1].delta_pulloff);
    add_meta(d, "delta0", rs - equilibrium_distance(g, 0, 1, opt.mapping));
  } else {
    const double gap = spec.wall_gap > 0 ? spec.wall_gap : 0.01 * c.r_min;
    const double zw = g.lo.z() - gap;
    lo.z() = zw - gap;
    approach = gap / spec.velocity;
    b << "# Aggregate onto a flat wall at z = " << fmt_short(zw) << " m at " << fmt_short(spec.velocity) << " m/s\n";
    b << "fix wall all wall/gran granular " << c.wall.coefficient_args() << " zplane " << fmt(zw) << " NULL\n";
    b << "velocity all set 0 0 " << fmt(-spec.velocity) << " units box\n";
    b << "variable zb atom z-radius\ncompute zb all reduce min v_zb\n";
    b << "variable sep equal c_zb-" << fmt(zw) << "\n";
    b << "variable vn equal vcm(all,z)\nvariable fn equal fcm(all,z)\n";
    add_meta(d, "target", "wall");
    add_meta(d, "z_wall", zw);
    add_meta(d, "delta_pulloff", c.wall.delta_pulloff);
    add_meta(d, "delta0", c.wall.pair.jkr.delta0);
  }
  const double duration = spec.duration > 0 ? spec.duration : 2.0 * approach + 40.0 * c.period;
  const long steps = steps_for(duration, d.timestep);
  b << "fix out all print " << every << " \"$(step) $(time) $(v_sep) $(v_vn) $(v_fn)\" file " << kCollideOut
    << " screen no title \"# step time sep v_n f_n\"\n";
  b << "run " << steps << "\n";
  add_meta(d, "v_in", spec.velocity);
  add_meta(d, "output_every", std::to_string(every));
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(2.0 * c.r_max);
  finish(c, lo - pad, hi + pad, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

Deck build_compress_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                         const CompressSpec& spec, const DeckOptions& opt) {
  require_in_range("--speed", spec.speed, 0.0, 1e3, "m/s");
  require_in_range("--strain", spec.strain, 0.0, 1.0);
  if (spec.output_every < 1) throw InputError("--output-every", std::to_string(spec.output_every), ">= 1");
  Common c;
  make_common(c, agg, materials, opt, Experiment::compress, true);
  Deck& d = c.deck;
  const GrainSet& g = d.grains;
  // Bottom wall at the equilibrium overlap of the lowest grain(s); piston just above the highest grain
  // (walls form a contact already at r = R, unlike grain pairs; probed in tests/lammps/).
  const double zb = g.lo.z() + c.wall.pair.jkr.delta0;
  const double zt = g.hi.z() + 1e-3 * c.r_min;
  const double height = zt - zb;
  const double area = (g.hi.x() - g.lo.x()) * (g.hi.y() - g.lo.y());
  const long steps = steps_for(spec.strain * height / spec.speed, d.timestep);
  std::ostringstream b;
  b << "# Uniaxial compression: fixed flat wall at z = " << fmt_short(zb) << " m, piston from z = " << fmt_short(zt)
    << " m moving down at " << fmt_short(spec.speed) << " m/s for " << fmt_short(spec.strain) << " of the height\n";
  b << "variable dzp equal " << fmt(-spec.speed) << "*time\n";
  b << "region piston plane 0 0 " << fmt(zt) << " 0 0 -1 side in units box move NULL NULL v_dzp\n";
  b << "fix bottom all wall/gran granular " << c.wall.coefficient_args() << " zplane " << fmt(zb) << " NULL contacts\n";
  b << "fix top all wall/gran/region granular " << c.wall.coefficient_args() << " region piston contacts\n";
  b << "fix bal all balance 1000 1.1 rcb\n";
  b << "compute fb all reduce sum f_bottom[4]\ncompute ft all reduce sum f_top[4]\n";
  b << "compute nb all reduce sum f_bottom[1]\ncompute nt all reduce sum f_top[1]\n";
  b << "variable zp equal " << fmt(zt) << "+v_dzp\n";
  // Wall forces on the grains: bottom pushes +z, piston pushes -z; F_bottom, F_top reported as compressive > 0.
  b << "fix out all print " << spec.output_every << " \"$(step) $(time) " << fmt(zb)
    << " $(v_zp) $(c_fb) $(-c_ft) $(c_nb) $(c_nt)\" file " << kCompressOut
    << " screen no title \"# step time z_bottom z_top F_bottom F_top n_bottom n_top\"\n";
  b << "run " << steps << "\n";
  add_meta(d, "speed", spec.speed);
  add_meta(d, "strain", spec.strain);
  add_meta(d, "z_bottom", zb);
  add_meta(d, "z_top0", zt);
  add_meta(d, "area", area);
  add_meta(d, "output_every", std::to_string(spec.output_every));
  Eigen::Vector3d lo = g.lo, hi = g.hi;
  lo.z() = zb;
  hi.z() = zt;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(2.0 * c.r_max);
  finish(c, lo - pad, hi + pad, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

Deck build_wave_deck(const aggregate::Aggregate& agg, const std::vector<Material>& materials, const WaveSpec& spec,
                     const DeckOptions& opt) {
  require_in_range("--threshold", spec.threshold, 0.0, 100.0);
  Common c;
  make_common(c, agg, materials, opt, Experiment::wave, false);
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
  b << "variable zlow atom z-radius<" << fmt(z_push) << "\ngroup pushed variable zlow\n";
  b << "fix push pushed addforce 0 0 " << fmt(F) << "\n";
  b << "compute d all displace/atom\n";
  b << "dump w all custom " << every << ' ' << kWaveDump << " id z c_d[3] c_d[4]\n";
  b << "dump_modify w sort id format float %.17g\n";
  b << "run " << steps << "\n";
  add_meta(d, "push_force", F);
  add_meta(d, "z_push", z_push);
  add_meta(d, "z_min", g.lo.z());
  add_meta(d, "threshold_m", spec.threshold * p11.jkr.delta0);
  add_meta(d, "chain_sound_speed", c_chain);
  add_meta(d, "dump_every", std::to_string(every));
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(2.0 * c.r_max);
  finish(c, g.lo - pad, g.hi + pad, b.str(), steps, static_cast<int>(steps / 20));
  return c.deck;
}

void write_deck(const Deck& deck, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create directory " + dir + ": " + ec.message());
  io::write_file_atomic(dir + "/" + kDataFile, deck.data);
  std::string meta = "# dustcake LAMMPS deck metadata (key value, SI)\n";
  for (const auto& [k, v] : deck.meta) meta += k + " " + v + "\n";
  io::write_file_atomic(dir + "/" + kMetaFile, meta);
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
  if (nx < 1 || ny < 1 || nz < 1 || static_cast<long>(nx) * ny * nz > 10000000L)
    throw InputError("block size", std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz),
                     "1 .. 1e7 grains");
  const Material m = find_material(material);
  const double d = 2.0 * radius - contact::pair_properties(m, radius, contact::Geometry::sphere_sphere, mapping.pair).jkr.delta0;
  aggregate::Aggregate a;
  auto idx = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        a.position.push_back({i * d, j * d, k * d});
        a.radius.push_back(radius);
        a.material.push_back(0);
        if (i > 0) a.contacts.emplace_back(idx(i - 1, j, k), idx(i, j, k));
        if (j > 0) a.contacts.emplace_back(idx(i, j - 1, k), idx(i, j, k));
        if (k > 0) a.contacts.emplace_back(idx(i, j, k - 1), idx(i, j, k));
      }
  a.materials = {material};
  a.provenance = {{"builder", "cubic-block"}};
  return a;
}

}  // namespace dustcake::lammps
