// The header evaluator (reader/evaluator.hpp, DUSTCAKE_HOST_DEVICE) in device code: a table opened on the
// host with the C API, its flat buffer and views copied to the GPU, every quantity evaluated there by a
// kernel at points inside and outside the grid, and the results compared with the same evaluator on the
// host. Self-contained test executable (built with nvcc wherever the CUDA toolkit is found):
//   dustcake_reader_cuda_test [TABLE]
// Without TABLE it writes its own table: four quantities covering the four interpolation kinds and the four
// range policies. Prints PASS or FAIL with the largest differences; exit 0 pass, 1 fail, 77 when no CUDA
// device is present (CTest: skipped).
// Tolerance: values and derivatives agree to 1e-12 relative (device log/exp/pow and fused multiply-adds differ
// from the host's in the last bits; the interpolation itself is the same code); flags and error codes exactly;
// values at the nodes exactly (the evaluator returns the stored value there).
#include <cuda_runtime.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dustcake/reader/dustcake_table.h"
#include "dustcake/reader/evaluator.hpp"
#include "h5_writer.hpp"

namespace {

__global__ void eval_kernel(const double* buffer, const dustcake_quantity_view* views, int n_views, const double* phi,
                            int n_phi, double* value, double* dvalue, int* rc) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n_phi * n_views) return;
  const int q = i / n_phi, k = i % n_phi;
  const auto view = dustcake::reader::QuantityView::from_flat(buffer, views[q]);
  dustcake::reader::Result r{};
  rc[i] = view.eval(phi[k], r);
  value[i] = r.value;
  dvalue[i] = r.dvalue;
}

bool cuda_ok(cudaError_t e, const char* what) {
  if (e == cudaSuccess) return true;
  std::printf("FAIL: %s: %s\n", what, cudaGetErrorString(e));
  return false;
}

/// Four quantities: every interpolation kind and every out-of-grid policy.
std::string write_own_table() {
  reader_test::H5Spec s;
  s.modern = true;
  for (int i = 0; i < 14; ++i) s.phi.push_back(0.05 + 0.045 * i);
  const char* interp[4] = {"pchip_loglog", "linear_loglog", "pchip_linear", "linear"};
  // (extrapolate_loglog needs positive values: not on the signed pchip_linear quantity)
  const char* below[4] = {"clamp", "extrapolate_loglog", "error", "inf"};
  const char* above[4] = {"inf", "clamp", "clamp", "error"};
  const char* names[4] = {"compressive_strength", "bulk_modulus", "dalpha_dp", "coordination_number"};
  for (int k = 0; k < 4; ++k) {
    reader_test::H5Quantity q;
    q.name = names[k];
    q.interpolation = interp[k];
    q.below = below[k];
    q.above = above[k];
    q.valid[0] = 0.1;
    q.valid[1] = 0.6;
    for (double p : s.phi) {
      const double v = k == 2 ? -1e-3 * std::cos(9 * p) / p  // any sign (pchip_linear)
                              : 100.0 * std::pow(p / 0.2, 3.0 + k) * (1.0 + 0.3 * std::sin(20 * p) * (k == 3));
      q.values.push_back(k == 3 ? std::fabs(v) + 1.0 : v);
      q.sigma.push_back(0.1 * std::fabs(v));
    }
    s.q.push_back(q);
  }
  const std::string path = "/tmp/dustcake_cuda_table_" + std::to_string(::getpid()) + ".h5";
  return reader_test::write_h5(path, s) ? path : "";
}

}  // namespace

