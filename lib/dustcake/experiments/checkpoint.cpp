#include "dustcake/experiments/checkpoint.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/h5.hpp"
#include "dustcake/io/atomic_file.hpp"

namespace dustcake::experiments {

namespace {
constexpr double kFormatVersion = 1;
constexpr std::size_t kContactScalarCount = 11;
constexpr const char* kContactScalars =
    "delta_m a_m fn_el_N fn_damp_N d_roll_J d_slide_J d_twist_J p_damp_W u_roll_J u_slide_J u_twist_J";

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void write_state(hid_t g, const nbody::SystemState& s, const std::string& f) {
  h5::attr_double(g, "time_s", s.time);
  h5::attr_double(g, "dt_s", s.dt);
  h5::attr_double(g, "skin_m", s.skin);
  h5::attr_double(g, "external_work_J", s.external_work);
  h5::write_longs(g, "counters", {s.rebuilds, s.events.onsets, s.events.ruptures, s.events.clamped}, f);
  const auto& d = s.dissipated;
  h5::write_doubles(g, "dissipated_J",
                    {d.rolling, d.sliding, d.twisting, d.asperity, d.damping, d.onset, d.breaking, d.event}, f);
  h5::write_vec3(g, "x", s.x, f);
  h5::write_vec3(g, "v", s.v, f);
  h5::write_vec3(g, "w", s.w, f);
  h5::write_vec3(g, "F", s.F, f);
  h5::write_vec3(g, "T", s.T, f);
  h5::write_vec3(g, "F_ext", s.F_ext, f);
  h5::write_vec3(g, "x_build", s.x_build, f);
  h5::write_longs(g, "prescribed", std::vector<long long>(s.prescribed.begin(), s.prescribed.end()), f);
  // contacts: every field of nbody::Contact except the derived pt and cand
  std::vector<long long> ij, asp;
  std::vector<double> sc, hist;
  std::vector<Eigen::Vector3d> n1, n2, anchor, n, F1, M1, M2, Ft;
  for (const auto& c : s.contacts) {
    ij.insert(ij.end(), {c.i, c.j});
    asp.push_back(c.asperity_taken ? 1 : 0);
    sc.insert(sc.end(), {c.delta, c.a, c.fn_el, c.fn_damp, c.d_roll, c.d_slide, c.d_twist, c.p_damp, c.u_roll,
                         c.u_slide, c.u_twist});
    hist.insert(hist.end(), c.s.hist.begin(), c.s.hist.end());
    n1.push_back(c.s.n1);
    n2.push_back(c.s.n2);
    anchor.push_back(c.s.anchor);
    n.push_back(c.n);
    F1.push_back(c.F1);
    M1.push_back(c.M1);
    M2.push_back(c.M2);
    Ft.push_back(c.Ft);
  }
  h5::Handle cg = h5::create_group(g, "contacts", f);
  h5::attr_string(cg, "scalar_columns", kContactScalars);
  h5::write_longs(cg, "ij", ij, f, 2);
  h5::write_longs(cg, "asperity_taken", asp, f);
  h5::write_doubles(cg, "scalars", sc, f, kContactScalarCount);
  h5::write_doubles(cg, "history", hist, f, nbody::kMaxHistory);
  h5::write_vec3(cg, "n1", n1, f);
  h5::write_vec3(cg, "n2", n2, f);
  h5::write_vec3(cg, "anchor", anchor, f);
  h5::write_vec3(cg, "n", n, f);
  h5::write_vec3(cg, "F1", F1, f);
  h5::write_vec3(cg, "M1", M1, f);
  h5::write_vec3(cg, "M2", M2, f);
  h5::write_vec3(cg, "Ft", Ft, f);
  // walls
  std::vector<Eigen::Vector3d> wp, wn, wv, wf;
  std::vector<long long> wm;
  for (const auto& w : s.walls) {
    wp.push_back(w.point0);
    wn.push_back(w.normal);
    wv.push_back(w.velocity);
    wf.push_back(w.force);
    wm.push_back(w.material);
  }
  h5::Handle wg = h5::create_group(g, "walls", f);
  h5::write_vec3(wg, "point0", wp, f);
  h5::write_vec3(wg, "normal", wn, f);
  h5::write_vec3(wg, "velocity", wv, f);
  h5::write_vec3(wg, "force", wf, f);
  h5::write_longs(wg, "material", wm, f);
  h5::Handle bg = h5::create_group(g, "box", f);
  h5::write_doubles(bg, "lo", {s.box.lo.x(), s.box.lo.y(), s.box.lo.z()}, f);
  h5::write_doubles(bg, "hi", {s.box.hi.x(), s.box.hi.y(), s.box.hi.z()}, f);
  h5::write_longs(bg, "periodic", {s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]}, f);
}

nbody::SystemState read_state(hid_t g, const std::string& f) {
  nbody::SystemState s;
  s.time = h5::read_attr_double(g, "time_s", f);
  s.dt = h5::read_attr_double(g, "dt_s", f);
  s.skin = h5::read_attr_double(g, "skin_m", f);
  s.external_work = h5::read_attr_double(g, "external_work_J", f);
  const auto cnt = h5::read_longs(g, "counters", f);
  const auto d = h5::read_doubles(g, "dissipated_J", f);
  if (cnt.size() != 4 || d.size() != 8) throw IoError("'" + f + "': malformed counters or dissipated_J");
  s.rebuilds = cnt[0];
  s.events.onsets = cnt[1];
  s.events.ruptures = cnt[2];
  s.events.clamped = cnt[3];
  s.dissipated = {d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]};
  s.x = h5::read_vec3(g, "x", f);
  s.v = h5::read_vec3(g, "v", f);
  s.w = h5::read_vec3(g, "w", f);
  s.F = h5::read_vec3(g, "F", f);
  s.T = h5::read_vec3(g, "T", f);
  s.F_ext = h5::read_vec3(g, "F_ext", f);
  s.x_build = h5::read_vec3(g, "x_build", f);
  for (auto p : h5::read_longs(g, "prescribed", f)) s.prescribed.push_back(p ? 1 : 0);
  h5::Handle cg = h5::open_group(g, "contacts", f);
  const auto ij = h5::read_longs(cg, "ij", f);
  const auto asp = h5::read_longs(cg, "asperity_taken", f);
  const auto sc = h5::read_doubles(cg, "scalars", f);
  const auto hist = h5::read_doubles(cg, "history", f);
  const auto n1 = h5::read_vec3(cg, "n1", f), n2 = h5::read_vec3(cg, "n2", f), an = h5::read_vec3(cg, "anchor", f),
             n = h5::read_vec3(cg, "n", f), F1 = h5::read_vec3(cg, "F1", f), M1 = h5::read_vec3(cg, "M1", f),
             M2 = h5::read_vec3(cg, "M2", f), Ft = h5::read_vec3(cg, "Ft", f);
  const std::size_t m = asp.size(), K = kContactScalarCount;
  if (ij.size() != 2 * m || sc.size() != K * m || hist.size() != nbody::kMaxHistory * m || n1.size() != m ||
      n2.size() != m || an.size() != m || n.size() != m || F1.size() != m || M1.size() != m || M2.size() != m ||
      Ft.size() != m)
    throw IoError("'" + f + "': contact datasets of inconsistent length");
  for (std::size_t k = 0; k < m; ++k) {
    nbody::Contact c;
    c.i = static_cast<int>(ij[2 * k]);
    c.j = static_cast<int>(ij[2 * k + 1]);
    c.asperity_taken = asp[k] != 0;
    const double* q = &sc[K * k];
    c.delta = q[0];
    c.a = q[1];
    c.fn_el = q[2];
    c.fn_damp = q[3];
    c.d_roll = q[4];
    c.d_slide = q[5];
    c.d_twist = q[6];
    c.p_damp = q[7];
    c.u_roll = q[8];
    c.u_slide = q[9];
    c.u_twist = q[10];
    for (int h = 0; h < nbody::kMaxHistory; ++h) c.s.hist[static_cast<std::size_t>(h)] = hist[nbody::kMaxHistory * k + h];
    c.s.n1 = n1[k];
    c.s.n2 = n2[k];
    c.s.anchor = an[k];
    c.n = n[k];
    c.F1 = F1[k];
    c.M1 = M1[k];
    c.M2 = M2[k];
    c.Ft = Ft[k];
    s.contacts.push_back(c);
  }
  h5::Handle wg = h5::open_group(g, "walls", f);
  const auto wp = h5::read_vec3(wg, "point0", f), wn = h5::read_vec3(wg, "normal", f),
             wv = h5::read_vec3(wg, "velocity", f), wf = h5::read_vec3(wg, "force", f);
  const auto wm = h5::read_longs(wg, "material", f);
  if (wn.size() != wp.size() || wv.size() != wp.size() || wf.size() != wp.size() || wm.size() != wp.size())
    throw IoError("'" + f + "': wall datasets of inconsistent length");
  for (std::size_t k = 0; k < wp.size(); ++k) {
    nbody::Wall w;
    w.point0 = wp[k];
    w.normal = wn[k];
    w.velocity = wv[k];
    w.force = wf[k];
    w.material = static_cast<int>(wm[k]);
    s.walls.push_back(w);
  }
  if (!h5::exists(g, "box")) return s;  // checkpoints written before the periodic box: open boundaries
  h5::Handle bg = h5::open_group(g, "box", f);
  const auto lo = h5::read_doubles(bg, "lo", f), hi = h5::read_doubles(bg, "hi", f);
  const auto per = h5::read_longs(bg, "periodic", f);
  if (lo.size() != 3 || hi.size() != 3 || per.size() != 3) throw IoError("'" + f + "': malformed box");
  s.box.lo = Eigen::Vector3d(lo[0], lo[1], lo[2]);
  s.box.hi = Eigen::Vector3d(hi[0], hi[1], hi[2]);
  for (std::size_t k = 0; k < 3; ++k) s.box.periodic[k] = per[k] != 0;
  return s;
}
}  // namespace

