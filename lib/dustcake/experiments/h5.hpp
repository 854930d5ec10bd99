#pragma once
// Minimal RAII helpers over the HDF5 C API for the experiment files (curves, checkpoints). Internal to
// lib/dustcake/experiments. Errors throw IoError naming the file and the object.
#include <hdf5.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dustcake::experiments::h5 {

/// Owns an hid_t and closes it with the matching H5*close.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : m_id(id), m_close(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : m_id(o.m_id), m_close(o.m_close) { o.m_id = -1; }
  ~Handle() {
    if (m_id >= 0 && m_close) m_close(m_id);
  }
  operator hid_t() const { return m_id; }
  bool valid() const { return m_id >= 0; }

 private:
  hid_t m_id;
  herr_t (*m_close)(hid_t);
};

/// Silences HDF5's own error printing while alive.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &m_func, &m_data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, m_func, m_data); }

 private:
  H5E_auto2_t m_func = nullptr;
  void* m_data = nullptr;
};

Handle create_file(const std::string& path);
Handle open_file(const std::string& path);  ///< read-only
Handle create_group(hid_t parent, const std::string& name, const std::string& file);
Handle open_group(hid_t parent, const std::string& name, const std::string& file);
bool exists(hid_t parent, const std::string& name);

void write_doubles(hid_t g, const std::string& name, const std::vector<double>& v, const std::string& file,
                   hsize_t cols = 1);
void write_longs(hid_t g, const std::string& name, const std::vector<long long>& v, const std::string& file,
                 hsize_t cols = 1);
void write_vec3(hid_t g, const std::string& name, const std::vector<Eigen::Vector3d>& v, const std::string& file);
void write_strings(hid_t g, const std::string& name, const std::vector<std::string>& v, const std::string& file);

std::vector<double> read_doubles(hid_t g, const std::string& name, const std::string& file);
std::vector<long long> read_longs(hid_t g, const std::string& name, const std::string& file);
std::vector<Eigen::Vector3d> read_vec3(hid_t g, const std::string& name, const std::string& file);
std::vector<std::string> read_strings(hid_t g, const std::string& name, const std::string& file);

void attr_double(hid_t obj, const std::string& name, double v);
void attr_string(hid_t obj, const std::string& name, const std::string& v);
double read_attr_double(hid_t obj, const std::string& name, const std::string& file);
std::string read_attr_string(hid_t obj, const std::string& name, const std::string& file);

}  // namespace dustcake::experiments::h5
