#include "dustcake/aggregate/aggregate.hpp"

#include <cmath>
#include <numbers>

namespace dustcake::aggregate {

double CutShape::volume() const {
  if (kind == "cylinder") return std::numbers::pi * 0.25 * diameter * diameter * height;
  if (kind == "box") return size.x() * size.y() * size.z();
  return 0.0;
}

bool CutShape::contains(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d d = x - centre;
  if (kind == "cylinder")
    return d.x() * d.x() + d.y() * d.y() <= 0.25 * diameter * diameter && std::abs(d.z()) <= 0.5 * height;
  if (kind == "box")
    return std::abs(d.x()) <= 0.5 * size.x() && std::abs(d.y()) <= 0.5 * size.y() && std::abs(d.z()) <= 0.5 * size.z();
  return true;
}

Eigen::Vector3d Aggregate::separation(int i, int j) const {
  Eigen::Vector3d d = position[static_cast<std::size_t>(j)] - position[static_cast<std::size_t>(i)];
  for (int k = 0; k < 3; ++k) {
    if (!periodic[static_cast<std::size_t>(k)]) continue;
    const double L = box_hi[k] - box_lo[k];
    d[k] -= L * std::round(d[k] / L);
  }
  return d;
}

std::string Aggregate::provenance_value(const std::string& key) const {
  for (const auto& [k, v] : provenance)
    if (k == key) return v;
  return {};
}

void Aggregate::set_provenance(const std::string& key, const std::string& value) {
  for (auto& [k, v] : provenance)
    if (k == key) {
      v = value;
      return;
    }
  provenance.emplace_back(key, value);
}

}  // namespace dustcake::aggregate
