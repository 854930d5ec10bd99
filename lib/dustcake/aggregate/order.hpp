#pragma once
// The numbering of an aggregate's grains. Builders number grains in the order they made them (growth order for
// BPCA/BCCA: each grain bonded to a random earlier one), so neighbours in space are far apart in index. The
// engine's threads take contiguous index ranges of grains and contacts; a spatial order (grains sorted along a
// space-filling curve) keeps most contacts inside one thread's range (docs/performance.md, "Spatial order").
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"

namespace dustcake::aggregate {

enum class GrainOrder {
  input,   ///< the aggregate's own numbering (the default)
  morton,  ///< sorted by the Morton (Z-order) key of the centre on a 2^21 grid over the bounding box / periodic box
};

/// "input" or "morton" (also "spatial" = morton); InputError naming `what` otherwise.
GrainOrder parse_grain_order(const std::string& s, const std::string& what = "grain order");
const char* grain_order_name(GrainOrder o);

/// The permutation of a spatial order: order[new] = old. Ties (equal keys) keep their input order, so the result
/// depends only on the positions (and, in periodic directions, the box). GrainOrder::input gives the identity.
std::vector<int> grain_order(const Aggregate& a, GrainOrder o);

/// The aggregate with its grains renumbered: grain k of the result is grain order[k] of `a` (order a
/// permutation of 0 .. n-1, else InputError). Contacts are renumbered with their grains, kept as i < j (a
/// contact whose ends swap also swaps its pointers n1 and n2; its twisting angle, a relative rotation about the
/// contact normal, is the same for either end's view), and sorted by (i, j) with their state; substrate
/// contacts are renumbered. Provenance: "grain_order" set to the order's name when it is not the identity.
Aggregate renumbered(const Aggregate& a, const std::vector<int>& order, const std::string& name = "permuted");

}  // namespace dustcake::aggregate
