#pragma once
// The dustcake material table (schema porous-aggregate-table 2.0.0, docs/table-format.md): quantities of a
// porous aggregate (compressive/tensile/shear strength, moduli, sound speed, ...) against the filling factor
// phi, in SI units, with their uncertainty, per-point flags (origin, and whether a point is a lower or upper
// bound), validity range, out-of-range policies, fits, the initial structure of the simulated samples and
// provenance (raw N-body samples, command line, seeds, dustcake version). Files of schema 1.x are read too
// (docs/table-format.md "Reading 1.x files": their tensile_strength and shear_strength come back under the
// names they have in 2.x, tensile_strength_isotropic and shear_strength_von_mises).
//
// Building a table is a few calls (what `dustcake table build` does):
//   Table t = make_table(material_info, grid);           // grid from tables/grid.hpp
//   t.add(quantity_from_fit(...)) / t.add(Quantity{...}); // values on t.phi
//   t.fits.push_back(fit_record(...)); t.provenance.samples.push_back(...);
//   write_hdf5(t, "x.h5"); write_csv(t, "x.csv");         // tables/io.hpp; both validate first
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/reader/dustcake_table.h"  // DUSTCAKE_FLAG_* bits of Evaluation::flags

namespace dustcake::tables {

inline constexpr const char* schema_name = "porous-aggregate-table";
inline constexpr const char* schema_version = "2.0.0";
inline constexpr int schema_major = 2;      ///< written
inline constexpr int schema_major_min = 1;  ///< oldest major version read (1.x files are migrated on reading)

/// What a quantity does outside the grid [phi_0, phi_{N-1}].
enum class RangePolicy { clamp, extrapolate_loglog, inf, error };
/// How a quantity is interpolated between nodes.
enum class Interpolation { pchip_loglog, linear_loglog, pchip_linear, linear };
/// Origin of one table point.
enum class PointFlag : std::uint8_t { measured = 0, interpolated = 1, extrapolated = 2, model = 3 };
/// Whether a table point is an estimate of the quantity or only a bound on it (`<q>_bound`, schema 2.x):
/// e.g. a tensile strength taken before the stress peak is a lower bound; a value held constant beyond the
/// extrapolation margin of a quantity that grows with phi is an upper bound below the range and a lower bound
/// above it; a sound speed capped at the chain bound is an upper bound.
enum class BoundFlag : std::uint8_t { value = 0, lower = 1, upper = 2 };
std::string to_string(BoundFlag b);

std::string to_string(RangePolicy p);
std::string to_string(Interpolation i);
/// Parse a file keyword; throws InputError naming `parameter` and the allowed keywords.
RangePolicy parse_range_policy(const std::string& s, const std::string& parameter = "range policy");
Interpolation parse_interpolation(const std::string& s, const std::string& parameter = "interpolation");

/// One tabulated quantity q(phi).
struct Quantity {
  std::string name;                 ///< dataset name, e.g. "compressive_strength"
  std::string unit;                 ///< UDUNITS text, e.g. "Pa", "m s-1", "1"
  std::string symbol;               ///< e.g. "Sigma"
  std::string method;               ///< how the values were obtained (experiment, fit, model)
  Interpolation interpolation = Interpolation::pchip_loglog;
  double valid_phi_min = 0, valid_phi_max = 0;  ///< range backed by measurements [1]
  RangePolicy below = RangePolicy::clamp, above = RangePolicy::clamp;
  std::string sign_convention;      ///< e.g. for tensile_strength: "positive magnitude; ..." (optional)
  std::vector<double> values;       ///< on the table grid [unit]
  std::vector<double> sigma;        ///< 1-sigma [unit]; empty = none
  std::vector<std::uint8_t> flags;  ///< PointFlag per node; empty = none
  std::vector<std::uint8_t> bounds; ///< BoundFlag per node; empty = every point is an estimate
  bool any_bound() const;           ///< some node is a lower or upper bound
};

/// Material and preparation attributes (/material).
struct MaterialInfo {
  std::string name;
  double monomer_radius = 0;    ///< [m]
  double matrix_density = 0;    ///< rho_s [kg m^-3]
  double surface_energy = 0;    ///< gamma per surface [J m^-2]
  double youngs_modulus = 0;    ///< [Pa]
  double poisson_ratio = 0;     ///< [1]
  double xi_crit_rolling = 0;   ///< [m]
  std::string preparation;      ///< RBD | BPCA | PCA | cake
  /// The material's one-line description as the build knew it (optional; "" in files without one). A provisional
  /// material (silica-lab) says so here, so the table says it too.
  std::string description;
  std::vector<std::string> references;
};

/// How the simulated samples of a table started (`/initial`, schema 2.x): the initial aggregate structure and
/// how it was put into the compression box.
struct InitialStructure {
  std::string structure;   ///< "rbd" | "bpca" | "bcca"; "" = not recorded (1.x files without a preparation)
  std::string protocol;    ///< how the sample was prepared and compressed (text)
  double grains = 0;       ///< grains per sample (0 = not recorded)
  std::vector<std::string> references;
};
/// The initial structures `table build --initial` knows: rbd, bpca, bcca.
const std::vector<std::string>& initial_structures();

/// One fitted parameter.
struct FitParameter {
  std::string name, unit;
  double value = 0;
  bool fixed = false;  ///< held fixed in the fit (its covariance row is zero)
  /// The range the fit allowed (built into its parametrisation), for the at-a-bound test of assess_fit
  /// (tables/quality.hpp). In memory only: files store the outcome (the fit's quality figures), not the range.
  double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
};

/// A fit of a functional form to raw samples (/fits/<name>).
struct FitRecord {
  std::string name;       ///< "sirono_geretshauser", "power_law", ...
  std::string model;      ///< the formula as text
  std::string quantity;   ///< quantity fitted
  std::vector<FitParameter> parameters;
  std::vector<double> covariance;  ///< row-major p x p over `parameters` [unit_i unit_j]
  double phi_min = 0, phi_max = 0; ///< fitted phi range
  double rms_dlog = 0;    ///< rms of ln(q_data / q_fit)
  int n_points = 0;
  std::vector<std::pair<std::string, double>> extra_numbers;    ///< e.g. jump_at_phi_0p125
  std::vector<std::pair<std::string, std::string>> extra_text;  ///< e.g. miluphcuda_cfg
  const FitParameter* find(const std::string& p) const;
  double value(const std::string& p) const;  ///< throws InputError when absent
  double sigma(const std::string& p) const;  ///< sqrt(cov_ii)
};

/// Raw samples of one quantity (/provenance/samples/<quantity>).
struct SampleSet {
  std::string quantity;
  std::vector<double> phi, value;
  std::vector<std::uint64_t> seed;  ///< per sample; empty = unknown
  std::vector<std::uint8_t> bound;  ///< per sample BoundFlag (e.g. a strength taken before its peak: lower); empty = values
};

struct Provenance {
  std::string generator;     ///< "dustcake <version> <git-sha>"
  std::string dustcake_version, git_sha;
  std::string created_utc;   ///< ISO 8601
  std::string command_line;
  std::vector<std::uint64_t> seeds;
  std::string input;         ///< input deck / recipe text
  std::vector<SampleSet> samples;
};

struct Table {
  MaterialInfo material;
  InitialStructure initial;
  std::vector<double> phi;      ///< grid, strictly increasing in (0,1)
  std::string spacing = "custom";  ///< how the grid was made (e.g. "equal_dlogq+dphi_max")
  std::vector<Quantity> quantities;
  std::vector<FitRecord> fits;
  Provenance provenance;
  std::string schema_version_read = schema_version;  ///< the version the file carried (reading)

