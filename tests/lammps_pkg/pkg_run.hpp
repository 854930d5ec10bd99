#pragma once
// Side-by-side runs of the embedded engine and LAMMPS with the DUSTCAKE package (`pair_style dustcake`,
// build/lammps/lmp from scripts/build-lammps.sh) on the same grains, the same time step and the same number
// of steps. One description (PkgSetup) gives both: the engine System and the LAMMPS deck (positions, radii,
// masses, velocities and spins written at full precision; prescribed grains moved by fix nve/noforce,
// x += dt v as in the engine; external forces by fix addforce). Both are recorded every step: per grain
// x, v, omega, force, torque, and the engine's dissipation channels / LAMMPS's `compute pair dustcake`.
// Tests skip with a message when the package binary is absent.
#include <doctest/doctest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/format.hpp"
#include "dustcake/lammps/output.hpp"
#include "dustcake/lammps/runner.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::test {

/// The package's lmp: $DUSTCAKE_PKG_LMP, else build/lammps/lmp of the source tree; nothing when absent.
/// (Defined in pkg_lmp.cpp, the one file of these tests that needs the source tree's path.)
std::optional<std::string> pkg_lmp();

struct PkgGrain {
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  double r = 0.6e-6;
  bool prescribed = false;                              ///< PD08 wall grain: moves at v, no rotation
  Eigen::Vector3d fext = Eigen::Vector3d::Zero();       ///< constant external force [N]
};

/// A flat wall of the engine (nbody::Wall) = fix wall/dustcake; material: the grains' unless named.
struct PkgWall {
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitX(), velocity = Eigen::Vector3d::Zero();
};

struct PkgSetup {
  std::string name = "pkg";
  std::vector<PkgGrain> grains;
  std::vector<PkgWall> walls;
  Material material = find_material("silica-pd08");
  nbody::ModelConfig model;          ///< dustcake's default model unless changed
  double dt = 0;                     ///< [s]
  double skin = 0;                   ///< neighbour skin, both engines [m]
  long steps = 0;
  int every = 1;                     ///< record every this many steps (both engines)
  int ranks = 1;
  bool newton = true;
  bool periodic = false;             ///< periodic box [box_lo, box_hi) in x, y, z (both engines)
  Eigen::Vector3d box_lo = Eigen::Vector3d::Zero(), box_hi = Eigen::Vector3d::Zero();
  std::string lammps_extra;          ///< commands inserted before `run` (e.g. a restart round trip)
  std::string run_command;           ///< replaces "run <steps>" when set
};

/// Record (every PkgSetup::every steps, from step 0) of one engine: [step][grain] x, v, omega, F, T (0..14), JKR contacts of the grain (15),
/// contacts it formed and that broke (16, 17; LAMMPS's per-atom output only, NaN for the engine);
/// tallies [step][channel].
struct PkgTrace {
  std::vector<std::vector<std::array<double, 18>>> atoms;
  /// pvector order of pair dustcake: U_n, U_r, U_s, U_t, then the dissipated onset, breaking, rolling,
  /// sliding, twisting, asperity, damping, event [J], onsets, ruptures, clamped, contacts.
  std::vector<std::array<double, 16>> tallies;
  std::vector<std::vector<double>> wall_force;  ///< [step][3 * wall + k]: force of the grains on the wall [N]
};

inline std::string pair_style_args(const nbody::ModelConfig& m) {
  return "normal " + m[nbody::Kind::normal] + " damping " + m[nbody::Kind::damping] + " rolling " + m[nbody::Kind::rolling] + " sliding " + m[nbody::Kind::sliding] +
         " twisting " + m[nbody::Kind::twisting] + " asperity " + m[nbody::Kind::asperity];
}

