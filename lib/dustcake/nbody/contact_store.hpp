#pragma once
// The engine's contacts as structure of arrays (System's private storage; docs/performance.md "Layout"): the
// contact pass loads and stores each per-contact quantity for four consecutive contacts with one vector access.
// Per contact: grain indices, pair type, candidate index; the Wada pointers n1, n2 and the sub-model history
// (read and written every step); the values of the last evaluation that events, energies and the Contact
// records read (written every step); the forces F1, M1, M2 the per-grain reduction gathers (one 72-byte record
// per contact, so a gather touches one or two cache lines); wall anchors only while there are flat walls.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "dustcake/nbody/submodel.hpp"

namespace dustcake::nbody {

/// The forces of one contact for the per-grain reduction: F1 (on i; -F1 on j), M1 (on i), M2 (on j), each padded
/// to four doubles so that the reduction and the vectorised pass move each with one vector access.
struct alignas(32) ContactOut {
  double F1[4] = {0, 0, 0, 0}, M1[4] = {0, 0, 0, 0}, M2[4] = {0, 0, 0, 0};
  ContactOut() = default;
  ContactOut(const Eigen::Vector3d& f, const Eigen::Vector3d& m1, const Eigen::Vector3d& m2)
      : F1{f.x(), f.y(), f.z(), 0}, M1{m1.x(), m1.y(), m1.z(), 0}, M2{m2.x(), m2.y(), m2.z(), 0} {}
  Eigen::Vector3d f1() const { return {F1[0], F1[1], F1[2]}; }
  Eigen::Vector3d m1() const { return {M1[0], M1[1], M1[2]}; }
  Eigen::Vector3d m2() const { return {M2[0], M2[1], M2[2]}; }
};

struct ContactStore {
  enum Field {
    n1x, n1y, n1z, n2x, n2y, n2z,              // pointers (hot)
    delta, fn, ftx, fty, ftz,                  // last evaluation: overlap, elastic normal force, tangential force
    u_roll, u_slide, u_twist,                  // spring energies
    a, fd, pd, d_roll, d_slide, d_twist,       // contact radius, damping force and power, slip dissipation
    hist0,                                     // kMaxHistory history fields follow (H of them used)
    kFields = hist0 + kMaxHistory
  };
  std::vector<int> i, j, pt, cand;
  std::vector<char> asp;  // asperity energy taken
  std::array<std::vector<double>, kFields> f;
  std::vector<ContactOut> out;
  std::vector<Eigen::Vector3d> anchor;  // per contact while the system has flat walls (else empty)
  int H = 0;                            // history fields in use
  bool anchors = false;

  std::size_t size() const { return i.size(); }
  int used_fields() const { return hist0 + H; }
  double* p(int field) { return f[static_cast<std::size_t>(field)].data(); }
  const double* p(int field) const { return f[static_cast<std::size_t>(field)].data(); }
  double& at(int field, std::size_t k) { return f[static_cast<std::size_t>(field)][k]; }
  double at(int field, std::size_t k) const { return f[static_cast<std::size_t>(field)][k]; }
  Eigen::Vector3d vec(int field, std::size_t k) const { return {at(field, k), at(field + 1, k), at(field + 2, k)}; }
  void set_vec(int field, std::size_t k, const Eigen::Vector3d& v) {
    at(field, k) = v.x();
    at(field + 1, k) = v.y();
    at(field + 2, k) = v.z();
  }
  void clear() { resize(0); }
  void reserve(std::size_t n) {
    for (auto* v : {&i, &j, &pt, &cand}) v->reserve(n);
    asp.reserve(n);
    for (int q = 0; q < used_fields(); ++q) f[static_cast<std::size_t>(q)].reserve(n);
    out.reserve(n);
    if (anchors) anchor.reserve(n);
  }
  void resize(std::size_t n) {
    for (auto* v : {&i, &j, &pt, &cand}) v->resize(n);
    asp.resize(n);
    for (int q = 0; q < used_fields(); ++q) f[static_cast<std::size_t>(q)].resize(n, 0.0);
    out.resize(n);
    anchor.resize(anchors ? n : 0, Eigen::Vector3d::Zero());
  }
  /// Contact `from` copied into slot `to` (compaction).
  void move(std::size_t from, std::size_t to) {
    i[to] = i[from];
    j[to] = j[from];
    pt[to] = pt[from];
    cand[to] = cand[from];
    asp[to] = asp[from];
    for (int q = 0; q < used_fields(); ++q) f[static_cast<std::size_t>(q)][to] = f[static_cast<std::size_t>(q)][from];
    out[to] = out[from];
    if (anchors) anchor[to] = anchor[from];
  }
  void enable_anchors() {
    if (anchors) return;
    anchors = true;
    anchor.assign(size(), Eigen::Vector3d::Zero());
  }
};

}  // namespace dustcake::nbody