  std::vector<double> rho() const;    ///< phi * rho_s [kg m^-3]
  std::vector<double> alpha() const;  ///< 1 / phi [1]
  const Quantity* find(const std::string& name) const;
  Quantity* find(const std::string& name);
  const Quantity& at(const std::string& name) const;  ///< throws InputError listing the quantities
  /// Adds or replaces a quantity (by name).
  void add(Quantity q);
  /// Applies the load rules (docs/table-format.md sec. 4); throws InputError naming the first violation.
  void validate() const;
};

/// A table with material attributes and provenance filled from dustcake's version (created_utc = now).
Table make_table(MaterialInfo material, std::vector<double> phi, std::string command_line = "");

/// Major version of a "MAJOR.MINOR.PATCH" text; -1 if it is not of that form.
int schema_major_of(const std::string& version);
/// Brings a table read from a schema 1.x file to the 2.x names (readers call it): `tensile_strength` (1.x: the
/// isotropic-expansion probe) becomes `tensile_strength_isotropic`, `shear_strength` (1.x: sqrt(T Sigma)) becomes
/// `shear_strength_von_mises`, the matching fits and sample sets are renamed, and `initial.structure` is taken
/// from `material.preparation` when that names one of rbd, bpca, bcca. A no-op for 2.x tables.
void migrate_from_schema1(Table& t);

/// Current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now();

/// Interpolated value at phi with the quantity's interpolation and range policies: the same arithmetic as
/// the reader (dustcake/reader/evaluator.hpp). `flags` receives the DUSTCAKE_FLAG_* bits; returns
/// {value, dvalue/dphi}. Throws InputError for phi <= 0 and DomainError for the "error" policy. The flags include
/// DUSTCAKE_FLAG_LOWER_BOUND / _UPPER_BOUND where the value rests on a bound node (reader::bound_flags).
struct Evaluation {
  double value = 0, dvalue = 0, sigma = 0;
  bool has_sigma = false;
  int flags = 0;
};
Evaluation evaluate(const Table& t, const Quantity& q, double phi);

}  // namespace dustcake::tables
