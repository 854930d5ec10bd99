#include "dustcake/io/hdf5.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"

namespace dustcake::io::h5 {

namespace {

std::recursive_mutex g_mutex;
bool g_forked_child = false;

struct Walk {
  std::string os_reason, innermost, outermost;
};

herr_t walk_cb(unsigned n, const H5E_error2_t* e, void* data) {
  auto* w = static_cast<Walk*>(data);
  const std::string desc = e->desc ? e->desc : "";
  // The sec2/core drivers record the system error as "... error message = 'No space left on device' ...".
  const auto k = desc.find("error message = '");
  if (k != std::string::npos && w->os_reason.empty()) {
    const auto a = k + 17, b = desc.find('\'', a);
    w->os_reason = desc.substr(a, b == std::string::npos ? std::string::npos : b - a);
  }
  if (n == 0) w->outermost = desc;
  w->innermost = desc;
  return 0;
}

std::string shorten(std::string s) {
  if (s.size() > 200) s = s.substr(0, 200) + "...";
  return s;
}

hid_t string_type_id(H5T_cset_t cset) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0) return t;
  if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, cset) < 0) {
    H5Tclose(t);
    return -1;
  }
  return t;
}

std::atomic<unsigned long> g_memory_file_counter{0};

}  // namespace

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    if (m_id >= 0 && m_close) m_close(m_id);
    m_id = o.m_id;
    m_close = o.m_close;
    o.m_id = -1;
  }
  return *this;
}

Id::~Id() {
  if (m_id >= 0 && m_close) m_close(m_id);
}

void Id::close(const std::string& context) {
  if (m_id < 0 || !m_close) return;
  const hid_t id = m_id;
  m_id = -1;
  if (m_close(id) < 0) fail(context + ": cannot close an HDF5 object");
}

void in_forked_child() { g_forked_child = true; }

Session::Session() : m_lock(g_mutex, std::defer_lock) {
  if (!g_forked_child) m_lock.lock();
  H5Eget_auto2(H5E_DEFAULT, &m_func, &m_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Session::~Session() { H5Eset_auto2(H5E_DEFAULT, m_func, m_data); }

std::string reason() {
  Walk w;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_cb, &w);
  if (!w.os_reason.empty()) return w.os_reason;
  if (!w.innermost.empty() && w.innermost != w.outermost) return shorten(w.innermost + " (" + w.outermost + ")");
  if (!w.innermost.empty()) return shorten(w.innermost);
  return "unknown HDF5 error";
}

void fail(const std::string& context) { throw IoError(context + ": " + reason()); }

hid_t check(hid_t id, const std::string& context) {
  if (id < 0) fail(context);
  return id;
}

void check_status(herr_t status, const std::string& context) {
  if (status < 0) fail(context);
}

// ---- MemoryFile ----
//
// The core driver keeps the file in one buffer allocated through the file-image callbacks below; at
// H5Fclose it hands the buffer to image_free (op FILE_CLOSE), which keeps it: that is the final file, with
// every superblock and checksum as HDF5 would have written them to disk. (H5Fget_file_image is not used:
// in HDF5 1.10 it clears the superblock status flags of a file open for writing without updating the
// superblock checksum, so v2 superblock images fail to open.)

struct MemoryFile::Capture {
  void* buffer = nullptr;  // the core driver's buffer while open; the final image after close
  std::size_t size = 0;    // its allocated size
  bool closed = false;
  ~Capture() { std::free(buffer); }
};

namespace {

void* image_malloc(std::size_t size, H5FD_file_image_op_t, void* udata) {
  auto* c = static_cast<MemoryFile::Capture*>(udata);
  void* p = std::malloc(size);
  if (p) {
    c->buffer = p;
    c->size = size;
  }
  return p;
}
void* image_memcpy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
  return std::memcpy(dest, src, size);
}
void* image_realloc(void* ptr, std::size_t size, H5FD_file_image_op_t, void* udata) {
  auto* c = static_cast<MemoryFile::Capture*>(udata);
  void* p = std::realloc(ptr, size);
  if (p) {
    c->buffer = p;
    c->size = size;
  }
  return p;
}
herr_t image_free(void* ptr, H5FD_file_image_op_t op, void* udata) {
  auto* c = static_cast<MemoryFile::Capture*>(udata);
  if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && ptr == c->buffer) {
    c->closed = true;  // keep it: the finished file
    return 0;
  }
  if (ptr == c->buffer) c->buffer = nullptr;
  std::free(ptr);
  return 0;
}

