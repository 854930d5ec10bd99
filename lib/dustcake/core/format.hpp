#pragma once
// Number and text formatting for human output (terminal lines, summaries, plot labels). JSON and data files
// keep every digit instead (format_number in error.hpp: shortest round trip; tables::format_exact: %.17g).
#include <string>
#include <string_view>

namespace dustcake {

/// v with at most `digits` significant digits (1..17), trailing zeros dropped: "0.05" (not
/// "0.050000000000000003"), "0.3" for 0.1 + 0.2, "0.333333", "2650", "1.5e-06"; "-0" prints as "0";
/// "nan", "inf", "-inf".
std::string format_human(double v, int digits = 6);

/// format_human(v, digits) + " " + unit (no space when unit is empty): "1.5e-06 m".
std::string format_human(double v, const std::string& unit, int digits = 6);

/// The text with control characters and bytes that are not valid UTF-8 replaced by '?' (newlines and
/// tabs kept): for messages that quote the content of a file, which may be corrupt.
std::string printable(std::string_view s);

/// The text with &, <, > and " as XML entities (SVG labels, VTK files).
std::string xml_escape(std::string_view s);

}  // namespace dustcake