/// compute pair dustcake, a dump of every grain every step (traj<tag>.dump) and a print of the pair's
/// vector every step (tallies<tag>.out), as run_pkg_lmp reads them.
inline std::string output_commands(const std::string& tag = "", int nwalls = 0, int every = 1) {
  std::ostringstream in;
  in << "compute p all pair dustcake\n"
     << "dump d all custom " << every << " traj" << tag << ".dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz "
        "f_DUSTCAKE_EVENTS[1] f_DUSTCAKE_EVENTS[2] f_DUSTCAKE_EVENTS[3]\n"
     << "dump_modify d format float %.20g sort id\n";
  in << "fix pr all print " << every << " \"$(step)";
  for (int k = 1; k <= 16; ++k) in << " $(c_p[" << k << "])";
  for (int w = 1; w <= nwalls; ++w)
    for (int k = 1; k <= 3; ++k) in << " $(f_wall" << w << "[" << k << "])";
  in << "\" file tallies" << tag << ".out screen no title \"# step U_n U_r U_s U_t onset breaking rolling sliding twisting "
        "asperity damping event onsets ruptures clamped contacts";
  for (int w = 1; w <= nwalls; ++w) in << " Fx" << w << " Fy" << w << " Fz" << w;
  in << "\"\n";
  return in.str();
}

/// The deck of one set-up; its output files carry `tag` (traj<tag>.dump, tallies<tag>.out).
inline std::string pkg_deck(const PkgSetup& s, const std::string& tag = "") {
  using lammps::fmt;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& g : s.grains) {
    lo = lo.cwiseMin(g.x - Eigen::Vector3d::Constant(20 * g.r));
    hi = hi.cwiseMax(g.x + Eigen::Vector3d::Constant(20 * g.r));
  }
  std::ostringstream in;
  if (s.periodic) {
    lo = s.box_lo;
    hi = s.box_hi;
  }
  in << "units si\natom_style sphere\natom_modify map array sort 0 0\nboundary " << (s.periodic ? "p p p" : "f f f") << "\n"
     << "newton " << (s.newton ? "on" : "off") << "\ncomm_modify vel yes\n"
     << "region box block " << fmt(lo.x()) << " " << fmt(hi.x()) << " " << fmt(lo.y()) << " " << fmt(hi.y()) << " "
     << fmt(lo.z()) << " " << fmt(hi.z()) << " units box\ncreate_box 1 box\n";
  bool any_prescribed = false;
  for (const auto& g : s.grains)
    in << "create_atoms 1 single " << fmt(g.x.x()) << " " << fmt(g.x.y()) << " " << fmt(g.x.z()) << " units box\n";
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    const auto& g = s.grains[k];
    const int id = static_cast<int>(k) + 1;
    in << "set atom " << id << " diameter " << fmt(2 * g.r) << " mass "
       << fmt(contact::sphere_mass(g.r, s.material.density)) << " vx " << fmt(g.v.x()) << " vy " << fmt(g.v.y())
       << " vz " << fmt(g.v.z()) << " omega " << fmt(g.w.x()) << " " << fmt(g.w.y()) << " " << fmt(g.w.z()) << "\n";
    if (g.prescribed) any_prescribed = true;
  }
  std::string pres, free_ids;
  for (std::size_t k = 0; k < s.grains.size(); ++k) (s.grains[k].prescribed ? pres : free_ids) += " " + std::to_string(k + 1);
  if (any_prescribed) in << "group walls id" << pres << "\n";
  in << (free_ids.empty() ? std::string("group free empty") : "group free id" + free_ids) << "\n";
  in << "pair_style dustcake " << pair_style_args(s.model)
     << " twisting_modulus " << contact::to_string(s.model.pair_options.twisting_modulus)
     << " rolling_critical " << contact::to_string(s.model.pair_options.rolling_critical)
     << " damping_decay " << fmt(s.model.damping_decay) << " damping_periods " << fmt(s.model.damping_periods)
     << (any_prescribed ? " prescribed walls" : "") << "\n";
  in << "pair_coeff * * " << s.material.name << " asperity_epsilon " << fmt(s.material.asperity_epsilon)
     << " xi_crit " << fmt(s.material.xi_crit) << "\n";
  in << "neighbor " << fmt(s.skin) << " bin\nneigh_modify delay 0 every 1 check yes\ntimestep " << fmt(s.dt) << "\n";
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const auto& W = s.walls[w];
    in << "fix wall" << w + 1 << " all wall/dustcake point " << fmt(W.point.x()) << " " << fmt(W.point.y()) << " "
       << fmt(W.point.z()) << " normal " << fmt(W.normal.x()) << " " << fmt(W.normal.y()) << " " << fmt(W.normal.z())
       << " velocity " << fmt(W.velocity.x()) << " " << fmt(W.velocity.y()) << " " << fmt(W.velocity.z())
       << " material " << s.material.name << "\n";
  }
  in << "fix nve free nve/sphere\n";
  if (any_prescribed) in << "fix walls walls nve/noforce\n";
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    const auto& g = s.grains[k];
    if (g.fext.squaredNorm() == 0.0) continue;
    in << "group g" << k + 1 << " id " << k + 1 << "\nfix ext" << k + 1 << " g" << k + 1 << " addforce "
       << fmt(g.fext.x()) << " " << fmt(g.fext.y()) << " " << fmt(g.fext.z()) << "\n";
  }
  in << output_commands(tag, static_cast<int>(s.walls.size()), s.every);
  in << "thermo 0\n" << s.lammps_extra;
  in << (s.run_command.empty() ? "run " + std::to_string(s.steps) : s.run_command) << "\n";
  return in.str();
}

