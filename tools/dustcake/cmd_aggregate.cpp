// `dustcake aggregate build|stats|plot`: aggregate builders, statistics and figures.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.hpp"
#include "cli_paths.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/aggregate/stats.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/io/plot.hpp"

namespace dustcake::cli {

namespace {

std::string& command_line_store() {
  static std::string s;
  return s;
}

struct BuildCli {
  std::string kind;
  std::size_t grains = 0;
  std::string radius = "0.6um";
  std::string material = "silica-pd08";
  std::uint64_t seed = 1;
  std::string impact = "linear";
  std::string width;
  bool periodic = false;
  std::string cut;
  double filling_factor = 0;
  CLI::Option* filling_factor_opt = nullptr;
  int candidates = 64;
  std::string output, xyz;
  bool json = false, quiet = false;
};

struct StatsCli {
  std::string file;
  bool json = false;
  std::string inner_cylinder, inner_z, profile, radial;
  std::size_t fit_min = 16;
};

struct PlotCli {
  std::string what;
  std::vector<std::string> files;
  std::string output, dz = "1.2um";
};

/// "cylinder:D:H[:cx:cy:cz]" or "box:X:Y:Z[:cx:cy:cz]"; omitted centre components are automatic (NaN).
aggregate::CutShape parse_cut(const std::string& text) {
  std::vector<std::string> f;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ':')) f.push_back(tok);
  const std::string allowed = "cylinder:D:H[:cx:cy:cz] or box:X:Y:Z[:cx:cy:cz] with units, e.g. cylinder:13.2um:13.2um";
  if (f.empty()) throw InputError("--cut", text, allowed);
  aggregate::CutShape s;
  s.kind = f[0];
  const double nan = std::nan("");
  s.centre = Eigen::Vector3d(nan, nan, nan);
  std::size_t k = 1;
  auto len = [&](const std::string& t) { return quantity(t, units::dim::length, "--cut"); };
  if (s.kind == "cylinder") {
    if (f.size() != 3 && f.size() != 6) throw InputError("--cut", text, allowed);
    s.diameter = len(f[1]);
    s.height = len(f[2]);
    k = 3;
  } else if (s.kind == "box") {
    if (f.size() != 4 && f.size() != 7) throw InputError("--cut", text, allowed);
    s.size = Eigen::Vector3d(len(f[1]), len(f[2]), len(f[3]));
    k = 4;
  } else {
    throw InputError("--cut", text, allowed);
  }
  if (f.size() > k)
    for (int d = 0; d < 3; ++d) s.centre[d] = len(f[k + static_cast<std::size_t>(d)]);
  return s;
}

Json fit_json(const aggregate::PowerFit& f) {
  Json o = Json::object();
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  o["slope"] = num(f.slope);
  o["slope_stderr"] = num(f.slope_stderr);
  o["prefactor"] = num(f.prefactor);
  Json pts = Json::array();
  for (std::size_t i = 0; i < f.x.size(); ++i) pts.push_back(Json(Json::Array{f.x[i], f.y[i]}));
  o["points"] = pts;
  return o;
}

