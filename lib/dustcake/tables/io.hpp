#pragma once
// Table files: HDF5 (C API, schema porous-aggregate-table 1.0.0) and CSV (`#` metadata lines, units in
// brackets, %.17g numbers that round-trip exactly). Layouts: docs/table-format.md.
// Writers validate the table first and write atomically (a reader never sees a half-written file).
// HDF5 tables are sealed: a SHA-256 of the content in the file's 512-byte user block
// (lib/dustcake/reader/seal.hpp, docs/table-format.md "Content checksum"), checked on every load before
// HDF5 parses the file; files without a seal (older dustcake) still load, with a note in ReadReport.
// Readers apply the load rules (Table::validate) and throw IoError (unreadable, missing or mistyped
// dataset/attribute, wrong schema/version, checksum mismatch) or InputError (a value breaks a load rule),
// naming the item.
#include <string>

#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

/// What a load found out about the file besides its content.
struct ReadReport {
  bool sealed = false;  ///< the content checksum was present and verified
  std::string note;     ///< e.g. "no content checksum (...)"; empty when sealed
};

void write_hdf5(const Table& t, const std::string& path);
Table read_hdf5(const std::string& path);
/// As read_hdf5; fills `report` (may be null). verify = false skips the checksum (it is still reported).
Table read_hdf5(const std::string& path, ReadReport* report, bool verify = true);
/// Recomputes the seal of a sealed table file after a deliberate edit of its content (h5py, the HDF5 C
/// API); the content must still be a valid table. Throws IoError for unsealed files.
void reseal_hdf5(const std::string& path);

/// CSV text of a table: metadata, fits (parameters and sigmas) and the node values; raw samples and
/// covariance matrices are in the HDF5 file only.
std::string to_csv(const Table& t);
Table from_csv(const std::string& text, const std::string& source = "<csv>");
void write_csv(const Table& t, const std::string& path);
Table read_csv(const std::string& path);

/// HDF5 or CSV by content (HDF5 signature or seal, else CSV).
Table read_table(const std::string& path);
Table read_table(const std::string& path, ReadReport* report);

/// "%.17g": the shortest printf form that always round-trips a double.
std::string format_exact(double v);

}  // namespace dustcake::tables
