#include "dustcake/lammps/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/impact_rule.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/format.hpp"
#include "dustcake/lammps/output.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::lammps {

ModelMapping map_model(const nbody::ModelConfig& c) {
  ModelMapping m;
  m.mapping.pair = c.pair_options;
  m.mapping.damping_decay = c.damping_decay;
  m.mapping.damping_periods = c.damping_periods;
  m.runs = c;
  for (nbody::Kind k : nbody::kKinds) {
    const auto& row = nbody::registry_entry(k, c[k]);
    const std::string option = "--" + std::string(nbody::to_string(k)) + " " + c[k];
    switch (row.lammps.status) {
      case nbody::LammpsForm::Status::same: break;
      case nbody::LammpsForm::Status::substituted:
        m.substituted.push_back(option + ": " + row.lammps.note + ": " + row.lammps.keyword);
        m.runs[k] = row.lammps.keyword;
        break;
      case nbody::LammpsForm::Status::none:
        m.refused.push_back(option);
        m.refused_kinds.push_back({k, row.lammps.note});
        m.runs[k] = "none";
        break;
    }
  }
  // The LAMMPS option enums are named after the engine keywords LAMMPS runs.
  if (registry_entry(nbody::Kind::damping, m.runs[nbody::Kind::damping]).lammps.status == nbody::LammpsForm::Status::same)
    m.mapping.damping = parse_damping(m.runs[nbody::Kind::damping]);
  if (registry_entry(nbody::Kind::twisting, m.runs[nbody::Kind::twisting]).lammps.status == nbody::LammpsForm::Status::same)
    m.mapping.twisting = parse_twisting(m.runs[nbody::Kind::twisting]);
  return m;
}

std::string dustcake_style_args(const nbody::ModelConfig& c) {
  std::string a;
  for (nbody::Kind k : nbody::kKinds) a += std::string(a.empty() ? "" : " ") + std::string(nbody::to_string(k)) + " " + c[k];
  a += " twisting_modulus " + std::string(contact::to_string(c.pair_options.twisting_modulus));
  a += " rolling_critical " + std::string(contact::to_string(c.pair_options.rolling_critical));
  a += " hertz_prefactor " + std::string(contact::to_string(c.pair_options.hertz_prefactor));
  a += " damping_decay " + fmt(c.damping_decay) + " damping_periods " + fmt(c.damping_periods);
  return a;
}

bool maps_exactly(const nbody::ModelConfig& cfg) {
  const ModelMapping m = map_model(cfg);
  return m.substituted.empty() && m.refused.empty();
}

DeckOptions deck_options(const nbody::ModelConfig& cfg, double dt_fraction, bool strict, const std::string& command_line,
                         bool package) {
  if (package) {
    DeckOptions d;
    d.mapping.pair = cfg.pair_options;
    d.mapping.damping_decay = cfg.damping_decay;
    d.mapping.damping_periods = cfg.damping_periods;
    d.dt_fraction = dt_fraction;
    d.command_line = command_line;
    d.dustcake_style = dustcake_style_args(cfg);
    return d;
  }
  const ModelMapping mm = map_model(cfg);
  if (strict && !mm.refused.empty())
    throw InputError(mm.refused.front().substr(0, mm.refused.front().find(' ')),
                     mm.refused.front().substr(mm.refused.front().find(' ') + 1),
                     "a sub-model LAMMPS pair_style granular (29 Sep 2021) has, with --engine lammps (" +
                         mm.refused_kinds.front().why + ")");
  DeckOptions d;
  d.mapping = mm.mapping;
  d.dt_fraction = dt_fraction;
  d.command_line = command_line;
  return d;
}

namespace {

std::vector<Material> resolve_materials(const aggregate::Aggregate& agg) {
  std::vector<Material> mats;
  for (const auto& name : agg.materials) mats.push_back(find_material(name));
  if (mats.empty()) throw InputError("aggregate materials", "none", "at least one material name");
  return mats;
}

// The commands of a deck: its lines without comments and blank lines (the header records versions and the
// command line, which may differ between the run made elsewhere and the parse).
std::string deck_commands(const std::string& input) {
  std::istringstream is(input);
  std::string line, out;
  while (std::getline(is, line)) {
    const auto h = line.find('#');
    if (h != std::string::npos) line.erase(h);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) out += line + "\n";
  }
  return out;
}

void run_deck(const Deck& deck, const std::string& dir, const RunOptions& ro) {
  if (!ro.parse_only) {
    write_deck(deck, dir);
    run_lammps(dir, ro);
    return;
  }
  // A run made elsewhere: the deck in dir must be the one this plan writes (so the parse reads the right run):
  // the same commands and the same data file (grains, types, box; its first line is a comment).
  auto read = [&](const char* name) {
    try {
      return io::read_file(dir + "/" + name);
    } catch (const IoError&) {
      throw IoError("--parse-only: no LAMMPS deck " + dir + "/" + name + " (run the deck there first)");
    }
  };
  auto differ = [&](const std::string& a, const std::string& b, const char* name) {
    if (a == b) return;
    std::size_t k = 0;
    while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
    const auto line_of = [](const std::string& s, std::size_t at) {
      const auto from = at == 0 ? std::string::npos : s.rfind('\n', at - 1);
      const auto start = from == std::string::npos ? 0 : from + 1;
      return s.substr(start, s.find('\n', start) - start);
    };
    throw InputError("--parse-only " + dir, std::string("a deck written for other inputs (") + name + " differs at '" +
                                                line_of(a, k) + "')",
                     "the deck this command writes with the same options (expected '" + line_of(b, k) + "')");
  };
  differ(deck_commands(read(kInputFile)), deck_commands(deck.input), kInputFile);
  const auto body = [](const std::string& s) { return s.substr(std::min(s.size(), s.find('\n'))); };
  if (!deck.data.empty()) differ(body(read(kDataFile)), body(deck.data), kDataFile);  // (restart decks have none)
}

// Total steps run, from the "Loop time of X on N procs for M steps" lines of the screen output.
long loop_steps(const std::string& dir) {
  std::string text;
  try {
    text = io::read_file(dir + "/" + kScreenFile);
  } catch (const IoError&) {
    return 0;
  }
  long total = 0;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    const auto p = line.find(" procs for ");
    if (line.rfind("Loop time of", 0) == 0 && p != std::string::npos) total += std::atol(line.c_str() + p + 11);
  }
  return total;
}

}  // namespace

