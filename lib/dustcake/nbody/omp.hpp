#pragma once
// OpenMP for the N-body engine, and nothing of it when dustcake is built without OpenMP
// (-DDUSTCAKE_WITH_OPENMP=OFF).
//   DUSTCAKE_OMP(directive): a pragma that vanishes (without -Wunknown-pragmas warnings) without OpenMP.
//   team(T, f): runs f(t, T) on T threads (t = 0 .. T-1) in one parallel region; T <= 1 calls f(0, 1) directly,
//   with no OpenMP runtime call at all (small systems take this path every step).
//   slice(n, t, T): thread t's contiguous share [begin, end) of n items (the partition of schedule(static)).
#include <cstddef>
#include <utility>
#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#define DUSTCAKE_OMP(directive) _Pragma(#directive)
#else
#define DUSTCAKE_OMP(directive)
#endif

namespace dustcake::nbody {

/// Threads for a phase of `work` items: 1 below `min_work` (waking a team costs more than the work), else the
/// OpenMP default (omp_get_max_threads()).
inline int team_size(std::size_t work, std::size_t min_work) {
#ifdef DUSTCAKE_WITH_OPENMP
  return work < min_work ? 1 : omp_get_max_threads();
#else
  (void)work;
  (void)min_work;
  return 1;
#endif
}

template <class F>
inline void team(int T, F&& f) {
#ifdef DUSTCAKE_WITH_OPENMP
  if (T > 1) {
DUSTCAKE_OMP(omp parallel num_threads(T))
    f(omp_get_thread_num(), omp_get_num_threads());
    return;
  }
#endif
  (void)T;
  f(0, 1);
}

inline std::pair<std::size_t, std::size_t> slice(std::size_t n, int t, int T) {
  const std::size_t q = n / static_cast<std::size_t>(T), r = n % static_cast<std::size_t>(T);
  const std::size_t ut = static_cast<std::size_t>(t);
  const std::size_t b = ut * q + (ut < r ? ut : r);
  return {b, b + q + (ut < r ? 1 : 0)};
}

}  // namespace dustcake::nbody
