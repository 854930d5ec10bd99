#pragma once
// The verdict rule of one impact (experiments::simulate_collision on the embedded engine, lammps::run_collision's
// impact deck on pair_style dustcake), applied by both engines after every step: the onset at the first step with
// a formed contact, a bounce at the first step after it where a contact broke and none is left, a stick once the
// bodies have been in contact for the set-up's stick time.
namespace dustcake::experiments {

struct ImpactStep {
  bool onset = false;    ///< this step is the onset (the caller takes the impact normal now)
  bool bounce = false;   ///< decided: broke apart
  bool stick = false;    ///< decided: stuck
  bool decided() const { return bounce || stick; }
};

/// One step's verdict. `time` the engine's time after the step [s]; `formed`: a contact formed so far; `apart`: a
/// contact broke so far and none is left; `stick_time` = stick_periods x the pair's normal period [s]; `t_onset`
/// the onset time, < 0 before it (updated here).
inline ImpactStep impact_step(double time, bool formed, bool apart, double stick_time, double& t_onset) {
  ImpactStep r;
  if (t_onset < 0 && formed) {
    t_onset = time;
    r.onset = true;
  }
  if (t_onset >= 0 && apart) r.bounce = true;
  else if (t_onset >= 0 && time - t_onset > stick_time) r.stick = true;
  return r;
}

}  // namespace dustcake::experiments
