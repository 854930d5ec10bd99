#include "dustcake/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "dustcake/core/error.hpp"

namespace dustcake::io {

AtomicOutput::AtomicOutput(std::string path) : m_path(std::move(path)) {
  if (m_path.empty()) throw IoError("output path is empty");
  m_tmp = m_path + ".tmp." + std::to_string(::getpid());
}

AtomicOutput::~AtomicOutput() {
  if (!m_done) std::remove(m_tmp.c_str());
}

void AtomicOutput::commit() {
  if (std::rename(m_tmp.c_str(), m_path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(m_tmp.c_str());
    m_done = true;
    throw IoError("cannot write '" + m_path + "': " + why);
  }
  m_done = true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.tmp_path(), std::ios::binary | std::ios::trunc);
    if (!f) throw IoError("cannot open '" + path + "' for writing (temporary " + out.tmp_path() + "): " +
                          std::strerror(errno));
    f << content;
    f.flush();
    if (!f) throw IoError("write to '" + path + "' failed");
  }
  out.commit();
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace dustcake::io
