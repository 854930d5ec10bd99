#pragma once
// Four double lanes for the engine's vectorised contact kernels (kernels.cpp), as GCC vector extensions: one
// AVX register in the native build, two SSE2 registers in the portable one. Every operation is the lane-wise
// IEEE operation (+ - * / sqrt, compare, select), so a formula evaluated on Vd4 gives in each lane exactly the
// bits it gives on double (the build turns floating-point contraction off: -ffp-contract=off). The formula
// templates (formulas.hpp) are written once for both through the overloads below.
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

// Small helpers of the hot loops, forced inline: GCC otherwise keeps some out of line in the large kernel
// functions, and their vector arguments then go through memory.
#define DUSTCAKE_INLINE inline __attribute__((always_inline))

namespace dustcake::nbody::simd {

typedef double Vd4 __attribute__((vector_size(32)));
typedef std::int64_t Vm4 __attribute__((vector_size(32)));  // lane masks: -1 true, 0 false

DUSTCAKE_INLINE Vd4 splat(double x) { return Vd4{x, x, x, x}; }
/// A constant of type T (double or Vd4).
template <class T>
DUSTCAKE_INLINE T cst(double x);
template <>
DUSTCAKE_INLINE double cst<double>(double x) {
  return x;
}
template <>
DUSTCAKE_INLINE Vd4 cst<Vd4>(double x) {
  return splat(x);
}

// sqrt, select, abs, min/max, any/all, for double and Vd4 (overloads used by the formula templates).
DUSTCAKE_INLINE double sel(bool m, double a, double b) { return m ? a : b; }
DUSTCAKE_INLINE Vd4 sel(Vm4 m, Vd4 a, Vd4 b) { return m ? a : b; }
DUSTCAKE_INLINE double vsqrt(double x) { return std::sqrt(x); }
DUSTCAKE_INLINE Vd4 vsqrt(Vd4 x) {
#if defined(__AVX__)
  return reinterpret_cast<Vd4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
#elif defined(__SSE2__)
  typedef double V2 __attribute__((vector_size(16)));
  const V2 lo{x[0], x[1]}, hi{x[2], x[3]};
  const V2 a = reinterpret_cast<V2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(lo)));
  const V2 b = reinterpret_cast<V2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(hi)));
  return Vd4{a[0], a[1], b[0], b[1]};
#else
  return Vd4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}
DUSTCAKE_INLINE double vabs(double x) { return std::abs(x); }
DUSTCAKE_INLINE Vd4 vabs(Vd4 x) { return x < 0.0 ? -x : x; }  // (as std::abs: -0.0 -> +0.0 does not matter here)
DUSTCAKE_INLINE bool any(bool m) { return m; }
DUSTCAKE_INLINE bool any(Vm4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
DUSTCAKE_INLINE bool all(bool m) { return m; }
DUSTCAKE_INLINE bool all(Vm4 m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
DUSTCAKE_INLINE bool lane(bool m, int) { return m; }
DUSTCAKE_INLINE bool lane(Vm4 m, int l) { return m[l] != 0; }
DUSTCAKE_INLINE double lane(double x, int) { return x; }
DUSTCAKE_INLINE double lane(Vd4 x, int l) { return x[l]; }

template <class T>
struct Traits;
template <>
struct Traits<double> {
  using Mask = bool;
  static constexpr int width = 1;
  static Mask no() { return false; }
};
template <>
struct Traits<Vd4> {
  using Mask = Vm4;
  static constexpr int width = 4;
  static Mask no() { return Vm4{0, 0, 0, 0}; }
};
template <class T>
using MaskOf = typename Traits<T>::Mask;

// Loads and stores of four consecutive doubles (p aligned or not).
DUSTCAKE_INLINE Vd4 load4(const double* p) {
  Vd4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
DUSTCAKE_INLINE void store4(double* p, Vd4 v) { __builtin_memcpy(p, &v, sizeof v); }

}  // namespace dustcake::nbody::simd
