/* Example consumer of the dustcake table reader, in plain C (the C ABI of dustcake_table.h).
 *
 *   dustcake_example_consumer TABLE                 1-D quasi-static compaction + an SPH-style sweep
 *   dustcake_example_consumer TABLE --eval Q PHI    print "value dvalue flags" of quantity Q at PHI (%.17g)
 *
 * Compaction: a porous column at filling factor phi_0 is loaded by a pressure P that ramps up in steps.
 * Where P exceeds the compressive strength Sigma(phi) the material compacts plastically until
 * Sigma(phi) = P (Newton iterations on Sigma(phi) - P with the table's dSigma/dphi), as the Sirono model
 * does; P never decompacts it. The output is the crush curve phi(P) read back from the table.
 * SPH-style sweep: every "particle" (an array of densities) gets its sound speed from one batched call,
 * the pattern an SPH code uses once per step. Exit status: 0 on success, 1 on any reader error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dustcake/reader/dustcake_table.h"

static int fail(const char* what, int code) {
  fprintf(stderr, "example_consumer: %s: %s (%d)\n", what, dustcake_strerror(code), code);
  return 1;
}

/* Filling factor where Sigma(phi) = p, starting from phi (Sigma non-decreasing: Newton + bisection guard). */
static int compact_to(const dustcake_table* t, int q, double p, double* phi) {
  double lo = *phi, hi = 0.0;
  const double* grid = NULL;
  int n = 0;
  dustcake_table_grid(t, &grid, &n);
  hi = grid[n - 1];
  double s = 0, ds = 0;
  int rc = dustcake_table_eval(t, q, lo, &s, &ds);
  if (rc < 0) return rc;
  if (s >= p) return 0; /* strong enough: no compaction */
  double x = lo;
  for (int it = 0; it < 100; ++it) {
    rc = dustcake_table_eval(t, q, x, &s, &ds);
    if (rc < 0) return rc;
    if (s < p) lo = x; else hi = x;
    double next = (ds > 0 && isfinite(s)) ? x - (s - p) / ds : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (fabs(next - x) < 1e-14 * x) { x = next; break; }
    x = next;
  }
  *phi = x;
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s TABLE [--eval QUANTITY PHI]\n", argv[0]);
    return 2;
  }
  int err = 0;
  char msg[512];
  dustcake_table* t = dustcake_table_open_ex(argv[1], &err, msg, sizeof msg);
  if (!t) {
    fprintf(stderr, "example_consumer: %s\n", msg);
    return 1;
  }
  if (argc == 5 && strcmp(argv[2], "--eval") == 0) {
    const int q = dustcake_table_quantity(t, argv[3]);
    if (q < 0) { dustcake_table_close(t); return fail(argv[3], q); }
    double v = 0, d = 0;
    const int rc = dustcake_table_eval(t, q, strtod(argv[4], NULL), &v, &d);
    if (rc < 0) { dustcake_table_close(t); return fail("eval", rc); }
    printf("%.17g %.17g %d\n", v, d, rc);
    dustcake_table_close(t);
    return 0;
  }

  printf("table %s: material %s, rho_s = %g kg m-3, reader %s\n", argv[1], dustcake_table_material(t),
         dustcake_table_matrix_density(t), dustcake_version());
  const int qs = dustcake_table_quantity(t, "compressive_strength");
  if (qs < 0) { dustcake_table_close(t); return fail("compressive_strength", qs); }
  double lo = 0, hi = 0;
  dustcake_table_valid_range(t, qs, &lo, &hi);

  /* 1-D quasi-static compaction: P from 1 Pa to 1e5 Pa, 10 steps per decade. */
  double phi = lo;
  double prev = phi;
  printf("# compaction from phi = %.4f\n# P[Pa] phi Sigma(phi)[Pa] flags\n", phi);
  for (int k = 0; k <= 50; ++k) {
    const double p = pow(10.0, 0.1 * k);
    const int rc = compact_to(t, qs, p, &phi);
    if (rc < 0) { dustcake_table_close(t); return fail("compaction", rc); }
    double s = 0;
    const int flags = dustcake_table_eval(t, qs, phi, &s, NULL);
    if (phi < prev) { fprintf(stderr, "example_consumer: phi decreased under load\n"); dustcake_table_close(t); return 1; }
    prev = phi;
    if (k % 5 == 0) printf("%10.4g %.6f %10.4g %d\n", p, phi, s, flags);
  }

  /* SPH-style sweep: sound speed of 1000 particles in one batched call. */
  const int qc = dustcake_table_quantity(t, "sound_speed");
  if (qc >= 0) {
    enum { N = 1000 };
    static double rho[N], phis[N], cs[N];
    static int flags[N];
    const double rho_s = dustcake_table_matrix_density(t);
    for (int i = 0; i < N; ++i) {
      rho[i] = rho_s * (lo + (hi - lo) * i / (N - 1.0));
      phis[i] = rho[i] / rho_s;
    }
    const int rc = dustcake_table_eval_n(t, qc, N, phis, cs, NULL, flags);
    if (rc < 0) { dustcake_table_close(t); return fail("sound speed sweep", rc); }
    printf("sound speed over %d particles: %.4g .. %.4g m/s (flags %d)\n", N, cs[0], cs[N - 1], rc);
  }
  dustcake_table_close(t);
  printf("ok\n");
  return 0;
}
