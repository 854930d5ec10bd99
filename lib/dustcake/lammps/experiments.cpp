#include "dustcake/lammps/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "dustcake/contact/pair.hpp"
#include "dustcake/aggregate/overlap.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/core/error.hpp"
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
  if (c.normal == "jkr")
    m.substituted.push_back("--normal jkr: LAMMPS forms a contact only at r < R_i + R_j and breaks it at delta_p = "
                            "a_p^2/(3R) (load-controlled pull-off), not at -delta_c: jkr/lammps-2021");
  else if (c.normal != "jkr/lammps-2021")
    m.refused.push_back("--normal " + c.normal);
  if (c.damping == "pd08") m.mapping.damping = Damping::pd08;
  else if (c.damping == "none") m.mapping.damping = Damping::none;
  else if (c.damping == "viscoelastic") m.mapping.damping = Damping::viscoelastic;
  else m.refused.push_back("--damping " + c.damping);
  auto tangential = [&](const std::string& kind, const std::string& v, const std::string& lammps_kw) {
    if (v == lammps_kw) return;
    if (v == "wada")
      m.substituted.push_back("--" + kind + " wada: LAMMPS caps the spring at mu |F_ne + 2 Fc| (load dependent; equal to "
                              "Wada's limit at zero load): " + lammps_kw);
    else if (v == "none" && kind == "twisting")
      m.mapping.twisting = Twisting::none;
    else
      m.refused.push_back("--" + kind + " " + v);
  };
  tangential("rolling", c.rolling, "sds");
  tangential("sliding", c.sliding, "linear_history");
  tangential("twisting", c.twisting, "sds");
  if (c.asperity != "none") m.refused.push_back("--asperity " + c.asperity);
  return m;
}

