// The grains' order (aggregate/order.hpp): a spatial (Morton) order is a permutation that keeps neighbours close
// in index, and renumbered() carries every per-grain and per-contact field with its grain.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <set>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/order.hpp"
#include "dustcake/core/error.hpp"

using namespace dustcake;
using namespace dustcake::aggregate;
using Eigen::Vector3d;

namespace {
// Of the contacts, the fraction whose grains lie in different halves of the index range.
double cross_half(const Aggregate& a) {
  const int h = static_cast<int>(a.size() / 2);
  long c = 0;
  for (const auto& [i, j] : a.contacts) c += (i < h) != (j < h);
  return static_cast<double>(c) / static_cast<double>(a.contacts.size());
}
std::set<std::pair<std::array<double, 3>, std::array<double, 3>>> contact_ends(const Aggregate& a) {
  std::set<std::pair<std::array<double, 3>, std::array<double, 3>>> s;
  for (const auto& [i, j] : a.contacts) {
    const Vector3d &x = a.position[static_cast<std::size_t>(i)], &y = a.position[static_cast<std::size_t>(j)];
    s.insert({{x.x(), x.y(), x.z()}, {y.x(), y.y(), y.z()}});
  }
  return s;
}
}  // namespace

TEST_CASE("grain order: Morton order of a shuffled simple-cubic block cuts few contacts between the halves") {
  // 8^3 grains bonded to their 6 neighbours: 3 * 8 * 8 * 7 = 1344 bonds. Any order that puts one half-space in
  // each half of the indices cuts the 8 * 8 = 64 bonds across the middle plane (0.048); a random order cuts about
  // half of them.
  Aggregate a = bonded_cubic_block(8, 8, 8, 1.1e-6, 0.6e-6, "silica-pd08");
  REQUIRE(a.contacts.size() == 1344u);
  std::vector<int> shuffle(a.size());
  for (std::size_t k = 0; k < shuffle.size(); ++k) shuffle[k] = static_cast<int>(k);
  std::mt19937_64 rng(3);
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  const Aggregate s = renumbered(a, shuffle, "shuffled");
  CHECK(cross_half(s) > 0.4);
  const auto order = grain_order(s, GrainOrder::morton);
  const Aggregate m = renumbered(s, order, "morton");
  CHECK(cross_half(m) == 64.0 / 1344.0);  // the same division
  // the same grains and the same bonds (as pairs of centres, i < j kept), every contact sorted
  CHECK(contact_ends(m).size() == 1344u);
  std::set<std::array<double, 3>> xa, xm;
  for (const auto& x : a.position) xa.insert({x.x(), x.y(), x.z()});
  for (const auto& x : m.position) xm.insert({x.x(), x.y(), x.z()});
  CHECK(xa == xm);
  CHECK(std::is_sorted(m.contacts.begin(), m.contacts.end()));
  for (const auto& [i, j] : m.contacts) CHECK(i < j);
  // each bond of the shuffled aggregate is one of the Morton one's, through the permutation
  std::vector<int> inv(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) inv[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
  std::set<std::pair<int, int>> bonds(m.contacts.begin(), m.contacts.end());
  for (const auto& [i, j] : s.contacts) {
    const int p = inv[static_cast<std::size_t>(i)], q = inv[static_cast<std::size_t>(j)];
    CHECK(bonds.count({std::min(p, q), std::max(p, q)}) == 1);
  }
  CHECK(m.provenance_value("grain_order") == "morton");
  CHECK(m.provenance_value("growth_order") == "false");
  // the input order is the identity, and the order depends only on the positions
  const auto id = grain_order(s, GrainOrder::input);
  for (std::size_t k = 0; k < id.size(); ++k) CHECK(id[k] == static_cast<int>(k));
  CHECK(grain_order(m, GrainOrder::morton) == [&] {
    std::vector<int> v(m.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<int>(k);
    return v;
  }());
}

TEST_CASE("grain order: renumbered() carries the contact state and the substrate, and checks the permutation") {
  Aggregate a;
  a.position = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(2, 0, 0)};
  a.radius = {1.0, 2.0, 3.0};
  a.material = {0, 0, 0};
  a.materials = {"silica-pd08"};
  a.contacts = {{0, 1}, {1, 2}};
  a.contact_n1 = {Vector3d(1, 0, 0), Vector3d(0, 1, 0)};
  a.contact_n2 = {Vector3d(-1, 0, 0), Vector3d(0, -1, 0)};
  a.contact_twist = {0.1, 0.2};
  a.substrate_contacts = {0};
  const Aggregate b = renumbered(a, {2, 1, 0});  // reversed: both contacts swap their ends
  CHECK(b.radius == std::vector<double>{3.0, 2.0, 1.0});
  CHECK(b.contacts == std::vector<std::pair<int, int>>{{0, 1}, {1, 2}});
  // new (0, 1) is old (1, 2) seen from grain 2: n1 is old n2
  CHECK(b.contact_n1[0] == Vector3d(0, -1, 0));
  CHECK(b.contact_n2[0] == Vector3d(0, 1, 0));
  CHECK(b.contact_twist[0] == 0.2);
  CHECK(b.contact_n1[1] == Vector3d(-1, 0, 0));
  CHECK(b.contact_twist[1] == 0.1);
  CHECK(b.substrate_contacts == std::vector<int>{2});
  CHECK_THROWS_AS(renumbered(a, {0, 0, 1}), InputError);
  CHECK_THROWS_AS(renumbered(a, {0, 1}), InputError);
  CHECK_THROWS_AS(renumbered(a, {0, 1, 3}), InputError);
  CHECK_THROWS_AS(parse_grain_order("hilbert"), InputError);
  CHECK(parse_grain_order("spatial") == GrainOrder::morton);
}
