#include "dustcake/experiments/compress.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dustcake/aggregate/overlap.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/h5.hpp"
#include "dustcake/io/atomic_file.hpp"

namespace dustcake::experiments {

namespace {
constexpr std::array<Keyword<WallKind>, 3> kWalls{
    {{WallKind::grains, "grains"}, {WallKind::flat, "flat"}, {WallKind::grains, "grain"}}};
constexpr std::array<Keyword<AreaMode>, 2> kAreas{{{AreaMode::initial, "initial"}, {AreaMode::current, "current"}}};
}  // namespace

WallKind parse_wall_kind(const std::string& s) {
  return parse_keyword(kWalls, s, "--walls", "grains (PD08 wall grains) or flat");
}
std::string to_string(WallKind w) { return std::string(keyword_of(kWalls, w)); }
AreaMode parse_area_mode(const std::string& s) { return parse_keyword(kAreas, s, "--area"); }
std::string to_string(AreaMode a) { return std::string(keyword_of(kAreas, a)); }

CompressSetup::CompressSetup() { nbody::apply_preset("default", model); }

MaxFilter::MaxFilter(int n) {
  if (n < 1) throw InputError("filter length", std::to_string(n), ">= 1");
  m_buf.assign(static_cast<std::size_t>(n), 0.0);
}
void MaxFilter::push(double v) {
  m_buf[static_cast<std::size_t>(m_pushed % static_cast<long>(m_buf.size()))] = v;
  ++m_pushed;
}
double MaxFilter::max() const {
  if (m_pushed == 0) return 0.0;
  const auto n = static_cast<long>(std::min<long>(m_pushed, static_cast<long>(m_buf.size())));
  return *std::max_element(m_buf.begin(), m_buf.begin() + n);
}
void MaxFilter::restore(std::vector<double> buf, long pushed) {
  if (buf.size() != m_buf.size()) throw IoError("checkpoint: filter window of the wrong size");
  m_buf = std::move(buf);
  m_pushed = pushed;
}

namespace {
void validate(const CompressSetup& s) {
  require_in_range("--wall-radius", s.wall_radius, 1e-7, 1e-2, "m");
  require_in_range("--speed", s.wall_speed, 1e-6, 100.0, "m/s");
  require_in_range("--wall-gap", s.wall_gap, 0.0, 1e-4, "m", true);
  require_in_range("--inner-radius", s.inner_radius, 0.0, 1.0, "m", true);
  if (s.filter_steps < 1 || s.filter_steps > 100000)
    throw InputError("--filter", std::to_string(s.filter_steps), "1 .. 100000 steps (1 = off)");
  if (s.start_contacts < 0 || s.start_contacts > 1000000)
    throw InputError("--start-contacts", std::to_string(s.start_contacts), "0 .. 1000000");
  require_in_range("--max-pressure", s.max_pressure, 0.0, 1e12, "Pa");
  require_in_range("--max-compression", s.max_compression, 0.0, 0.95);
  require_in_range("--sample", s.sample_travel, 0.0, 1.0, "m", true);
  require_in_range("--max-time", s.max_time, 0.0, 1e3, "s", true);
  for (double p : s.snapshot_filling_factors) require_in_range("--snapshot", p, 0.0, 0.74);
}
}  // namespace

Compression::Compression(const aggregate::Aggregate& cake, const CompressSetup& setup) : m_setup(setup) {
  validate(m_setup);
  std::sort(m_setup.snapshot_filling_factors.begin(), m_setup.snapshot_filling_factors.end());
  if (cake.size() < 2) throw InputError("aggregate", std::to_string(cake.size()) + " grains", ">= 2 grains");
  if (cake.any_periodic())
    throw InputError("aggregate", "periodic", "an open (non-periodic) cake for compression between walls");
  m_base = cake;
  build(cake);
}

WallPlan plan_walls(const aggregate::Aggregate& cake, const CompressSetup& s) {
  const std::size_t n = cake.size();
  WallPlan p;
  p.grains = n;
  for (double r : cake.radius) p.r0 += r;
  p.r0 /= static_cast<double>(n);
  std::vector<int> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<int>(i);
  const CrossSection cs0 = cross_section(cake.position, cake.radius, all);
  p.hull0 = cs0.hull;
  p.gyration0 = cs0.gyration;
  if (cake.cut.kind == "cylinder") {
    p.axis = Eigen::Vector2d(cake.cut.centre.x(), cake.cut.centre.y());
    p.S0 = std::numbers::pi * 0.25 * cake.cut.diameter * cake.cut.diameter;
    p.inner_radius = s.inner_radius > 0 ? s.inner_radius : 0.5 * cake.cut.diameter - p.r0;
  } else {
    p.axis = cs0.centroid;
    p.S0 = cs0.hull;
    p.inner_radius = s.inner_radius > 0 ? s.inner_radius : std::sqrt(cs0.hull / std::numbers::pi) - 2.0 * p.r0;
  }
  if (!(p.inner_radius > p.r0))
    throw InputError("--inner-radius", format_number(p.inner_radius) + " m", "> the monomer radius " + format_number(p.r0) + " m");
  // Wall positions: as close as possible without overlapping any grain (+ gap).
  const double Rw = s.wall_radius;
  double z_top = -1e300, z_bot = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& x = cake.position[i];
    const double r = cake.radius[i];
    if (s.walls == WallKind::grains) {
      const double rho = std::hypot(x.x() - p.axis.x(), x.y() - p.axis.y());
      const double reach = r + Rw + s.wall_gap;
      if (rho >= reach) continue;
      const double dz = std::sqrt(reach * reach - rho * rho);
      z_top = std::max(z_top, x.z() + dz);
      z_bot = std::min(z_bot, x.z() - dz);
    } else {
      z_top = std::max(z_top, x.z() + r + s.wall_gap);
      z_bot = std::min(z_bot, x.z() - r - s.wall_gap);
    }
  }
  p.z_top0 = z_top;
  p.z_bottom0 = z_bot;
  return p;
}

