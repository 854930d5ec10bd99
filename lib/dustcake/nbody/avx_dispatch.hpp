#pragma once
// The portable (x86-64 baseline) build has no 32-byte registers: GCC keeps four-lane vectors on the stack there.
// The hot loops (the vectorised contact blocks of kernels.cpp, the per-grain reduction of system.cpp, the
// virial's contact sums of periodic.cpp) are therefore compiled a second time for AVX
// (__attribute__((target("avx")))) and chosen at run time where the CPU has it. Same IEEE operations lane by
// lane, no contraction: the same bits on either path (tests/nbody/test_kernels).
#if defined(__x86_64__) && !defined(__AVX__) && defined(__GNUC__)
#define DUSTCAKE_AVX_DISPATCH 1
namespace dustcake::nbody {
inline bool cpu_has_avx() {
  static const bool yes = __builtin_cpu_supports("avx");
  return yes;
}
}  // namespace dustcake::nbody
#else
#define DUSTCAKE_AVX_DISPATCH 0
#endif