std::string fresh_deck_dir(const std::string& beside_path, const std::string& stem) {
  namespace fs = std::filesystem;
  fs::path parent = fs::path(beside_path).parent_path();
  if (parent.empty()) parent = ".";
  std::string tmpl = (parent / (stem + "-lammps-XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw IoError("cannot create a LAMMPS deck directory " + tmpl);
  return buf.data();
}

// ------------------------------------------------------------------------------------------- collisions
void check_collision(const experiments::CollideSetup& s, bool package) {
  if (package) {  // pair_style dustcake: every target and impact of the engine (run_impact)
    if (!s.resolve_events)
      throw InputError("--no-event-resolution", "set",
                       "not with --engine lammps (pair_style dustcake resolves contact formation and rupture inside "
                       "the step, the engine's default; the plain scheme is the embedded engine's only)");
    if (s.target == experiments::Target::flat) {
      // fix wall/dustcake takes its material by name: the built-in's values, where pair_coeff carries the grain's.
      const Material named = find_material(s.material.name);
      if (named.asperity_epsilon != s.material.asperity_epsilon)
        throw InputError("--asperity-epsilon", fmt_short(s.material.asperity_epsilon) + " J/m^2",
                         "the material's own " + fmt_short(named.asperity_epsilon) + " J/m^2 with --target flat and "
                         "--engine lammps (fix wall/dustcake takes the wall's material by name)");
      if (named.xi_crit != s.material.xi_crit)
        throw InputError("xi_crit", fmt_short(s.material.xi_crit) + " m",
                         "the material's own " + fmt_short(named.xi_crit) + " m with --target flat and --engine lammps");
    }
    return;
  }
  const std::string stock = " with --engine lammps on stock pair_style granular (the lammps-2021 family; every other "
                            "model runs on pair_style dustcake, which has them)";
  if (s.target == experiments::Target::flat)
    throw InputError("--target", "flat",
                     "sphere or wall-grain" + stock + ": fix wall/gran's JKR contacts never break in LAMMPS 29 Sep "
                     "2021, trap 11");
  if (s.impact_parameter != 0.0)
    throw InputError("--impact-parameter", fmt_short(s.impact_parameter), "0" + stock + ": head-on decks only");
  if (s.angle != 0.0) throw InputError("--angle", fmt_short(s.angle), "0" + stock + ": head-on decks only");
  if (!s.resolve_events)
    throw InputError("--no-event-resolution", "set", "not with --engine lammps (LAMMPS samples contacts at steps)");
}

namespace {

// One impact on pair_style dustcake, as experiments::simulate_collision runs it: the same bodies, placement (the
// surfaces touch at (2 + phase) steps), time step and step budget; the verdict by the engine's rules, read from
// every step's row (experiments::impact_step: the onset at the first step with a formed contact, the impact normal
// then; bounce at the first step a contact broke and none is left, restitution from the normal relative speed;
// stick once in contact for stick_periods normal periods); the time accumulated step by step as the engine's.
experiments::CollisionResult run_impact(const experiments::CollideSetup& s, double v, const RunOptions& ro,
                                        const std::string& dir) {
  using experiments::Target;
  DeckOptions d = deck_options(s.model, s.dt_fraction, true, "", true);
  d.wall_radius = s.wall_grain_radius;
  const bool sphere = s.target == Target::sphere, big = s.target == Target::wall_grain, flat = s.target == Target::flat;
  const double r = s.radius;
  std::vector<Eigen::Vector3d> cls{Eigen::Vector3d::Zero()};
  aggregate::Aggregate classes = experiments::equal_grains(cls, r, s.material.name);
  if (big) {
    classes.position.emplace_back(1, 0, 0);
    classes.radius.push_back(s.wall_grain_radius);
    classes.material.push_back(0);
  }
  d.timestep = experiments::engine_timestep(classes, s.model, s.dt_fraction, {s.material},
                                            flat ? std::vector<int>{0} : std::vector<int>{});
  const double dt = d.timestep;
  std::vector<Eigen::Vector3d> x;
  ImpactSpec spec;
  if (sphere) {
    const double b = s.impact_parameter;
    const double sx = std::sqrt(4.0 * r * r - b * b) + v * dt * (2.0 + s.phase);
    x = {Eigen::Vector3d(-0.5 * sx, -0.5 * b, 0), Eigen::Vector3d(0.5 * sx, 0.5 * b, 0)};
    spec.velocity = {Eigen::Vector3d(0.5 * v, 0, 0), Eigen::Vector3d(-0.5 * v, 0, 0)};
  } else if (big) {
    x = {Eigen::Vector3d(r + s.wall_grain_radius + v * dt * (2.0 + s.phase), 0, 0)};
    spec.velocity = {Eigen::Vector3d(-v, 0, 0)};
    spec.wall_grain = true;
  } else {
    const double vn = v * std::cos(s.angle);
    x = {Eigen::Vector3d(r + vn * dt * (2.0 + s.phase), 0, 0)};
    spec.velocity = {Eigen::Vector3d(-vn, v * std::sin(s.angle), 0)};
    spec.flat_wall = true;
  }
  const aggregate::Aggregate agg = experiments::equal_grains(x, r, s.material.name);
  const auto pair = experiments::collision_pair(s);
  spec.steps = 10 + static_cast<long>((s.stick_periods + 5.0) * pair.period / dt) + 1000;
  const Deck deck = build_impact_deck(agg, {s.material}, spec, d);
  run_deck(deck, dir, ro);
  const Table t = read_print_file(dir + "/" + kImpactOut);
  const int cstep = t.column("step"), cn = t.column("contacts"), cf = t.column("formed"), cb = t.column("broken");
  int cx[2][3] = {}, cv[2][3] = {};
  const int atoms = sphere || big ? 2 : 1;
  for (int k = 0; k < atoms; ++k)
    for (int a = 0; a < 3; ++a) {
      cx[k][a] = t.column(std::string(1, "xyz"[a]) + std::to_string(k));
      cv[k][a] = t.column("v" + std::string(1, "xyz"[a]) + std::to_string(k));
    }
  auto vec = [](const std::vector<double>& row, const int (&c)[3]) { return Eigen::Vector3d(row[c[0]], row[c[1]], row[c[2]]); };
  experiments::CollisionResult res;
  res.velocity = v;
  double time = 0, t_onset = -1;
  Eigen::Vector3d n_impact = Eigen::Vector3d::UnitX();
  long last = 0;
  for (const auto& row : t.rows) {
    const long step = static_cast<long>(row[cstep]);
    if (step <= last) continue;  // the set-up row, or a row printed twice
    for (; last < step; ++last) time += dt;  // System::step: m_t += dt
    res.steps = step;
    const experiments::ImpactStep verdict =
        experiments::impact_step(time, row[cf] > 0, row[cb] > 0 && row[cn] == 0, s.stick_periods * pair.period, t_onset);
    if (verdict.onset && atoms == 2) nbody::contact_normal(vec(row, cx[1]) - vec(row, cx[0]), n_impact);
    if (verdict.bounce) {
      res.stuck = false;
      res.contact_time = time - t_onset;
      if (atoms == 2) {
        const Eigen::Vector3d dx = vec(row, cx[1]) - vec(row, cx[0]);
        res.restitution = (vec(row, cv[1]) - vec(row, cv[0])).dot(dx.normalized()) / std::abs(v * n_impact.x());
      } else {
        res.restitution = vec(row, cv[0]).x() / (v * std::cos(s.angle));  // the wall's normal is +x
      }
      return res;
    }
    if (verdict.stick) {
      res.stuck = true;
      res.contact_time = time - t_onset;
      return res;
    }
  }
  throw Error("LAMMPS collide in " + dir + ": no verdict within the step budget (v = " + fmt_short(v) + " m/s, " +
              std::to_string(last) + " of " + std::to_string(spec.steps) + " steps" +
              (t_onset < 0 ? ", the grains never touched)" : ")"));
}

}  // namespace

experiments::CollisionResult run_collision(const experiments::CollideSetup& s, double v, const RunOptions& ro,
                                           const std::string& dir, bool strict) {
  check_collision(s, ro.package);
  s.validate(v);
  if (ro.package) return run_impact(s, v, ro, dir);
  DeckOptions d = deck_options(s.model, s.dt_fraction, strict, "", ro.package);
  d.wall_radius = s.wall_grain_radius;
  const auto pair = experiments::collision_pair(s);
  // The embedded time step of the grain classes (the grain, and the wall grain).
  std::vector<Eigen::Vector3d> cls{Eigen::Vector3d::Zero()};
  aggregate::Aggregate classes = experiments::equal_grains(cls, s.radius, s.material.name);
  if (s.target == experiments::Target::wall_grain) {
    classes.position.emplace_back(1, 0, 0);
    classes.radius.push_back(s.wall_grain_radius);
    classes.material.push_back(0);
  }
  d.timestep = experiments::engine_timestep(classes, s.model, s.dt_fraction, {s.material});
  // Touch at (10 + phase) steps from the start, as the embedded run places the touching point inside a step.
  const double dt = d.timestep;
  const double gap = v * dt * (10.0 + s.phase);
  CollideSpec c;
  c.velocity = v;
  // Stuck = in contact stick_periods periods after formation (the embedded criterion); the default duration
  // (2 x approach + 40 periods) covers it.
  aggregate::Aggregate agg = two_grains(s.material.name, s.radius, gap);
  std::vector<Material> mats{s.material};
  if (s.target == experiments::Target::wall_grain) {
    agg.position.pop_back();
    agg.radius.pop_back();
    agg.material.pop_back();
    c.target = CollideTarget::wall;
    c.wall_gap = gap;
    d.wall_material = "";  // the grain's material (the embedded wall grain is of the same material)
  }
  c.duration = 2.0 * gap / v + std::max(40.0, s.stick_periods + 30.0) * pair.period;
  const Deck deck = build_collide_deck(agg, mats, c, d);
  run_deck(deck, dir, ro);
  const CollideResult r = analyse_collide(dir);
  if (r.verdict == "incomplete") throw Error("LAMMPS collide in " + dir + ": the grains never touched within the run");
  experiments::CollisionResult out;
  out.velocity = v;
  out.stuck = r.verdict == "stick";
  out.restitution = out.stuck ? 0.0 : r.restitution;
  out.contact_time = r.contact_time;
  out.steps = deck.steps;
  return out;
}

// ------------------------------------------------------------------------------------------- release
experiments::ReleaseRecord run_release(const experiments::ReleasePlan& p, const RunOptions& ro, const std::string& dir,
                                       bool strict) {
  DeckOptions d = deck_options(p.model, p.dt_fraction, strict, "", ro.package);
  d.timestep = experiments::engine_timestep(p.grains, p.model, p.dt_fraction, p.materials);
  ReleaseSpec rs;
  rs.record = {p.record};
  rs.duration = p.duration;
  const Deck deck = build_release_deck(p.grains, p.materials, rs, d);
  run_deck(deck, dir, ro);
  const Table t = read_print_file(dir + "/" + kRecordOut);
  const int ct = t.column("time"), cx = t.column("x0"), cv = t.column("vx0");
  const double x0 = deck.grains.position[static_cast<std::size_t>(p.record)].x();
  experiments::ReleaseRecord rec;
  if (t.rows.front()[ct] > 0) {  // no row at step 0: the release state
    rec.t.push_back(0.0);
    rec.u.push_back(0.0);
    rec.vel.push_back(0.0);
  }
  for (const auto& row : t.rows) {
    rec.t.push_back(row[ct]);
    rec.u.push_back(row[cx] - x0);
    rec.vel.push_back(row[cv]);
  }
  return rec;
}

experiments::PairRecord run_pair(const experiments::VibratePlan& p, const RunOptions& ro, const std::string& dir,
                                 bool strict) {
  // LAMMPS forms the listed contact only at r < R_i + R_j (trap 2): the pair must start overlapping.
  const double r0 = (p.grains.position[1] - p.grains.position[0]).norm();
  const double rs = p.grains.radius[0] + p.grains.radius[1];
  if (!ro.package && !(r0 < rs))
    throw InputError("--amplitude", fmt_short((rs - r0) / p.pair.jkr.delta0 - 1.0) + " delta0",
                     "> -1 with --engine lammps (LAMMPS forms a contact only for overlapping grains)");
  DeckOptions d = deck_options(p.model, p.dt_fraction, strict, "", ro.package);
  d.timestep = experiments::engine_timestep(p.grains, p.model, p.dt_fraction, p.materials);
  d.touch = TouchPolicy::warn;  // the pair is displaced from equilibrium on purpose
  ReleaseSpec spec;
  spec.record = {0, 1};
  spec.duration = p.duration;
  const Deck deck = build_release_deck(p.grains, p.materials, spec, d);
  run_deck(deck, dir, ro);
  const Table t = read_print_file(dir + "/" + kRecordOut);
  const int ct = t.column("time");
  int cx[2][3], cv[2][3];
  for (int g = 0; g < 2; ++g)
    for (int a = 0; a < 3; ++a) {
      cx[g][a] = t.column(std::string(1, "xyz"[a]) + std::to_string(g));
      cv[g][a] = t.column("v" + std::string(1, "xyz"[a]) + std::to_string(g));
    }
  experiments::PairRecord rec;
  auto add = [&](double time, const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& v0,
                 const Eigen::Vector3d& v1) {
    const Eigen::Vector3d dx = x1 - x0;
    rec.t.push_back(time);
    rec.overlap.push_back(rs - dx.norm());
    rec.speed.push_back((v1 - v0).dot(dx.normalized()));
  };
  if (t.rows.front()[ct] > 0)  // the release state
    add(0.0, deck.grains.position[0], deck.grains.position[1], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (const auto& row : t.rows) {
    Eigen::Vector3d x[2], v[2];
    for (int g = 0; g < 2; ++g)
      for (int a = 0; a < 3; ++a) {
        x[g][a] = row[cx[g][a]];
        v[g][a] = row[cv[g][a]];
      }
    add(row[ct], x[0], x[1], v[0], v[1]);
  }
  return rec;
}

experiments::ChainResult run_chain(const experiments::ChainSetup& s, const RunOptions& ro, const std::string& dir,
                                   bool strict) {
  const experiments::ChainPlan plan = experiments::plan_chain(s);
  return experiments::finish_chain(plan, run_release(plan.release, ro, dir, strict));
}

// ------------------------------------------------------------------------------------------- wave
experiments::WaveResult run_push(const aggregate::Aggregate& agg, const experiments::WavePlan& plan,
                                 const experiments::WaveSetup& s, const RunOptions& ro, const std::string& dir,
                                 bool strict) {
  DeckOptions d = deck_options(s.model, s.dt_fraction, strict, "", ro.package);
  d.timestep = experiments::engine_timestep(agg, s.model, s.dt_fraction, plan.materials);
  ResponseSpec rs;
  rs.pushed = plan.pushed;
  for (const auto& g : plan.result.grains) rs.watched.push_back(g.index);
  rs.direction = plan.direction;
  rs.force_per_grain = plan.direction * (s.force / static_cast<double>(plan.pushed.size()));
  rs.velocity_criterion = s.criterion == experiments::Response::velocity;
  rs.threshold = plan.result.threshold;
  rs.duration = plan.t_max;
  if (plan.paired_control) {
    // The embedded engine's lockstep pair in one deck: an unpushed twin of every grain (ResponseSpec::twins), and
    // its stop rule (the depth bins' medians, or the duration when one is given).
    if (!ro.package)
      throw InputError("paired zero-push control", "on pair_style granular (--model " + nbody::describe(s.model) + ")",
                       "a model run by the DUSTCAKE package (pair_style dustcake)");
    rs.twins = true;
    rs.bin_of = plan.bin_of;
    rs.halt = !(s.duration > 0);
  }
  aggregate::Aggregate grains = agg;
  if (agg.any_periodic()) {
    // A laterally periodic slab (open_slab): the box in its periodic directions, positions wrapped as the engine
    // wraps them (nbody::PeriodicBox::wrap), listed contacts by atom ID (the package finds the image).
    if (!ro.package)
      throw InputError("aggregate", "periodic", "open boundaries on pair_style granular (a periodic slab runs on the DUSTCAKE package)");
    nbody::PeriodicBox box;
    box.lo = agg.box_lo;
    box.hi = agg.box_hi;
    box.periodic = agg.periodic;
    for (auto& x : grains.position) x = box.wrap(x);
    rs.periodic = agg.periodic;
    rs.box_lo = agg.box_lo;
    rs.box_hi = agg.box_hi;
    grains.periodic = {false, false, false};
  }
  const Deck deck = build_response_deck(grains, plan.materials, rs, d);
  run_deck(deck, dir, ro);
  // response.dump: "ITEM: ATOMS id f_ta", then one line per watched grain; 0 = no response.
  const std::string path = dir + "/" + kResponseDump;
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::string line;
  std::vector<double> t_of(agg.size() + 1, -1.0);
  bool atoms = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      atoms = true;
      continue;
    }
    if (!atoms || line.rfind("ITEM:", 0) == 0) continue;
    std::istringstream ls(line);
    long id = 0;
    double ta = 0;
    if (!(ls >> id >> ta) || id < 1 || id > static_cast<long>(agg.size())) throw IoError(path + ": malformed line '" + line + "'");
    if (ta > 0) t_of[static_cast<std::size_t>(id)] = ta;
  }
  if (!atoms) throw IoError(path + ": no ITEM: ATOMS section");
  experiments::WaveResult res = plan.result;
  for (auto& g : res.grains) {
    g.time = t_of[static_cast<std::size_t>(g.index + 1)];
    g.speed = g.time > 0 ? g.distance / g.time : 0.0;
  }
  res.dt = deck.timestep;
  res.steps = loop_steps(dir);
  res.simulated_time = static_cast<double>(res.steps) * res.dt;
  return res;
}

experiments::WaveResult run_wave(const aggregate::Aggregate& agg, const experiments::WaveSetup& s, const RunOptions& ro,
                                 const std::string& dir, bool strict) {
  const experiments::WavePlan plan = experiments::plan_wave(agg, s);
  experiments::WaveResult res = run_push(agg, plan, s, ro, dir, strict);
  experiments::finish_wave(res, s);
  return res;
}

// ------------------------------------------------------------------------------------------- periodic boxes
PeriodicGrains prepare_periodic(const aggregate::Aggregate& agg_in, const std::vector<Material>& mats,
                                const contact::PairOptions& pair, double margin_in, bool package) {
  PeriodicGrains out;
  aggregate::Aggregate& agg = out.grains;
  agg = agg_in;
  double r0 = 0;
  for (double r : agg.radius) r0 += r;
  r0 /= static_cast<double>(agg.size());
  // The embedded box: open directions bounding box (centres +- r) + margin, periodic ones the aggregate's box.
  const nbody::PeriodicBox box = experiments::isotropic_initial_box(agg_in, margin_in);
  Eigen::Vector3d lo = box.lo, hi = box.hi;
  if (package && agg.any_periodic()) {
    // pair_style dustcake: the engine's box and positions (wrapped as the engine wraps them); listed contacts
    // go to the contacts file (by atom ID: LAMMPS finds the image across the boundary).
    nbody::PeriodicBox wrap;
    wrap.lo = lo;
    wrap.hi = hi;
    wrap.periodic = agg.periodic;
    for (auto& x : agg.position) x = wrap.wrap(x);
    agg.periodic = {false, false, false};
  } else if (agg.any_periodic()) {
    // Trap 2 for periodic aggregates: contract positions and box about the box centre so that every listed
    // contact (minimum image) is at R_i + R_j - delta0 or closer; LAMMPS then forms all of them, also across
    // the boundary. Contacts are not listed in the data file, so the list is dropped (prepare_grains would
    // measure cross-boundary pairs without the minimum image).
    double f = 1.0;
    for (const auto& [i, j] : agg.contacts) {
      const double dist = agg.separation(i, j).norm();
      const auto& mi = mats[static_cast<std::size_t>(agg.material.empty() ? 0 : agg.material[static_cast<std::size_t>(i)])];
      const auto& mj = mats[static_cast<std::size_t>(agg.material.empty() ? 0 : agg.material[static_cast<std::size_t>(j)])];
      const double ri = agg.radius[static_cast<std::size_t>(i)], rj = agg.radius[static_cast<std::size_t>(j)];
      const double target = ri + rj - contact::pair_properties(mi, ri, mj, rj, pair).jkr.delta0;
      if (dist > 0) f = std::min(f, target / dist);
    }
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    for (auto& x : agg.position) x = c + f * (x - c);
    lo = c + f * (lo - c);
    hi = c + f * (hi - c);
    nbody::PeriodicBox wrap;
    wrap.lo = lo;
    wrap.hi = hi;
    wrap.periodic = agg.periodic;
    for (auto& x : agg.position) x = wrap.wrap(x);
    agg.contacts.clear();
    agg.contact_n1.clear();
    agg.contact_n2.clear();
    agg.contact_twist.clear();
    agg.periodic = {false, false, false};
    out.contracted = true;
  }
  out.lo = lo;
  out.hi = hi;
  return out;
}

namespace {

// One row of kIsotropicOut as a sample (the embedded names); contacts = overlapping pairs.
struct BoxRow {
  experiments::IsotropicSample x;
  long step = 0;
  long contacts = 0;
};

std::vector<BoxRow> read_box_rows(const std::string& dir, double grain_volume, std::size_t grains,
                                  const char* file = kIsotropicOut) {
  const Table t = read_print_file(dir + "/" + file);
  const int cs = t.column("step"), ctime = t.column("time"), clx = t.column("lx"), cly = t.column("ly"),
            clz = t.column("lz"), cvol = t.column("vol"), cp = t.column("pressure"), cxx = t.column("pxx"),
            cyy = t.column("pyy"), czz = t.column("pzz"), ce = t.column("strain"), cex = t.column("ex"),
            cey = t.column("ey"), cez = t.column("ez"), cc = t.column("contact_sum");
  std::vector<BoxRow> rows;
  for (const auto& row : t.rows) {
    if (row[cs] <= 0) continue;  // a setup row at step 0 (the embedded run samples after steps only)
    BoxRow b;
    auto& x = b.x;
    x.time = row[ctime];
    x.lengths = Eigen::Vector3d(row[clx], row[cly], row[clz]);
    x.edge = x.lengths.mean();
    x.volume = row[cvol];
    x.filling_factor = grain_volume / x.volume;
    x.pressure = row[cp];
    x.stress = Eigen::Vector3d(row[cxx], row[cyy], row[czz]);
    x.strain = row[ce];
    x.axis_strain = Eigen::Vector3d(row[cex], row[cey], row[cez]);
    b.contacts = std::lround(row[cc] / 2.0);  // sum over atoms of contacts = 2 x contacts
    x.coordination = row[cc] / static_cast<double>(grains);
    b.step = static_cast<long>(row[cs]);
    rows.push_back(b);
  }
  if (rows.empty()) throw Error("LAMMPS box run in " + dir + ": no samples");
  return rows;
}

}  // namespace

namespace {
aggregate::Aggregate probe_snapshot(const aggregate::Aggregate& grains, const std::string& dir, long step, double phi,
                                    double pressure);
}  // namespace

experiments::IsotropicResult run_isotropic(const aggregate::Aggregate& agg_in, const experiments::IsotropicSetup& s,
                                           const RunOptions& ro, const std::string& dir,
                                           const std::function<void(const experiments::IsotropicSample&)>& on_sample) {
  s.validate();
  check_isotropic(s, ro.package);
  if (agg_in.size() < 2) throw InputError("aggregate", std::to_string(agg_in.size()) + " grains", ">= 2 grains");
  const std::vector<Material> mats = resolve_materials(agg_in);
  DeckOptions d = deck_options(s.model, s.dt_fraction, false, "", ro.package);
  const PeriodicGrains pg = prepare_periodic(agg_in, mats, d.mapping.pair, s.margin, ro.package);
  if (pg.contracted) d.touch = TouchPolicy::warn;
  const double vol = experiments::grain_volume(agg_in.radius);
  double r0 = 0;
  for (double r : agg_in.radius) r0 += r;
  r0 /= static_cast<double>(agg_in.size());
  const Eigen::Vector3d L = pg.hi - pg.lo;
  const double L0 = L.mean(), V0 = L.prod();
  d.timestep = experiments::engine_timestep(agg_in, s.model, s.dt_fraction, mats);
  const double dt = d.timestep;
  // Steps: until the first sample at which phi >= max, the edge < 8 r0 or the time limit (the embedded stops),
  // plus one sample; the pressure limit by fix halt.
  double t_end = std::numeric_limits<double>::infinity();
  const double q_phi = std::cbrt(vol / (V0 * s.max_filling_factor));  // L/L0 at phi_max
  t_end = std::min(t_end, L0 * (1.0 - std::min(1.0, q_phi)) / s.edge_speed);
  t_end = std::min(t_end, std::max(0.0, L0 - 8.0 * r0) / s.edge_speed);
  if (s.max_time > 0) t_end = std::min(t_end, s.max_time);
  const long S = s.sample_steps;
  const long samples = static_cast<long>(std::ceil(t_end / (dt * static_cast<double>(S)))) + 1;
  if (samples > 2000000000L / S) throw InputError("--speed", fmt_short(s.edge_speed) + " m/s", "a run of at most 2e9 steps");
  IsotropicSpec is;
  is.box_lo = pg.lo;
  is.box_hi = pg.hi;
  is.erate = Eigen::Vector3d::Constant(-s.edge_speed / L0);  // L_k(t) = L_k0 (1 - v t / L0): mean edge L0 - v t
  is.sample_steps = S;
  is.steps = std::max(1L, samples) * S;
  is.max_pressure = s.max_pressure;
  std::vector<double> probe_phi = s.probe_phi;
  std::sort(probe_phi.begin(), probe_phi.end());
  if (!probe_phi.empty()) {
    // The live state of each probe: a restart at the sample where phi first reaches it (the embedded rule), known
    // in advance from the box law; where the predicted phi of a sample lies within 1e-9 of the probe's, its
    // neighbour samples get one too (LAMMPS's box rounds differently), and the rows say which one is the probe's.
    d.resume_fix = true;
    auto phi_at = [&](long m) {  // the box of fix deform erate at step m S: L_k0 (1 + e m S dt)
      const double t = static_cast<double>(m * S) * dt;
      double V = 1;
      for (int k = 0; k < 3; ++k) V *= L[k] * (1.0 + is.erate[k] * t);
      return vol / V;
    };
    const long m_max = is.steps / S;
    std::vector<long> steps;
    for (double q : probe_phi) {
      long m = 1;
      while (m < m_max && phi_at(m) < q) ++m;
      for (long c : {m - 1, m, m + 1})
        if (c >= 1 && c <= m_max && (c == m || std::abs(phi_at(c) / q - 1.0) < 1e-9 || std::abs(phi_at(m) / q - 1.0) < 1e-9))
          steps.push_back(c * S);
    }
    std::sort(steps.begin(), steps.end());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
    is.restart_steps = steps;
    is.restart_frames = true;  // and the probe's frame: the snapshot of the pulse
  }
  const Deck deck = build_isotropic_deck(pg.grains, mats, is, d);
  run_deck(deck, dir, ro);
  experiments::IsotropicResult res;
  res.grains = agg_in.size();
  res.dt = deck.timestep;
  res.initial_filling_factor = vol / V0;
  struct ForkAt {
    double target;
    BoxRow row;
  };
  std::vector<ForkAt> forks;
  std::size_t next_probe = 0;
  for (const auto& b : read_box_rows(dir, vol, agg_in.size())) {
    res.samples.push_back(b.x);
    res.steps = b.step;
    if (on_sample) on_sample(b.x);
    // The embedded run's probes (after the sample, before its stop rule) and stopping rules, in its order.
    while (next_probe < probe_phi.size() && b.x.filling_factor >= probe_phi[next_probe]) forks.push_back({probe_phi[next_probe++], b});
    res.stop_reason = experiments::isotropic_stop(s, b.x, r0);
    if (!res.stop_reason.empty()) break;
  }
  if (res.stop_reason.empty()) res.stop_reason = "end of the LAMMPS run (" + std::to_string(res.steps) + " steps)";
  // The probes and the forks of the live state, each a LAMMPS run from the restart of its sample, analysed by the
  // embedded engine's code (experiments::fork_probe: the expansion, live_strength, live_moduli).
  for (std::size_t k = 0; k < forks.size(); ++k) {
    const ForkAt& fa = forks[k];
    const std::string restart = fork_restart_name(fa.row.step);
    if (std::find(is.restart_steps.begin(), is.restart_steps.end(), fa.row.step) == is.restart_steps.end() ||
        (!ro.parse_only && !std::filesystem::exists(std::filesystem::path(dir) / restart)))
      throw Error("LAMMPS compression in " + dir + ": no restart " + restart + " for the probe at phi " +
                  fmt_short(fa.target) + " (its sample is at step " + std::to_string(fa.row.step) +
                  "; the deck wrote restarts at the predicted sample steps)");
    experiments::LiveFork f;
    f.edge = fa.row.x.lengths.mean();
    f.dt = dt;
    const std::string pre = "probe" + std::to_string(k) + "-";
    f.deform = [&, pre, restart, lengths = fa.row.x.lengths](const experiments::DeformPlan& plan, const std::string& tag) {
      ForkStart start;
      start.restart = "../" + restart;
      start.lengths = lengths;
      return run_deform_from(pg.grains, mats, plan, ro, (std::filesystem::path(dir) / (pre + tag)).string(), {}, &start);
    };
    experiments::ProbeResult pr =
        experiments::fork_probe(f, s, fa.target, fa.row.x.filling_factor, fa.row.x.pressure, fa.row.x.coordination);
    // The snapshot at the probe (the embedded IsotropicRun::do_probe's periodic_snapshot): the frame the deck wrote
    // with the restart, positions wrapped as the engine wraps them, the JKR contacts the package held.
    pr.snapshot = probe_snapshot(agg_in, dir, fa.row.step, fa.row.x.filling_factor, fa.row.x.pressure);
    res.probes.push_back(std::move(pr));
  }
  res.note = ro.package ? ", engine lammps (pair_style dustcake)"
                        : ", engine lammps (coordination: overlapping pairs, compute contact/atom)";
  return res;
}

namespace {

/// The frames of kDeformFramesDump: step -> box and positions (id order).
struct DumpFrame {
  Eigen::Vector3d lo{0, 0, 0}, hi{0, 0, 0};
  std::vector<Eigen::Vector3d> x;
};
std::map<long, DumpFrame> read_deform_frames(const std::string& path, std::size_t n) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path + " (the frames of the deformation)");
  std::map<long, DumpFrame> frames;
  std::string line;
  long step = -1;
  DumpFrame f;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (!std::getline(in, line)) break;
      step = std::atol(line.c_str());
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int k = 0; k < 3 && std::getline(in, line); ++k) {
        std::istringstream ls(line);
        ls >> f.lo[k] >> f.hi[k];
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      f.x.assign(n, Eigen::Vector3d::Zero());
      std::size_t got = 0;
      for (std::size_t k = 0; k < n && std::getline(in, line); ++k) {
        std::istringstream ls(line);
        long id = 0;
        double x = 0, y = 0, z = 0;
        if (!(ls >> id >> x >> y >> z) || id < 1 || id > static_cast<long>(n)) break;
        f.x[static_cast<std::size_t>(id - 1)] = {x, y, z};
        ++got;
      }
      if (got == n) frames[step] = f;  // a frame cut off at the end is dropped
    }
  }
  return frames;
}