/// The frames of a `dump custom` (sorted by id), one per time step: a step written twice (at the end of one
/// run and at the set-up of the next) is kept once, the later frame.
inline std::vector<std::vector<std::array<double, 18>>> read_dump(const std::string& path, std::size_t natoms) {
  std::ifstream f(path);
  if (!f) throw Error("cannot read " + path);
  std::vector<std::vector<std::array<double, 18>>> frames;
  std::vector<long> steps;
  std::string line;
  long step = -1;
  while (std::getline(f, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      std::getline(f, line);
      step = std::stol(line);
      continue;
    }
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    std::vector<std::array<double, 18>> fr(natoms);
    for (std::size_t k = 0; k < natoms; ++k) {
      std::getline(f, line);
      std::istringstream is(line);
      int id;
      is >> id;
      for (auto& v : fr[id - 1]) is >> v;
    }
    if (!steps.empty() && steps.back() == step) {
      frames.back() = fr;
    } else {
      frames.push_back(fr);
      steps.push_back(step);
    }
  }
  return frames;
}

/// The rows of the tallies print file, one per step (a step printed twice is kept once, the later row);
/// columns after the 16 of the pair (wall forces) go to `extra`.
inline std::vector<std::array<double, 16>> read_tallies(const std::string& path,
                                                        std::vector<std::vector<double>>* extra = nullptr) {
  const auto tab = lammps::read_print_file(path);
  std::vector<std::array<double, 16>> out;
  double last_step = -1;
  for (const auto& row : tab.rows) {
    std::array<double, 16> a{};
    for (int c = 0; c < 16; ++c) a[c] = row[c + 1];
    std::vector<double> rest(row.begin() + 17, row.end());
    const bool again = !out.empty() && row[0] == last_step;
    if (again) out.back() = a;
    else out.push_back(a);
    if (extra) {
      if (again) extra->back() = rest;
      else extra->push_back(rest);
    }
    last_step = row[0];
  }
  return out;
}

/// Runs the decks of `setups` one after the other in one lmp process (separated by `clear`: one MPI start-up
/// for all), the trace of every step (0 .. steps) of each. All set-ups must use the same rank count.
inline std::vector<PkgTrace> run_pkg_lmp_many(const std::vector<PkgSetup>& setups, const std::string& lmp) {
  REQUIRE(!setups.empty());
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dustcake-pkg-" + std::to_string(::getpid()) + "-" + setups.front().name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string deck;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    if (k > 0) deck += "clear\n";
    deck += pkg_deck(setups[k], setups.size() > 1 ? "_" + std::to_string(k) : "");
  }
  io::write_file_atomic((dir / "in.pkg").string(), deck);
  lammps::RunOptions ro;
  ro.lmp = lmp;
  ro.ranks = setups.front().ranks;
  lammps::run_lammps(dir.string(), ro, "in.pkg");
  std::vector<PkgTrace> out;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    const std::string tag = setups.size() > 1 ? "_" + std::to_string(k) : "";
    PkgTrace t;
    t.atoms = read_dump((dir / ("traj" + tag + ".dump")).string(), setups[k].grains.size());
    t.tallies = read_tallies((dir / ("tallies" + tag + ".out")).string(), &t.wall_force);
    out.push_back(std::move(t));
  }
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
  return out;
}