double Checkpoint::scalar(const std::string& key) const {
  for (const auto& [k, v] : scalars)
    if (k == key) return v;
  throw IoError("checkpoint: missing value '" + key + "'");
}
const std::string& Checkpoint::string(const std::string& key) const {
  for (const auto& [k, v] : strings)
    if (k == key) return v;
  throw IoError("checkpoint: missing string '" + key + "'");
}
const std::vector<double>& Checkpoint::array(const std::string& key) const {
  for (const auto& [k, v] : arrays)
    if (k == key) return v;
  throw IoError("checkpoint: missing array '" + key + "'");
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  io::AtomicOutput out(path);
  {
    const std::string& f = path;
    h5::Handle file = h5::create_file(out.tmp_path());
    h5::attr_string(file, "format", "dustcake-checkpoint");
    h5::attr_double(file, "format_version", kFormatVersion);
    h5::attr_string(file, "kind", c.kind);
    h5::Handle gg = h5::create_group(file, "grains", f);
    h5::write_vec3(gg, "positions", c.grains.position, f);
    h5::write_doubles(gg, "radii", c.grains.radius, f);
    h5::write_longs(gg, "material_index", std::vector<long long>(c.grains.material.begin(), c.grains.material.end()), f);
    h5::write_strings(gg, "material_names", c.grains.materials, f);
    h5::Handle sg = h5::create_group(file, "system", f);
    write_state(sg, c.system, f);
    h5::Handle eg = h5::create_group(file, "experiment", f);
    std::vector<std::string> keys;
    std::vector<double> vals;
    for (const auto& [k, v] : c.scalars) {
      keys.push_back(k);
      vals.push_back(v);
    }
    h5::write_strings(eg, "scalar_keys", keys, f);
    h5::write_doubles(eg, "scalar_values", vals, f);
    keys.clear();
    std::vector<std::string> svals;
    for (const auto& [k, v] : c.strings) {
      keys.push_back(k);
      svals.push_back(v);
    }
    h5::write_strings(eg, "string_keys", keys, f);
    h5::write_strings(eg, "string_values", svals, f);
    h5::Handle ag = h5::create_group(eg, "arrays", f);
    for (const auto& [k, v] : c.arrays) h5::write_doubles(ag, k, v, f);
  }
  out.commit();
}

