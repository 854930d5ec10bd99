/* The smallest C consumer of the table reader: no libm, no C++ of its own, so it links only if
 * dustcake_table carries its own link dependencies (C++ runtime, libm, threads, HDF5). Built against an
 * installed tree through find_package (CMakeLists.txt here, a C-only project) and through pkg-config
 * (tests/cli/scripts/table_install_consumer.cmake).
 *   minimal TABLE    prints "<n> quantities, <material>, checksum <0|1>, Sigma(0.3) = <value> ok" */
#include <stdio.h>

#include "dustcake/reader/dustcake_table.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  char msg[512];
  int err = 0;
  dustcake_table* t = dustcake_table_open_ex(argv[1], &err, msg, sizeof msg);
  if (!t) {
    fprintf(stderr, "minimal: %s (%s)\n", msg, dustcake_strerror(err));
    return 1;
  }
  const int q = dustcake_table_quantity(t, "compressive_strength");
  double v = 0, dv = 0;
  const int rc = q >= 0 ? dustcake_table_eval(t, q, 0.3, &v, &dv) : q;
  printf("%d quantities, %s, checksum %d, Sigma(0.3) = %.6g %s\n", dustcake_table_n_quantities(t),
         dustcake_table_material(t), dustcake_table_checksum_verified(t), v, rc >= 0 ? "ok" : "FAILED");
  dustcake_table_close(t);
  return rc >= 0 ? 0 : 1;
}