bool wall_sample_due(const CompressSetup& s, double ds, double F, double travel, long wall_contacts, MaxFilter& window,
                     double& sum_F, long& n_F, bool& started, double& next_travel) {
  window.push(F);
  sum_F += F;
  ++n_F;
  if (!started && wall_contacts >= s.start_contacts) {
    started = true;
    next_travel = travel;
  }
  if (!(started && travel >= next_travel)) return false;
  next_travel += ds;
  return true;
}

std::pair<double, double> inner_filling_factor(const WallPlan& plan, const std::vector<Eigen::Vector3d>& x,
                                               const std::vector<double>& r, double z_lo, double z_hi) {
  const double Rin = plan.inner_radius, R2 = Rin - plan.r0;
  double v1 = 0, v2 = 0;
  for (std::size_t i = 0; i < plan.grains; ++i) {
    const auto& p = x[i];
    const double d = std::hypot(p.x() - plan.axis.x(), p.y() - plan.axis.y());
    v1 += aggregate::sphere_cylinder_volume(r[i], d, p.z(), Rin, z_lo, z_hi);
    v2 += aggregate::sphere_cylinder_volume(r[i], d, p.z(), R2, z_lo, z_hi);
  }
  const double h = z_hi - z_lo;
  return {v1 / (std::numbers::pi * Rin * Rin * h), v2 / (std::numbers::pi * R2 * R2 * h)};
}