aggregate::Aggregate probe_snapshot(const aggregate::Aggregate& grains, const std::string& dir, long step, double phi,
                                    double pressure) {
  const std::size_t n = grains.size();
  const std::string fpath = dir + "/" + fork_frame_name(step);
  const auto frames = read_deform_frames(fpath, n);
  const auto it = frames.find(step);
  if (it == frames.end()) throw IoError(fpath + ": no complete frame of step " + std::to_string(step));
  const DumpFrame& f = it->second;
  aggregate::Aggregate a;
  a.materials = grains.materials;
  a.material = grains.material;
  a.radius = grains.radius;
  a.provenance = grains.provenance;
  nbody::PeriodicBox box;
  box.lo = f.lo;
  box.hi = f.hi;
  box.periodic = {true, true, true};
  for (const auto& x : f.x) a.position.push_back(box.wrap(x));
  a.box_lo = f.lo;
  a.box_hi = f.hi;
  a.periodic = {true, true, true};
  // The contacts: "ITEM: ENTRIES c_dccon[1] c_dccon[2]", one line per contact and side (atom IDs; a pair across
  // ranks or periodic images may come twice).
  const std::string cpath = dir + "/" + fork_contacts_name(step);
  std::ifstream in(cpath);
  if (!in) throw IoError("cannot read " + cpath + " (the JKR contacts at the probe)");
  std::set<std::pair<int, int>> pairs;
  std::string line;
  bool entries = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM:", 0) == 0) {
      entries = line.rfind("ITEM: ENTRIES", 0) == 0;
      continue;
    }
    if (!entries) continue;
    std::istringstream ls(line);
    double t1 = 0, t2 = 0;
    if (!(ls >> t1 >> t2) || !(t1 >= 1 && t2 > t1 && t2 <= static_cast<double>(n)))
      throw IoError(cpath + ": malformed line '" + line + "'");
    pairs.insert({static_cast<int>(t1) - 1, static_cast<int>(t2) - 1});
  }
  for (const auto& p : pairs) a.contacts.push_back(p);
  a.set_provenance("snapshot_filling_factor", format_number(phi));
  a.set_provenance("snapshot_pressure_Pa", format_number(pressure));
  return a;
}

