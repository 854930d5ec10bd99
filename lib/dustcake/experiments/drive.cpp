#include "dustcake/experiments/drive.hpp"

#include <cmath>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/common.hpp"

namespace dustcake::experiments {

void DrivePlan::validate() const {
  if (grains.size() != 2) throw InputError("drive grains", std::to_string(grains.size()), "exactly 2");
  if (materials.empty()) throw InputError("drive materials", "none", "the grains' materials, resolved");
  double total = 0;
  for (const auto& l : legs) {
    require_positive("drive leg duration", l.duration, "s");
    if (!l.velocity.allFinite()) throw InputError("drive leg velocity", "not finite", "finite [m/s]");
    total += l.duration;
  }
  if (legs.empty()) require_positive("drive duration", duration, "s");
  require_in_range("drive duration", legs.empty() ? duration : total, 0.0, 1.0, "s");
}

DriveRecord simulate_drive(const DrivePlan& p) {
  p.validate();
  const auto system = make_system(p.grains, p.materials, p.model, p.dt_fraction);
  nbody::System& sys = *system;
  sys.set_prescribed(0, Eigen::Vector3d::Zero());
  const bool prescribed = !p.legs.empty();
  if (prescribed) {
    sys.set_prescribed(1, p.legs.front().velocity);
  } else {
    sys.set_velocity(1, p.initial_velocity);
    sys.set_angular_velocity(1, p.initial_spin);
    if (p.external_force.squaredNorm() > 0) sys.set_external_force(1, p.external_force);
  }
  sys.refresh_forces();
  DriveRecord rec;
  rec.dt = sys.dt();
  auto record = [&] {
    rec.t.push_back(sys.time());
    rec.x.push_back(sys.positions()[1]);
    rec.v.push_back(sys.velocities()[1]);
    rec.w.push_back(sys.angular_velocities()[1]);
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (const auto& c : sys.contacts()) {
      if (c.wall()) continue;
      F += c.i == 1 ? c.F1 : Eigen::Vector3d(-c.F1);  // F1: the contact's force on grain i
    }
    rec.force.push_back(F);
    rec.contacts.push_back(static_cast<int>(sys.contacts().size()));
    rec.dissipated.push_back(sys.energies().dissipated);
  };
  record();
  bool touched = !sys.contacts().empty();
  double t_leg_end = 0;
  std::size_t leg = 0;
  const double end = prescribed ? [&] {
    double s = 0;
    for (const auto& l : p.legs) s += l.duration;
    return s;
  }()
                                : p.duration;
  if (prescribed) t_leg_end = p.legs.front().duration;
  while (sys.time() < end - 0.5 * sys.dt()) {
    if (prescribed) {
      while (leg + 1 < p.legs.size() && sys.time() >= t_leg_end - 0.5 * sys.dt()) {
        ++leg;
        t_leg_end += p.legs[leg].duration;
        sys.set_prescribed(1, p.legs[leg].velocity);
      }
    }
    sys.step();
    record();
    if (!sys.contacts().empty()) touched = true;
    if (p.stop_at_rupture && touched && sys.contacts().empty()) break;
  }
  return rec;
}

}  // namespace dustcake::experiments