Checkpoint read_checkpoint(const std::string& path) {
  const std::string& f = path;
  h5::Handle file = h5::open_file(path);
  if (h5::read_attr_string(file, "format", f) != "dustcake-checkpoint")
    throw IoError("'" + f + "' is not a dustcake checkpoint (attribute format != dustcake-checkpoint)");
  if (h5::read_attr_double(file, "format_version", f) != kFormatVersion)
    throw IoError("'" + f + "': unsupported checkpoint format version");
  Checkpoint c;
  c.kind = h5::read_attr_string(file, "kind", f);
  h5::Handle gg = h5::open_group(file, "grains", f);
  c.grains.position = h5::read_vec3(gg, "positions", f);
  c.grains.radius = h5::read_doubles(gg, "radii", f);
  for (auto m : h5::read_longs(gg, "material_index", f)) c.grains.material.push_back(static_cast<int>(m));
  c.grains.materials = h5::read_strings(gg, "material_names", f);
  if (c.grains.radius.size() != c.grains.size() || c.grains.material.size() != c.grains.size())
    throw IoError("'" + f + "': grain datasets of inconsistent length");
  h5::Handle sg = h5::open_group(file, "system", f);
  c.system = read_state(sg, f);
  h5::Handle eg = h5::open_group(file, "experiment", f);
  const auto keys = h5::read_strings(eg, "scalar_keys", f);
  const auto vals = h5::read_doubles(eg, "scalar_values", f);
  if (keys.size() != vals.size()) throw IoError("'" + f + "': scalar keys and values differ in length");
  for (std::size_t k = 0; k < keys.size(); ++k) c.scalars.emplace_back(keys[k], vals[k]);
  const auto skeys = h5::read_strings(eg, "string_keys", f);
  const auto svals = h5::read_strings(eg, "string_values", f);
  if (skeys.size() != svals.size()) throw IoError("'" + f + "': string keys and values differ in length");
  for (std::size_t k = 0; k < skeys.size(); ++k) c.strings.emplace_back(skeys[k], svals[k]);
  h5::Handle ag = h5::open_group(eg, "arrays", f);
  hsize_t nobj = 0;
  H5Gget_num_objs(ag, &nobj);
  for (hsize_t k = 0; k < nobj; ++k) {
    char name[256];
    H5Gget_objname_by_idx(ag, k, name, sizeof name);
    c.arrays.emplace_back(name, h5::read_doubles(ag, name, f));
  }
  return c;
}