Json stats_json(const aggregate::Stats& s) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json o = Json::object();
  o["grains"] = s.grains;
  o["contacts"] = s.contacts;
  o["substrate_contacts"] = s.substrate_contacts;
  o["mean_radius_m"] = s.mean_radius;
  o["filling_factor"] = num(s.filling_factor);
  o["filling_factor_method"] = s.filling_factor_method;
  o["reference_volume_m3"] = s.reference_volume;
  o["coordination_mean"] = s.coordination_mean;
  Json h = Json::array();
  for (auto k : s.coordination_histogram) h.push_back(k);
  o["coordination_histogram"] = h;
  o["radius_of_gyration_m"] = s.radius_of_gyration;
  o["characteristic_radius_m"] = s.characteristic_radius;
  o["fractal_dimension"] = num(s.fractal_dimension);
  o["fractal_dimension_method"] = s.fractal_dimension_method;
  o["fractal_fit"] = fit_json(s.fractal_fit);
  o["fractal_dimension_mass_radius"] = num(s.mass_radius_fit.slope);
  if (s.inner) {
    Json ic = Json::object();
    ic["radius_m"] = s.inner->radius;
    ic["z_lo_m"] = s.inner->z_lo;
    ic["z_hi_m"] = s.inner->z_hi;
    ic["filling_factor"] = s.inner->filling_factor;
    ic["filling_factor_narrow"] = s.inner->filling_factor_narrow;
    ic["error"] = s.inner->error;
    o["inner_cylinder"] = ic;
  }
  if (!s.profile.empty()) {
    Json p = Json::array();
    for (const auto& b : s.profile) {
      Json e = Json::object();
      e["z_lo_m"] = b.z_lo;
      e["z_hi_m"] = b.z_hi;
      e["filling_factor"] = b.filling_factor;
      p.push_back(e);
    }
    o["filling_factor_profile"] = p;
  }
  if (!s.radial_profile.empty()) {
    Json p = Json::array();
    for (const auto& b : s.radial_profile) {
      Json e = Json::object();
      e["r_lo_m"] = b.z_lo;
      e["r_hi_m"] = b.z_hi;
      e["filling_factor"] = b.filling_factor;
      p.push_back(e);
    }
    o["radial_profile"] = p;
  }
  return o;
}

