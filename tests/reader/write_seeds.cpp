// Writes DIR/good.h5 and DIR/good.csv: valid tables used as fuzzing seeds.
#include <cstdio>
#include <fstream>
#include <string>

#include "h5_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  if (!reader_test::write_h5(dir + "/good.h5", reader_test::good_spec())) return 1;
  std::ofstream csv(dir + "/good.csv");
  csv << "# schema: porous-aggregate-table 1.0.0\n"
         "# material.name: seed\n"
         "# material.matrix_density[kg m-3]: 2000\n"
         "# quantity.compressive_strength.interpolation: pchip_loglog\n"
         "# quantity.compressive_strength.valid_phi: 0.1 0.3\n"
         "# quantity.compressive_strength.below_range: clamp\n"
         "# quantity.compressive_strength.above_range: extrapolate_loglog\n"
         "phi,rho[kg m-3],alpha,compressive_strength[Pa],compressive_strength_sigma[Pa],compressive_strength_flag\n"
         "0.1,200,10,10,1,0\n0.2,400,5,100,10,1\n0.3,600,3.3333333333333335,1000,100,2\n";
  return csv ? 0 : 1;
}
