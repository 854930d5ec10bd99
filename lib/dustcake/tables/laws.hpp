#pragma once
// Published laws of porous-aggregate mechanics as code, for comparison plots and ratio tables
// (docs/tables.md "Published laws"; docs/validation.md). Each law states its source, its formula, the range the
// source states it for, and what of it could be checked here: where a constant could not be verified against the
// paper's text, `verification` says so.
//
//   kataoka2013      Sigma = (E_roll / r0^3) (1/phi - 1/phi_max)^-3, phi_max = 0.33 (-> E_roll phi^3 / r0^3)
//                                                                          Kataoka et al. 2013, A&A 554, A4
//   tatsuuma2023     Sigma = (E_roll / r0^3) (1/phi - 1/phi_max)^-3, phi_max = 0.74
//                                                                          Tatsuuma et al. 2023, ApJ 953, 6
//   tatsuuma2019     T     = 6e5 Pa (r0 / 0.1 um)^-1 (gamma / 0.1 J m^-2) phi^1.8
//                                                                          Tatsuuma et al. 2019, ApJ 874, 159
//   omnidirectional  Sigma = pm ((phi2 - phi1)/(phi2 - phi) - 1)^(Delta ln 10), pm = 13 kPa, phi1 = 0.12,
//                    phi2 = 0.58, Delta = 0.58: the laboratory compression curve miluphcuda's Sirono model
//                    defaults to (Guettler et al. 2009 / Geretshauser et al. 2010)
//   blum_schraepler2004  uniaxial compression of an RBD cake (phi0 = 0.15 +- 0.01, r0 = 0.75 um)
//   teiser2007       c_s = 30 +- 4 m/s at phi = 0.15 in an RBD cake of 1.5-um-DIAMETER silica grains
//                    (r0 = 0.75 um), scaled to another radius as r0^-1/2 (the rolling chain speed)
//
// E_roll = 6 pi^2 gamma R xi_crit with the reduced radius R = r0/2 (Wada et al. 2007; contact::pair_properties,
// including the material's rolling multiplier, so the law sees the contact model the table was simulated with).
#include <functional>
#include <string>
#include <vector>

#include "dustcake/core/material.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::tables::laws {

struct Law {
  std::string name;          ///< registry key, e.g. "kataoka2013"
  std::string quantity;      ///< table quantity it predicts, e.g. "compressive_strength"
  std::string unit;          ///< "Pa", "m s-1"
  std::string formula;       ///< the law as text, with its constants evaluated for this material
  std::string citation;      ///< the source
  std::string verification;  ///< what was checked against the source, and what could not be
  double phi_min = 0, phi_max = 1;   ///< the range the source states it for [1]
  std::function<double(double phi)> value;   ///< [unit]
  std::function<double(double phi)> sigma;   ///< 1-sigma of the law itself [unit]; empty = none stated
};

/// E_roll of the pair of two grains of radius r0 (contact::pair_properties) [J].
double rolling_energy(const Material& m, double r0);

Law kataoka2013_compressive(const Material& m, double r0);
Law tatsuuma2023_compressive(const Material& m, double r0);
Law tatsuuma2019_tensile(const Material& m, double r0);
Law omnidirectional_sirono();
Law blum_schraepler2004_uniaxial();
Law teiser2007_sound_speed(double r0);

/// Registry: the names above in a stable order.
const std::vector<std::string>& law_names();
/// The law `name` for material m at radius r0; throws InputError naming the known laws.
Law law(const std::string& name, const Material& m, double r0);
/// The laws that predict `quantity` (all of law_names() whose Law::quantity matches).
std::vector<Law> laws_for(const std::string& quantity, const Material& m, double r0);

/// One row of a comparison of a table quantity with a law.
struct LawRatio {
  double phi = 0;
  double table = 0, table_sigma = 0;  ///< the table's value and 1-sigma there (sigma 0 when the table has none)
  double law = 0, law_sigma = 0;      ///< the law's value and its own 1-sigma (0 when it states none)
  double ratio = 0, ratio_sigma = 0;  ///< table / law and its 1-sigma (relative errors in quadrature); NaN where the
                                      ///< law is zero or diverges (e.g. kataoka2013 above its phi_max = 0.33)
  int flags = 0;                      ///< the table's evaluation flags (DUSTCAKE_FLAG_*; bound bits included)
  bool in_law_range = true;           ///< phi inside the range the law is stated for
};
/// Ratio per phi of table quantity `quantity` against `law` at the given filling factors (tables::evaluate). Throws
/// InputError when the table lacks the quantity or a phi is not in (0, 1).
std::vector<LawRatio> ratio_to_law(const Table& t, const std::string& quantity, const Law& law,
                                   const std::vector<double>& phis);

}  // namespace dustcake::tables::laws