/// Runs the deck of `s` with the package's lmp; the trace of every step (0 .. steps).
inline PkgTrace run_pkg_lmp(const PkgSetup& s, const std::string& lmp) { return run_pkg_lmp_many({s}, lmp).front(); }

/// The engine on the same set-up.
inline nbody::System make_engine(const PkgSetup& s) {
  aggregate::Aggregate agg;
  for (const auto& g : s.grains) {
    agg.position.push_back(g.x);
    agg.radius.push_back(g.r);
    agg.material.push_back(0);
  }
  agg.materials = {s.material.name};
  if (s.periodic) {
    agg.box_lo = s.box_lo;
    agg.box_hi = s.box_hi;
    agg.periodic = {true, true, true};
  }
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt = s.dt;
  opt.skin = s.skin;
  nbody::System sys(agg, {s.material}, opt);
  for (const auto& W : s.walls) {
    nbody::Wall w;
    w.point0 = W.point;
    w.normal = W.normal;
    w.velocity = W.velocity;
    w.material = 0;
    sys.add_wall(w);
  }
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    const auto& g = s.grains[k];
    const int i = static_cast<int>(k);
    if (g.prescribed) {
      sys.set_prescribed(i, g.v);
    } else {
      sys.set_velocity(i, g.v);
      sys.set_angular_velocity(i, g.w);
    }
    if (g.fext.squaredNorm() > 0.0) sys.set_external_force(i, g.fext);
  }
  sys.refresh_forces();
  return sys;
}

inline void record(const nbody::System& sys, PkgTrace& t) {
  std::vector<std::array<double, 18>> fr(sys.size());
  for (std::size_t i = 0; i < sys.size(); ++i) {
    const Eigen::Vector3d* q[5] = {&sys.positions()[i], &sys.velocities()[i], &sys.angular_velocities()[i],
                                   &sys.forces()[i], &sys.torques()[i]};
    for (int a = 0; a < 5; ++a)
      for (int k = 0; k < 3; ++k) fr[i][3 * a + k] = (*q[a])[k];
    fr[i][15] = 0;
    fr[i][16] = fr[i][17] = std::nan("");
  }
  for (const auto& c : sys.contacts()) {
    fr[c.i][15] += 1;
    if (!c.wall()) fr[c.j][15] += 1;
  }
  t.atoms.push_back(fr);
  const auto E = sys.energies();
  const auto& D = E.dissipated;
  t.tallies.push_back({E.normal_elastic, E.rolling_elastic, E.sliding_elastic, E.twisting_elastic, D.onset,
                       D.breaking, D.rolling, D.sliding, D.twisting, D.asperity, D.damping, D.event,
                       static_cast<double>(sys.events().onsets), static_cast<double>(sys.events().ruptures),
                       static_cast<double>(sys.events().clamped), static_cast<double>(sys.contacts().size())});
  std::vector<double> wf;
  for (const auto& W : sys.walls())
    for (int k = 0; k < 3; ++k) wf.push_back(W.force[k]);
  t.wall_force.push_back(wf);
}

inline PkgTrace run_engine_trace(const PkgSetup& s) {
  auto sys = make_engine(s);
  PkgTrace t;
  record(sys, t);
  for (long k = 1; k <= s.steps; ++k) {
    sys.step();
    if (k % s.every == 0) record(sys, t);
  }
  return t;
}

