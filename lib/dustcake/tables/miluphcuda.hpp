#pragma once
// miluphcuda material-file (libconfig) snippet for the Sirono/Geretshauser porosity model (eos.type = 10).
// miluphcuda reads the keys with config_setting_lookup_float into calloc'ed arrays (src/config_parameter.cu):
// a missing key, or one written as an integer ("1000"), silently stays 0.0. Every float key is therefore
// written, always with a '.' or an exponent. The comment block lists what miluphcuda hard-codes.
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/core/error.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/quality.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

/// Everything eos.type = 10 reads (SI units).
struct SironoParameters {
  sirono::StrengthParams strength;  ///< porsirono_pm, _phi0, _phimax, _delta, _alpha
  double K_0 = 0;       ///< porsirono_K_0 [Pa]: K = K_0 (rho / rho_0)^gamma_K
  double rho_0 = 0;     ///< porsirono_rho_0 [kg m^-3]
  double gamma_K = 0;   ///< porsirono_gamma_K [1]
  double rho_s = 0;     ///< porsirono_rho_s [kg m^-3], phi = rho / rho_s
};

/// From a Sirono strength fit and a power-law bulk-modulus fit K = a (phi/phi_ref)^n:
/// K_0 = a, rho_0 = phi_ref rho_s, gamma_K = n.
SironoParameters sirono_parameters(const FitRecord& strength_fit, const FitRecord& bulk_modulus_fit, double rho_s);

struct MiluphcudaOptions {
  int material_id = 0;
  std::string material_name = "dust";
  double sml = std::numeric_limits<double>::quiet_NaN();  ///< smoothing length [m]; NaN: a comment asks for it
  std::string source;         ///< table file / command the parameters came from (for the comment)
  bool allow_nan_region = false;  ///< write parameters that make miluphcuda produce NaN (phi0 >= 0.125 or phimax <= 0.58)
  /// Write a set whose Sigma DROPS at miluphcuda's plateau (the branch just above phi = 0.125 below 31.45166 Pa x
  /// alpha: a non-monotone Sigma, runaway compaction in an SPH run); with a WARNING line. Off: refused.
  bool allow_plateau_drop = false;
  /// Extra comment lines (e.g. WARNING lines of a forced snippet, the measured shear modulus); each written as "# ...".
  std::vector<std::string> notes;
  /// Shear modulus to write [Pa]; NaN: K_0 / 2 (what miluphcuda sets on yield anyway).
  double shear_modulus = std::numeric_limits<double>::quiet_NaN();
};

/// The snippet: `materials = ( { ID; name; [sml;] eos = { type = 10; porsirono_*...; bulk_modulus;
/// shear_modulus; rho_0 }; } );` preceded by the comment block (hard-coded parts, Sigma at phi = 0.125, the fit
/// residuals and quality figures when fits are given, the compile flags). Throws InputError for non-finite or
/// non-positive parameters, (unless allow_nan_region) for phi0 >= 0.125 or phimax <= 0.58, where miluphcuda would
/// compute pow(negative) = NaN, and (unless allow_plateau_drop) when Sigma drops at phi = 0.125, naming the jump.
std::string miluphcuda_sirono_cfg(const SironoParameters& p, const MiluphcudaOptions& opt = {},
                                  const FitRecord* strength_fit = nullptr, const FitRecord* bulk_modulus_fit = nullptr);

/// Relative tolerance of the plateau rule: a branch value at phi = 0.125 below the plateau by more than this
/// fraction is a drop (the plateau-constrained fit meets it to round-off).
inline constexpr double plateau_drop_tolerance = 1e-6;

/// Everything eos.type = 6 (Murnaghan matrix + P-alpha porosity, PALPHA_POROSITY) reads (SI units).
struct PalphaParameters {
  palpha::CrushCurve crush;    ///< porjutzi_* and crushcurve_style
  double bulk_modulus = 0;     ///< the matrix's K_s = E / (3 (1 - 2 nu)) [Pa] (Murnaghan K_0)
  double shear_modulus = 0;    ///< the matrix's G_s = E / (2 (1 + nu)) [Pa]
  double rho_0 = 0;            ///< the matrix density [kg m^-3] (Murnaghan rho_0)
  double murnaghan_n = 1.0;    ///< n (miluphcuda's default 1: the linear "liquid" EoS)
  double rho_limit = 0.9;      ///< rho_limit (miluphcuda's default): p_solid = 0 below eta = 0.9
  double cs_porous = 0;        ///< [m/s]: the sound speed at alpha_0 (linear in alpha to the matrix's at 1)
};
/// The P-alpha snippet: `materials = ( { ID; name; [sml;] eos = { type = 6; crushcurve_style; porjutzi_*; cs_porous;
/// bulk_modulus; shear_modulus; rho_0; n; rho_limit }; } );` after a comment block (what miluphcuda does with each
/// key, what the table cannot set, the fit's quality and range, opt.notes). Throws InputError for non-finite or
/// non-positive values or an inconsistent crush curve (p_e < p_t <= p_s, 1 <= alpha_t <= alpha_e, alpha_0 > 1).
std::string miluphcuda_palpha_cfg(const PalphaParameters& p, const MiluphcudaOptions& opt = {},
                                  const FitRecord* crush_fit = nullptr);
