#pragma once
// The one set of HDF5 (C API) helpers of the dustcake library (aggregate, experiment and table files; the
// SPH reader in lib/dustcake/reader has its own, as it depends on HDF5 alone).
//
// Rules every dustcake HDF5 writer follows:
//  * The file is built in memory (core driver, no backing store) and written to disk by one checked
//    io::write_file_atomic() call: a full disk, a quota or a read-only directory gives one IoError naming
//    the path and the system's reason, the previous file of that name is kept, no file appears at the final
//    name, and no HDF5 file is ever left open on a failed disk write (which made HDF5 crash at exit).
//  * Every create/write/flush/close is checked; a failure throws IoError("<context>: <HDF5's reason>").
//  * HDF5's automatic error printer is off while dustcake calls HDF5 (Session); the reason of a failure
//    is taken from the HDF5 error stack and put into the exception instead.
//  * Files use the HDF5 1.8 file format (libver bounds v18..v18): object headers, the superblock and the
//    B-trees carry HDF5's own metadata checksums, and every HDF5 >= 1.8 (h5py, h5dump) reads them.
//  * Strings (attributes and string datasets) are variable-length UTF-8, so h5py returns `str`.
//  * Links and attributes are stored compactly in the object headers (up to kCompactMax per object), never
//    in HDF5's "dense" storage: object headers are checksummed, dense storage's fractal-heap blocks are not,
//    and libhdf5 1.10.8 frees wild pointers iterating corrupt dense link storage (found by the fuzz replay).
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace dustcake::io::h5 {

/// Owns one HDF5 identifier. The destructor closes it and ignores the result (it runs on error paths);
/// on the success path call close(), which is checked.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) noexcept : m_id(id), m_close(close) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : m_id(o.m_id), m_close(o.m_close) { o.m_id = -1; }
  Id& operator=(Id&& o) noexcept;
  ~Id();
  operator hid_t() const noexcept { return m_id; }
  hid_t get() const noexcept { return m_id; }
  bool valid() const noexcept { return m_id >= 0; }
  /// Gives up ownership (the caller closes).
  hid_t release() noexcept {
    const hid_t id = m_id;
    m_id = -1;
    return id;
  }
  /// Checked close; throws IoError("<context>: cannot close ...: <reason>").
  void close(const std::string& context);

 private:
  hid_t m_id = -1;
  herr_t (*m_close)(hid_t) = nullptr;
};

/// While alive: HDF5 calls of the library are serialised (one recursive mutex: the Debian HDF5 is not
/// thread-safe) and HDF5's automatic error printing is off. Nests.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> m_lock;  // not held in a forked child (in_forked_child)
  H5E_auto2_t m_func = nullptr;
  void* m_data = nullptr;
};

/// In a forked child (io::run_isolated) the library is single-threaded and the parent's lock state is a copy
/// that no thread of the child can release: call this first there, and Sessions stop locking.
void in_forked_child();

/// The reason of the last HDF5 failure, from the error stack (the operating system's message where HDF5
/// recorded one, else the innermost HDF5 message); "unknown HDF5 error" when the stack is empty.
std::string reason();
/// Throws IoError(context + ": " + reason()).
[[noreturn]] void fail(const std::string& context);
/// Returns id, or throws IoError(context + ": " + reason()) when it is negative.
hid_t check(hid_t id, const std::string& context);
void check_status(herr_t status, const std::string& context);

/// A new HDF5 file built in memory and written to `path` atomically by commit(). Destroying it without
/// commit() discards it (nothing is written). Holds a Session for its whole life.
class MemoryFile {
 public:
  struct Options {
    std::size_t userblock = 0;  ///< bytes reserved before the HDF5 data (0 or a power of two >= 512)
    /// Called on the finished image before it is written (fills the userblock: the table seal).
    std::function<void(std::string& image)> finalize;
  };
  explicit MemoryFile(std::string path);
  MemoryFile(std::string path, Options options);
  ~MemoryFile();
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  hid_t id() const noexcept { return m_file.get(); }
  operator hid_t() const noexcept { return m_file.get(); }
  const std::string& path() const noexcept { return m_path; }

  /// Flushes and closes the HDF5 file and returns its bytes (each step checked). Every object opened in
  /// the file must be closed before.
  std::string finish();
  /// finish(), options.finalize, then io::write_file_atomic(path, image).
  void commit();

  struct Capture;  ///< the core driver's buffer (internal)

 private:
  Session m_session;
  std::string m_path;
  Options m_options;
  std::unique_ptr<Capture> m_capture;
  Id m_file;
};

/// Opens an existing HDF5 file read-only (IoError naming the path when it is missing or not HDF5).
Id open_read(const std::string& path);
/// Opens an in-memory file image read-only (core driver; the image is copied).
Id open_image(const std::string& image, const std::string& name);

/// Links / attributes per object kept compact (in the checksummed object header).
constexpr unsigned kCompactMax = 1000;
/// Sets compact link and attribute storage (kCompactMax) on a group, file or object creation property list
/// (links only where the list is a group/file one).
void set_compact_storage(hid_t create_plist, const std::string& context);

// ---- writing (context names the file for messages) ----
Id create_group(hid_t parent, const std::string& name, const std::string& context, bool track_order = false);
/// Dataset of the given file/memory types and shape (data may be null when a dimension is 0).
Id write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                 const std::vector<hsize_t>& dims, const void* data, const std::string& context,
                 bool track_attr_order = false);
/// 1-D dataset of variable-length UTF-8 strings; a scalar string dataset when `scalar` (v.size() == 1).
Id write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& v, const std::string& context,
                 bool scalar = false);
/// Variable-length UTF-8 scalar string attribute (replaces an existing one of that name).
void attr_string(hid_t obj, const std::string& name, const std::string& value, const std::string& context);
/// float64 attribute: scalar when n == 1 and `scalar`, else 1-D of n.
void attr_doubles(hid_t obj, const std::string& name, const double* v, std::size_t n, const std::string& context,
                  bool scalar = true);
void attr_double(hid_t obj, const std::string& name, double v, const std::string& context);
/// int32 (n values, 1-D; scalar when n == 1 and `scalar`) and int64 scalar attributes.
void attr_ints(hid_t obj, const std::string& name, const int* v, std::size_t n, const std::string& context,
               bool scalar = false);
void attr_int64(hid_t obj, const std::string& name, long long v, const std::string& context);

// ---- reading ----
/// A variable-length UTF-8 string memory type (close it with H5Tclose) whose character set is `cset`
/// (HDF5 does not convert between ASCII and UTF-8).
Id vlen_string_type(H5T_cset_t cset = H5T_CSET_UTF8);
/// Reads a scalar string attribute, fixed-length or variable-length, ASCII or UTF-8.
std::string read_attr_string(hid_t obj, const std::string& name, const std::string& context);
/// Reads a string dataset (1-D or scalar), fixed- or variable-length.
std::vector<std::string> read_strings(hid_t parent, const std::string& name, const std::string& context);

}  // namespace dustcake::io::h5
