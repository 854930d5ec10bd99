#include "dustcake/tables/laws.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/tables/fits.hpp"

namespace dustcake::tables::laws {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

double rolling_energy(const Material& m, double r0) {
  require_positive("monomer radius", r0, "m");
  return contact::pair_properties(m, r0, contact::Geometry::sphere_sphere).E_roll;
}

Law kataoka2013_compressive(const Material& m, double r0) {
  const double p0 = rolling_energy(m, r0) / (r0 * r0 * r0);
  constexpr double phi_max = 0.33;
  Law l;
  l.name = "kataoka2013";
  l.quantity = "compressive_strength";
  l.unit = "Pa";
  l.formula = "Sigma = (E_roll / r0^3) (1/phi - 1/0.33)^-3 (-> (E_roll / r0^3) phi^3 for phi << 0.33), E_roll / r0^3 = " +
              num(p0) + " Pa";
  l.citation = "Kataoka, A., Tanaka, H., Okuzumi, S. & Wada, K. 2013, A&A 554, A4 (static compression of BCCA "
               "aggregates in a periodic box)";
  l.verification = "the method (periodic boundaries moving slowly inward, BCCA start, rolling-dominated, derived for "
                   "phi << 0.1) is checked against the paper's abstract; the empirical form with phi_max = 0.33 is from our "
                   "reading of the paper and reproduces the ratios the project's review quotes for the shipped ice table "
                   "(7-14x at phi 0.15-0.25); NOT checked against the paper's equation here";
  l.phi_min = 1e-4;
  l.phi_max = 0.1;
  l.value = [p0](double phi) {
    const double d = 1.0 / phi - 1.0 / phi_max;
    return d > 0 ? p0 / (d * d * d) : HUGE_VAL;
  };
  return l;
}

Law tatsuuma2023_compressive(const Material& m, double r0) {
  const double p0 = rolling_energy(m, r0) / (r0 * r0 * r0);
  constexpr double phi_max = 0.74;
  Law l;
  l.name = "tatsuuma2023";
  l.quantity = "compressive_strength";
  l.unit = "Pa";
  l.formula = "Sigma = (E_roll / r0^3) (1/phi - 1/0.74)^-3, E_roll / r0^3 = " + num(p0) + " Pa";
  l.citation = "Tatsuuma, M., Kataoka, A., Okuzumi, S. & Tanaka, H. 2023, ApJ 953, 6 (arXiv:2306.09259)";
  l.verification = "the method (moving periodic boundaries, low to high phi; rolling below phi ~ 0.1, closest packing "
                   "above) is checked against the abstract; the closed form with phi_max = 0.74 (closest packing) "
                   "is from our reading of the paper, NOT checked against its equation here";
  l.phi_min = 1e-3;
  l.phi_max = 0.7;
  l.value = [p0](double phi) {
    const double d = 1.0 / phi - 1.0 / phi_max;
    return d > 0 ? p0 / (d * d * d) : HUGE_VAL;
  };
  return l;
}

Law tatsuuma2019_tensile(const Material& m, double r0) {
  require_positive("monomer radius", r0, "m");
  const double t0 = 6e5 * (0.1e-6 / r0) * (m.surface_energy / 0.1);
  Law l;
  l.name = "tatsuuma2019";
  l.quantity = "tensile_strength";
  l.unit = "Pa";
  l.formula = "T = 6e5 Pa (r0/0.1 um)^-1 (gamma/0.1 J m^-2) phi^1.8 = " + num(t0) + " Pa phi^1.8";
  l.citation = "Tatsuuma, M., Kataoka, A. & Tanaka, H. 2019, ApJ 874, 159 (uniaxial stretching of periodic samples "
               "compressed to phi = 0.01 .. 0.5; the tensile strength is the maximum stress, reached when phi has "
               "fallen to about half its initial value)";
  l.verification = "protocol and phi range checked against the abstract; the prefactor 6e5 Pa and exponent 1.8 are "
                   "the values the project's validation notes and Phantom's porosity module (0.6 gamma/r0 phi^1.8) "
                   "use, NOT checked against the paper's equation here";
  l.phi_min = 0.01;
  l.phi_max = 0.5;
  l.value = [t0](double phi) { return t0 * std::pow(phi, 1.8); };
  return l;
}

Law omnidirectional_sirono() {
  const sirono::StrengthParams p{13e3, 0.12, 0.58, 0.58, 1.0};
  Law l;
  l.name = "omnidirectional";
  l.quantity = "compressive_strength";
  l.unit = "Pa";
  l.formula = "Sigma = pm ((phi2 - phi1)/(phi2 - phi) - 1)^(Delta ln 10), pm = 13 kPa, phi1 = 0.12, phi2 = 0.58, "
              "Delta = 0.58 (31.45 Pa at phi = 0.125)";
  l.citation = "the omnidirectional laboratory compression curve of silica dust (r0 = 0.75 um) that miluphcuda's "
               "Sirono model defaults to; attributed to Guettler et al. 2009 (ApJ 701, 130) and used by Geretshauser "
               "et al. 2010 (A&A 513, A58)";
  l.verification = "the constants reproduce miluphcuda's hard-coded plateau, 31.45166 Pa at phi = 0.125, to 1e-4 "
                   "(tested); the attribution to the laboratory paper is NOT checked against its text here";
  l.phi_min = 0.125;
  l.phi_max = 0.55;
  l.value = [p](double phi) {
    const double v = sirono::branch(p, phi);
    return std::isfinite(v) ? v : 0.0;
  };
  return l;
}

Law blum_schraepler2004_uniaxial() {
  // The anchors of the laboratory curve (as in docs/validation.md, from PD08 Fig. 4.5): phi = 0.15 +- 0.01 flat up
  // to ~5e2 Pa, then rising to ~0.33-0.35. Represented by the same Fermi-type form with phi1 = 0.15, phi2 = 0.34,
  // Delta = 0.5 and pm = 5e3 Pa: OUR representation of those anchors, not a fit taken from the paper.
  const sirono::StrengthParams p{5e3, 0.15, 0.34, 0.5, 1.0};
  Law l;
  l.name = "blum_schraepler2004";
  l.quantity = "compressive_strength";
  l.unit = "Pa";
  l.formula = "uniaxial lab curve of an RBD cake represented as Sigma = pm ((phi2 - phi1)/(phi2 - phi) - 1)^(Delta ln 10), "
              "pm = 5 kPa, phi1 = 0.15, phi2 = 0.34, Delta = 0.5";
  l.citation = "Blum, J. & Schraepler, R. 2004, PRL 93, 115503 (RBD cake of 1.5-um-diameter silica spheres, phi0 = "
               "0.15 +- 0.01, uniaxial compression between plates)";
  l.verification = "phi0 = 0.15 +- 0.01 is the paper's; the onset (~5e2 Pa) and the saturation (phi ~ 0.33-0.35) are "
                   "read from PD08's Fig. 4.5; the parameters of this representation are OURS, chosen to pass through "
                   "those anchors, and are no substitute for the measured curve. Uniaxial: not directly comparable "
                   "with an isotropic (periodic-box) Sigma, which must lie below it at equal phi";
  l.phi_min = 0.16;
  l.phi_max = 0.33;
  l.value = [p](double phi) {
    const double v = sirono::branch(p, phi);
    return std::isfinite(v) ? v : 0.0;
  };
  return l;
}

Law teiser2007_sound_speed(double r0) {
  require_positive("monomer radius", r0, "m");
  // 1.5 um is the grains' DIAMETER: r0 = 0.75 um. The rolling chain speed scales as r0^-1/2 (PD08 eq. 4.33).
  constexpr double r_lab = 0.75e-6;
  const double f = std::sqrt(r_lab / r0);
  Law l;
  l.name = "teiser2007";
  l.quantity = "sound_speed";
  l.unit = "m s-1";
  l.formula = "c_s = 30 +- 4 m/s at phi = 0.15 for r0 = 0.75 um, scaled as (r0 / 0.75 um)^-1/2: " + num(30 * f) + " +- " +
              num(4 * f) + " m/s at r0 = " + num(r0) + " m";
  l.citation = "Teiser, J. 2007, PhD thesis, TU Braunschweig (sound speed in RBD dust cakes of 1.5-um-diameter "
               "monodisperse silica spheres); quoted by Paszun & Dominik 2008";
  l.verification = "the value 30 +- 4 m/s at phi = 0.15 and the grain DIAMETER 1.5 um are as PD08 quotes them; the "
                   "r0^-1/2 scaling is the rolling chain speed's (an assumption: the lab signal need not be rolling-"
                   "dominated); the thesis itself is not checked here";
  l.phi_min = 0.14;
  l.phi_max = 0.16;
  l.value = [f](double) { return 30.0 * f; };
  l.sigma = [f](double) { return 4.0 * f; };
  return l;
}

const std::vector<std::string>& law_names() {
  static const std::vector<std::string> v{"kataoka2013",     "tatsuuma2023",        "tatsuuma2019",
                                          "omnidirectional", "blum_schraepler2004", "teiser2007"};
  return v;
}

Law law(const std::string& name, const Material& m, double r0) {
  if (name == "kataoka2013") return kataoka2013_compressive(m, r0);
  if (name == "tatsuuma2023") return tatsuuma2023_compressive(m, r0);
  if (name == "tatsuuma2019") return tatsuuma2019_tensile(m, r0);
  if (name == "omnidirectional") return omnidirectional_sirono();
  if (name == "blum_schraepler2004") return blum_schraepler2004_uniaxial();
  if (name == "teiser2007") return teiser2007_sound_speed(r0);
  std::string names;
  for (const auto& n : law_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("law", "\"" + name + "\"", names);
}

std::vector<Law> laws_for(const std::string& quantity, const Material& m, double r0) {
  std::vector<Law> out;
  for (const auto& n : law_names()) {
    Law l = law(n, m, r0);
    if (l.quantity == quantity) out.push_back(std::move(l));
  }
  return out;
}

std::vector<LawRatio> ratio_to_law(const Table& t, const std::string& quantity, const Law& l,
                                   const std::vector<double>& phis) {
  const Quantity& q = t.at(quantity);
  std::vector<LawRatio> out;
  for (double phi : phis) {
    if (!(phi > 0 && phi < 1)) throw InputError("phi", format_number(phi), "0 < phi < 1");
    const Evaluation e = evaluate(t, q, phi);
    LawRatio r;
    r.phi = phi;
    r.table = e.value;
    r.table_sigma = e.has_sigma ? e.sigma : 0.0;
    r.law = l.value(phi);
    r.law_sigma = l.sigma ? l.sigma(phi) : 0.0;
    r.ratio = r.law > 0 && std::isfinite(r.law) ? r.table / r.law : std::numeric_limits<double>::quiet_NaN();
    const double rt = r.table > 0 ? r.table_sigma / r.table : 0.0, rl = r.law > 0 ? r.law_sigma / r.law : 0.0;
    r.ratio_sigma = std::isfinite(r.ratio) ? r.ratio * std::sqrt(rt * rt + rl * rl) : 0.0;
    r.flags = e.flags;
    r.in_law_range = phi >= l.phi_min && phi <= l.phi_max;
    out.push_back(r);
  }
  return out;
}

}  // namespace dustcake::tables::laws