CheckpointTimer::CheckpointTimer(long every_steps, double every_seconds)
    : m_steps(every_steps), m_seconds(every_seconds), m_last_clock(now_seconds()) {}

bool CheckpointTimer::due(long step) {
  if (m_steps > 0 && step - m_last_step >= m_steps) return true;
  if (m_seconds > 0 && now_seconds() - m_last_clock >= m_seconds) return true;
  return false;
}

void CheckpointTimer::reset(long step) {
  m_last_step = step;
  m_last_clock = now_seconds();
}

Progress::Progress(std::string label, bool enabled)
    : m_label(std::move(label)), m_on(enabled && isatty(STDERR_FILENO)), m_start(now_seconds()) {}

Progress::~Progress() { finish(); }

void Progress::update(double fraction, const std::string& detail) {
  if (!m_on) return;
  const double t = now_seconds();
  if (m_last >= 0 && t - m_last < 0.5) return;
  m_last = t;
  const double el = t - m_start;
  const double f = std::clamp(fraction, 0.0, 1.0);
  const double eta = f > 1e-6 ? el * (1.0 - f) / f : 0.0;
  std::fprintf(stderr, "\r%s: %5.1f %%  elapsed %.0f s  eta %.0f s  %s\033[K", m_label.c_str(), 100.0 * f, el, eta,
               detail.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (m_on && m_last >= 0) {
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  m_on = false;
}

}  // namespace dustcake::experiments