DeckOptions deck_options(const nbody::ModelConfig& cfg, double dt_fraction, bool strict, const std::string& command_line) {
  const ModelMapping mm = map_model(cfg);
  if (strict && !mm.refused.empty())
    throw InputError(mm.refused.front().substr(0, mm.refused.front().find(' ')),
                     mm.refused.front().substr(mm.refused.front().find(' ') + 1),
                     "a sub-model LAMMPS pair_style granular (29 Sep 2021) has, with --engine lammps "
                     "(normal jkr|jkr/lammps-2021, damping none|pd08|viscoelastic, rolling wada|sds, sliding "
                     "wada|linear_history, twisting wada|sds|none, asperity none)");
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

// The embedded engine's timestep for grains of these (material, radius) classes: a System of one grain per
// class, far apart (nbody::System::compute_time_step covers every class pair: normal and tangential periods).
double engine_dt(const std::vector<std::pair<std::string, double>>& classes, const nbody::ModelConfig& model,
                 double dt_fraction) {
  aggregate::Aggregate a;
  double rmax = 0;
  for (const auto& c : classes) rmax = std::max(rmax, c.second);
  for (const auto& [mat, r] : classes) {
    int mi = -1;
    for (std::size_t k = 0; k < a.materials.size(); ++k)
      if (a.materials[k] == mat) mi = static_cast<int>(k);
    if (mi < 0) {
      a.materials.push_back(mat);
      mi = static_cast<int>(a.materials.size()) - 1;
    }
    a.position.emplace_back(static_cast<double>(a.position.size()) * 10.0 * rmax, 0, 0);
    a.radius.push_back(r);
    a.material.push_back(mi);
  }
  nbody::EngineOptions opt;
  opt.model = model;
  opt.dt_fraction = dt_fraction;
  nbody::System sys(a, opt);
  sys.refresh_forces();  // finishes the set-up, which computes the timestep
  return sys.dt();
}

std::vector<std::pair<std::string, double>> classes_of(const aggregate::Aggregate& agg) {
  std::vector<std::pair<std::string, double>> c;
  for (std::size_t i = 0; i < agg.size(); ++i) {
    const std::string& m = agg.materials[static_cast<std::size_t>(agg.material.empty() ? 0 : agg.material[i])];
    if (std::find(c.begin(), c.end(), std::make_pair(m, agg.radius[i])) == c.end()) c.emplace_back(m, agg.radius[i]);
    if (c.size() > 64) break;  // the engine evaluates only like pairs beyond 64 classes: no exact match anyway
  }
  return c;
}

void run_deck(const Deck& deck, const std::string& dir, const RunOptions& ro) {
  write_deck(deck, dir);
  run_lammps(dir, ro);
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
nbody::CollisionResult run_collision(const nbody::CollideSetup& s, double v, const RunOptions& ro, const std::string& dir,
                                     bool strict) {
  if (s.target == nbody::Target::flat)
    throw InputError("--target", "flat", "sphere or wall-grain with --engine lammps (fix wall/gran's JKR contacts "
                                         "never break in LAMMPS 29 Sep 2021, trap 11)");
  if (s.impact_parameter != 0.0)
    throw InputError("--impact-parameter", fmt_short(s.impact_parameter), "0 with --engine lammps (head-on decks only)");
  if (s.angle != 0.0) throw InputError("--angle", fmt_short(s.angle), "0 with --engine lammps (head-on decks only)");
  if (!s.resolve_events)
    throw InputError("--no-event-resolution", "set", "not with --engine lammps (LAMMPS samples contacts at steps)");
  require_in_range("--velocity", v, 0.0, 1e4, "m/s");
  DeckOptions d = deck_options(s.model, s.dt_fraction, strict);
  d.wall_radius = s.wall_grain_radius;
  const auto pair = nbody::collision_pair(s);
  std::vector<std::pair<std::string, double>> cls{{s.material.name, s.radius}};
  if (s.target == nbody::Target::wall_grain) cls.emplace_back(s.material.name, s.wall_grain_radius);
  d.timestep = engine_dt(cls, s.model, s.dt_fraction);
  // Touch at (10 + phase) steps from the start, as the embedded run places the touching point inside a step.
  const double dt = d.timestep;
  const double gap = v * dt * (10.0 + s.phase);
  CollideSpec c;
  c.velocity = v;
  // Stuck = in contact stick_periods periods after formation (the embedded criterion); the default duration
  // (2 x approach + 40 periods) covers it.
  aggregate::Aggregate agg = two_grains(s.material.name, s.radius, gap);
  std::vector<Material> mats{s.material};
  if (s.target == nbody::Target::wall_grain) {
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
  nbody::CollisionResult out;
  out.velocity = v;
  out.stuck = r.verdict == "stick";
  out.restitution = out.stuck ? 0.0 : r.restitution;
  out.contact_time = r.contact_time;
  out.steps = deck.steps;
  return out;
}

nbody::CriticalVelocity find_critical_velocity(const nbody::CollideSetup& s, double v_lo, double v_hi,
                                               double rel_precision, const RunOptions& ro, const std::string& dir) {
  int k = 0;
  return nbody::find_critical_velocity(
      [&](double v) {
        char name[32];
        std::snprintf(name, sizeof name, "/vcrit%03d", k++);
        return run_collision(s, v, ro, dir + name).stuck;
      },
      v_lo, v_hi, rel_precision);
}

// ------------------------------------------------------------------------------------------- chain
nbody::ChainResult run_chain(const nbody::ChainSetup& s, const RunOptions& ro, const std::string& dir, bool strict) {
  if (s.grains < 3 || s.grains > 100000) throw InputError("--grains", std::to_string(s.grains), "3 .. 100000");
  require_in_range("--amplitude", s.amplitude, 0.0, 5.0, "delta0");
  require_in_range("--threshold", s.threshold, 0.0, 1.0);
  // The embedded set-up (nbody::simulate_chain): along x at 2 r - delta0, first grain displaced by A delta0
  // towards the chain, released from rest; the last grain recorded every step.
  const auto pair = contact::pair_properties(s.material, s.radius, contact::Geometry::sphere_sphere, s.model.pair_options);
  const double d0 = pair.jkr.delta0, r = s.radius, spacing = 2.0 * r - d0;
  aggregate::Aggregate agg;
  for (int k = 0; k < s.grains; ++k) {
    agg.position.emplace_back(k * spacing, 0, 0);
    agg.radius.push_back(r);
    agg.material.push_back(0);
    if (k > 0) agg.contacts.emplace_back(k - 1, k);
  }
  agg.materials = {s.material.name};
  agg.position[0].x() += s.amplitude * d0;
  nbody::ChainResult res;
  res.distance = (s.grains - 1) * spacing;
  const double m = contact::sphere_mass(r, s.material.density);
  res.analytic = contact::chain_sound_speed(s.grains, r, d0, pair.jkr.k_n, m);
  res.analytic_infinite = contact::chain_sound_speed(0, r, d0, pair.jkr.k_n, m);
  DeckOptions d = deck_options(s.model, s.dt_fraction, strict);
  d.timestep = engine_dt({{s.material.name, s.radius}}, s.model, s.dt_fraction);
  ReleaseSpec rs;
  rs.record = s.grains - 1;
  rs.duration = 2.5 * res.distance / res.analytic;
  const Deck deck = build_release_deck(agg, {s.material}, rs, d);
  run_deck(deck, dir, ro);
  const Table t = read_print_file(dir + "/" + kRecordOut);
  const int ct = t.column("time"), cx = t.column("x"), cv = t.column("vx");
  const double x0 = deck.grains.position[static_cast<std::size_t>(rs.record)].x();
  std::vector<double> tt, u, vel;
  if (t.rows.front()[ct] > 0) {  // no row at step 0: the release state
    tt.push_back(0.0);
    u.push_back(0.0);
    vel.push_back(0.0);
  }
  for (const auto& row : t.rows) {
    tt.push_back(row[ct]);
    u.push_back(row[cx] - x0);
    vel.push_back(row[cv]);
  }
  nbody::chain_arrivals(res, tt, u, vel, s.threshold * s.amplitude * d0);
  return res;
}

// ------------------------------------------------------------------------------------------- wave
experiments::WaveResult run_wave(const aggregate::Aggregate& agg, const experiments::WaveSetup& s, const RunOptions& ro,
                                 const std::string& dir, bool strict) {
  experiments::WavePlan plan = experiments::plan_wave(agg, s);
  DeckOptions d = deck_options(s.model, s.dt_fraction, strict);
  d.timestep = engine_dt(classes_of(agg), s.model, s.dt_fraction);
  ResponseSpec rs;
  rs.pushed = plan.pushed;
  for (const auto& g : plan.result.grains) rs.watched.push_back(g.index);
  rs.direction = plan.direction;
  rs.force_per_grain = plan.direction * (s.force / static_cast<double>(plan.pushed.size()));
  rs.velocity_criterion = s.criterion == experiments::Response::velocity;
  rs.threshold = plan.result.threshold;
  rs.duration = plan.t_max;
  const Deck deck = build_response_deck(agg, plan.materials, rs, d);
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
  experiments::finish_wave(res, s);
  return res;
}

// ------------------------------------------------------------------------------------------- isotropic
experiments::IsotropicResult run_isotropic(const aggregate::Aggregate& agg_in, const experiments::IsotropicSetup& s,
                                           const RunOptions& ro, const std::string& dir) {
  require_in_range("--speed", s.edge_speed, 0.0, 100.0, "m/s");
  require_in_range("--margin", s.margin, 0.0, 1e-3, "m", true);
  require_in_range("--max-filling-factor", s.max_filling_factor, 0.0, 0.74);
  require_in_range("--max-pressure", s.max_pressure, 0.0, 1e12, "Pa");
  if (s.sample_steps < 1) throw InputError("sample steps", std::to_string(s.sample_steps), ">= 1");
  if (agg_in.size() < 2) throw InputError("aggregate", std::to_string(agg_in.size()) + " grains", ">= 2 grains");
  const std::vector<Material> mats = resolve_materials(agg_in);
  DeckOptions d = deck_options(s.model, s.dt_fraction, false);
  aggregate::Aggregate agg = agg_in;
  double r0 = 0, vol = 0;
  for (double r : agg.radius) {
    r0 += r;
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  r0 /= static_cast<double>(agg.size());
  // The embedded box: open directions bounding box (centres +- r) + margin, periodic ones the aggregate's box.
  Eigen::Vector3d lo = agg.position[0], hi = agg.position[0];
  const double margin = s.margin > 0 ? s.margin : 2.0 * r0;
  for (std::size_t i = 0; i < agg.size(); ++i) {
    lo = lo.cwiseMin(agg.position[i] - Eigen::Vector3d::Constant(agg.radius[i] + margin));
    hi = hi.cwiseMax(agg.position[i] + Eigen::Vector3d::Constant(agg.radius[i] + margin));
  }
  for (int k = 0; k < 3; ++k)
    if (agg.periodic[static_cast<std::size_t>(k)]) {
      lo[k] = agg.box_lo[k];
      hi[k] = agg.box_hi[k];
    }
  if (agg.any_periodic()) {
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
      const double target = ri + rj - contact::pair_properties(mi, ri, mj, rj, d.mapping.pair).jkr.delta0;
      if (dist > 0) f = std::min(f, target / dist);
    }
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    for (auto& x : agg.position) x = c + f * (x - c);
    lo = c + f * (lo - c);
    hi = c + f * (hi - c);
    agg.contacts.clear();
    agg.contact_n1.clear();
    agg.contact_n2.clear();
    agg.contact_twist.clear();
    agg.periodic = {false, false, false};
    d.touch = TouchPolicy::warn;
  }
  const Eigen::Vector3d L = hi - lo;
  const double L0 = L.mean(), V0 = L.prod();
  d.timestep = engine_dt(classes_of(agg_in), s.model, s.dt_fraction);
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
  is.box_lo = lo;
  is.box_hi = hi;
  is.edge_speed = s.edge_speed;
  is.sample_steps = S;
  is.steps = std::max(1L, samples) * S;
  is.max_pressure = s.max_pressure;
  const Deck deck = build_isotropic_deck(agg, mats, is, d);
  run_deck(deck, dir, ro);
  const Table t = read_print_file(dir + "/" + kIsotropicOut);
  const int cs = t.column("step"), ctime = t.column("time"), clx = t.column("lx"), cly = t.column("ly"),
            clz = t.column("lz"), cvol = t.column("vol"), cp = t.column("pressure"), cc = t.column("contact_sum");
  experiments::IsotropicResult res;
  res.grains = agg.size();
  res.dt = deck.timestep;
  for (const auto& row : t.rows) {
    if (row[cs] <= 0) continue;  // a setup row at step 0 (the embedded run samples after steps only)
    experiments::IsotropicSample x;
    x.time = row[ctime];
    x.edge = (row[clx] + row[cly] + row[clz]) / 3.0;
    x.volume = row[cvol];
    x.filling_factor = vol / x.volume;
    x.pressure = row[cp];
    x.coordination = row[cc] / static_cast<double>(agg.size());  // sum over atoms of contacts = 2 x contacts
    res.samples.push_back(x);
    res.steps = static_cast<long>(row[cs]);
    // The embedded run's stopping rules, in its order.
    if (x.filling_factor >= s.max_filling_factor) {
      res.stop_reason = "filling factor reached --max-filling-factor";
      break;
    }
    if (x.pressure >= s.max_pressure) {
      res.stop_reason = "pressure reached --max-pressure";
      break;
    }
    if (s.max_time > 0 && x.time >= s.max_time * (1.0 - 1e-12)) {
      res.stop_reason = "simulated time reached --max-time";
      break;
    }
    if (x.edge < 8.0 * r0) {
      res.stop_reason = "box edge below 8 monomer radii";
      break;
    }
  }
  if (res.samples.empty()) throw Error("LAMMPS isotropic run in " + dir + ": no samples");
  if (res.stop_reason.empty()) res.stop_reason = "end of the LAMMPS run (" + std::to_string(res.steps) + " steps)";
  return res;
}

// ------------------------------------------------------------------------------------------- walls
CompressRun run_compress(const aggregate::Aggregate& cake, const experiments::CompressSetup& s, const RunOptions& ro,
                         const std::string& dir) {
  if (s.walls != experiments::WallKind::grains)
    throw InputError("--walls", experiments::to_string(s.walls),
                     "grains with --engine lammps (fix wall/gran's JKR contacts never break in LAMMPS 29 Sep 2021, "
                     "trap 11)");
  if (!s.snapshot_filling_factors.empty())
    throw InputError("--snapshot", "set", "not with --engine lammps (no snapshots of LAMMPS runs yet)");
  // The embedded set-up fixes the geometry (axis, inner radius, S0, wall positions, sample travel).
  const experiments::Compression emb(cake, s);
  const std::vector<Material> mats = resolve_materials(cake);
  DeckOptions d = deck_options(s.model, s.dt_fraction, true);
  d.wall_radius = s.wall_radius;
  const double dt = emb.system().dt();
  d.timestep = dt;
  const double h0 = emb.initial_height(), r0 = emb.monomer_radius(), Rin = emb.inner_radius(), S0 = emb.initial_area();
  const double ds = s.sample_travel > 0 ? s.sample_travel : h0 / 500.0;
  const long K = std::max(1L, static_cast<long>(std::floor(ds / (s.wall_speed * dt))));
  double travel_max = s.max_compression * h0;
  travel_max = std::min(travel_max, h0 - 4.0 * r0);
  double t_max = travel_max / s.wall_speed;
  if (s.max_time > 0) t_max = std::min(t_max, s.max_time);
  WallsSpec w;
  w.axis_x = emb.axis().x();
  w.axis_y = emb.axis().y();
  w.z_bottom = emb.wall_z0().first;
  w.z_top = emb.wall_z0().second;
  w.speed = s.wall_speed;
  w.steps = static_cast<long>(std::ceil(t_max / dt)) + K;
  w.dump_every = K;
  if (s.area == experiments::AreaMode::initial) {
    w.halt_pressure = s.max_pressure;
    w.halt_area = S0;
  }
  const Deck deck = build_walls_deck(cake, mats, w, d);
  run_deck(deck, dir, ro);
  const Table t = read_print_file(dir + "/" + kCompressOut);
  const int cstep = t.column("step"), ctime = t.column("time"), czb = t.column("z_bottom"), czt = t.column("z_top"),
            cfb = t.column("F_bottom"), cft = t.column("F_top"), cwc = t.column("wall_contacts");
  // Frames: step -> (positions, contact counts) of the cake grains, in id order.
  const std::size_t n = cake.size();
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
    long step = -1;
    while (std::getline(in, line)) {
      if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
        if (!std::getline(in, line)) break;
        step = std::atol(line.c_str());
      } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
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
        if (got == n) frames.emplace(step, std::move(f));  // a frame cut off at the end is dropped
      }
    }
  }
  std::vector<int> free(n);
  for (std::size_t i = 0; i < n; ++i) free[i] = static_cast<int>(i);
  const experiments::CrossSection cs0 = experiments::cross_section(cake.position, cake.radius, free);
  CompressRun out;
  experiments::MaxFilter window(s.filter_steps);
  double sum_F = 0;
  long n_F = 0;
  bool started = s.start_contacts == 0, pending = false, done = false;
  double next_travel = 0;
  std::string stop;
  long last_step = 0;
  const Eigen::Vector2d axis = emb.axis();
  for (const auto& row : t.rows) {
    const long step = static_cast<long>(row[cstep]);
    if (step <= 0) continue;
    last_step = step;
    const double time = row[ctime];
    const double Fb = row[cfb], Ft = row[cft];
    const double F = 0.5 * (Fb + Ft);
    window.push(F);
    sum_F += F;
    ++n_F;
    const double travel = s.wall_speed * time;
    if (!started && row[cwc] >= s.start_contacts) {
      started = true;
      next_travel = travel;
    }
    if (started && travel >= next_travel) {
      pending = true;
      next_travel += ds;
    }
    const double z_lo = row[czb], z_hi = row[czt], height = z_hi - z_lo;
    auto fr = frames.find(step);
    if (pending && fr != frames.end()) {
      pending = false;
      experiments::CompressSample x;
      x.time = time;
      x.travel = travel;
      x.height = height;
      x.force_top = Ft;
      x.force_bottom = Fb;
      x.force_filtered = window.max();
      x.force_mean = n_F > 0 ? sum_F / static_cast<double>(n_F) : F;
      sum_F = 0;
      n_F = 0;
      const experiments::CrossSection cs = experiments::cross_section(fr->second.x, cake.radius, free);
      x.area_hull = cs.hull;
      x.area_gyration = cs.gyration;
      x.growth_hull = cs.hull / cs0.hull;
      x.growth_gyration = cs.gyration / cs0.gyration;
      x.pressure_initial_area = x.force_filtered / S0;
      x.pressure_current_area = x.force_filtered / cs.hull;
      const double S = s.area == experiments::AreaMode::initial ? S0 : cs.hull;
      x.pressure_mean = x.force_mean / S;
      x.pressure = s.mean_pressure ? x.pressure_mean : x.force_filtered / S;
      // Inner-cylinder filling factor: exact partial volumes, as Compression::filling_factor.
      const double R2 = Rin - r0;
      double v1 = 0, v2 = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = fr->second.x[i];
        const double r = cake.radius[i];
        const double dd = std::hypot(p.x() - axis.x(), p.y() - axis.y());
        v1 += aggregate::sphere_cylinder_volume(r, dd, p.z(), Rin, z_lo, z_hi);
        v2 += aggregate::sphere_cylinder_volume(r, dd, p.z(), R2, z_lo, z_hi);
      }
      x.filling_factor = v1 / (std::numbers::pi * Rin * Rin * height);
      x.filling_factor_narrow = v2 / (std::numbers::pi * R2 * R2 * height);
      x.filling_factor_error = std::abs(x.filling_factor - x.filling_factor_narrow);
      x.wall_contacts = static_cast<long>(row[cwc]);
      x.contacts = static_cast<long>(std::lround((fr->second.contact_sum - row[cwc]) / 2.0));
      x.coordination = 2.0 * static_cast<double>(x.contacts) / static_cast<double>(n);
      out.samples.push_back(x);
      if (x.pressure_mean >= s.max_pressure) {
        done = true;
        stop = "pressure reached --max-pressure";
      } else if (x.height <= (1.0 - s.max_compression) * h0) {
        done = true;
        stop = "height reached (1 - --max-compression) of the initial height";
      }
    }
    if (!done && s.max_time > 0 && time >= s.max_time) {
      done = true;
      stop = "simulated time reached --max-time";
    }
    if (!done && height <= 4.0 * r0) {
      done = true;
      stop = "walls closer than 4 monomer radii";
    }
    if (done) break;
  }
  out.info.setup = s;
  out.info.engine = "lammps";
  out.info.model = "LAMMPS pair_style granular (jkr, damping " + std::string(to_string(d.mapping.damping)) +
                   ", linear_history, rolling sds, twisting " + std::string(to_string(d.mapping.twisting)) + ")";
  out.info.dt = deck.timestep;
  out.info.grains = n;
  out.info.monomer_radius = r0;
  out.info.inner_radius = Rin;
  out.info.initial_height = h0;
  out.info.initial_area = S0;
  out.info.initial_hull_area = emb.initial_hull_area();
  out.info.steps = last_step;
  out.info.stop_reason = done ? stop : "end of the LAMMPS run (" + std::to_string(last_step) + " steps)";
  return out;
}

}  // namespace dustcake::lammps
