#pragma once
// OpenMP pragmas that vanish (without -Wunknown-pragmas warnings) when dustcake is built without OpenMP
// (-DDUSTCAKE_WITH_OPENMP=OFF). Usage: DUSTCAKE_OMP(omp parallel for schedule(static)).
#ifdef DUSTCAKE_WITH_OPENMP
#define DUSTCAKE_OMP(directive) _Pragma(#directive)
#else
#define DUSTCAKE_OMP(directive)
#endif
