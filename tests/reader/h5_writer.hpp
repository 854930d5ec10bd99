#pragma once
// A minimal, independent writer of porous-aggregate-table files with the HDF5 C API, written from
// docs/table-format.md (not from dustcake's writer), so the reader tests need only dustcake_table + HDF5.
// Each field can be spoiled to make the bad files the reader must reject.
#include <hdf5.h>

#include <cstring>
#include <string>
#include <vector>

namespace reader_test {

struct H5Quantity {
  std::string name, units = "Pa", interpolation = "pchip_loglog", below = "clamp", above = "clamp";
  std::vector<double> values, sigma;
  std::vector<unsigned char> flags, bounds;  // bounds: <q>_bound (schema 2.x), written when non-empty
  double valid[2] = {0.0, 0.0};
  bool write_units = true, write_valid = true;
};

struct H5Spec {
  std::string schema = "porous-aggregate-table", version = "1.0.0";
  double rho_s = 2000.0;
  bool write_rho_s = true, write_grid_phi = true, write_rho = true, write_alpha = true, write_properties = true;
  std::vector<double> phi;
  std::vector<double> rho_override, alpha_override;  // non-empty: written instead of phi*rho_s, 1/phi
  std::vector<H5Quantity> q;
  std::string preparation;        // /material preparation, when non-empty
  std::string initial_structure;  // /initial structure (schema 2.x), when non-empty
};

inline void attr_str(hid_t o, const char* n, const std::string& v) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, v.size() + 1);
  hid_t s = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(o, n, t, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, v.c_str());
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
}
inline void attr_dbl(hid_t o, const char* n, const double* v, hsize_t k) {
  hid_t s = k == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &k, nullptr);
  hid_t a = H5Acreate2(o, n, H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, v);
  H5Aclose(a);
  H5Sclose(s);
}
inline hid_t dset(hid_t g, const std::string& n, const std::vector<double>& v) {
  hsize_t k = v.size();
  hid_t s = H5Screate_simple(1, &k, nullptr);
  hid_t d = H5Dcreate2(g, n.c_str(), H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  return d;
}

inline bool write_h5(const std::string& path, const H5Spec& sp) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return false;
  attr_str(f, "schema", sp.schema);
  attr_str(f, "schema_version", sp.version);
  attr_str(f, "generator", "reader_test h5_writer");
  attr_str(f, "units_system", "SI");
  hid_t m = H5Gcreate2(f, "material", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  attr_str(m, "name", "test-material");
  if (!sp.preparation.empty()) attr_str(m, "preparation", sp.preparation);
  if (sp.write_rho_s) attr_dbl(m, "matrix_density", &sp.rho_s, 1);
  H5Gclose(m);
  hid_t g = H5Gcreate2(f, "grid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<double> rho, alpha;
  for (double p : sp.phi) {
    rho.push_back(p * sp.rho_s);
    alpha.push_back(1.0 / p);
  }
  if (!sp.rho_override.empty()) rho = sp.rho_override;
  if (!sp.alpha_override.empty()) alpha = sp.alpha_override;
  if (sp.write_grid_phi) H5Dclose(dset(g, "phi", sp.phi));
  if (sp.write_rho) H5Dclose(dset(g, "rho", rho));
  if (sp.write_alpha) H5Dclose(dset(g, "alpha", alpha));
  H5Gclose(g);
  if (!sp.initial_structure.empty()) {
    hid_t ig = H5Gcreate2(f, "initial", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    attr_str(ig, "structure", sp.initial_structure);
    H5Gclose(ig);
  }
  if (sp.write_properties) {
    hid_t pg = H5Gcreate2(f, "properties", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (const auto& q : sp.q) {
      hid_t d = dset(pg, q.name, q.values);
      if (q.write_units) attr_str(d, "units", q.units);
      attr_str(d, "interpolation", q.interpolation);
      attr_str(d, "below_range", q.below);
      attr_str(d, "above_range", q.above);
      if (q.write_valid) attr_dbl(d, "valid_phi", q.valid, 2);
      H5Dclose(d);
      if (!q.sigma.empty()) H5Dclose(dset(pg, q.name + "_sigma", q.sigma));
      if (!q.flags.empty()) {
        hsize_t k = q.flags.size();
        hid_t s = H5Screate_simple(1, &k, nullptr);
        hid_t fd = H5Dcreate2(pg, (q.name + "_flag").c_str(), H5T_STD_U8LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(fd, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, q.flags.data());
        H5Dclose(fd);
        H5Sclose(s);
      }
      if (!q.bounds.empty()) {
        hsize_t k = q.bounds.size();
        hid_t s = H5Screate_simple(1, &k, nullptr);
        hid_t bd = H5Dcreate2(pg, (q.name + "_bound").c_str(), H5T_STD_U8LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(bd, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, q.bounds.data());
        H5Dclose(bd);
        H5Sclose(s);
      }
    }
    H5Gclose(pg);
  }
  H5Fclose(f);
  return true;
}

/// A good table: Sigma = 100 Pa (phi/0.2)^4 (a pure power law), K = 1e5 Pa (phi/0.3)^3, on 12 nodes in [0.05, 0.6].
inline H5Spec good_spec() {
  H5Spec s;
  for (int i = 0; i < 12; ++i) s.phi.push_back(0.05 + 0.05 * i);
  H5Quantity sig;
  sig.name = "compressive_strength";
  sig.valid[0] = 0.1;
  sig.valid[1] = 0.5;
  sig.above = "inf";
  H5Quantity k;
  k.name = "bulk_modulus";
  k.valid[0] = 0.05;
  k.valid[1] = 0.6;
  k.above = "extrapolate_loglog";
  k.below = "error";
  for (double p : s.phi) {
    const double v = 100.0 * (p / 0.2) * (p / 0.2) * (p / 0.2) * (p / 0.2);
    sig.values.push_back(v);
    sig.sigma.push_back(0.1 * v);
    sig.flags.push_back(0);
    k.values.push_back(1e5 * (p / 0.3) * (p / 0.3) * (p / 0.3));
  }
  s.q = {sig, k};
  return s;
}

}  // namespace reader_test
