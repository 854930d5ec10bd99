#include <doctest/doctest.h>

#include <cmath>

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
