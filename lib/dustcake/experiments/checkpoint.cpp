#include "dustcake/experiments/checkpoint.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/h5.hpp"

namespace dustcake::experiments {

namespace {
constexpr double kFormatVersion = 1;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---- field tables: one list per record drives both write_state and read_state ----
// Adding a field to nbody::SystemState / Contact / Wall means adding one row here (and, for a new dataset,
// a note in docs/experiments.md); the writer and the reader cannot disagree. Accessors return references
// into the state; the writer only reads through them.
using S = nbody::SystemState;
using C = nbody::Contact;
using W = nbody::Wall;

struct AttrField {
  const char* name;  // root attribute of the "system" group
  double S::*m;
};
constexpr AttrField kAttrs[] = {
    {"time_s", &S::time}, {"dt_s", &S::dt}, {"skin_m", &S::skin}, {"external_work_J", &S::external_work}};

struct GrainField {
  const char* name;  // dataset [N,3] of the "system" group
  std::vector<Eigen::Vector3d> S::*m;
};
constexpr GrainField kGrainFields[] = {{"x", &S::x},   {"v", &S::v},         {"w", &S::w},           {"F", &S::F},
                                       {"T", &S::T},   {"F_ext", &S::F_ext}, {"x_build", &S::x_build}};

struct CounterField {
  const char* name;  // column of the dataset "counters"
  long& (*ref)(S&);
};
constexpr CounterField kCounters[] = {
    {"rebuilds", [](S& s) -> long& { return s.rebuilds; }},
    {"onsets", [](S& s) -> long& { return s.events.onsets; }},
    {"ruptures", [](S& s) -> long& { return s.events.ruptures; }},
    {"clamped", [](S& s) -> long& { return s.events.clamped; }}};

struct DissipationField {
  const char* name;  // column of the dataset "dissipated_J"
  double nbody::Dissipation::*m;
};
constexpr DissipationField kDissipation[] = {
    {"rolling", &nbody::Dissipation::rolling}, {"sliding", &nbody::Dissipation::sliding},
    {"twisting", &nbody::Dissipation::twisting}, {"asperity", &nbody::Dissipation::asperity},
    {"damping", &nbody::Dissipation::damping}, {"onset", &nbody::Dissipation::onset},
    {"breaking", &nbody::Dissipation::breaking}, {"event", &nbody::Dissipation::event}};

struct ContactScalar {
  const char* name;  // column of contacts/scalars (names listed in its attribute scalar_columns)
  double C::*m;
};
constexpr ContactScalar kContactScalars[] = {
    {"delta_m", &C::delta},     {"a_m", &C::a},           {"fn_el_N", &C::fn_el},   {"fn_damp_N", &C::fn_damp},
    {"d_roll_J", &C::d_roll},   {"d_slide_J", &C::d_slide}, {"d_twist_J", &C::d_twist}, {"p_damp_W", &C::p_damp},
    {"u_roll_J", &C::u_roll},   {"u_slide_J", &C::u_slide}, {"u_twist_J", &C::u_twist}};
constexpr std::size_t kContactScalarCount = std::size(kContactScalars);

struct ContactVector {
  const char* name;  // dataset [M,3] of the "contacts" group
  Eigen::Vector3d& (*ref)(C&);
};
constexpr ContactVector kContactVectors[] = {
    {"n1", [](C& c) -> Eigen::Vector3d& { return c.s.n1; }},
    {"n2", [](C& c) -> Eigen::Vector3d& { return c.s.n2; }},
    {"anchor", [](C& c) -> Eigen::Vector3d& { return c.s.anchor; }},
    {"n", [](C& c) -> Eigen::Vector3d& { return c.n; }},
    {"F1", [](C& c) -> Eigen::Vector3d& { return c.F1; }},
    {"M1", [](C& c) -> Eigen::Vector3d& { return c.M1; }},
    {"M2", [](C& c) -> Eigen::Vector3d& { return c.M2; }},
    {"Ft", [](C& c) -> Eigen::Vector3d& { return c.Ft; }}};

struct WallVector {
  const char* name;  // dataset [K,3] of the "walls" group
  Eigen::Vector3d W::*m;
};
constexpr WallVector kWallVectors[] = {
    {"point0", &W::point0}, {"normal", &W::normal}, {"velocity", &W::velocity}, {"force", &W::force}};

std::string contact_scalar_columns() {
  std::string s;
  for (const auto& f : kContactScalars) {
    if (!s.empty()) s += ' ';
    s += f.name;
  }
  return s;
}

void write_state(hid_t g, const S& state, const std::string& f) {
  S& s = const_cast<S&>(state);  // read only: the accessors of the field tables take non-const references
  for (const auto& a : kAttrs) h5::attr_double(g, a.name, s.*a.m);
  std::vector<long long> cnt;
  for (const auto& c : kCounters) cnt.push_back(c.ref(s));
  h5::write_longs(g, "counters", cnt, f);
  std::vector<double> d;
  for (const auto& c : kDissipation) d.push_back(s.dissipated.*c.m);
  h5::write_doubles(g, "dissipated_J", d, f);
  for (const auto& v : kGrainFields) h5::write_vec3(g, v.name, s.*v.m, f);
  h5::write_longs(g, "prescribed", std::vector<long long>(s.prescribed.begin(), s.prescribed.end()), f);
  // contacts: every field of nbody::Contact except the derived pt and cand
  std::vector<long long> ij, asp;
  std::vector<double> sc, hist;
  std::vector<std::vector<Eigen::Vector3d>> vecs(std::size(kContactVectors));
  for (auto& c : s.contacts) {
    ij.insert(ij.end(), {c.i, c.j});
    asp.push_back(c.asperity_taken ? 1 : 0);
    for (const auto& col : kContactScalars) sc.push_back(c.*col.m);
    hist.insert(hist.end(), c.s.hist.begin(), c.s.hist.end());
    for (std::size_t k = 0; k < std::size(kContactVectors); ++k) vecs[k].push_back(kContactVectors[k].ref(c));
  }
  h5::Handle cg = h5::create_group(g, "contacts", f);
  h5::attr_string(cg, "scalar_columns", contact_scalar_columns());
  h5::write_longs(cg, "ij", ij, f, 2);
  h5::write_longs(cg, "asperity_taken", asp, f);
  h5::write_doubles(cg, "scalars", sc, f, kContactScalarCount);
  h5::write_doubles(cg, "history", hist, f, nbody::kMaxHistory);
  for (std::size_t k = 0; k < std::size(kContactVectors); ++k) h5::write_vec3(cg, kContactVectors[k].name, vecs[k], f);
  cg.close("'" + f + "'");
  // walls
  h5::Handle wg = h5::create_group(g, "walls", f);
  for (const auto& v : kWallVectors) {
    std::vector<Eigen::Vector3d> col;
    for (const auto& w : s.walls) col.push_back(w.*v.m);
    h5::write_vec3(wg, v.name, col, f);
  }
  std::vector<long long> wm;
  for (const auto& w : s.walls) wm.push_back(w.material);
  h5::write_longs(wg, "material", wm, f);
  wg.close("'" + f + "'");
  h5::Handle bg = h5::create_group(g, "box", f);
  h5::write_doubles(bg, "lo", {s.box.lo.x(), s.box.lo.y(), s.box.lo.z()}, f);
  h5::write_doubles(bg, "hi", {s.box.hi.x(), s.box.hi.y(), s.box.hi.z()}, f);
  h5::write_longs(bg, "periodic", {s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]}, f);
  bg.close("'" + f + "'");
}

S read_state(hid_t g, const std::string& f) {
  S s;
  for (const auto& a : kAttrs) s.*a.m = h5::read_attr_double(g, a.name, f);
  const auto cnt = h5::read_longs(g, "counters", f);
  const auto d = h5::read_doubles(g, "dissipated_J", f);
  if (cnt.size() != std::size(kCounters) || d.size() != std::size(kDissipation))
    throw IoError("'" + f + "': malformed counters or dissipated_J");
  for (std::size_t k = 0; k < cnt.size(); ++k) kCounters[k].ref(s) = static_cast<long>(cnt[k]);
  for (std::size_t k = 0; k < d.size(); ++k) s.dissipated.*kDissipation[k].m = d[k];
  for (const auto& v : kGrainFields) s.*v.m = h5::read_vec3(g, v.name, f);
  const std::size_t n = s.x.size();
  for (const auto& v : kGrainFields)
    if ((s.*v.m).size() != n) throw IoError("'" + f + "': grain dataset " + v.name + " has " + std::to_string((s.*v.m).size()) + " rows for " + std::to_string(n) + " grains");
  for (auto p : h5::read_longs(g, "prescribed", f)) s.prescribed.push_back(p ? 1 : 0);
  if (s.prescribed.size() != n) throw IoError("'" + f + "': prescribed has the wrong length");
  h5::Handle cg = h5::open_group(g, "contacts", f);
  const std::string cols = h5::read_attr_string(cg, "scalar_columns", f);
  if (cols != contact_scalar_columns())
    throw IoError("'" + f + "': contact scalar columns are '" + cols + "', this dustcake reads '" + contact_scalar_columns() + "'");
  const auto ij = h5::read_longs(cg, "ij", f);
  const auto asp = h5::read_longs(cg, "asperity_taken", f);
  const auto sc = h5::read_doubles(cg, "scalars", f);
  const auto hist = h5::read_doubles(cg, "history", f);
  std::vector<std::vector<Eigen::Vector3d>> vecs;
  for (const auto& v : kContactVectors) vecs.push_back(h5::read_vec3(cg, v.name, f));
  const std::size_t m = asp.size(), K = kContactScalarCount;
  bool ok = ij.size() == 2 * m && sc.size() == K * m && hist.size() == nbody::kMaxHistory * m;
  for (const auto& v : vecs) ok = ok && v.size() == m;
  if (!ok) throw IoError("'" + f + "': contact datasets of inconsistent length");
  for (std::size_t k = 0; k < m; ++k) {
    C c;
    c.i = static_cast<int>(ij[2 * k]);
    c.j = static_cast<int>(ij[2 * k + 1]);
    if (c.i < 0 || static_cast<std::size_t>(c.i) >= n || (c.j >= 0 && static_cast<std::size_t>(c.j) >= n))
      throw IoError("'" + f + "': contact " + std::to_string(k) + " names a grain out of range");
    c.asperity_taken = asp[k] != 0;
    for (std::size_t q = 0; q < K; ++q) c.*kContactScalars[q].m = sc[K * k + q];
    for (int h = 0; h < nbody::kMaxHistory; ++h) c.s.hist[static_cast<std::size_t>(h)] = hist[nbody::kMaxHistory * k + h];
    for (std::size_t q = 0; q < vecs.size(); ++q) kContactVectors[q].ref(c) = vecs[q][k];
    s.contacts.push_back(c);
  }
  h5::Handle wg = h5::open_group(g, "walls", f);
  std::vector<std::vector<Eigen::Vector3d>> wv;
  for (const auto& v : kWallVectors) wv.push_back(h5::read_vec3(wg, v.name, f));
  const auto wm = h5::read_longs(wg, "material", f);
  for (const auto& v : wv)
    if (v.size() != wm.size()) throw IoError("'" + f + "': wall datasets of inconsistent length");
  for (std::size_t k = 0; k < wm.size(); ++k) {
    W w;
    for (std::size_t q = 0; q < wv.size(); ++q) w.*kWallVectors[q].m = wv[q][k];
    w.material = static_cast<int>(wm[k]);
    s.walls.push_back(w);
  }
  for (const auto& c : s.contacts)
    if (c.j < 0 && static_cast<std::size_t>(-1 - c.j) >= s.walls.size())
      throw IoError("'" + f + "': a contact names wall " + std::to_string(-1 - c.j) + " of " + std::to_string(s.walls.size()));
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
  h5::File file(path);
  try {
    const std::string& f = path;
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
    ag.close("'" + f + "'");
    eg.close("'" + f + "'");
    sg.close("'" + f + "'");
    gg.close("'" + f + "'");
  } catch (const IoError& e) {
    const std::string what = e.what();
    if (what.rfind("cannot write '" + path + "'", 0) == 0) throw;
    throw IoError("cannot write checkpoint '" + path + "': " + what);
  }
  file.commit();
}

Checkpoint read_checkpoint(const std::string& path) {
  h5::QuietErrors session;  // serialised HDF5, no error stack printed, for the whole read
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
  H5G_info_t info{};
  io::h5::check_status(H5Gget_info(ag, &info), "'" + f + "': group experiment/arrays");
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(ag, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len <= 0 || len > 4096) io::h5::fail("'" + f + "': name of array " + std::to_string(k));
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(ag, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT) != len)
      io::h5::fail("'" + f + "': name of array " + std::to_string(k));
    name.resize(static_cast<std::size_t>(len));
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