void* udata_copy(void* udata) { return udata; }  // the capture is shared, owned by the MemoryFile
herr_t udata_free(void*) { return 0; }

std::uint64_t le64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

/// The file's end (superblock v2/v3 "end of file address", format spec sec. II.A) when it lies inside the
/// buffer; else the whole buffer (trailing bytes past the end of the HDF5 data are allowed).
std::size_t image_end(const unsigned char* b, std::size_t size, std::size_t userblock) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (size < userblock + 48 || std::memcmp(b + userblock, sig, 8) != 0) return size;
  const unsigned char* sb = b + userblock;
  if ((sb[8] != 2 && sb[8] != 3) || sb[9] != 8) return size;
  const std::uint64_t base = le64(sb + 12), eof = le64(sb + 28);
  const std::uint64_t end = base + eof;
  return end >= userblock + 48 && end <= size ? static_cast<std::size_t>(end) : size;
}

}  // namespace

MemoryFile::MemoryFile(std::string path) : MemoryFile(std::move(path), Options{}) {}

MemoryFile::MemoryFile(std::string path, Options options)
    : m_path(std::move(path)), m_options(std::move(options)), m_capture(std::make_unique<Capture>()) {
  if (m_path.empty()) throw IoError("output path is empty");
  const std::string ctx = "cannot create '" + m_path + "'";
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), ctx), H5Pclose);
  check_status(H5Pset_fapl_core(fapl, 1 << 16, 0), ctx);
  check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), ctx);
  H5FD_file_image_callbacks_t cb = {image_malloc, image_memcpy, image_realloc, image_free, udata_copy, udata_free,
                                    m_capture.get()};
  check_status(H5Pset_file_image_callbacks(fapl, &cb), ctx);
  Id fcpl(check(H5Pcreate(H5P_FILE_CREATE), ctx), H5Pclose);
  set_compact_storage(fcpl, ctx);  // the root group
  if (m_options.userblock > 0) check_status(H5Pset_userblock(fcpl, m_options.userblock), ctx);
  // A name no other open file has (the core driver keeps it in memory only).
  const std::string name = "dustcake-memory-" + std::to_string(++g_memory_file_counter) + "-" + m_path;
  m_file = Id(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl, fapl), ctx), H5Fclose);
}

MemoryFile::~MemoryFile() {
  m_file = Id();  // close (discard) before the capture buffer goes
}

std::string MemoryFile::finish() {
  const std::string ctx = "cannot write '" + m_path + "'";
  if (!m_file.valid()) throw IoError(ctx + ": the file was already finished");
  check_status(H5Fflush(m_file, H5F_SCOPE_GLOBAL), ctx + ": flush");
  m_file.close(ctx);
  if (!m_capture->closed || !m_capture->buffer) throw IoError(ctx + ": HDF5 did not hand over the file image");
  const auto* b = static_cast<const unsigned char*>(m_capture->buffer);
  const std::size_t n = image_end(b, m_capture->size, m_options.userblock);
  std::string image(reinterpret_cast<const char*>(b), n);
  std::free(m_capture->buffer);
  m_capture->buffer = nullptr;
  // The bytes must be an HDF5 file that opens (cheap: metadata only).
  { Id check_open = open_image(image, m_path); }
  return image;
}

void MemoryFile::commit() {
  std::string image = finish();
  if (m_options.finalize) m_options.finalize(image);
  write_file_atomic(m_path, image);
}

Id open_read(const std::string& path) {
  if (::access(path.c_str(), R_OK) != 0)
    throw IoError("cannot open '" + path + "': " + (errno == ENOENT ? std::string("no such file") : std::strerror(errno)));
  const std::string ctx = "cannot open '" + path + "' as HDF5";
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), ctx), H5Pclose);
  // CLOSE_STRONG: closing the file closes every object in it, even after errors in a corrupt file.
  check_status(H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG), ctx);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw IoError("'" + path + "' is not an HDF5 file");
  return Id(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), ctx), H5Fclose);
}

