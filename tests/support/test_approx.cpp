// The comparison helpers must be able to fail: tiny SI numbers that differ must not compare equal.
#include <doctest/doctest.h>

#include "support/approx.hpp"

using namespace dustcake::test;

TEST_CASE("rel_close fails on tiny but different SI values") {
  CHECK(rel_close(1.0e-10, 1.0e-10, 1e-12));
  CHECK_FALSE(rel_close(1.0e-10, 2.0e-10, 1e-3));  // doctest::Approx with default scale would pass this
  CHECK_FALSE(rel_close(1.0, 0.0, 1.0));            // zero reference is refused
  CHECK_FALSE(rel_close(std::nan(""), 1.0, 1.0));
}

TEST_CASE("matches_printed respects the printed digits") {
  CHECK(matches_printed(513.84, 513.8, 4));
  CHECK_FALSE(matches_printed(513.86, 513.8, 4));
  CHECK(matches_printed(7.06858e-3, 7.0686e-3, 5));
  CHECK_FALSE(matches_printed(7.0690e-3, 7.0686e-3, 5));
}

TEST_CASE("abs_small") {
  CHECK(abs_small(1e-13, 1e-12));
  CHECK_FALSE(abs_small(1e-11, 1e-12));
}