/// A dumped frame as a periodic snapshot of `snap`'s grains: positions wrapped into the box, contacts the
/// overlapping pairs (minimum image), no contact state.
aggregate::Aggregate frame_aggregate(const aggregate::Aggregate& snap, const DumpFrame& f) {
  aggregate::Aggregate a = snap;
  a.box_lo = f.lo;
  a.box_hi = f.hi;
  a.periodic = {true, true, true};
  const Eigen::Vector3d L = f.hi - f.lo;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      double v = f.x[i][k] - f.lo[k];
      v -= std::floor(v / L[k]) * L[k];
      if (!(v < L[k])) v = 0;  // round-off at the upper edge
      a.position[i][k] = f.lo[k] + v;
    }
  a.contacts.clear();
  a.contact_n1.clear();
  a.contact_n2.clear();
  a.contact_twist.clear();
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      Eigen::Vector3d d = a.position[j] - a.position[i];
      for (int k = 0; k < 3; ++k) d[k] -= std::round(d[k] / L[k]) * L[k];
      const double R = a.radius[i] + a.radius[j];
      if (d.squaredNorm() < R * R) a.contacts.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  return a;
}

}  // namespace

experiments::DeformRecord run_deform(const aggregate::Aggregate& snap, const experiments::DeformPlan& plan,
                                     const RunOptions& ro, const std::string& dir,
                                     const experiments::DeformHooks& hooks) {
  if (hooks.frame_every < 0) throw InputError("frame interval", std::to_string(hooks.frame_every), ">= 0 samples");
  experiments::require_periodic_snapshot(snap);
  return run_deform_from(snap, resolve_materials(snap), plan, ro, dir, hooks, nullptr);
}

