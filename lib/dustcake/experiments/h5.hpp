#pragma once
// Helpers over the HDF5 C API for the experiment files (curves, checkpoints), on top of io/hdf5.hpp (which
// states the rules: memory file + one checked atomic write, every call checked, UTF-8 strings). Internal to
// lib/dustcake/experiments. Errors throw IoError naming the file and the object.
#include <hdf5.h>

#include "dustcake/io/hdf5.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dustcake::experiments::h5 {

using Handle = io::h5::Id;
using QuietErrors = io::h5::Session;
/// A new file, built in memory: write into it, then commit() (checked, atomic; see io/hdf5.hpp).
using File = io::h5::MemoryFile;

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
