#pragma once
// The engine's contacts (System's private storage; docs/performance.md "Layout"): the contact pass loads and
// stores each per-contact quantity for four consecutive contacts with one vector access. Per contact: grain
// indices, pair type, candidate index; the Wada pointers n1, n2 and the sub-model history (read and written
// every step); the values of the last evaluation that events, energies and the Contact records read (written
// every step); the forces F1, M1, M2 the per-grain reduction gathers (one 96-byte record per contact, so a
// gather touches one or two cache lines); wall anchors only while there are flat walls.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <new>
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

/// A std::allocator for the store's blocks, aligned to a cache line (so that no four-double vector of a block
/// straddles two lines).
template <class T>
struct LineAllocator {
  using value_type = T;
  static constexpr std::size_t kAlign = 64;
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kAlign))); }
  void deallocate(T* q, std::size_t) noexcept { ::operator delete(q, std::align_val_t(kAlign)); }
  template <class U>
  bool operator==(const LineAllocator<U>&) const noexcept {
    return true;
  }
};

/// The per-contact doubles are kept in blocks of four contacts (kLanes), each block holding every field of its
/// four contacts, field after field, four lanes each ("array of structures of arrays"): a vector group of the
/// contact pass reads and writes one contiguous block per array instead of one line in each of ~30 arrays. Two
/// arrays of blocks: the hot one (the pointers and the sub-model history, read and written every step) and the
/// cold one (the values of the last evaluation, written every step and read by events, records and the
/// dissipation sums).
struct ContactStore {
  enum Field {
    n1x, n1y, n1z, n2x, n2y, n2z,  // pointers (hot)
    // cold: the last evaluation, those the vector groups write every step first (one half line each):
    delta, ftx, fty, ftz, fd, pd,  // overlap, tangential force, damping force and power
    u_slide, u_roll, u_twist,      // spring energies (the state-only ones are not written: System::last_spring_energy)
    fn, a,                         // elastic normal force, contact radius (not written for JKR: System::last_normal)
    d_roll, d_slide, d_twist,      // slip dissipation (not written again while +0)
    hist0,                         // kMaxHistory history fields follow (H of them used; hot)
    kFields = hist0 + kMaxHistory
  };
  static constexpr std::size_t kLanes = 4;
  static constexpr int kCold = hist0 - delta;  ///< fields of a cold block
  std::vector<int> i, j, pt, cand;
  std::vector<char> asp;  // asperity energy taken
  std::vector<ContactOut> out;
  std::vector<Eigen::Vector3d> anchor;  // per contact while the system has flat walls (else empty)
  int H = 0;                            // history fields in use (set while the store is empty)
  bool anchors = false;

  std::size_t size() const { return i.size(); }
  int used_fields() const { return hist0 + H; }
  /// Lane k & 3 of `field` of contact k; for k a multiple of kLanes the four lanes of k .. k + 3 follow it.
  double* ptr(int field, std::size_t k) { return const_cast<double*>(static_cast<const ContactStore*>(this)->ptr(field, k)); }
  const double* ptr(int field, std::size_t k) const {
    const std::size_t b = k / kLanes, l = k % kLanes;
    const double* block = is_cold(field) ? m_cold.data() + b * cold_stride() : m_hot.data() + b * hot_stride();
    return block + lane0_offset(field) + l;
  }
  /// Whether `field` lives in the cold blocks, and the offset of its lane 0 inside its block (hot: the pointers,
  /// then the history; cold: the last evaluation): the one address rule, used by ptr() and the kernels' groups.
  static constexpr bool is_cold(int field) { return field >= delta && field < hist0; }
  static constexpr std::size_t lane0_offset(int field) {
    return static_cast<std::size_t>(field < delta ? field : field < hist0 ? field - delta : field - hist0 + delta) * kLanes;
  }
  double& at(int field, std::size_t k) { return *ptr(field, k); }
  double at(int field, std::size_t k) const { return *ptr(field, k); }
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
    m_hot.reserve(blocks(n) * hot_stride());
    m_cold.reserve(blocks(n) * cold_stride());
    out.reserve(n);
    if (anchors) anchor.reserve(n);
  }
  /// n contacts; the doubles of new contacts are zero.
  void resize(std::size_t n) {
    const std::size_t old = size();
    for (auto* v : {&i, &j, &pt, &cand}) v->resize(n);
    asp.resize(n);
    m_hot.resize(blocks(n) * hot_stride(), 0.0);
    m_cold.resize(blocks(n) * cold_stride(), 0.0);
    for (std::size_t k = old; k < n; ++k)  // (lanes of a block left by an earlier shrink)
      for (int q = 0; q < used_fields(); ++q) at(q, k) = 0.0;
    m_dzero.resize(blocks(n), 0);
    for (std::size_t b = std::min(old, n) / kLanes; b < m_dzero.size(); ++b) m_dzero[b] = 0;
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
    for (int q = 0; q < used_fields(); ++q) at(q, to) = at(q, from);
    touched(to);
    out[to] = out[from];
    if (anchors) anchor[to] = anchor[from];
  }
  /// Whether the slip dissipations d_roll, d_slide, d_twist of the block of contact k (a multiple of kLanes) are
  /// all +0 (so a vector group with no slip need not store them again); `touched` clears it, for any write of
  /// them other than a vector group's.
  bool dissipation_zero(std::size_t k) const { return m_dzero[k / kLanes] != 0; }
  void set_dissipation_zero(std::size_t k, bool z) { m_dzero[k / kLanes] = z ? 1 : 0; }
  void touched(std::size_t k) { m_dzero[k / kLanes] = 0; }
  void enable_anchors() {
    if (anchors) return;
    anchors = true;
    anchor.assign(size(), Eigen::Vector3d::Zero());
  }

 private:
  static std::size_t blocks(std::size_t n) { return (n + kLanes - 1) / kLanes; }
  std::size_t hot_stride() const { return static_cast<std::size_t>(delta + H) * kLanes; }
  static constexpr std::size_t cold_stride() { return static_cast<std::size_t>(kCold) * kLanes; }
  std::vector<double, LineAllocator<double>> m_hot, m_cold;
  std::vector<unsigned char> m_dzero;  // per block: dissipation_zero()
};

}  // namespace dustcake::nbody
