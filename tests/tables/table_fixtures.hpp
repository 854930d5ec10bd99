#pragma once
// Shared helpers of the table tests: temporary paths, field-by-field comparison of tables.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "dustcake/tables/table.hpp"

namespace dustcake::test {

/// A fresh path under the system temp directory, removed at scope exit.
struct TempPath {
  std::string path;
  explicit TempPath(const std::string& name) {
    static int counter = 0;
    path = (std::filesystem::temp_directory_path() /
            ("dustcake_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + name))
               .string();
  }
  ~TempPath() { std::remove(path.c_str()); }
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
};

/// Exact (==) comparison of everything a CSV carries; with `full` also samples, covariances, seeds, input.
inline void check_same_table(const tables::Table& a, const tables::Table& b, bool full) {
  CHECK(a.material.name == b.material.name);
  CHECK(a.material.matrix_density == b.material.matrix_density);
  CHECK(a.material.monomer_radius == b.material.monomer_radius);
  CHECK(a.material.surface_energy == b.material.surface_energy);
  CHECK(a.material.youngs_modulus == b.material.youngs_modulus);
  CHECK(a.material.poisson_ratio == b.material.poisson_ratio);
  CHECK(a.material.xi_crit_rolling == b.material.xi_crit_rolling);
  CHECK(a.material.preparation == b.material.preparation);
  CHECK(a.material.description == b.material.description);
  CHECK(a.material.references == b.material.references);
  CHECK(a.initial.structure == b.initial.structure);
  CHECK(a.initial.protocol == b.initial.protocol);
  CHECK(a.initial.grains == b.initial.grains);
  CHECK(a.initial.references == b.initial.references);
  CHECK(a.phi == b.phi);
  CHECK(a.spacing == b.spacing);
  CHECK(a.provenance.generator == b.provenance.generator);
  CHECK(a.provenance.created_utc == b.provenance.created_utc);
  CHECK(a.provenance.command_line == b.provenance.command_line);
  CHECK(a.provenance.dustcake_version == b.provenance.dustcake_version);
  CHECK(a.provenance.git_sha == b.provenance.git_sha);
  CHECK(a.provenance.seeds == b.provenance.seeds);
  REQUIRE(a.quantities.size() == b.quantities.size());
  for (size_t i = 0; i < a.quantities.size(); ++i) {
    const auto &p = a.quantities[i], &q = b.quantities[i];
    CAPTURE(p.name);
    CHECK(p.name == q.name);
    CHECK(p.unit == q.unit);
    CHECK(p.symbol == q.symbol);
    CHECK(p.method == q.method);
    CHECK(p.interpolation == q.interpolation);
    CHECK(p.valid_phi_min == q.valid_phi_min);
    CHECK(p.valid_phi_max == q.valid_phi_max);
    CHECK(p.below == q.below);
    CHECK(p.above == q.above);
    CHECK(p.sign_convention == q.sign_convention);
    CHECK(p.values == q.values);  // bitwise-equal doubles
    CHECK(p.sigma == q.sigma);
    CHECK(p.flags == q.flags);
    CHECK(p.bounds == q.bounds);
  }
  REQUIRE(a.fits.size() == b.fits.size());
  for (size_t i = 0; i < a.fits.size(); ++i) {
    const auto &f = a.fits[i], &g = b.fits[i];
    CAPTURE(f.name);
    CHECK(f.name == g.name);
    CHECK(f.model == g.model);
    CHECK(f.quantity == g.quantity);
    REQUIRE(f.parameters.size() == g.parameters.size());
    for (size_t k = 0; k < f.parameters.size(); ++k) {
      CHECK(f.parameters[k].name == g.parameters[k].name);
      CHECK(f.parameters[k].unit == g.parameters[k].unit);
      CHECK(f.parameters[k].value == g.parameters[k].value);
      CHECK(f.parameters[k].fixed == g.parameters[k].fixed);
      CHECK(f.sigma(f.parameters[k].name) == g.sigma(g.parameters[k].name));
    }
    CHECK(f.phi_min == g.phi_min);
    CHECK(f.phi_max == g.phi_max);
    CHECK(f.rms_dlog == g.rms_dlog);
    CHECK(f.n_points == g.n_points);
    CHECK(f.extra_numbers == g.extra_numbers);
    CHECK(f.extra_text == g.extra_text);
    if (full) CHECK(f.covariance == g.covariance);
  }
  if (full) {
    CHECK(a.provenance.input == b.provenance.input);
    REQUIRE(a.provenance.samples.size() == b.provenance.samples.size());
    for (size_t i = 0; i < a.provenance.samples.size(); ++i) {
      CHECK(a.provenance.samples[i].quantity == b.provenance.samples[i].quantity);
      CHECK(a.provenance.samples[i].phi == b.provenance.samples[i].phi);
      CHECK(a.provenance.samples[i].value == b.provenance.samples[i].value);
      CHECK(a.provenance.samples[i].seed == b.provenance.samples[i].seed);
      CHECK(a.provenance.samples[i].bound == b.provenance.samples[i].bound);
    }
  }
}

}  // namespace dustcake::test
