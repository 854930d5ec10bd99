#pragma once
// Files for viewing aggregates and runs (docs/aggregates.md "Viewing"):
//  * extended XYZ (OVITO, ASE): to_xyz in io.hpp, one frame; a trajectory is the frames one after another;
//  * VTK XML PolyData (.vtp, ParaView, VisIt): one point per grain with point data radius [m],
//    coordination (grain-grain contacts), material index and the caller's per-grain fields, one vertex cell
//    per grain and one line cell per contact (contacts that wrap around a periodic boundary are left out
//    of the lines, not of the coordination); the time as field data TimeValue. In ParaView: Glyph filter,
//    sphere, scale by "radius" (scale factor 2: the sphere glyph has diameter 1);
//  * a trajectory: XYZ frames in one file, or a ParaView collection (.pvd) of one .vtp per frame.
// Every file is complete when its name appears: frames and collections are written atomically; an XYZ
// trajectory grows as PATH.partial and is renamed to PATH by finish().
#include <cstddef>
#include <string>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/aggregate/io.hpp"

namespace dustcake::aggregate {

/// VTK XML PolyData text of one snapshot (ASCII, %.17g numbers).
std::string to_vtp(const Aggregate& a, const GrainFields& fields = {});
void write_vtp(const Aggregate& a, const std::string& path, const GrainFields& fields = {});

/// A sequence of snapshots for a viewer. The format follows the path: ".xyz"/".extxyz" -> one multi-frame
/// extended-XYZ file; ".pvd" -> a ParaView collection PATH with the frames STEM_000000.vtp beside it.
class Trajectory {
 public:
  enum class Format { xyz, vtk };
  /// Throws InputError for another extension. Nothing is written before the first add().
  explicit Trajectory(std::string path);
  ~Trajectory();  ///< without finish(): an XYZ trajectory stays as PATH.partial (complete frames)
  Trajectory(const Trajectory&) = delete;
  Trajectory& operator=(const Trajectory&) = delete;

  /// Appends one frame (fields.time is its time; NaN: the frame number). Checked write; throws IoError.
  void add(const Aggregate& a, const GrainFields& fields = {});
  /// XYZ: renames PATH.partial to PATH. VTK: nothing more (the collection is rewritten at every add).
  void finish();

  Format format() const { return m_format; }
  std::size_t frames() const { return m_frames; }
  const std::string& path() const { return m_path; }
  /// The file a frame went to (VTK: its .vtp; XYZ: the trajectory file).
  std::string frame_path(std::size_t k) const;

 private:
  std::string m_path, m_collection;  // m_collection: the .pvd text of the frames so far
  Format m_format;
  std::size_t m_frames = 0;
  int m_fd = -1;  // XYZ: the open PATH.partial
  bool m_finished = false;
};

}  // namespace dustcake::aggregate
