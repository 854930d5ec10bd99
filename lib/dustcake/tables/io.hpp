#pragma once
// Table files: HDF5 (C API, schema porous-aggregate-table 1.0.0) and CSV (`#` metadata lines, units in
// brackets, %.17g numbers that round-trip exactly). Layouts: docs/table-format.md.
// Writers validate the table first and write atomically (a reader never sees a half-written file).
// Readers apply the load rules (Table::validate) and throw IoError (unreadable, missing or mistyped
// dataset/attribute, wrong schema/version) or InputError (a value breaks a load rule), naming the item.
#include <string>

#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

void write_hdf5(const Table& t, const std::string& path);
Table read_hdf5(const std::string& path);

/// CSV text of a table: metadata, fits (parameters and sigmas) and the node values; raw samples and
/// covariance matrices are in the HDF5 file only.
std::string to_csv(const Table& t);
Table from_csv(const std::string& text, const std::string& source = "<csv>");
void write_csv(const Table& t, const std::string& path);
Table read_csv(const std::string& path);

/// HDF5 or CSV by content (HDF5 signature, else CSV).
Table read_table(const std::string& path);

/// "%.17g": the shortest printf form that always round-trips a double.
std::string format_exact(double v);

}  // namespace dustcake::tables