experiments::DeformRecord run_deform_from(const aggregate::Aggregate& snap, const std::vector<Material>& mats,
                                          const experiments::DeformPlan& plan, const RunOptions& ro,
                                          const std::string& dir, const experiments::DeformHooks& hooks,
                                          const ForkStart* fork) {
  plan.validate();
  if (fork && !ro.package)
    throw Error("internal: a fork of the live state needs pair_style dustcake (fix dustcake/resume)");
  if (fork && !hooks.empty()) throw Error("internal: no frames of a fork of the live state");
  DeckOptions d = deck_options(plan.model, plan.dt_fraction, false, "", ro.package);
  PeriodicGrains pg;
  if (fork) {  // the grains of the compression's deck (types, coefficients); box and state from the restart
    pg.grains = snap;
    pg.lo.setZero();
    pg.hi = fork->lengths;
    d.restart_file = fork->restart;
  } else {
    pg = prepare_periodic(snap, mats, d.mapping.pair, 0.0, ro.package);
  }
  d.touch = TouchPolicy::warn;
  d.timestep = experiments::engine_timestep(snap, plan.model, plan.dt_fraction, mats);
  const double dt = d.timestep;
  const Eigen::Vector3d L = pg.hi - pg.lo;
  const double L0 = L.mean();
  // Run until the control strain reaches max_strain, plus one sample; the stop rule cuts the record. A held
  // control (edge speed 0) runs max_steps, plus one sample.
  const Eigen::Vector3d erate = plan.edge_speed / L0;
  const double e_rate = plan.control_axis < 0 ? std::abs(plan.edge_speed.mean()) / L0 : std::abs(erate[plan.control_axis]);
  const bool held = !(plan.edge_speed.cwiseAbs().maxCoeff() > 0.0);
  if (!held && !(e_rate > 0)) throw InputError("deformation", "no strain on the control axis", "a non-zero rate there");
  const long S = plan.sample_steps;
  const long samples = held ? (plan.max_steps + S - 1) / S + 1
                            : static_cast<long>(std::ceil(plan.max_strain / e_rate / (dt * static_cast<double>(S)))) + 1;
  if (samples > 2000000000L / S) throw InputError("--max-strain", fmt_short(plan.max_strain), "a run of at most 2e9 steps");
  IsotropicSpec is;
  is.box_lo = pg.lo;
  is.box_hi = pg.hi;
  is.erate = erate;
  is.sample_steps = S;
  is.steps = samples * S;
  is.max_pressure = 0;
  is.experiment = Experiment::deform;
  const bool hold = plan.hold_steps > 0;
  if (hold) {  // the ramp ends where the stop rule's strain is reached (fix halt), then the box is held
    if (held) throw InputError("deformation hold steps", std::to_string(plan.hold_steps), "0 for a held control");
    if (!ro.package)
      throw InputError("deformation hold steps", std::to_string(plan.hold_steps),
                       "0 on stock pair_style granular (the hold's run continues the ramp's with fix dustcake/resume: "
                       "pair_style dustcake, the models other than the lammps-2021 family)");
    d.resume_fix = true;  // the hold's first step uses the ramp's last forces (fix dustcake/resume across runs)
    if (plan.hold_steps % S != 0)
      throw InputError("deformation hold steps", std::to_string(plan.hold_steps),
                       "a whole number of samples of " + std::to_string(S) + " steps");
    is.hold_steps = plan.hold_steps;
    is.hold_strain_axis = plan.control_axis;
    is.hold_strain = plan.max_strain;
  }
  if (!hooks.empty()) is.frame_every = S;  // every sample: the final state is the sample the stop rule cuts at
  const Deck deck = build_isotropic_deck(pg.grains, mats, is, d);
  run_deck(deck, dir, ro);
  const double vol = experiments::grain_volume(snap.radius);
  experiments::DeformRecord rec;
  rec.dt = deck.timestep;
  rec.filling_factor = vol / L.prod();
  if (ro.package) {  // the start state: the row of step 0 (the engine's pressure and JKR contacts there)
    const Table t = read_print_file(dir + "/" + kIsotropicOut);
    const int cs = t.column("step"), cp = t.column("pressure_now"), cc = t.column("contact_sum");
    for (const auto& row : t.rows)
      if (row[cs] == 0) {
        rec.pressure = row[cp];
        rec.coordination = row[cc] / static_cast<double>(snap.size());
      }
  }
  experiments::DeformStopRule stop(plan);
  const std::vector<BoxRow> ramp = read_box_rows(dir, vol, snap.size());
  bool holding = false;
  for (std::size_t i = 0; i < ramp.size(); ++i) {
    const BoxRow& b = ramp[i];
    rec.samples.push_back(b.x);
    rec.steps = b.step;
    stop.set_steps(b.step);
    const double control = plan.control_axis < 0 ? b.x.edge / L0 - 1.0 : b.x.lengths[plan.control_axis] / L[plan.control_axis] - 1.0;
    // compute contact/atom counts overlapping pairs only, not the stretched bonds (0 < r - R_i - R_j < delta_p)
    // that hold a stretched sample together: "no contacts left" cannot be told, the run ends at max strain.
    rec.stop_reason = stop.after(b.x, control, ro.package ? b.contacts : -1);
    if (hold && rec.stop_reason == plan.strain_reason) {
      // The ramp is done (deform_system's rule): the deck's fix halt ended it at this very sample, on the same
      // strain in the same arithmetic; anything else is a deck that did not do what the plan asked.
      if (i + 1 != ramp.size())
        throw Error("LAMMPS deformation in " + dir + ": the ramp reached the strain " + fmt_short(plan.max_strain) +
                    " at step " + std::to_string(b.step) + " but ran on to step " + std::to_string(ramp.back().step) +
                    " (the deck's fix halt did not end it there)");
      rec.stop_reason.clear();
      rec.hold_from = rec.samples.size();
      holding = true;
      break;
    }
    if (!rec.stop_reason.empty()) break;
  }
  if (hold && rec.stop_reason.empty() && !holding)
    throw Error("LAMMPS deformation in " + dir + ": the ramp ended at step " + std::to_string(rec.steps) +
                " before its strain reached " + fmt_short(plan.max_strain) + " (no hold)");
  if (holding) {
    // The held samples: kDeformHoldOut from the ramp's end on (its setup row at the ramp's last step is not a
    // sample); only the hold's length and the contacts end it (deform_system).
    const long ramp_end = rec.steps, hold_end = ramp_end + plan.hold_steps;
    for (const auto& b : read_box_rows(dir, vol, snap.size(), kDeformHoldOut)) {
      if (b.step <= ramp_end) continue;
      if (b.step != rec.steps + S)
        throw Error("LAMMPS deformation in " + dir + ": " + kDeformHoldOut + " has step " + std::to_string(b.step) +
                    " after step " + std::to_string(rec.steps) + " (samples of " + std::to_string(S) + " steps)");
      rec.samples.push_back(b.x);
      rec.steps = b.step;
      if (rec.steps >= hold_end) rec.stop_reason = "hold time reached";
      else if (ro.package && b.contacts == 0) rec.stop_reason = "no contacts left";
      if (!rec.stop_reason.empty()) break;
    }
    if (rec.stop_reason.empty())
      throw Error("LAMMPS deformation in " + dir + ": the hold ended at step " + std::to_string(rec.steps) +
                  ", before its end at step " + std::to_string(hold_end) + " (" + kDeformHoldOut + " cut short)");
  }
  if (rec.stop_reason.empty()) rec.stop_reason = "end of the LAMMPS run (" + std::to_string(rec.steps) + " steps)";
  if (!hooks.empty()) {
    const auto frames = read_deform_frames(dir + "/" + kDeformFramesDump, snap.size());
    const auto n = static_cast<long>(rec.samples.size());
    for (long k = 0; k <= n; ++k) {
      const bool final = k == n;
      if (!hooks.due(k, final)) continue;
      const long step = k * S;  // rows are every S steps from step S on
      const auto it = frames.find(step);
      if (it == frames.end())
        throw Error("LAMMPS deformation in " + dir + ": no frame of step " + std::to_string(step) + " in " + kDeformFramesDump);
      experiments::DeformFrame f;
      f.grains = frame_aggregate(snap, it->second);
      const double strain = (it->second.hi - it->second.lo).mean() / L0 - 1.0;
      f.grains.set_provenance("snapshot_filling_factor", fmt_short(vol / (it->second.hi - it->second.lo).prod()));
      f.grains.set_provenance("deform_strain", fmt_short(strain));
      f.grains.set_provenance("deform_step", std::to_string(step));
      f.grains.set_provenance("contacts", "overlapping pairs of the LAMMPS dump (no contact state)");
      f.sample = k;
      f.step = step;
      f.time = static_cast<double>(step) * dt;
      f.final = final;
      hooks.on_frame(f);
    }
  }
  return rec;
}