Id open_image(const std::string& image, const std::string& name) {
  const std::string ctx = "cannot open '" + name + "' as HDF5";
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), ctx), H5Pclose);
  check_status(H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG), ctx);
  check_status(H5Pset_fapl_core(fapl, 1 << 16, 0), ctx);
  check_status(H5Pset_file_image(fapl, const_cast<char*>(image.data()), image.size()), ctx);
  const std::string mem = "dustcake-image-" + std::to_string(++g_memory_file_counter) + "-" + name;
  return Id(check(H5Fopen(mem.c_str(), H5F_ACC_RDONLY, fapl), ctx), H5Fclose);
}

// ---- writing ----

void set_compact_storage(hid_t plist, const std::string& context) {
  if (H5Pisa_class(plist, H5P_GROUP_CREATE) > 0)
    check_status(H5Pset_link_phase_change(plist, kCompactMax, kCompactMax - 1), context + ": link storage");
  check_status(H5Pset_attr_phase_change(plist, kCompactMax, kCompactMax - 1), context + ": attribute storage");
}

Id create_group(hid_t parent, const std::string& name, const std::string& context, bool track_order) {
  const std::string ctx = context + ": cannot create group " + name;
  Id gcpl(check(H5Pcreate(H5P_GROUP_CREATE), ctx), H5Pclose);
  set_compact_storage(gcpl, ctx);
  if (track_order) {
    check_status(H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), ctx);
    check_status(H5Pset_attr_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), ctx);
  }
  return Id(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), ctx), H5Gclose);
}

Id write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type, const std::vector<hsize_t>& dims,
                 const void* data, const std::string& context, bool track_attr_order) {
  const std::string ctx = context + ": cannot write dataset " + name;
  Id space(check(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), ctx),
           H5Sclose);
  Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), ctx), H5Pclose);
  set_compact_storage(dcpl, ctx);
  if (track_attr_order) check_status(H5Pset_attr_creation_order(dcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), ctx);
  Id ds(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), ctx), H5Dclose);
  hsize_t count = 1;
  for (auto d : dims) count *= d;
  if (count > 0) check_status(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), ctx);
  space.close(ctx);
  dcpl.close(ctx);
  return ds;
}

Id write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& v, const std::string& context,
                 bool scalar) {
  const std::string ctx = context + ": cannot write dataset " + name;
  Id type(check(string_type_id(H5T_CSET_UTF8), ctx), H5Tclose);
  std::vector<const char*> p;
  p.reserve(v.size());
  for (const auto& s : v) p.push_back(s.c_str());
  if (scalar && v.size() != 1) throw IoError(ctx + ": a scalar string dataset needs exactly one string");
  const std::vector<hsize_t> dims = scalar ? std::vector<hsize_t>{} : std::vector<hsize_t>{v.size()};
  Id ds = write_dataset(parent, name, type, type, dims, p.data(), context);
  type.close(ctx);
  return ds;
}

void attr_string(hid_t obj, const std::string& name, const std::string& value, const std::string& context) {
  const std::string ctx = context + ": cannot write attribute " + name;
  Id type(check(string_type_id(H5T_CSET_UTF8), ctx), H5Tclose);
  Id space(check(H5Screate(H5S_SCALAR), ctx), H5Sclose);
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) fail(ctx);
  if (exists > 0) check_status(H5Adelete(obj, name.c_str()), ctx);
  Id at(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), ctx), H5Aclose);
  const char* p = value.c_str();
  check_status(H5Awrite(at, type, &p), ctx);
  at.close(ctx);
  space.close(ctx);
  type.close(ctx);
}

namespace {
/// Numeric attribute of n values (scalar when n == 1 and `scalar`).
void numeric_attr(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, const void* v, std::size_t n,
                  bool scalar, const std::string& context) {
  const std::string ctx = context + ": cannot write attribute " + name;
  const hsize_t dim = n;
  Id space(check(n == 1 && scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, nullptr), ctx), H5Sclose);
  Id at(check(H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), ctx), H5Aclose);
  check_status(H5Awrite(at, mem_type, v), ctx);
  at.close(ctx);
  space.close(ctx);
}
}  // namespace