CompressSample wall_sample(const CompressSetup& s, const WallPlan& plan, const WallFrame& f, const MaxFilter& window,
                           double& sum_F, long& n_F) {
  CompressSample x;
  x.time = f.time;
  x.travel = s.wall_speed * f.time;
  x.height = f.z_hi - f.z_lo;
  x.force_top = f.force_top;
  x.force_bottom = f.force_bottom;
  x.force_filtered = window.max();
  x.force_mean = n_F > 0 ? sum_F / static_cast<double>(n_F) : 0.5 * (f.force_top + f.force_bottom);
  sum_F = 0;
  n_F = 0;
  std::vector<int> cake(plan.grains);
  for (std::size_t i = 0; i < plan.grains; ++i) cake[i] = static_cast<int>(i);
  const CrossSection cs = cross_section(*f.positions, *f.radii, cake);
  x.area_hull = cs.hull;
  x.area_gyration = cs.gyration;
  x.growth_hull = cs.hull / plan.hull0;
  x.growth_gyration = cs.gyration / plan.gyration0;
  x.pressure_initial_area = x.force_filtered / plan.S0;
  x.pressure_current_area = x.force_filtered / cs.hull;
  const double S = s.area == AreaMode::initial ? plan.S0 : cs.hull;
  x.pressure_mean = x.force_mean / S;
  x.pressure = s.mean_pressure ? x.pressure_mean : x.force_filtered / S;
  const auto [phi, phi_n] = inner_filling_factor(plan, *f.positions, *f.radii, f.z_lo, f.z_hi);
  x.filling_factor = phi;
  x.filling_factor_narrow = phi_n;
  x.filling_factor_error = std::abs(phi - phi_n);
  x.contacts = f.contacts;
  x.wall_contacts = f.wall_contacts;
  x.coordination = 2.0 * static_cast<double>(f.contacts) / static_cast<double>(plan.grains);
  return x;
}

std::string wall_sample_stop(const CompressSetup& s, const CompressSample& x, double h0) {
  if (x.pressure_mean >= s.max_pressure) return "pressure reached --max-pressure";
  if (x.height <= (1.0 - s.max_compression) * h0) return "height reached (1 - --max-compression) of the initial height";
  return "";
}

std::string wall_step_stop(const CompressSetup& s, double time, double height, double r0) {
  if (s.max_time > 0 && time >= s.max_time) return "simulated time reached --max-time";
  if (height <= 4.0 * r0) return "walls closer than 4 monomer radii";
  return "";
}

WallPlan Compression::plan() const {
  WallPlan p;
  p.grains = m_free.size();
  p.r0 = m_r0;
  p.axis = m_axis;
  p.inner_radius = m_Rin;
  p.S0 = m_S0;
  const CrossSection cs0 = cross_section(m_grains.position, m_grains.radius, m_free);
  p.hull0 = cs0.hull;
  p.gyration0 = cs0.gyration;
  p.z_bottom0 = m_z_bot0;
  p.z_top0 = m_z_top0;
  return p;
}

void Compression::build(const aggregate::Aggregate& cake) {
  const std::size_t n = cake.size();
  const WallPlan p = plan_walls(cake, m_setup);
  m_r0 = p.r0;
  for (std::size_t i = 0; i < n; ++i) m_free.push_back(static_cast<int>(i));
  m_A0 = p.hull0;
  m_axis = p.axis;
  m_S0 = p.S0;
  m_Rin = p.inner_radius;
  const double Rw = m_setup.wall_radius;
  const double z_top = p.z_top0, z_bot = p.z_bottom0;
  m_z_top0 = z_top;
  m_z_bot0 = z_bot;
  aggregate::Aggregate full;
  full.position = cake.position;
  full.radius = cake.radius;
  full.material = cake.material;
  full.materials = cake.materials;
  if (m_setup.walls == WallKind::grains) {
    for (int k = 0; k < 2; ++k) {
      m_wall_grain[k] = static_cast<int>(full.size());
      full.position.emplace_back(m_axis.x(), m_axis.y(), k == 0 ? z_bot : z_top);
      full.radius.push_back(Rw);
      full.material.push_back(cake.material[0]);
    }
  }
  m_grains = full;  // no contacts: what a resumed run rebuilds the System from
  full.contacts = cake.contacts;
  nbody::EngineOptions opt;
  opt.model = m_setup.model;
  opt.dt_fraction = m_setup.dt_fraction;
  m_sys = std::make_unique<nbody::System>(full, opt);
  if (m_setup.walls == WallKind::grains) {
    m_sys->set_prescribed(m_wall_grain[0], Eigen::Vector3d::Zero());
    m_sys->set_prescribed(m_wall_grain[1], Eigen::Vector3d(0, 0, -m_setup.wall_speed));
  } else {
    nbody::Wall b, t;
    b.point0 = Eigen::Vector3d(m_axis.x(), m_axis.y(), z_bot);
    b.normal = Eigen::Vector3d::UnitZ();
    t.point0 = Eigen::Vector3d(m_axis.x(), m_axis.y(), z_top);
    t.normal = -Eigen::Vector3d::UnitZ();
    t.velocity = Eigen::Vector3d(0, 0, -m_setup.wall_speed);
    b.material = t.material = cake.material[0];
    m_sys->add_wall(b);
    m_sys->add_wall(t);
  }
  m_sys->refresh_forces();
  m_h0 = height();
  m_ds = m_setup.sample_travel > 0 ? m_setup.sample_travel : m_h0 / 500.0;
  m_window = MaxFilter(m_setup.filter_steps);
  if (m_setup.start_contacts == 0) m_started = true;
}

