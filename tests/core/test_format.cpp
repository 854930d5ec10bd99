// Human number formatting (meaningful digits) and printable text; JSON keeps every digit.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dustcake/core/format.hpp"
#include "dustcake/core/json.hpp"

using dustcake::format_human;
using dustcake::printable;

TEST_CASE("format: human output rounds to meaningful digits") {
  const double phi = 0.05;  // stored as 0.050000000000000003
  CHECK(format_human(phi) == "0.05");
  CHECK(format_human(0.1 + 0.2) == "0.3");
  CHECK(format_human(1.0 / 3.0) == "0.333333");
  CHECK(format_human(1.0 / 3.0, 3) == "0.333");
  CHECK(format_human(2650) == "2650");
  CHECK(format_human(0.6e-6) == "6e-07");
  CHECK(format_human(1.5e-6, "m") == "1.5e-06 m");
  CHECK(format_human(0.14583, 3) == "0.146");
  CHECK(format_human(-2.5) == "-2.5");
  CHECK(format_human(-0.0) == "0");
  CHECK(format_human(0.0, "Pa") == "0 Pa");
  CHECK(format_human(123456) == "123456");
  CHECK(format_human(1234567) == "1.23457e+06");
  CHECK(format_human(1234567, 7) == "1234567");
  CHECK(format_human(std::nan("")) == "nan");
  CHECK(format_human(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(format_human(-std::numeric_limits<double>::infinity()) == "-inf");
  CHECK(format_human(0.1, 0) == "0.1");    // digits clamped to >= 1
  CHECK(format_human(0.1, 40).size() <= 24);  // and <= 17
}

TEST_CASE("format: JSON keeps every digit (round trip)") {
  CHECK(dustcake::Json(0.1 + 0.2).dump(-1) == "0.30000000000000004");
  CHECK(dustcake::Json(0.05).dump(-1) == "0.05");  // shortest round trip of the same double
  CHECK(std::stod(dustcake::Json(1.0 / 3.0).dump(-1)) == 1.0 / 3.0);
}

TEST_CASE("format: printable replaces control bytes and invalid UTF-8, keeps valid UTF-8") {
  CHECK(printable("silica-pd08") == "silica-pd08");
  CHECK(printable("line\nnext\ttab") == "line\nnext\ttab");
  CHECK(printable(std::string("a\0b\x1b[31m", 8)) == "a?b?[31m");
  CHECK(printable("\xc3\xb6l \xe2\x82\xac \xf0\x9f\x98\x80") == "\xc3\xb6l \xe2\x82\xac \xf0\x9f\x98\x80");  // ö € emoji
  CHECK(printable("\x85\xff\xc3") == "???");     // continuation, invalid, truncated
  CHECK(printable("\xc0\xaf") == "??");          // overlong
  CHECK(printable("\xed\xa0\x80") == "???");     // surrogate
  CHECK(printable("\xf4\x90\x80\x80") == "????");  // above U+10FFFF
}

TEST_CASE("format: xml_escape") {
  CHECK(dustcake::xml_escape("a < b & \"c\" > d") == "a &lt; b &amp; &quot;c&quot; &gt; d");
  CHECK(dustcake::xml_escape("φ [Pa]") == "φ [Pa]");
}