void attr_doubles(hid_t obj, const std::string& name, const double* v, std::size_t n, const std::string& context,
                  bool scalar) {
  numeric_attr(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, n, scalar, context);
}

void attr_double(hid_t obj, const std::string& name, double v, const std::string& context) {
  attr_doubles(obj, name, &v, 1, context, true);
}

void attr_ints(hid_t obj, const std::string& name, const int* v, std::size_t n, const std::string& context, bool scalar) {
  numeric_attr(obj, name, H5T_STD_I32LE, H5T_NATIVE_INT, v, n, scalar, context);
}

void attr_int64(hid_t obj, const std::string& name, long long v, const std::string& context) {
  numeric_attr(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &v, 1, true, context);
}

// ---- reading ----

Id vlen_string_type(H5T_cset_t cset) {
  return Id(check(string_type_id(cset), "HDF5 string type"), H5Tclose);
}

std::string read_attr_string(hid_t obj, const std::string& name, const std::string& context) {
  const std::string ctx = context + ": attribute " + name;
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) fail(ctx + " cannot be looked up");
  if (exists == 0) throw IoError(ctx + " is missing");
  Id at(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), ctx + " cannot be opened"), H5Aclose);
  Id ftype(check(H5Aget_type(at), ctx), H5Tclose);
  Id space(check(H5Aget_space(at), ctx), H5Sclose);
  if (H5Tget_class(ftype) != H5T_STRING) throw IoError(ctx + " is not a string");
  if (H5Sget_simple_extent_npoints(space) != 1) throw IoError(ctx + " is not a single string");
  const H5T_cset_t cset = H5Tget_cset(ftype);
  if (cset < 0) fail(ctx);
  if (H5Tis_variable_str(ftype) > 0) {
    Id mem = vlen_string_type(cset);
    char* p = nullptr;
    check_status(H5Aread(at, mem, &p), ctx + " cannot be read");
    std::string s = p ? p : "";
    if (p) H5free_memory(p);
    return s;
  }
  const std::size_t len = H5Tget_size(ftype);
  if (len == 0 || len > (std::size_t{1} << 24)) throw IoError(ctx + " has a bad size");
  std::vector<char> buf(len + 1, '\0');
  check_status(H5Aread(at, ftype, buf.data()), ctx + " cannot be read");
  return std::string(buf.data(), strnlen(buf.data(), len));
}

std::vector<std::string> read_strings(hid_t parent, const std::string& name, const std::string& context) {
  const std::string ctx = context + ": dataset " + name;
  Id ds(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), ctx + " is missing"), H5Dclose);
  Id ftype(check(H5Dget_type(ds), ctx), H5Tclose);
  Id space(check(H5Dget_space(ds), ctx), H5Sclose);
  if (H5Tget_class(ftype) != H5T_STRING) throw IoError(ctx + " does not hold strings");
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0 || rank > 1) throw IoError(ctx + " must be a scalar or 1-D list of strings");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0 || n > (hssize_t{1} << 26)) throw IoError(ctx + " has a bad size");
  std::vector<std::string> out;
  if (n == 0) return out;
  const H5T_cset_t cset = H5Tget_cset(ftype);
  if (cset < 0) fail(ctx);
  if (H5Tis_variable_str(ftype) > 0) {
    Id mem = vlen_string_type(cset);
    std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
    check_status(H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), ctx + " cannot be read");
    for (char* s : p) out.emplace_back(s ? s : "");
    check_status(H5Dvlen_reclaim(mem, space, H5P_DEFAULT, p.data()), ctx + ": its strings cannot be freed");
    return out;
  }
  const std::size_t len = H5Tget_size(ftype);
  if (len == 0 || len > (std::size_t{1} << 24) || static_cast<std::size_t>(n) * len > (std::size_t{1} << 28))
    throw IoError(ctx + " has a bad size");
  std::vector<char> buf(len * static_cast<std::size_t>(n));
  check_status(H5Dread(ds, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), ctx + " cannot be read");
  for (hssize_t i = 0; i < n; ++i) {
    const char* s = &buf[static_cast<std::size_t>(i) * len];
    out.emplace_back(s, strnlen(s, len));
  }
  return out;
}

}  // namespace dustcake::io::h5