// ------------------------------------------------------------------------------------------- walls
void check_compress(const experiments::CompressSetup& s, bool package) {
  if (s.walls != experiments::WallKind::grains && !package)  // pair_style dustcake: fix wall/dustcake
    throw InputError("--walls", experiments::to_string(s.walls),
                     "grains with --engine lammps on stock pair_style granular (the lammps-2021 family; every other "
                     "model runs flat walls on pair_style dustcake): fix wall/gran's JKR contacts never break in "
                     "LAMMPS 29 Sep 2021, trap 11");
  if (!s.snapshot_filling_factors.empty())
    throw InputError("--snapshot", "set", "not with --engine lammps (no snapshots of LAMMPS runs yet)");
}

void check_isotropic(const experiments::IsotropicSetup& s, bool package) {
  if (!s.probe_phi.empty() && !package)
    throw InputError("--probe-phi", "(given)",
                     "not with --engine lammps on stock pair_style granular (the probes and forks of the live state "
                     "continue the compression's restarts with fix dustcake/resume: the paper's model on pair_style "
                     "dustcake)");
  if (!s.snapshot_phi.empty()) throw InputError("--snapshot", "(given)", "not with --engine lammps");
}

experiments::WallRun run_compress(const aggregate::Aggregate& cake, const experiments::CompressSetup& s,
                                  const RunOptions& ro, const std::string& dir) {
  check_compress(s, ro.package);
  if (cake.size() < 2) throw InputError("aggregate", std::to_string(cake.size()) + " grains", ">= 2 grains");
  if (cake.any_periodic())
    throw InputError("aggregate", "periodic", "an open (non-periodic) cake for compression between walls");
  const experiments::WallPlan plan = experiments::plan_walls(cake, s);
  const std::vector<Material> mats = resolve_materials(cake);
  DeckOptions d = deck_options(s.model, s.dt_fraction, true, "", ro.package);
  d.wall_radius = s.wall_radius;
  // The embedded time step of the cake's classes and the wall grains or flat walls (of the first grain's material).
  const bool flat = s.walls == experiments::WallKind::flat;
  const int wall_material = cake.material.empty() ? 0 : cake.material[0];
  aggregate::Aggregate classes = cake;
  if (!flat) {
    classes.position.emplace_back(0, 0, 0);
    classes.radius.push_back(s.wall_radius);
    classes.material.push_back(wall_material);
  }
  const double dt = experiments::engine_timestep(classes, s.model, s.dt_fraction, mats,
                                                 flat ? std::vector<int>{wall_material, wall_material} : std::vector<int>{});
  d.timestep = dt;
  const double Rw = flat ? 0.0 : s.wall_radius, r0 = plan.r0, S0 = plan.S0;
  const double h0 = plan.z_top0 - plan.z_bottom0 - 2.0 * Rw;
  const double ds = s.sample_travel > 0 ? s.sample_travel : h0 / 500.0;
  // The sample interval in steps: the halt's force mean runs over it.
  const long K = std::max(1L, static_cast<long>(std::floor(ds / (s.wall_speed * dt))));
  double travel_max = s.max_compression * h0;
  travel_max = std::min(travel_max, h0 - 4.0 * r0);
  double t_max = travel_max / s.wall_speed;
  if (s.max_time > 0) t_max = std::min(t_max, s.max_time);
  WallsSpec w;
  w.axis_x = plan.axis.x();
  w.axis_y = plan.axis.y();
  w.z_bottom = plan.z_bottom0;
  w.z_top = plan.z_top0;
  w.speed = s.wall_speed;
  w.flat = flat;
  w.steps = static_cast<long>(std::ceil(t_max / dt)) + K;
  w.sample_travel = ds;
  w.start_contacts = s.start_contacts;
  w.halt_every = K;
  if (s.area == experiments::AreaMode::initial) {
    w.halt_pressure = s.max_pressure;
    w.halt_area = S0;
  }
  // The run and its reading; the reader applies the embedded sampling and stop rules to the rows of every step
  // and takes each sample's positions from the frame of that step (the deck writes frames at exactly those
  // steps). The deck's halt is a bound (2 x --max-pressure): when it still stopped LAMMPS before the embedded
  // rule did, the run is made again without it.
  const std::size_t n = cake.size();
  experiments::WallRun out;
  std::string stop;
  long last_step = 0, late = 0;
  Deck deck;
  auto run_and_read = [&](bool halt) {
    WallsSpec ws = w;
    if (!halt) ws.halt_pressure = 0;
    deck = build_walls_deck(cake, mats, ws, d);
    if (ro.parse_only && halt && ws.halt_pressure > 0) {  // a run made elsewhere may be the rerun without the halt
      WallsSpec nh = w;
      nh.halt_pressure = 0;
      const Deck d2 = build_walls_deck(cake, mats, nh, d);
      std::string have;
      try {
        have = io::read_file(dir + "/" + kInputFile);
      } catch (const IoError&) {
      }
      if (!have.empty() && deck_commands(have) == deck_commands(d2.input)) deck = d2, ws = nh;
    }
    run_deck(deck, dir, ro);
    const Table t = read_print_file(dir + "/" + kCompressOut);
    const int cstep = t.column("step"), ctime = t.column("time"), czb = t.column("z_bottom"), czt = t.column("z_top"),
              cfb = t.column("F_bottom"), cft = t.column("F_top"), cwc = t.column("wall_contacts");
    // Frames: step -> (positions, contact counts) of the cake grains, in id order; frames before the start have
    // no atoms, a frame cut off at the end is dropped.
    struct Frame {
      std::vector<Eigen::Vector3d> x;
      double contact_sum = 0;
    };
    std::map<long, Frame> frames;
    {
      const std::string path = dir + "/" + kFramesDump;
      std::ifstream in(path);
      if (!in) throw IoError("cannot read " + path);
      std::string line;
      long step = -1, natoms = -1;
      while (std::getline(in, line)) {
        if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
          if (!std::getline(in, line)) break;
          step = std::atol(line.c_str());
          natoms = -1;
        } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
          if (!std::getline(in, line)) break;
          natoms = std::atol(line.c_str());
        } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
          if (natoms != static_cast<long>(n)) continue;  // before the start (no atoms)
          Frame f;
          f.x.assign(n, Eigen::Vector3d::Zero());
          std::size_t got = 0;
          for (std::size_t k = 0; k < n && std::getline(in, line); ++k) {
            std::istringstream ls(line);
            long id = 0;
            double x = 0, y = 0, z = 0, cn = 0;
            if (!(ls >> id >> x >> y >> z >> cn) || id < 1 || id > static_cast<long>(n)) break;
            f.x[static_cast<std::size_t>(id - 1)] = {x, y, z};
            f.contact_sum += cn;
            ++got;
          }
          if (got == n) frames.emplace(step, std::move(f));
        }
      }
    }
    out = experiments::WallRun{};
    experiments::MaxFilter window(s.filter_steps);
    double sum_F = 0;
    long n_F = 0;
    bool started = s.start_contacts == 0, pending = false;
    double next_travel = 0;
    stop.clear();
    last_step = 0;
    late = 0;
    for (const auto& row : t.rows) {
      const long step = static_cast<long>(row[cstep]);
      if (step <= last_step) continue;  // step 0, or a row printed twice
      last_step = step;
      const double time = row[ctime];
      const double Fb = row[cfb], Ft = row[cft];
      const double travel = s.wall_speed * time;
      if (experiments::wall_sample_due(s, ds, 0.5 * (Fb + Ft), travel, static_cast<long>(row[cwc]), window, sum_F, n_F,
                                       started, next_travel))
        pending = true;
      const double z_lo = row[czb], z_hi = row[czt];
      auto fr = frames.find(step);
      if (pending && fr == frames.end()) ++late;  // no frame at the due step (a tie of the deck's step arithmetic)
      if (pending && fr != frames.end()) {
        pending = false;
        experiments::WallFrame f;
        f.time = time;
        f.z_lo = z_lo;
        f.z_hi = z_hi;
        f.force_top = Ft;
        f.force_bottom = Fb;
        f.positions = &fr->second.x;
        f.radii = &cake.radius;
        f.wall_contacts = static_cast<long>(row[cwc]);
        f.contacts = static_cast<long>(std::lround((fr->second.contact_sum - row[cwc]) / 2.0));
        out.samples.push_back(experiments::wall_sample(s, plan, f, window, sum_F, n_F));
        stop = experiments::wall_sample_stop(s, out.samples.back(), h0);
      }
      if (stop.empty()) stop = experiments::wall_step_stop(s, time, z_hi - z_lo, r0);
      if (!stop.empty()) break;
    }
    return ws.halt_pressure > 0 && stop.empty() && last_step < ws.steps;  // halted before the embedded stop
  };
  if (run_and_read(true)) {
    if (ro.parse_only)
      throw Error("--parse-only: the LAMMPS run in " + dir + " halted (fix halt) at step " + std::to_string(last_step) +
                  " before the embedded stop rule; run the deck without its fix halt (what --engine lammps does then)");
    run_and_read(false);
  }
  if (late > 0)
    throw Error("LAMMPS compression in " + dir + ": " + std::to_string(late) +
                " sample step(s) without a frame (the deck's sample steps differ from the embedded rule's)");
  out.info.setup = s;
  out.info.engine = "lammps";
  out.info.model = nbody::describe(ro.package ? s.model : map_model(s.model).runs);  // the sub-models LAMMPS runs
  out.info.dt = deck.timestep;
  out.info.grains = n;
  out.info.monomer_radius = r0;
  out.info.inner_radius = plan.inner_radius;
  out.info.initial_height = h0;
  out.info.initial_area = S0;
  out.info.initial_hull_area = plan.hull0;
  out.info.steps = last_step;
  out.info.stop_reason = !stop.empty() ? stop : "end of the LAMMPS run (" + std::to_string(last_step) + " steps)";
  out.complete = true;
  return out;
}

}  // namespace dustcake::lammps