int main(int argc, char** argv) {
  const bool own = argc < 2;
  const std::string path = own ? write_own_table() : argv[1];
  if (path.empty()) {
    std::printf("FAIL: cannot write the test table\n");
    return 1;
  }
  int err = 0;
  char msg[512];
  dustcake_table* t = dustcake_table_open_ex(path.c_str(), &err, msg, sizeof msg);
  if (own) std::remove(path.c_str());
  if (!t) {
    std::printf("FAIL: cannot open %s: %s\n", path.c_str(), msg);
    return 1;
  }
  const double* buf = nullptr;
  size_t nd = 0;
  const dustcake_quantity_view* views = nullptr;
  int nv = 0;
  dustcake_table_flat(t, &buf, &nd, &views, &nv);
  const double* grid = nullptr;
  int ng = 0;
  dustcake_table_grid(t, &grid, &ng);
  // Points: every node, between nodes, below and above the grid, and invalid arguments.
  std::vector<double> phi(grid, grid + ng);
  for (int i = 0; i < 2000; ++i) phi.push_back(1e-3 * std::pow(0.999 / 1e-3, i / 1999.0));
  phi.push_back(0.0);
  phi.push_back(-0.1);
  phi.push_back(NAN);
  const int np = static_cast<int>(phi.size()), total = np * nv;
  // The host half (table, points) runs everywhere; the device half needs a GPU.
  int devices = 0;
  if (cudaGetDeviceCount(&devices) != cudaSuccess || devices == 0) {
    std::printf("SKIP: no CUDA device (the kernel was compiled and the table opened: %d quantities; run this on a "
                "GPU machine)\n", nv);
    dustcake_table_close(t);
    return 77;
  }

  double *d_buf, *d_phi, *d_val, *d_dval;
  dustcake_quantity_view* d_views;
  int* d_rc;
  if (!cuda_ok(cudaMalloc(&d_buf, nd * sizeof(double)), "cudaMalloc") ||
      !cuda_ok(cudaMalloc(&d_views, nv * sizeof(dustcake_quantity_view)), "cudaMalloc") ||
      !cuda_ok(cudaMalloc(&d_phi, np * sizeof(double)), "cudaMalloc") ||
      !cuda_ok(cudaMalloc(&d_val, total * sizeof(double)), "cudaMalloc") ||
      !cuda_ok(cudaMalloc(&d_dval, total * sizeof(double)), "cudaMalloc") ||
      !cuda_ok(cudaMalloc(&d_rc, total * sizeof(int)), "cudaMalloc"))
    return 1;
  cudaMemcpy(d_buf, buf, nd * sizeof(double), cudaMemcpyHostToDevice);
  cudaMemcpy(d_views, views, nv * sizeof(dustcake_quantity_view), cudaMemcpyHostToDevice);
  cudaMemcpy(d_phi, phi.data(), np * sizeof(double), cudaMemcpyHostToDevice);
  eval_kernel<<<(total + 255) / 256, 256>>>(d_buf, d_views, nv, d_phi, np, d_val, d_dval, d_rc);
  if (!cuda_ok(cudaGetLastError(), "kernel launch") || !cuda_ok(cudaDeviceSynchronize(), "kernel")) return 1;
  std::vector<double> val(total), dval(total);
  std::vector<int> rc(total);
  cudaMemcpy(val.data(), d_val, total * sizeof(double), cudaMemcpyDeviceToHost);
  cudaMemcpy(dval.data(), d_dval, total * sizeof(double), cudaMemcpyDeviceToHost);
  cudaMemcpy(rc.data(), d_rc, total * sizeof(int), cudaMemcpyDeviceToHost);

  int bad = 0, errors_seen = 0, flagged = 0;
  double worst_v = 0, worst_d = 0;
  auto rel = [](double a, double b) -> double {
    if (a == b || (std::isnan(a) && std::isnan(b))) return 0.0;
    if (std::isinf(a) || std::isinf(b)) return HUGE_VAL;
    return std::fabs(a - b) / std::fmax(std::fabs(b), 1e-300);
  };
  for (int q = 0; q < nv; ++q) {
    const auto host = dustcake::reader::QuantityView::from_flat(buf, views[q]);
    for (int k = 0; k < np; ++k) {
      const int i = q * np + k;
      dustcake::reader::Result r{};
      const int hrc = host.eval(phi[k], r);
      errors_seen += hrc < 0;
      flagged += hrc > 0;
      const double ev = rel(val[i], r.value), ed = rel(dval[i], r.dvalue);
      const bool node = k < ng;
      const bool ok = rc[i] == hrc && (hrc < 0 || ((node ? val[i] == r.value : ev <= 1e-12) && ed <= 1e-12));
      if (hrc >= 0) {
        worst_v = std::fmax(worst_v, ev);
        worst_d = std::fmax(worst_d, ed);
      }
      if (!ok && bad++ < 10)
        std::printf("  mismatch: %s phi = %.17g: device %.17g %.17g rc %d, host %.17g %.17g rc %d\n",
                    dustcake_table_quantity_name(t, q), phi[k], val[i], dval[i], rc[i], r.value, r.dvalue, hrc);
    }
  }
  std::printf("%s: %d quantities x %d points on the device (%d errors, %d flagged, as on the host); largest relative "
              "difference: value %.3g, derivative %.3g; %d mismatches\n",
              bad ? "FAIL" : "PASS", nv, np, errors_seen, flagged, worst_v, worst_d, bad);
  cudaFree(d_buf);
  cudaFree(d_views);
  cudaFree(d_phi);
  cudaFree(d_val);
  cudaFree(d_dval);
  cudaFree(d_rc);
  dustcake_table_close(t);
  return bad ? 1 : 0;
}
