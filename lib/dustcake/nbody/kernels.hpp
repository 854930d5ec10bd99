#pragma once
// The engine's force kernels. The contact pass of System::step (rotate the pointers, advance the histories,
// evaluate the normal, damping and tangential sub-models, store the forces) is one function template over the
// sub-model types. Instantiated with the base classes it is the generic path (virtual calls; any combination
// the registry can build); instantiated with the final classes of a common combination it is a specialised
// kernel: the same code, devirtualised and inlined into one loop, so the numbers are bitwise those of the
// generic path (tests/nbody/test_kernels.cpp). Which combinations have one is the registry's table
// (registry.cpp, force_kernel()); the System picks it once, when it is built.
#include <string_view>

#include "dustcake/nbody/registry.hpp"

namespace dustcake::nbody {

enum class ForceKernel {
  generic,        ///< virtual calls, any combination
  jkr_wada,       ///< jkr, damping none, wada rolling/sliding/twisting (the `default` preset)
  jkr_pd08_wada,  ///< jkr, pd08 damping, wada x 3 (PD08's model, the table build)
  lammps_2021,    ///< jkr/lammps-2021, pd08, sds, linear_history, sds (the `lammps-2021` preset)
};
std::string_view to_string(ForceKernel);

/// The specialised kernel for the sub-models named in `cfg` (normal, damping, rolling, sliding, twisting; the
/// asperity model is not part of the force pass), or ForceKernel::generic. Defined in registry.cpp, the one
/// place that names sub-models.
ForceKernel force_kernel(const ModelConfig& cfg);

}  // namespace dustcake::nbody