/// Largest difference between the traces, per quantity, relative to that quantity's largest magnitude in
/// the engine's trace: x (relative to `length`, e.g. delta0, since positions themselves are ~ r), v, omega,
/// F, T; and the tallies relative to their own largest magnitude (counts: exact).
struct TraceDiff {
  double x = 0, v = 0, w = 0, F = 0, T = 0;
  long contact_count_mismatch = 0;  ///< (step, grain) with another number of contacts
  double wall_force = 0;            ///< relative to the largest wall force component
  double tally[16] = {};
  long steps_compared = 0;
  double worst() const { return std::max({x, v, w, F, T, wall_force}); }
};

inline TraceDiff compare(const PkgTrace& L, const PkgTrace& E, double length, bool skip_prescribed_forces = false,
                         const std::vector<PkgGrain>* grains = nullptr, const Eigen::Vector3d& period = Eigen::Vector3d::Zero()) {
  TraceDiff d;
  REQUIRE(L.atoms.size() == E.atoms.size());
  REQUIRE(L.tallies.size() == E.tallies.size());
  double scale[5] = {length, 0, 0, 0, 0};
  for (const auto& fr : E.atoms)
    for (std::size_t i = 0; i < fr.size(); ++i)
      for (int a = 1; a < 5; ++a)
        for (int k = 0; k < 3; ++k) scale[a] = std::max(scale[a], std::abs(fr[i][3 * a + k]));
  double* out[5] = {&d.x, &d.v, &d.w, &d.F, &d.T};
  for (std::size_t s = 0; s < E.atoms.size(); ++s) {
    for (std::size_t i = 0; i < E.atoms[s].size(); ++i) {
      const bool pres = grains && (*grains)[i].prescribed;
      for (int a = 0; a < 5; ++a) {
        if (a >= 3 && pres && skip_prescribed_forces) continue;
        if (!(scale[a] > 0)) continue;
        for (int k = 0; k < 3; ++k) {
          double diff = L.atoms[s][i][3 * a + k] - E.atoms[s][i][3 * a + k];
          if (a == 0 && period[k] > 0) diff -= period[k] * std::round(diff / period[k]);  // LAMMPS wraps at rebuilds
          *out[a] = std::max(*out[a], std::abs(diff) / scale[a]);
        }
      }
      if (L.atoms[s][i][15] != E.atoms[s][i][15]) ++d.contact_count_mismatch;
    }
    ++d.steps_compared;
  }
  {
    double sc = 0;
    for (const auto& row : E.wall_force)
      for (double v : row) sc = std::max(sc, std::abs(v));
    REQUIRE(L.wall_force.size() == E.wall_force.size());
    for (std::size_t s = 0; s < E.wall_force.size(); ++s) {
      REQUIRE(L.wall_force[s].size() == E.wall_force[s].size());
      for (std::size_t k = 0; k < E.wall_force[s].size(); ++k)
        if (sc > 0) d.wall_force = std::max(d.wall_force, std::abs(L.wall_force[s][k] - E.wall_force[s][k]) / sc);
    }
  }
  for (int c = 0; c < 16; ++c) {
    double sc = 0;
    for (const auto& t : E.tallies) sc = std::max(sc, std::abs(t[c]));
    for (std::size_t s = 0; s < E.tallies.size(); ++s) {
      const double diff = std::abs(L.tallies[s][c] - E.tallies[s][c]);
      d.tally[c] = std::max(d.tally[c], sc > 0 ? diff / sc : diff);
    }
  }
  return d;
}

}  // namespace dustcake::test

/// Skips the rest of a test case (with a message) when build/lammps/lmp (scripts/build-lammps.sh) is absent.
#define DUSTCAKE_REQUIRE_PKG_LMP(var)                                                                     \
  const auto var##_opt = ::dustcake::test::pkg_lmp();                                                     \
  if (!var##_opt) {                                                                                        \
    MESSAGE("build/lammps/lmp (LAMMPS with the DUSTCAKE package, scripts/build-lammps.sh) not found: skipped"); \
    return;                                                                                                \
  }                                                                                                        \
  const std::string var = *var##_opt