double Compression::height() const {
  if (m_setup.walls == WallKind::grains)
    return m_sys->positions()[static_cast<std::size_t>(m_wall_grain[1])].z() -
           m_sys->positions()[static_cast<std::size_t>(m_wall_grain[0])].z() - 2.0 * m_setup.wall_radius;
  const double t = m_sys->time();
  return m_sys->walls()[1].point(t).z() - m_sys->walls()[0].point(t).z();
}

double Compression::wall_force(int which) const {
  // Force of the grains on the wall, along the wall's inward normal reversed (> 0 compressive).
  if (m_setup.walls == WallKind::grains) {
    const double fz = m_sys->forces()[static_cast<std::size_t>(m_wall_grain[which])].z();
    return which == 0 ? -fz : fz;
  }
  const double fz = m_sys->walls()[static_cast<std::size_t>(which)].force.z();
  return which == 0 ? -fz : fz;
}

long Compression::wall_contact_count() const {
  long k = 0;
  for (const auto& c : m_sys->contacts())
    if (c.wall() || c.j == m_wall_grain[0] || c.j == m_wall_grain[1] || c.i == m_wall_grain[0] || c.i == m_wall_grain[1])
      ++k;
  return k;
}

std::pair<double, double> Compression::filling_factor() const {
  const auto [z_lo, z_hi] = wall_faces();
  return inner_filling_factor(plan(), m_sys->positions(), m_sys->radii(), z_lo, z_hi);
}

std::pair<double, double> Compression::wall_faces() const {
  if (m_setup.walls == WallKind::grains)
    return {m_sys->positions()[static_cast<std::size_t>(m_wall_grain[0])].z() + m_setup.wall_radius,
            m_sys->positions()[static_cast<std::size_t>(m_wall_grain[1])].z() - m_setup.wall_radius};
  return {m_sys->walls()[0].point(m_sys->time()).z(), m_sys->walls()[1].point(m_sys->time()).z()};
}

aggregate::Aggregate Compression::cake() const {
  auto a = snapshot(*m_sys, m_base, m_free);
  a.set_provenance("compressed_from", m_base.provenance_value("builder"));
  return a;
}