void print_stats(const aggregate::Stats& s) {
  std::cout << "grains                 " << s.grains << "\n";
  std::cout << "contacts               " << s.contacts << " (+" << s.substrate_contacts << " with the substrate)\n";
  std::cout << "filling factor         " << format_number(s.filling_factor) << " (" << s.filling_factor_method << ")\n";
  std::cout << "coordination mean      " << format_number(s.coordination_mean) << "\n";
  std::cout << "coordination histogram";
  for (std::size_t k = 0; k < s.coordination_histogram.size(); ++k) std::cout << " " << k << ":" << s.coordination_histogram[k];
  std::cout << "\n";
  std::cout << "radius of gyration     " << format_number(s.radius_of_gyration) << " m\n";
  if (std::isfinite(s.fractal_dimension)) {
    std::cout << "fractal dimension      " << format_number(s.fractal_dimension) << " +- "
              << format_number(s.fractal_fit.slope_stderr) << " (" << s.fractal_dimension_method << ")\n";
  } else {
    std::cout << "fractal dimension      n/a (no growth order or radial range to fit, e.g. a cut aggregate)\n";
  }
  if (s.inner)
    std::cout << "inner cylinder         r = " << format_number(s.inner->radius) << " m: phi = "
              << format_number(s.inner->filling_factor) << " +- " << format_number(s.inner->error) << " (r - r0: "
              << format_number(s.inner->filling_factor_narrow) << ")\n";
  for (const auto& b : s.radial_profile)
    std::cout << "  r " << format_number(b.z_lo) << " .. " << format_number(b.z_hi) << " m: phi = " << format_number(b.filling_factor) << "\n";
  for (const auto& b : s.profile)
    std::cout << "  z " << format_number(b.z_lo) << " .. " << format_number(b.z_hi) << " m: phi = " << format_number(b.filling_factor) << "\n";
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

void run_build(const BuildCli& c) {
  Files f;
  if (ends_with(c.material, ".toml")) f.in("--material", c.material);
  f.out("--output", c.output).out("--xyz", c.xyz).check();
  if (c.filling_factor_opt && c.filling_factor_opt->count() > 0) {
    if (c.cut.empty()) throw InputError("--filling-factor", format_number(c.filling_factor), "only with --cut");
    require_in_range("--filling-factor", c.filling_factor, 0.0, 0.74, "", false, true);
  }
  // Checked before building, so that a long build never ends in an unreadable file name.
  if (!ends_with(c.output, ".h5") && !ends_with(c.output, ".hdf5")) throw InputError("--output", c.output, "a .h5 or .hdf5 file");
  if (!c.xyz.empty() && !ends_with(c.xyz, ".xyz") && !ends_with(c.xyz, ".extxyz"))
    throw InputError("--xyz", c.xyz, "a .xyz or .extxyz file");
  aggregate::BuildOptions o;
  o.kind = aggregate::parse_kind(c.kind);
  o.grains = c.grains;
  o.radius = quantity(c.radius, units::dim::length, "--radius");
  o.material = c.material;
  o.seed = c.seed;
  if (c.impact == "linear") o.impact = aggregate::Impact::linear;
  else if (c.impact == "area") o.impact = aggregate::Impact::area;
  else throw InputError("--impact", c.impact, "linear or area");
  if (!c.width.empty()) o.substrate_width = quantity(c.width, units::dim::length, "--width");
  o.periodic = c.periodic;
  if (!c.cut.empty()) o.cut = parse_cut(c.cut);
  o.target_filling_factor = c.filling_factor;
  o.cut_candidates = c.candidates;
  const bool tty = !c.quiet && isatty(fileno(stderr));
  if (tty)
    o.progress = [kind = c.kind](std::size_t done, std::size_t total) {
      std::fprintf(stderr, "\rbuilding %s: %zu / %zu", kind.c_str(), done, total);
      if (done >= total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  aggregate::Aggregate a = aggregate::build(o);
  a.set_provenance("command_line", command_line_store());
  aggregate::write_hdf5(a, c.output);
  if (!c.xyz.empty()) aggregate::write_xyz(a, c.xyz);
  const auto s = aggregate::compute_stats(a);
  if (c.json) {
    Json j = stats_json(s);
    j["file"] = c.output;
    if (!c.xyz.empty()) j["xyz"] = c.xyz;
    j["kind"] = std::string(aggregate::to_string(o.kind));
    j["seed"] = static_cast<std::uint64_t>(c.seed);
    Json prov = Json::object();
    for (const auto& [k, v] : a.provenance) prov[k] = v;
    j["provenance"] = prov;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "wrote " << c.output << (c.xyz.empty() ? "" : " and " + c.xyz) << ": " << aggregate::to_string(o.kind)
              << ", seed " << c.seed << "\n";
    print_stats(s);
  }
}

aggregate::StatsOptions stats_options(const StatsCli& c) {
  aggregate::StatsOptions so;
  if (!c.inner_cylinder.empty()) so.inner_radius = quantity(c.inner_cylinder, units::dim::length, "--inner-cylinder");
  if (!c.inner_z.empty()) {
    const auto [lo, hi] = quantity_range(c.inner_z, units::dim::length, "--inner-z");
    if (!(hi > lo)) throw InputError("--inner-z", c.inner_z, "lo:hi with hi > lo");
    so.inner_z_lo = lo;
    so.inner_z_hi = hi;
  }
  if (!c.profile.empty()) {
    so.profile_dz = quantity(c.profile, units::dim::length, "--profile");
    require_positive("--profile", so.profile_dz, "m");
  }
  if (c.fit_min < 2) throw InputError("--fit-min", std::to_string(c.fit_min), ">= 2");
  so.fit_n_min = c.fit_min;
  if (!c.radial.empty()) {
    so.radial_dr = quantity(c.radial, units::dim::length, "--radial");
    require_positive("--radial", so.radial_dr, "m");
  }
  return so;
}

void run_stats(const StatsCli& c) {
  const auto a = aggregate::read_aggregate(c.file);
  const auto s = aggregate::compute_stats(a, stats_options(c));
  if (c.json) {
    Json j = stats_json(s);
    j["file"] = c.file;
    j["builder"] = a.provenance_value("builder");
    std::cout << j.dump() << "\n";
  } else {
    print_stats(s);
  }
}

const char* palette(std::size_t k) {
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};
  return colours[k % 7];
}

void run_plot(const PlotCli& c) {
  {
    Files f;
    for (const auto& x : c.files) f.in("FILES", x);
    f.out("--output", c.output).check();
  }
  io::PlotSpec spec;
  std::size_t file_no = 0;
  if (c.what == "fractal") {
    spec.title = "Fractal dimension: N = k0 (Rg/r0)^D";
    spec.xlabel = "Rg / r0";
    spec.ylabel = "N";
    spec.logx = spec.logy = true;
    for (const auto& f : c.files) {
      const auto a = aggregate::read_aggregate(f);
      const auto s = aggregate::compute_stats(a);
      const auto& fit = s.fractal_fit;
      if (fit.x.empty()) throw InputError("plot fractal file", f, "an aggregate with a fractal-dimension fit (>= 64 grains)");
      io::Series pts;
      pts.label = a.provenance_value("builder") + " (" + s.fractal_dimension_method + ")";
      pts.x = fit.x;
      pts.y = fit.y;
      pts.line = false;
      pts.markers = true;
      pts.color = palette(file_no);
      spec.series.push_back(pts);
      io::Series line;
      char buf[64];
      std::snprintf(buf, sizeof buf, "fit D = %.3f", fit.slope);
      line.label = buf;
      line.dashed = true;
      line.color = palette(file_no++);
      for (double x : {fit.x.front(), fit.x.back()}) {
        line.x.push_back(x);
        line.y.push_back(fit.prefactor * std::pow(x, fit.slope));
      }
      spec.series.push_back(line);
    }
  } else if (c.what == "profile") {
    spec.title = "Filling factor vs height (exact slab volumes)";
    spec.xlabel = "z / r0";
    spec.ylabel = "filling factor";
    aggregate::StatsOptions so;
    so.profile_dz = quantity(c.dz, units::dim::length, "--dz");
    require_positive("--dz", so.profile_dz, "m");
    for (const auto& f : c.files) {
      const auto a = aggregate::read_aggregate(f);
      const auto s = aggregate::compute_stats(a, so);
      io::Series ser;
      ser.label = a.provenance_value("builder") + " seed " + a.provenance_value("seed");
      ser.color = palette(file_no);
      for (const auto& b : s.profile) {
        ser.x.push_back(0.5 * (b.z_lo + b.z_hi) / s.mean_radius);
        ser.y.push_back(b.filling_factor);
      }
      spec.series.push_back(ser);
      const std::size_t this_file = file_no++;
      (void)this_file;
      if (std::isfinite(s.filling_factor) && s.filling_factor_method == "rbd-bulk-slab") {
        io::Series bulk;
        char buf[64];
        std::snprintf(buf, sizeof buf, "bulk slab mean %.4f", s.filling_factor);
        bulk.label = buf;
        bulk.dashed = true;
        bulk.color = palette(this_file);
        bulk.x = {10.0, ser.x.empty() ? 10.0 : ser.x.back()};
        bulk.y = {s.filling_factor, s.filling_factor};
        spec.series.push_back(bulk);
      }
    }
    spec.ymin = 0;
  } else if (c.what == "radial") {
    spec.title = "Radial filling factor about the centre of mass (centre counting)";
    spec.xlabel = "r / r0";
    spec.ylabel = "filling factor";
    aggregate::StatsOptions so;
    so.radial_dr = quantity(c.dz, units::dim::length, "--dz");
    require_positive("--dz", so.radial_dr, "m");
    for (const auto& f : c.files) {
      const auto a = aggregate::read_aggregate(f);
      const auto s = aggregate::compute_stats(a, so);
      io::Series ser;
      ser.label = a.provenance_value("builder") + " N = " + std::to_string(s.grains);
      ser.markers = true;
      ser.color = palette(file_no++);
      for (const auto& b : s.radial_profile) {
        ser.x.push_back(0.5 * (b.z_lo + b.z_hi) / s.mean_radius);
        ser.y.push_back(b.filling_factor);
      }
      spec.series.push_back(ser);
    }
    spec.ymin = 0;
  } else {
    throw InputError("plot kind", c.what, "fractal, profile or radial");
  }
  io::write_svg(spec, c.output);
  std::cout << "wrote " << c.output << "\n";
}

}  // namespace

void set_command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    s += argv[i];
  }
  command_line_store() = s;
}