/// Names of the float keys miluphcuda_palpha_cfg writes inside eos {} (type and crushcurve_style are ints).
const std::vector<std::string>& miluphcuda_palpha_float_keys();

/// Which model `table miluphcuda` / `table build --miluphcuda` writes: auto = the Sirono snippet when its fits pass,
/// else the P-alpha one when its fit passes, else refused naming both.
enum class MiluphcudaModel { automatic, sirono, palpha };
MiluphcudaModel parse_miluphcuda_model(const std::string& s, const std::string& option = "--miluphcuda-model");
std::string to_string(MiluphcudaModel m);

/// What `dustcake table miluphcuda` and `table build --miluphcuda` write from a table.
struct MiluphcudaTableOptions {
  MiluphcudaModel model = MiluphcudaModel::automatic;
  /// Fit only the table's compression data in [phi_lo, phi_hi] (the range an SPH run of a given density visits):
  /// the Sirono and P-alpha fits are then made now from those points (the stored Sirono fits cover the whole range).
  /// NaN: the whole simulated range.
  double phi_lo = std::numeric_limits<double>::quiet_NaN(), phi_hi = std::numeric_limits<double>::quiet_NaN();
  /// P-alpha crush-curve style: -1 = the better of 0 and 1 (the lower chi2/dof among those that pass, else style 1).
  int crushcurve_style = -1;
  std::string strength_fit = "sirono_geretshauser";    ///< the Sirono fit to write
  /// The power-law bulk-modulus fit; "" = bulk_modulus_relaxed_power_law where the table has it (the relaxed
  /// modulus of the live moduli probe: what an SPH step sees, docs/tables.md "Which modulus"), else
  /// bulk_modulus_power_law (the unloading modulus of the expansion probe).
  std::string k_fit;
  /// Write even from a degenerate fit or a set whose Sigma drops at phi = 0.125 (WARNING lines in the comment).
  bool force = false;
  MiluphcudaOptions cfg;                                ///< name, sml, source, allow_nan_region
  /// A refusal on the whole range (no phi range asked, not forced) scans the sub-ranges whose snippet passes
  /// (miluphcuda_scan_phi_ranges) and lists them in the MiluphcudaRefused it throws. Off: not scanned.
  bool scan_phi_ranges = true;
  /// For the commands the scan prints: the table file (`dustcake table miluphcuda TABLE ...`; "" = FILE.h5) and the
  /// snippet path asked for (its stem + "_phiLO-HI" + its extension is the -o; "" = <material name>_phiLO-HI.cfg).
  std::string table_file, snippet_file;
};
/// The snippet from a table's fits, or a DomainError saying why not: the fits' quality figures (a degenerate fit --
/// a parameter at its bound, a relative error > 100 %, chi2/dof > 10 -- is refused unless forced; a fit from a file
/// that predates the figures is assessed against the file's compressive-strength samples when it has them, else
/// refused unless forced) and the plateau rule (Sigma must not drop at phi = 0.125; the jump is named). The shear
/// modulus key takes the table's shear_modulus at rho_0 when the table has one. InputError for a missing fit.
std::string miluphcuda_from_table(const Table& t, const MiluphcudaTableOptions& o);

