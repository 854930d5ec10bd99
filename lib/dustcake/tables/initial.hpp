#pragma once
// The initial structure of the samples a table is simulated from (`table build --initial rbd|bpca|bcca`,
// recorded in the file as /initial; docs/tables.md "Campaign").
//
//   rbd   a laterally periodic RBD cake (Blum & Schraepler 2004's dust cakes; PD08), substrate width chosen so
//         that the cake is about a cube at phi ~ 0.15; the compression box keeps the lateral period and closes
//         z at the bounding box + 2 r0.
//   bpca  a ballistic particle-cluster aggregate (Kozasa et al. 1992), and
//   bcca  a ballistic cluster-cluster aggregate of 2^k grains (Kozasa et al. 1992; Mukai et al. 1992): placed in a
//         periodic CUBE of edge = its largest extent (centres) + 2 r0, so that no grain is closer than 2 r0 to an
//         image of another; the shrinking box then makes the aggregate compress itself over the periodic
//         boundaries -- the static-compression protocol of Kataoka et al. 2013 (A&A 554, A4) and Tatsuuma et al.
//         2023 (ApJ 953, 6), who start from BCCA.
#include <cstdint>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

/// Checks an --initial keyword; throws InputError naming --initial and rbd, bpca, bcca.
void check_initial_structure(const std::string& initial);
/// Grains a run of this initial structure has: `grains`, except bcca: the nearest power of two (in log2).
std::size_t campaign_grains(const std::string& initial, std::size_t grains);
/// Substrate width of the RBD cake: (N (4/3) pi r0^3 / 0.15)^(1/3) [m].
double campaign_cake_width(std::size_t grains, double r0);
/// The initial sample of one run (seeded, reproducible): rbd as above, bpca/bcca in their periodic cube.
aggregate::Aggregate campaign_aggregate(const std::string& initial, const std::string& material, double r0,
                                        std::size_t grains, std::uint64_t seed);
/// The protocol text stored in /initial (how the sample is made and put into the box).
std::string initial_protocol(const std::string& initial, std::size_t grains);
/// The references stored in /initial.
std::vector<std::string> initial_references(const std::string& initial);

}  // namespace dustcake::tables
