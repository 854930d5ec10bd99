// Viewer files: VTK XML PolyData snapshots and trajectories (layout in view.hpp).
#include "dustcake/aggregate/view.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/format.hpp"
#include "dustcake/io/atomic_file.hpp"

namespace dustcake::aggregate {

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}


}  // namespace

std::string to_vtp(const Aggregate& a, const GrainFields& fields) {
  validate(a, "aggregate to write as VTK");
  fields.check(a.size());
  const std::size_t n = a.size();
  std::vector<int> coord(n, 0);
  std::vector<std::pair<int, int>> lines;
  for (const auto& [i, j] : a.contacts) {
    ++coord[static_cast<std::size_t>(i)];
    ++coord[static_cast<std::size_t>(j)];
    // A contact across a periodic boundary would be drawn across the box: not a line.
    const double d = (a.position[static_cast<std::size_t>(j)] - a.position[static_cast<std::size_t>(i)]).norm();
    if (d <= 1.5 * (a.radius[static_cast<std::size_t>(i)] + a.radius[static_cast<std::size_t>(j)])) lines.emplace_back(i, j);
  }
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "<!-- dustcake aggregate snapshot: SI units; materials:";
  for (const auto& m : a.materials) o << " " << xml_escape(m);
  o << " -->\n<PolyData>\n";
  if (std::isfinite(fields.time))
    o << "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
      << num(fields.time) << "</DataArray></FieldData>\n";
  o << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n << "\" NumberOfLines=\"" << lines.size()
    << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  o << "<PointData Scalars=\"radius\">\n<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double r : a.radius) o << num(r) << "\n";
  o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"coordination\" format=\"ascii\">\n";
  for (int c : coord) o << c << "\n";
  o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
  for (int m : a.material) o << m << "\n";
  o << "</DataArray>\n";
  for (const auto& [name, v] : fields.scalars) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (double x : v) o << num(x) << "\n";
    o << "</DataArray>\n";
  }
  for (const auto& [name, v] : fields.vectors) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& x : v) o << num(x.x()) << " " << num(x.y()) << " " << num(x.z()) << "\n";
    o << "</DataArray>\n";
  }
  o << "</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : a.position) o << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << "\n";
  o << "</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i << (i + 1 < n ? " " : "\n");
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i + 1 << (i + 1 < n ? " " : "\n");
  o << "</DataArray>\n</Verts>\n<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& [i, j] : lines) o << i << " " << j << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < lines.size(); ++k) o << 2 * (k + 1) << "\n";
  o << "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

void write_vtp(const Aggregate& a, const std::string& path, const GrainFields& fields) {
  io::write_file_atomic(path, to_vtp(a, fields));
}

Trajectory::Trajectory(std::string path) : m_path(std::move(path)) {
  if (ends_with(m_path, ".xyz") || ends_with(m_path, ".extxyz")) m_format = Format::xyz;
  else if (ends_with(m_path, ".pvd")) m_format = Format::vtk;
  else throw InputError("trajectory file", m_path, "a .xyz/.extxyz (OVITO) or .pvd (ParaView) path");
}

Trajectory::~Trajectory() {
  if (m_fd >= 0) ::close(m_fd);
}

std::string Trajectory::frame_path(std::size_t k) const {
  if (m_format == Format::xyz) return m_path;
  char idx[16];
  std::snprintf(idx, sizeof idx, "_%06zu.vtp", k);
  return m_path.substr(0, m_path.size() - 4) + idx;
}

void Trajectory::add(const Aggregate& a, const GrainFields& fields) {
  if (m_finished) throw IoError("trajectory '" + m_path + "' is already finished");
  const double t = std::isfinite(fields.time) ? fields.time : static_cast<double>(m_frames);
  if (m_format == Format::vtk) {
    write_vtp(a, frame_path(m_frames), fields);
    const std::string file = std::filesystem::path(frame_path(m_frames)).filename().string();
    m_collection += "<DataSet timestep=\"" + num(t) + "\" part=\"0\" file=\"" + xml_escape(file) + "\"/>\n";
    io::write_file_atomic(m_path, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n" +
                                      m_collection + "</Collection>\n</VTKFile>\n");
    ++m_frames;
    return;
  }
  const std::string partial = m_path + ".partial";
  if (m_fd < 0) {
    m_fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (m_fd < 0) throw IoError("cannot write '" + partial + "': " + std::strerror(errno));
  }
  const std::string frame = to_xyz(a, fields);
  const off_t start = ::lseek(m_fd, 0, SEEK_CUR);
  const char* p = frame.data();
  std::size_t left = frame.size();
  while (left > 0) {
    const ssize_t w = ::write(m_fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = w < 0 ? std::strerror(errno) : "write returned 0 bytes";
      // Keep the complete frames: cut the partial one off (best effort; the write error is the one reported).
      if (start >= 0 && ::ftruncate(m_fd, start) == 0) ::lseek(m_fd, start, SEEK_SET);
      throw IoError("cannot write '" + partial + "': " + why);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  ++m_frames;
}

void Trajectory::finish() {
  if (m_finished) return;
  m_finished = true;
  if (m_format == Format::vtk) return;
  const std::string partial = m_path + ".partial";
  if (m_fd < 0) {  // no frame: an empty trajectory file
    io::write_file_atomic(m_path, "");
    return;
  }
  const int fd = m_fd;
  m_fd = -1;
  // Both always (a failed fsync must not leak the descriptor); the first error is the one reported.
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  if (synced != 0 || closed != 0)
    throw IoError("cannot write '" + partial + "': " + std::strerror(synced != 0 ? synced : closed));
  if (std::rename(partial.c_str(), m_path.c_str()) != 0)
    throw IoError("cannot write '" + m_path + "': " + std::strerror(errno));
}

}  // namespace dustcake::aggregate
