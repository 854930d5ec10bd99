#pragma once
// Parsers for the outputs of dustcake's LAMMPS decks (fixed file names, see deck.hpp) and the analyses
// dustcake makes of them: collision verdict and restitution, compression curve, wave arrival times.
#include <string>
#include <vector>

namespace dustcake::lammps {

/// A numeric table with named columns.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  ///< index; throws IoError when absent
  std::string to_csv() const;                 ///< header line, then rows at "%.17g"
};

/// Reads a `fix print` file whose title line is "# name name ...". Throws IoError (missing, malformed).
Table read_print_file(const std::string& path);

/// Collision outcome, by LAMMPS's own contact rule: a contact is broken once the surface separation
/// exceeds delta_p (meta "delta_pulloff").
struct CollideResult {
  std::string verdict;      ///< "stick", "bounce" or "incomplete" (no contact yet at the end)
  double v_in = 0;          ///< initial relative normal speed [m/s]
  double v_out = 0;         ///< final relative normal speed, > 0 separating [m/s]
  double restitution = 0;   ///< v_out / v_in for a bounce, 0 for a stick
  double max_overlap = 0;   ///< largest overlap reached [m]
  double contact_time = 0;  ///< time spent with separation < delta_p after first contact [s]
};
CollideResult analyse_collide(const std::string& dir);

/// Compression curve: the compress.out columns plus gap = z_top - z_bottom, strain = 1 - gap/gap0 and
/// pressures P = F / A with A the initial bounding-box cross-section (meta "area").
Table analyse_compress(const std::string& dir);

/// Wave arrivals: per grain id, initial z, distance from the pushed side, arrival time (first dump frame
/// where |displacement| > meta "threshold_m"; NaN if never).
struct WaveResult {
  Table arrivals;           ///< columns id z0 distance arrival_time
  double sound_speed = 0;   ///< least-squares slope of distance vs arrival time (grains above the pushed layer) [m/s]
  int n_arrived = 0;
};
WaveResult analyse_wave(const std::string& dir);

}  // namespace dustcake::lammps