void Compression::take_sample() {
  long grain_contacts = 0;
  for (const auto& c : m_sys->contacts())
    if (!c.wall() && c.i != m_wall_grain[0] && c.i != m_wall_grain[1] && c.j != m_wall_grain[0] && c.j != m_wall_grain[1])
      ++grain_contacts;
  WallFrame f;
  f.time = m_sys->time();
  std::tie(f.z_lo, f.z_hi) = wall_faces();
  f.force_top = wall_force(1);
  f.force_bottom = wall_force(0);
  f.positions = &m_sys->positions();
  f.radii = &m_sys->radii();
  f.contacts = grain_contacts;
  f.wall_contacts = static_cast<long>(m_sys->contacts().size()) - grain_contacts;
  const CompressSample s = wall_sample(m_setup, plan(), f, m_window, m_sum_F, m_n_F);
  const double phi = s.filling_factor;
  m_samples.push_back(s);
  m_last_P = s.pressure_mean;
  while (m_next_snapshot < m_setup.snapshot_filling_factors.size() &&
         phi >= m_setup.snapshot_filling_factors[m_next_snapshot]) {
    CompressSnapshot snap{phi, s.pressure, cake()};
    snap.cake.set_provenance("snapshot_filling_factor", format_number(phi));
    snap.cake.set_provenance("snapshot_pressure_Pa", format_number(s.pressure));
    if (on_snapshot) on_snapshot(snap);
    m_snapshots.push_back(std::move(snap));
    ++m_next_snapshot;
  }
  m_stop = wall_sample_stop(m_setup, s, m_h0);
  m_done = !m_stop.empty();
}

void Compression::step_once() {
  m_sys->step();
  ++m_step;
  const double F = 0.5 * (wall_force(0) + wall_force(1));
  const double travel = m_setup.wall_speed * m_sys->time();
  if (wall_sample_due(m_setup, m_ds, F, travel, m_started ? 0 : wall_contact_count(), m_window, m_sum_F, m_n_F,
                      m_started, m_next_travel))
    take_sample();
  if (!m_done) {
    m_stop = wall_step_stop(m_setup, m_sys->time(), height(), m_r0);
    m_done = !m_stop.empty();
  }
}

void Compression::advance(long max_steps) {
  for (long k = 0; !m_done && (max_steps <= 0 || k < max_steps); ++k) step_once();
}

double Compression::progress() const {
  const double f_travel = (m_h0 - height()) / (m_setup.max_compression * m_h0);
  double f_p = 0;
  if (m_last_P > 1.0) f_p = std::log(m_last_P) / std::log(std::max(m_setup.max_pressure, 10.0));
  double f = std::max(f_travel, f_p);
  if (m_setup.max_time > 0) f = std::max(f, m_sys->time() / m_setup.max_time);
  return m_done ? 1.0 : std::clamp(f, 0.0, 1.0);
}

// ------------------------------------------------------------------------------------------- checkpoints
namespace {
// Sample columns, in CSV order: name, unit, accessor.
struct Column {
  const char* name;
  double CompressSample::* d;
  long CompressSample::* l;
};
const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"time_s", &CompressSample::time, nullptr},
      {"travel_m", &CompressSample::travel, nullptr},
      {"height_m", &CompressSample::height, nullptr},
      {"pressure_Pa", &CompressSample::pressure, nullptr},
      {"filling_factor", &CompressSample::filling_factor, nullptr},
      {"filling_factor_narrow", &CompressSample::filling_factor_narrow, nullptr},
      {"filling_factor_error", &CompressSample::filling_factor_error, nullptr},
      {"pressure_initial_area_Pa", &CompressSample::pressure_initial_area, nullptr},
      {"pressure_current_area_Pa", &CompressSample::pressure_current_area, nullptr},
      {"pressure_mean_Pa", &CompressSample::pressure_mean, nullptr},
      {"force_filtered_N", &CompressSample::force_filtered, nullptr},
      {"force_mean_N", &CompressSample::force_mean, nullptr},
      {"force_top_N", &CompressSample::force_top, nullptr},
      {"force_bottom_N", &CompressSample::force_bottom, nullptr},
      {"area_hull_m2", &CompressSample::area_hull, nullptr},
      {"area_gyration_m2", &CompressSample::area_gyration, nullptr},
      {"growth_hull", &CompressSample::growth_hull, nullptr},
      {"growth_gyration", &CompressSample::growth_gyration, nullptr},
      {"coordination", &CompressSample::coordination, nullptr},
      {"wall_contacts", nullptr, &CompressSample::wall_contacts},
      {"contacts", nullptr, &CompressSample::contacts},
  };
  return c;
}
}  // namespace

