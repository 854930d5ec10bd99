// Driver for fuzz_reader.cpp without libFuzzer (GCC builds):
//   dustcake_fuzz_replay FILE...            run each file through the target
//   dustcake_fuzz_replay --mutate N SEED FILE...  also N deterministic mutations of each file
//                                          (bit flips, byte overwrites, truncations, insertions)
//   dustcake_fuzz_replay --mutate N SEED --reseal FILE...  for sealed files: mutate the content behind the
//                                          512-byte seal, then seal it again, so HDF5 itself parses the
//                                          corrupt content (as from a writer with a bug)
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dustcake/reader/seal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  int mutations = 0;
  std::uint64_t seed = 1;
  int i = 1;
  if (argc > 3 && std::strcmp(argv[1], "--mutate") == 0) {
    mutations = std::atoi(argv[2]);
    seed = std::strtoull(argv[3], nullptr, 10);
    i = 4;
  }
  bool reseal = false;
  if (i < argc && std::strcmp(argv[i], "--reseal") == 0) {
    reseal = true;
    ++i;
  }
  namespace seal = dustcake::reader::seal;
  std::mt19937_64 rng(seed);
  int runs = 0;
  for (; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "cannot read %s\n", argv[i]);
      return 2;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string base = ss.str();
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(base.data()), base.size());
    ++runs;
    const bool resealing = reseal && seal::starts_sealed(base.data(), base.size()) && base.size() > seal::kUserblock;
    for (int m = 0; m < mutations; ++m) {
      std::string s = resealing ? base.substr(seal::kUserblock) : base;
      const int kind = static_cast<int>(rng() % 4);
      const size_t n = s.empty() ? 0 : rng() % s.size();
      if (kind == 0 && !s.empty()) {
        for (int k = 0; k < 1 + static_cast<int>(rng() % 8); ++k) s[rng() % s.size()] ^= static_cast<char>(1u << (rng() % 8));
      } else if (kind == 1 && !s.empty()) {
        for (int k = 0; k < 1 + static_cast<int>(rng() % 16); ++k) s[rng() % s.size()] = static_cast<char>(rng() & 0xff);
      } else if (kind == 2) {
        s.resize(n);
      } else {
        s.insert(n, std::string(1 + rng() % 32, static_cast<char>(rng() & 0xff)));
      }
      if (resealing) {
        s = base.substr(0, seal::kUserblock) + s;
        if (s.size() > seal::kUserblock) seal::write(s);
      }
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
      ++runs;
    }
  }
  std::printf("fuzz replay: %d inputs, no crash\n", runs);
  return 0;
}
