#pragma once
// Checks of an HDF5 file image for the structures that libhdf5 1.10 decodes without bounds checks and that
// carry no HDF5 checksum, run before HDF5 parses an unverified file (docs/table-format.md "Content checksum").
//
// Global heap collections (HDF5 file format spec, sec. III.E) hold variable-length strings, as dustcake and
// h5py write them. libhdf5 1.10.8 walks a collection trusting every object size and later copies that many
// bytes (H5HG_read): a corrupt size reads past the collection (found by the fuzz replay). Every collection in
// the image must have its objects inside it. Collections are found by their signature "GCOL" followed by
// version 1 and three zero bytes; one that fails the check makes the file refused.
// Header-only, C++17, no dependencies.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace dustcake::reader::hdf5_precheck {

/// Empty if the image passes, else what is wrong ("global heap collection at byte 4096: object 3 of 24 bytes
/// runs past the collection end").
inline std::string check(const char* image, std::size_t n) {
  auto u16 = [&](std::size_t at) { return std::uint64_t(std::uint8_t(image[at])) | std::uint64_t(std::uint8_t(image[at + 1])) << 8; };
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int k = 7; k >= 0; --k) v = (v << 8) | std::uint8_t(image[at + static_cast<std::size_t>(k)]);
    return v;
  };
  constexpr std::size_t kHeader = 16;  // "GCOL", version, 3 reserved, collection size (8-byte lengths)
  constexpr std::size_t kObjHeader = 16;  // index (2), references (2), reserved (4), size (8)
  for (std::size_t at = 0; at + kHeader <= n; ++at) {
    if (image[at] != 'G' || std::memcmp(image + at, "GCOL\x01\0\0\0", 8) != 0) continue;
    const std::string where = "global heap collection at byte " + std::to_string(at);
    const std::uint64_t size = u64(at + 8);
    if (size < kHeader || size > n - at) return where + ": its size " + std::to_string(size) + " runs past the file";
    const std::size_t end = at + static_cast<std::size_t>(size);
    std::size_t p = at + kHeader;
    while (p + kObjHeader <= end) {
      const std::uint64_t idx = u16(p), obj = u64(p + 8);
      if (idx == 0) {  // free space, its size counting its own header (HDF5 walks on past it)
        if (obj < kObjHeader || obj > end - p) return where + ": free space of " + std::to_string(obj) + " bytes does not fit";
        p += static_cast<std::size_t>(obj);
        continue;
      }
      const std::uint64_t padded = obj > (std::uint64_t{1} << 62) ? obj : (obj + 7) / 8 * 8;
      if (padded > end - p - kObjHeader)
        return where + ": object " + std::to_string(idx) + " of " + std::to_string(obj) + " bytes runs past the collection end";
      p += kObjHeader + static_cast<std::size_t>(padded);
    }
  }
  return "";
}

}  // namespace dustcake::reader::hdf5_precheck