Checkpoint Compression::checkpoint() const {
  Checkpoint c;
  c.kind = "compress";
  c.grains = m_grains;
  c.system = m_sys->save_state();
  const auto& s = m_setup;
  c.set("walls", to_string(s.walls));
  c.set("area", to_string(s.area));
  store_model(c, s.model);
  c.set("wall_radius", s.wall_radius);
  c.set("wall_speed", s.wall_speed);
  c.set("wall_gap", s.wall_gap);
  c.set("dt_fraction", s.dt_fraction);
  c.set("inner_radius_setup", s.inner_radius);
  c.set("filter_steps", s.filter_steps);
  c.set("mean_pressure", s.mean_pressure ? 1.0 : 0.0);
  c.set("start_contacts", s.start_contacts);
  c.set("max_pressure", s.max_pressure);
  c.set("max_compression", s.max_compression);
  c.set("sample_travel", s.sample_travel);
  c.set("max_time", s.max_time);
  c.set("snapshot_filling_factors", s.snapshot_filling_factors);
  c.set("wall_grain_bottom", m_wall_grain[0]);
  c.set("wall_grain_top", m_wall_grain[1]);
  c.set("cake_grains", static_cast<double>(m_free.size()));
  c.set("axis_x", m_axis.x());
  c.set("axis_y", m_axis.y());
  c.set("r0", m_r0);
  c.set("inner_radius", m_Rin);
  c.set("h0", m_h0);
  c.set("S0", m_S0);
  c.set("A0", m_A0);
  c.set("ds", m_ds);
  c.set("z_top0", m_z_top0);
  c.set("z_bot0", m_z_bot0);
  c.set("step", static_cast<double>(m_step));
  c.set("started", m_started ? 1.0 : 0.0);
  c.set("done", m_done ? 1.0 : 0.0);
  c.set("stop", m_stop);
  c.set("window", m_window.buffer());
  c.set("window_pos", static_cast<double>(m_window.pushed()));
  c.set("sum_F", m_sum_F);
  c.set("n_F", static_cast<double>(m_n_F));
  c.set("next_travel", m_next_travel);
  c.set("last_P", m_last_P);
  c.set("next_snapshot", static_cast<double>(m_next_snapshot));
  c.set("cut_kind", m_base.cut.kind);
  for (const auto& col : columns()) {
    std::vector<double> v;
    for (const auto& smp : m_samples) v.push_back(col.d ? smp.*(col.d) : static_cast<double>(smp.*(col.l)));
    c.set(std::string("sample.") + col.name, v);
  }
  return c;
}

