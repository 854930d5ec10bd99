// Writes the fuzzing seeds, valid tables of every kind the reader meets:
//   DIR/good.h5      HDF5's earliest format (v1 object headers, no metadata checksums, fixed-length
//                    strings): the tables dustcake wrote before it sealed them;
//   DIR/modern.h5    the format dustcake writes now (1.8 format, UTF-8 strings, 512-byte user block), unsealed;
//   DIR/sealed.h5    the same, sealed (SHA-256 in the user block, lib/dustcake/reader/seal.hpp);
//   DIR/good.csv     a CSV table.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "dustcake/reader/seal.hpp"
#include "h5_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  if (!reader_test::write_h5(dir + "/good.h5", reader_test::good_spec())) return 1;
  auto modern = reader_test::good_spec();
  modern.modern = true;
  if (!reader_test::write_h5(dir + "/modern.h5", modern)) return 1;
  {
    std::ifstream in(dir + "/modern.h5", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string bytes = ss.str();
    if (!dustcake::reader::seal::write(bytes)) return 1;
    std::ofstream out(dir + "/sealed.h5", std::ios::binary);
    out << bytes;
    if (!out) return 1;
  }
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