/// One model's candidate for the snippet: its fit, quality and why it is refused (empty when it passes).
struct MiluphcudaCandidate {
  bool assessed = false;                 ///< false: not tried (the other model was asked for)
  std::string fit_name;                  ///< the fit the snippet would be written from
  std::optional<FitRecord> fit;          ///< the fit (a copy; made now for P-alpha or a --phi-range)
  std::optional<FitQuality> quality;     ///< its quality figures
  std::vector<std::string> refusals;     ///< why not (degenerate, plateau drop, missing fit or sound speed)
  double max_abs_dln = std::numeric_limits<double>::quiet_NaN();  ///< max |ln(Sigma_fit/Sigma_table)| over the fitted range
  double max_abs_dln_phi = std::numeric_limits<double>::quiet_NaN();  ///< where
  int crushcurve_style = -1;             ///< P-alpha: the style written
  std::string style_choice;              ///< P-alpha: why this style
};
/// The snippet, which model was written and why, and both candidates' figures.
struct MiluphcudaSnippet {
  std::string cfg;
  MiluphcudaModel model = MiluphcudaModel::sirono;  ///< sirono or palpha
  std::string why;                                  ///< one sentence
  bool forced = false;                              ///< written from a refused candidate (force)
  MiluphcudaCandidate sirono, palpha;
  double phi_lo = 0, phi_hi = 0;                    ///< the phi range the written fit covers
};
/// One phi range of the scan whose snippet passes (what `table miluphcuda --miluphcuda-phi-range LO:HI` writes).
struct MiluphcudaPassingRange {
  double phi_lo = 0, phi_hi = 0;                   ///< the range asked for (multiples of the step)
  MiluphcudaModel model = MiluphcudaModel::sirono;  ///< the model written there (sirono or palpha)
  int crushcurve_style = -1;                        ///< P-alpha: the style written; -1 for Sirono
  std::string fit_name;                             ///< the fit written
  double chi2_dof = std::numeric_limits<double>::quiet_NaN();     ///< its chi2/dof
  double max_abs_dln = std::numeric_limits<double>::quiet_NaN();  ///< max |ln(Sigma_fit/Sigma_table)| over the range
  double max_abs_dln_phi = std::numeric_limits<double>::quiet_NaN();  ///< where
  std::string command;                              ///< the exact command that writes it
  std::string text() const;                         ///< one line: range, model, style, figures, command
};
/// The scan of a refusal: ranges [LO, LO + width] with LO every `step` (multiples of it) inside the table's
/// simulated range of compressive_strength (the compression points' extent where it has none).
struct MiluphcudaRangeScan {
  bool scanned = false;
  double width = 0.1, step = 0.05;
  double phi_min = 0, phi_max = 0;                  ///< the simulated range scanned
  int tried = 0;                                    ///< ranges tried
  std::vector<MiluphcudaPassingRange> passing;      ///< those whose snippet passes, by LO
  std::string text() const;                         ///< the list, or that none passes (and why none was tried)
};
/// Tries every range of the scan with `o` (its model, fits, names; force off) and keeps those whose snippet passes.
/// InputError for width or step outside (0, 1].
MiluphcudaRangeScan miluphcuda_scan_phi_ranges(const Table& t, const MiluphcudaTableOptions& o, double width = 0.1,
                                               double step = 0.05);

/// A refusal of the snippet (a DomainError): the candidates tried and, where the whole range was refused, the scan of
/// the sub-ranges whose snippet passes (also in the message).
class MiluphcudaRefused : public DomainError {
 public:
  MiluphcudaRefused(const std::string& message, MiluphcudaSnippet tried, MiluphcudaRangeScan scan)
      : DomainError(message), m_tried(std::move(tried)), m_scan(std::move(scan)) {}
  const MiluphcudaSnippet& tried() const noexcept { return m_tried; }  ///< candidates (cfg empty)
  const MiluphcudaRangeScan& scan() const noexcept { return m_scan; }

 private:
  MiluphcudaSnippet m_tried;
  MiluphcudaRangeScan m_scan;
};

/// miluphcuda_from_table with the choice explained. MiluphcudaRefused when refused: the message names every tried
/// model's reasons and quality figures and (whole range, not forced, o.scan_phi_ranges) the phi ranges whose snippet
/// passes, each with the command that writes it.
MiluphcudaSnippet miluphcuda_snippet(const Table& t, const MiluphcudaTableOptions& o);

/// The table's compression data the fits are made from: the phi-binned seed means of the file's
/// compressive-strength samples (as table build bins them; sigma_ln = max(0.01, sigma/P)) inside the simulated
/// range, else the measured nodes of compressive_strength with their sigma. Empty when the table has neither.
struct CompressionPoints {
  std::vector<double> phi, sigma_pa, sigma_ln;
  std::string source;  ///< "binned samples" | "measured nodes"
};
CompressionPoints compression_points(const Table& t);

/// A float literal that libconfig parses as a float: %.17g, with ".0" added when it has no '.'/exponent.
std::string libconfig_float(double v);

/// Per-particle initial fields miluphcuda's Sirono model requires in the input file (src/io.cu) for a
/// stress-free start at density rho. OUR INFERENCE, not confirmed upstream: rho_0' = rho_c+ = rho_c- = rho,
/// K = K_0 (rho/rho_0)^gamma_K floored at 2000 Pa (the floor miluphcuda applies on yield), flags -1, and the
/// strengths as miluphcuda computes them (Sigma from its piecewise form, T = -10^(2.8 + 1.48 phi) < 0,
/// Y = sqrt(|T| Sigma)).
struct SironoInitialState {
  double rho_0prime = 0, rho_c_plus = 0, rho_c_minus = 0;  ///< [kg m^-3]
  double K = 0;                                            ///< [Pa]
  double compressive_strength = 0, tensile_strength = 0, shear_strength = 0;  ///< [Pa]; T negative
  int flag_rho_0prime = -1, flag_plastic = -1;
};
SironoInitialState sirono_initial_state(const SironoParameters& p, double rho);
/// The nine ASCII input columns after the deviatoric stress, in miluphcuda's order: rho_0prime, rho_c_plus,
/// rho_c_minus, compressive_strength, tensile_strength, K, flag_rho_0prime, flag_plastic, shear_strength
/// (%.17g, space-separated). The HDF5 input uses datasets of the same names.
std::string sirono_initial_state_ascii(const SironoInitialState& s);

/// Names of the float keys miluphcuda_sirono_cfg writes inside eos {} (for tests and docs).
const std::vector<std::string>& miluphcuda_sirono_float_keys();

}  // namespace dustcake::tables