Compression::Compression(const Checkpoint& c) {
  if (c.kind != "compress") throw IoError("checkpoint kind '" + c.kind + "' is not a compression run");
  auto& s = m_setup;
  s.walls = parse_wall_kind(c.string("walls"));
  s.area = parse_area_mode(c.string("area"));
  s.model = load_model(c);
  s.wall_radius = c.scalar("wall_radius");
  s.wall_speed = c.scalar("wall_speed");
  s.wall_gap = c.scalar("wall_gap");
  s.dt_fraction = c.scalar("dt_fraction");
  s.inner_radius = c.scalar("inner_radius_setup");
  s.filter_steps = static_cast<int>(c.scalar("filter_steps"));
  s.mean_pressure = c.scalar("mean_pressure") != 0.0;
  s.start_contacts = static_cast<int>(c.scalar("start_contacts"));
  s.max_pressure = c.scalar("max_pressure");
  s.max_compression = c.scalar("max_compression");
  s.sample_travel = c.scalar("sample_travel");
  s.max_time = c.scalar("max_time");
  s.snapshot_filling_factors = c.array("snapshot_filling_factors");
  m_wall_grain[0] = static_cast<int>(c.scalar("wall_grain_bottom"));
  m_wall_grain[1] = static_cast<int>(c.scalar("wall_grain_top"));
  const auto ncake = static_cast<std::size_t>(c.scalar("cake_grains"));
  m_grains = c.grains;
  if (ncake > m_grains.size()) throw IoError("checkpoint: more cake grains than grains");
  for (std::size_t i = 0; i < ncake; ++i) m_free.push_back(static_cast<int>(i));
  m_base.position.assign(m_grains.position.begin(), m_grains.position.begin() + static_cast<long>(ncake));
  m_base.radius.assign(m_grains.radius.begin(), m_grains.radius.begin() + static_cast<long>(ncake));
  m_base.material.assign(m_grains.material.begin(), m_grains.material.begin() + static_cast<long>(ncake));
  m_base.materials = m_grains.materials;
  m_base.cut.kind = c.string("cut_kind");
  m_axis = Eigen::Vector2d(c.scalar("axis_x"), c.scalar("axis_y"));
  m_r0 = c.scalar("r0");
  m_Rin = c.scalar("inner_radius");
  m_h0 = c.scalar("h0");
  m_S0 = c.scalar("S0");
  m_A0 = c.scalar("A0");
  m_ds = c.scalar("ds");
  m_z_top0 = c.scalar("z_top0");
  m_z_bot0 = c.scalar("z_bot0");
  m_step = static_cast<long>(c.scalar("step"));
  m_started = c.scalar("started") != 0.0;
  m_done = c.scalar("done") != 0.0;
  m_stop = c.string("stop");
  m_window = MaxFilter(s.filter_steps);
  m_window.restore(c.array("window"), static_cast<long>(c.scalar("window_pos")));
  m_sum_F = c.scalar("sum_F");
  m_n_F = static_cast<long>(c.scalar("n_F"));
  m_next_travel = c.scalar("next_travel");
  m_last_P = c.scalar("last_P");
  m_next_snapshot = static_cast<std::size_t>(c.scalar("next_snapshot"));
  std::size_t ns = c.array("sample.time_s").size();
  m_samples.resize(ns);
  for (const auto& col : columns()) {
    const auto& v = c.array(std::string("sample.") + col.name);
    if (v.size() != ns) throw IoError(std::string("checkpoint: sample column ") + col.name + " has the wrong length");
    for (std::size_t k = 0; k < ns; ++k) {
      if (col.d)
        m_samples[k].*(col.d) = v[k];
      else
        m_samples[k].*(col.l) = static_cast<long>(v[k]);
    }
  }
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  m_sys = std::make_unique<nbody::System>(m_grains, opt);
  m_sys->restore_state(c.system);
}

void run(Compression& c, const RunControl& rc) {
  Progress bar("compress", rc.progress);
  CheckpointTimer timer(rc.checkpoint_steps, rc.checkpoint_seconds);
  timer.reset(c.steps());
  const long chunk = 200;
  long done_here = 0;
  while (!c.done()) {
    long n = chunk;
    if (rc.stop_after_steps > 0) n = std::min(n, rc.stop_after_steps - done_here);
    if (n <= 0) break;
    c.advance(n);
    done_here += n;
    if (!rc.checkpoint_path.empty() && timer.due(c.steps())) {
      write_checkpoint(rc.checkpoint_path, c.checkpoint());
      timer.reset(c.steps());
    }
    if (!c.samples().empty()) {
      const auto& s = c.samples().back();
      std::ostringstream os;
      os.precision(3);
      os << "P = " << s.pressure << " Pa  phi = " << s.filling_factor;
      bar.update(c.progress(), os.str());
    } else {
      bar.update(c.progress(), "approaching");
    }
  }
  bar.finish();
  if (!rc.checkpoint_path.empty() && !c.done()) write_checkpoint(rc.checkpoint_path, c.checkpoint());
}

