#include "dustcake/tables/initial.hpp"

#include <cmath>
#include <numbers>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/core/error.hpp"

namespace dustcake::tables {

namespace {
constexpr double cake_filling_factor = 0.15;  // the RBD cake is about a cube at this phi
}

void check_initial_structure(const std::string& s) {
  for (const auto& k : initial_structures())
    if (s == k) return;
  throw InputError("--initial", "\"" + s + "\"", "one of rbd, bpca, bcca");
}

std::size_t campaign_grains(const std::string& initial, std::size_t grains) {
  if (initial != "bcca" || grains == 0) return grains;
  const double k = std::round(std::log2(static_cast<double>(grains)));
  return static_cast<std::size_t>(1) << static_cast<unsigned>(std::max(1.0, k));
}

double campaign_cake_width(std::size_t grains, double r0) {
  return std::cbrt(static_cast<double>(grains) * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0 / cake_filling_factor);
}

aggregate::Aggregate campaign_aggregate(const std::string& initial, const std::string& material, double r0,
                                        std::size_t grains, std::uint64_t seed) {
  check_initial_structure(initial);
  aggregate::BuildOptions bo;
  bo.grains = campaign_grains(initial, grains);
  bo.radius = r0;
  bo.material = material;
  bo.seed = seed;
  if (initial == "rbd") {
    bo.kind = aggregate::Kind::rbd;
    bo.periodic = true;
    bo.substrate_width = campaign_cake_width(bo.grains, r0);
    return aggregate::build(bo);
  }
  bo.kind = initial == "bcca" ? aggregate::Kind::bcca : aggregate::Kind::bpca;
  aggregate::Aggregate a = aggregate::build(bo);
  // The periodic cube: edge = largest extent of the centres + 2 r0 (no grain nearer than 2 r0 to an image of
  // another), centred on the aggregate; positions are inside [lo, hi) by construction.
  Eigen::Vector3d lo = a.position.front(), hi = a.position.front();
  for (const auto& p : a.position) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double rmax = 0;
  for (double r : a.radius) rmax = std::max(rmax, r);
  const double L = (hi - lo).maxCoeff() + 2.0 * rmax + 1e-9 * rmax;
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  a.box_lo = c - Eigen::Vector3d::Constant(0.5 * L);
  a.box_hi = c + Eigen::Vector3d::Constant(0.5 * L);
  a.periodic = {true, true, true};
  a.provenance.emplace_back("periodic_cube_edge_m", format_number(L));
  return a;
}

std::string initial_protocol(const std::string& initial, std::size_t grains) {
  const std::string n = std::to_string(campaign_grains(initial, grains));
  if (initial == "rbd")
    return "laterally periodic RBD cake of " + n + " grains (aggregate::build rbd --periodic, substrate width (N (4/3) pi "
           "r0^3 / 0.15)^(1/3)); compression box: its lateral period, z closed at the bounding box + 2 r0; the box shrinks "
           "isotropically (experiments::run_isotropic)";
  return (initial == "bcca" ? "BCCA aggregate of " : "BPCA aggregate of ") + n +
         " grains (aggregate::build " + initial + ") in a periodic cube of edge = its largest extent + 2 r0; the cube shrinks "
         "isotropically and the aggregate is compressed by itself over the periodic boundaries (the protocol of Kataoka et "
         "al. 2013 and Tatsuuma et al. 2023)";
}

std::vector<std::string> initial_references(const std::string& initial) {
  if (initial == "rbd")
    return {"Blum, J. & Schraepler, R. 2004, PRL 93, 115503 (RBD dust cakes)",
            "Paszun, D. & Dominik, C. 2008, A&A 484, 859 (contact model, RBD cake)"};
  std::vector<std::string> r{"Kozasa, T., Blum, J. & Mukai, T. 1992, A&A 263, 423 (BPCA, BCCA)",
                             "Kataoka, A., Tanaka, H., Okuzumi, S. & Wada, K. 2013, A&A 554, A4 (periodic static compression)",
                             "Tatsuuma, M., Kataoka, A., Okuzumi, S. & Tanaka, H. 2023, ApJ 953, 6 (compressive strength from low to high phi)"};
  return r;
}

}  // namespace dustcake::tables
