#pragma once
// Aggregate files.
//  * HDF5 (the exact format; C API, layout "dustcake-aggregate" version 1, documented in docs/aggregates.md):
//    datasets positions [N,3] m, radii [N] m, material_index [N], material_names [K], contacts [M,2], optional
//    contact_n1 / contact_n2 [M,3] and contact_twist [M] rad (engine contact state), substrate_contacts [S],
//    provenance_keys / provenance_values [P]; root attributes format, format_version, box_lo, box_hi,
//    periodic, cut_*, substrate_z and a copy of every provenance entry. Reads back bitwise.
//  * Extended XYZ (for viewers such as OVITO): one frame, header line with Lattice, Origin, pbc and
//    Properties=species:S:1:pos:R:3:radius:R:1:material:I:1:coordination:I:1, numbers in %.17g (exact
//    round trip of positions and radii). Contacts are not stored: read_xyz rebuilds them as the touching pairs
//    (centre distance < r_i + r_j), which is exact for built aggregates.
// Writers are atomic (dustcake/io/atomic_file.hpp); readers validate and throw IoError naming file and fault.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"

namespace dustcake::aggregate {

/// Per-grain data of a snapshot beyond the aggregate itself, for the viewer files (XYZ columns, VTK point
/// data): the time and named per-grain scalars and vectors in SI (names carry the unit: "speed_m_per_s").
struct GrainFields {
  double time = std::numeric_limits<double>::quiet_NaN();  ///< [s]; NaN: not written
  std::vector<std::pair<std::string, std::vector<double>>> scalars;
  std::vector<std::pair<std::string, std::vector<Eigen::Vector3d>>> vectors;
  /// Throws InputError unless every field has one entry per grain and a name of [A-Za-z0-9_] only.
  void check(std::size_t grains) const;
};

/// Throws IoError (prefixed with `where`) unless the aggregate is consistent: sizes match, positions finite,
/// radii > 0, material indices in range, contacts in range with i < j, contact state empty or one per contact.
void validate(const Aggregate& a, const std::string& where);

void write_hdf5(const Aggregate& a, const std::string& path);
Aggregate read_hdf5(const std::string& path);

std::string to_xyz(const Aggregate& a);
/// As to_xyz with a "Time=" header entry (when finite) and one more column per field (name:R:1 / name:R:3).
std::string to_xyz(const Aggregate& a, const GrainFields& fields);
void write_xyz(const Aggregate& a, const std::string& path);
Aggregate xyz_from_string(const std::string& text, const std::string& where = "<string>");
Aggregate read_xyz(const std::string& path);

/// Reads by extension: .h5/.hdf5 -> HDF5, .xyz/.extxyz -> XYZ; anything else: IoError.
Aggregate read_aggregate(const std::string& path);

}  // namespace dustcake::aggregate