std::string compress_csv(const Compression& c) {
  std::ostringstream os;
  os.precision(10);
  os << "dustcake compress: " << c.grains() << " grains, walls " << to_string(c.setup().walls) << ", speed "
     << c.setup().wall_speed << " m/s, S0 " << c.initial_area() << " m^2, inner radius " << c.inner_radius()
     << " m, filter " << c.setup().filter_steps << " steps, area " << to_string(c.setup().area);
  return compress_csv(c.samples(), os.str());
}

std::string compress_csv(const std::vector<CompressSample>& samples, const std::string& comment) {
  std::ostringstream os;
  os.precision(10);
  os << "# " << comment << "\n";
  bool first = true;
  for (const auto& col : columns()) {
    os << (first ? "" : ",") << col.name;
    first = false;
  }
  os << "\n";
  for (const auto& s : samples) {
    first = true;
    for (const auto& col : columns()) {
      os << (first ? "" : ",");
      if (col.d)
        os << s.*(col.d);
      else
        os << s.*(col.l);
      first = false;
    }
    os << "\n";
  }
  return os.str();
}

CompressRunInfo run_info(const Compression& c) {
  CompressRunInfo r;
  r.setup = c.setup();
  r.dt = c.system().dt();
  r.grains = c.grains();
  r.monomer_radius = c.monomer_radius();
  r.inner_radius = c.inner_radius();
  r.initial_height = c.initial_height();
  r.initial_area = c.initial_area();
  r.initial_hull_area = c.initial_hull_area();
  r.steps = c.steps();
  r.stop_reason = c.stop_reason();
  r.model = nbody::ContactModel(c.setup().model).describe();
  return r;
}

void write_compress_hdf5(const Compression& c, const std::string& path, const std::string& command_line) {
  write_compress_hdf5(run_info(c), c.samples(), path, command_line);
}

void write_compress_hdf5(const CompressRunInfo& c, const std::vector<CompressSample>& samples, const std::string& path,
                         const std::string& command_line) {
  io::AtomicOutput out(path);
  {
    h5::Handle f = h5::create_file(out.tmp_path());
    h5::attr_string(f, "format", "dustcake-compress");
    h5::attr_double(f, "format_version", 1);
    h5::attr_string(f, "dustcake_version", std::string(version_string) + " (" + git_sha + ")");
    h5::attr_string(f, "command_line", command_line);
    h5::attr_string(f, "engine", c.engine);
    const auto& s = c.setup;
    h5::attr_string(f, "walls", to_string(s.walls));
    h5::attr_string(f, "area_mode", to_string(s.area));
    h5::attr_string(f, "pressure_from", s.mean_pressure ? "mean" : "max-filter");
    h5::attr_string(f, "model", c.model);
    h5::attr_double(f, "wall_radius_m", s.wall_radius);
    h5::attr_double(f, "wall_speed_m_per_s", s.wall_speed);
    h5::attr_double(f, "dt_s", c.dt);
    h5::attr_double(f, "dt_fraction", s.dt_fraction);
    h5::attr_double(f, "filter_steps", s.filter_steps);
    h5::attr_double(f, "start_contacts", s.start_contacts);
    h5::attr_double(f, "grains", static_cast<double>(c.grains));
    h5::attr_double(f, "monomer_radius_m", c.monomer_radius);
    h5::attr_double(f, "inner_radius_m", c.inner_radius);
    h5::attr_double(f, "initial_height_m", c.initial_height);
    h5::attr_double(f, "initial_area_m2", c.initial_area);
    h5::attr_double(f, "initial_hull_area_m2", c.initial_hull_area);
    h5::attr_double(f, "steps", static_cast<double>(c.steps));
    h5::attr_string(f, "stop_reason", c.stop_reason);
    h5::Handle g = h5::create_group(f, "curve", path);
    for (const auto& col : columns()) {
      std::vector<double> v;
      for (const auto& smp : samples) v.push_back(col.d ? smp.*(col.d) : static_cast<double>(smp.*(col.l)));
      h5::write_doubles(g, col.name, v, path);
    }
  }
  out.commit();
}

}  // namespace dustcake::experiments