void setup_aggregate(CLI::App& app) {
  // Unsigned options: CLI11 would otherwise wrap "-1" around to 2^64 - 1.
  const CLI::Validator non_negative(
      [](std::string& v) { return !v.empty() && v[0] == '-' ? std::string("must be >= 0, got " + v) : std::string(); },
      "INTEGER >= 0");
  auto* grp = app.add_subcommand("aggregate", "Build aggregates (PCA, BPCA, BCCA, RBD, lattices, chains), cut them, and measure them");
  grp->require_subcommand(1);

  auto b = std::make_shared<BuildCli>();
  auto* build = grp->add_subcommand("build", "Build an aggregate and write it as HDF5 (and optionally extended XYZ)");
  build->add_option("KIND", b->kind, "pca, bpca, bcca, rbd, sc, fcc (ccp), chain, random-chain")->required();
  build->add_option("--grains,-n", b->grains, "Number of grains (bcca: a power of two; lattices: rounded to full cells; "
                                               "0 = automatic with --cut)")
      ->check(non_negative);
  build->add_option("--radius,-r", b->radius, "Monomer radius with unit")->capture_default_str();
  build->add_option("--material,-m", b->material, "Built-in material or .toml file")->capture_default_str();
  build->add_option("--seed,-s", b->seed, "Random seed (0 .. 2^64 - 1)")->capture_default_str()->check(fits_uint64());
  build->add_option("--impact", b->impact, "PCA impact-parameter distribution: linear (b = b_max U) or area (b = b_max sqrt U)")
      ->capture_default_str();
  build->add_option("--width", b->width, "RBD substrate edge with unit (default 30 r0, or the cut + 4 r0)");
  build->add_flag("--periodic", b->periodic, "Periodic lateral boundaries (RBD) or a periodic lattice");
  build->add_option("--cut", b->cut, "Cut to cylinder:D:H[:cx:cy:cz] (axis z) or box:X:Y:Z[:cx:cy:cz]");
  b->filling_factor_opt = build->add_option("--filling-factor", b->filling_factor,
                    "With --cut: choose among --candidates seeded cut centres the one closest to this filling factor");
  build->add_option("--candidates", b->candidates, "Cut centres tried with --filling-factor")->capture_default_str();
  build->add_option("--output,-o", b->output, "Output HDF5 file (.h5)")->required();
  build->add_option("--xyz", b->xyz, "Also write extended XYZ (OVITO)");
  build->add_flag("--json", b->json, "Print a JSON summary (statistics and provenance)");
  build->add_flag("--quiet,-q", b->quiet, "No progress display");
  build->callback([b] { run_build(*b); });

  auto s = std::make_shared<StatsCli>();
  auto* stats = grp->add_subcommand("stats", "Statistics of an aggregate file (.h5 or .xyz)");
  stats->add_option("FILE", s->file, "Aggregate file")->required();
  stats->add_flag("--json", s->json, "Print JSON (SI units)");
  stats->add_option("--inner-cylinder", s->inner_cylinder,
                    "Filling factor in an inner cylinder of this radius (PD08: 6um), with the r - r0 error estimate");
  stats->add_option("--inner-z", s->inner_z, "Height range lo:hi of the inner cylinder (default: the cut's)");
  stats->add_option("--profile", s->profile, "Filling-factor profile along z in slabs of this thickness");
  stats->add_option("--radial", s->radial, "Radial filling-factor profile about the centre of mass in shells of this thickness");
  stats->add_option("--fit-min", s->fit_min, "Smallest cluster size N in the R_g(N) fit")->capture_default_str();
  stats->callback([s] { run_stats(*s); });

  auto p = std::make_shared<PlotCli>();
  auto* plot = grp->add_subcommand("plot", "SVG figures: `fractal FILES...` (R_g-N fits), `profile FILES...` (phi vs z) or `radial FILES...` (phi vs r)");
  plot->add_option("WHAT", p->what, "fractal, profile or radial")->required();
  plot->add_option("FILES", p->files, "Aggregate files")->required();
  plot->add_option("--output,-o", p->output, "Output SVG")->required();
  plot->add_option("--dz", p->dz, "Slab (profile) or shell (radial) thickness")->capture_default_str();
  plot->callback([p] { run_plot(*p); });
}

}  // namespace dustcake::cli
