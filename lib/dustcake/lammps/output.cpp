#include "dustcake/lammps/output.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/format.hpp"

namespace dustcake::lammps {

int Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  throw IoError("LAMMPS output has no column '" + name + "'");
}

std::string Table::to_csv() const {
  std::string s;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) s += ',';
    s += columns[i];
  }
  s += "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) s += ',';
      s += fmt(r[i]);
    }
    s += "\n";
  }
  return s;
}

namespace {
double to_double(const std::string& tok, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0') throw IoError(where + ": not a number: '" + tok + "'");
  return v;
}
double meta_number(const std::map<std::string, std::string>& m, const std::string& key, const std::string& dir) {
  auto it = m.find(key);
  if (it == m.end()) throw IoError(dir + "/" + kMetaFile + ": missing key '" + key + "'");
  return to_double(it->second, dir + "/" + kMetaFile);
}
}  // namespace

Table read_print_file(const std::string& path) {
  const std::string text = io::read_file(path);
  Table t;
  std::istringstream is(text);
  std::string line;
  int ln = 0;
  while (std::getline(is, line)) {
    ++ln;
    if (line.empty()) continue;
    std::istringstream ls(line);
    if (line[0] == '#') {
      if (t.columns.empty()) {
        std::string tok;
        ls >> tok;  // '#'
        while (ls >> tok) t.columns.push_back(tok);
      }
      continue;
    }
    std::vector<double> row;
    std::string tok;
    while (ls >> tok) row.push_back(to_double(tok, path + ":" + std::to_string(ln)));
    if (t.columns.empty()) throw IoError(path + ": no '# column ...' title line");
    if (row.size() != t.columns.size()) {
      // A run cut off mid-line leaves a short last row: drop it, anything else is malformed.
      if (is.peek() == EOF) break;
      throw IoError(path + ":" + std::to_string(ln) + ": " + std::to_string(row.size()) + " values, expected " +
                    std::to_string(t.columns.size()));
    }
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) throw IoError(path + ": no data rows");
  return t;
}

CollideResult analyse_collide(const std::string& dir) {
  const auto meta = read_meta(dir);
  const Table t = read_print_file(dir + "/" + kCollideOut);
  const int cs = t.column("sep"), cv = t.column("v_n"), ct = t.column("time");
  CollideResult r;
  r.v_in = meta_number(meta, "v_in", dir);
  const double dp = meta_number(meta, "delta_pulloff", dir);
  // Package decks (pair_style dustcake) print the pair's contact count: in contact = a contact exists.
  int cc = -1;
  for (std::size_t k = 0; k < t.columns.size(); ++k)
    if (t.columns[k] == "contacts") cc = static_cast<int>(k);
  const auto in_contact = [&](const std::vector<double>& row) { return cc >= 0 ? row[cc] > 0 : row[cs] <= dp; };
  bool touched = false;
  double t_first = 0, t_last = 0;
  for (const auto& row : t.rows) {
    const double sep = row[cs];
    if (sep < 0 || (cc >= 0 && row[cc] > 0)) {
      if (!touched) t_first = row[ct];
      touched = true;
    }
    if (sep < 0) r.max_overlap = std::max(r.max_overlap, -sep);
    if (touched && in_contact(row)) t_last = row[ct];
  }
  const auto& last = t.rows.back();
  r.v_out = last[cv];
  if (!touched) {
    r.verdict = "incomplete";
  } else if (!in_contact(last) && r.v_out > 0) {
    r.verdict = "bounce";
    r.restitution = r.v_out / r.v_in;
    r.contact_time = t_last - t_first;
  } else {
    r.verdict = "stick";
    r.contact_time = t_last - t_first;
  }
  return r;
}

Table analyse_compress(const std::string& dir) {
  const auto meta = read_meta(dir);
  Table t = read_print_file(dir + "/" + kCompressOut);
  const double area = meta_number(meta, "area", dir);
  const int zb = t.column("z_bottom"), zt = t.column("z_top"), fb = t.column("F_bottom"), ft = t.column("F_top");
  const double gap0 = t.rows.front()[zt] - t.rows.front()[zb];
  for (const char* c : {"gap", "strain", "P_bottom", "P_top"}) t.columns.push_back(c);
  for (auto& row : t.rows) {
    const double gap = row[zt] - row[zb];
    const double pb = row[fb] / area, pt = row[ft] / area;
    row.insert(row.end(), {gap, 1.0 - gap / gap0, pb, pt});
  }
  return t;
}

WaveResult analyse_wave(const std::string& dir) {
  const auto meta = read_meta(dir);
  const double thr = meta_number(meta, "threshold_m", dir);
  const double zmin = meta_number(meta, "z_min", dir);
  const double zpush = meta_number(meta, "z_push", dir);
  const double dt = meta_number(meta, "timestep", dir);
  const std::string path = dir + "/" + kWaveDump;
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::map<long, double> z0, arrival;
  std::string line;
  long step = -1;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (!std::getline(in, line)) break;
      if (step >= 0) first = false;
      step = static_cast<long>(to_double(line, path));
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      // columns: id z c_d[3] c_d[4]
      std::streampos pos = in.tellg();
      while (std::getline(in, line)) {
        if (line.rfind("ITEM:", 0) == 0) {
          in.seekg(pos);
          break;
        }
        pos = in.tellg();
        std::istringstream ls(line);
        long id;
        double z, dz, d;
        if (!(ls >> id >> z >> dz >> d)) continue;  // a cut-off last line
        if (first) z0[id] = z - dz;
        if (d > thr && !arrival.count(id)) arrival[id] = step * dt;
      }
    }
  }
  if (z0.empty()) throw IoError(path + ": no dump frames");
  WaveResult w;
  w.arrivals.columns = {"id", "z0", "distance", "arrival_time"};
  double st = 0, sd = 0, stt = 0, std_ = 0;
  int n = 0;
  for (auto [id, z] : z0) {
    auto it = arrival.find(id);
    const double ta = it == arrival.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    const double dist = z - zmin;
    w.arrivals.rows.push_back({static_cast<double>(id), z, dist, ta});
    if (std::isfinite(ta)) ++w.n_arrived;
    // fit over grains above the pushed layer
    if (std::isfinite(ta) && z > zpush + 2.0 * (zpush - zmin)) {
      st += ta;
      sd += dist;
      stt += ta * ta;
      std_ += ta * dist;
      ++n;
    }
  }
  if (n >= 2) {
    const double den = n * stt - st * st;
    if (den > 0) w.sound_speed = (n * std_ - st * sd) / den;
  }
  return w;
}

}  // namespace dustcake::lammps
