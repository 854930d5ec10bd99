#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"

using dustcake::Json;

TEST_CASE("JSON writer: ordered keys, shortest round-trip numbers, escapes, refuses NaN") {
  Json o = Json::object();
  o["b"] = 1.5;
  o["a"] = "x\"y";
  o["c"]["d"] = 2.78e10;
  o["e"].push_back(1);
  o["e"].push_back(true);
  CHECK(o.dump(-1) == R"({"b":1.5,"a":"x\"y","c":{"d":2.78e+10},"e":[1,true]})");
  Json bad = Json::object();
  bad["x"] = std::nan("");
  CHECK_THROWS_AS(bad.dump(), dustcake::Error);
  Json t = 0.1 + 0.2;
  CHECK(std::stod(t.dump()) == 0.1 + 0.2);
}

TEST_CASE("JSON writer: unsigned integers (seeds) are exact up to 2^64 - 1") {
  Json o = Json::object();
  o["seed"] = static_cast<std::uint64_t>(18446744073709551615ull);
  o["big"] = static_cast<std::uint64_t>(9007199254740993ull);  // 2^53 + 1: not representable as a double
  o["n"] = static_cast<std::size_t>(400);
  CHECK(o.dump(-1) == R"({"seed":18446744073709551615,"big":9007199254740993,"n":400})");
  CHECK(o.find("n")->is_number());
  CHECK(o.find("n")->as_number() == 400.0);
}
