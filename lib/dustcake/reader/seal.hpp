#pragma once
// The content seal of dustcake's HDF5 table files (docs/table-format.md "Content checksum").
//
// A sealed file begins with a 512-byte HDF5 user block (HDF5 itself skips it; h5py and h5dump read the
// file as usual) holding, in ASCII and then NUL padding:
//     dustcake-seal 1\n
//     sha256 <64 lower-case hex digits>\n
//     bytes <decimal length>\n
// The SHA-256 (FIPS 180-4) covers every byte after the user block, which is <length> bytes long, so any
// change of the file (corruption, truncation, an edit with h5py) is detected before HDF5 parses a byte of
// it. Verify by hand: `head -c 512 T.h5; tail -c +513 T.h5 | sha256sum`.
//
// Header-only, C++17, no dependencies: used by the table writer (lib/dustcake/tables), its reader, and the
// SPH reader (dustcake_table.cpp).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace dustcake::reader::seal {

constexpr std::size_t kUserblock = 512;
constexpr const char* kMagic = "dustcake-seal 1\n";

/// SHA-256 of n bytes as 64 lower-case hex digits.
inline std::string sha256_hex(const unsigned char* data, std::size_t n) {
  static const std::uint32_t K[64] = {
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
      0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
      0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
      0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
      0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
      0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
      0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
  std::uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  auto rotr = [](std::uint32_t x, int r) { return (x >> r) | (x << (32 - r)); };
  auto block = [&](const unsigned char* p) {
    std::uint32_t w[64];
    for (int t = 0; t < 16; ++t)
      w[t] = (std::uint32_t(p[4 * t]) << 24) | (std::uint32_t(p[4 * t + 1]) << 16) | (std::uint32_t(p[4 * t + 2]) << 8) |
             std::uint32_t(p[4 * t + 3]);
    for (int t = 16; t < 64; ++t) {
      const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
      const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
      w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
    for (int t = 0; t < 64; ++t) {
      const std::uint32_t S1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
      const std::uint32_t ch = (e & f) ^ (~e & g);
      const std::uint32_t t1 = k + S1 + ch + K[t] + w[t];
      const std::uint32_t S0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
      const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
      const std::uint32_t t2 = S0 + maj;
      k = g;
      g = f;
      f = e;
      e = d + t1;
      d = c;
      c = b;
      b = a;
      a = t1 + t2;
    }
    h[0] += a; h[1] += b; h[2] += c; h[3] += d; h[4] += e; h[5] += f; h[6] += g; h[7] += k;
  };
  std::size_t full = n / 64;
  for (std::size_t i = 0; i < full; ++i) block(data + 64 * i);
  unsigned char tail[128] = {};
  const std::size_t rem = n - 64 * full;
  if (rem) std::memcpy(tail, data + 64 * full, rem);
  tail[rem] = 0x80;
  const std::size_t tail_len = rem + 1 + 8 <= 64 ? 64 : 128;
  const std::uint64_t bits = static_cast<std::uint64_t>(n) * 8;
  for (int k = 0; k < 8; ++k) tail[tail_len - 1 - k] = static_cast<unsigned char>(bits >> (8 * k));
  block(tail);
  if (tail_len == 128) block(tail + 64);
  static const char* hex = "0123456789abcdef";
  std::string out(64, '0');
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 8; ++k) out[static_cast<std::size_t>(8 * i + k)] = hex[(h[i] >> (28 - 4 * k)) & 0xf];
  return out;
}

/// The 512-byte user block sealing `payload_size` bytes of digest `hex`.
inline std::string header(const std::string& hex, std::size_t payload_size) {
  std::string s = std::string(kMagic) + "sha256 " + hex + "\nbytes " + std::to_string(payload_size) + "\n";
  s.resize(kUserblock, '\0');
  return s;
}

/// Seals a file image whose first kUserblock bytes are its (reserved, unused) HDF5 user block.
inline bool write(std::string& image) {
  if (image.size() <= kUserblock) return false;
  const auto* p = reinterpret_cast<const unsigned char*>(image.data()) + kUserblock;
  const std::size_t n = image.size() - kUserblock;
  image.replace(0, kUserblock, header(sha256_hex(p, n), n));
  return true;
}

enum class Status {
  none,      ///< the file carries no seal (written before seals, or by another program)
  verified,  ///< the seal matches every byte after the user block
  mismatch,  ///< sealed, but the bytes differ (corrupt, truncated, or modified after writing)
  malformed  ///< the user block starts like a seal but is not one
};

struct Result {
  Status status = Status::none;
  std::string detail;  ///< what failed (for messages)
};

/// Where the HDF5 superblock signature is: HDF5 looks at byte 0, 512, 1024, 2048, ... (a file may start
/// with a user block, as sealed tables do). Returns the offset, or -1 if there is none.
inline long long hdf5_signature_offset(const char* bytes, std::size_t n) {
  static const char sig[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::size_t off = 0; off + 8 <= n; off = off == 0 ? 512 : 2 * off)
    if (std::memcmp(bytes + off, sig, 8) == 0) return static_cast<long long>(off);
  return -1;
}

/// The file claims a seal: it begins with "dustcake", or its first 512 bytes hold any of the seal's other
/// markers (so a seal with a damaged first line is still checked, not taken for an unsealed user block);
/// check() says whether the seal holds.
inline bool starts_sealed(const char* bytes, std::size_t n) {
  if (n >= 8 && std::memcmp(bytes, "dustcake", 8) == 0) return true;
  const std::string head(bytes, n < kUserblock ? n : kUserblock);
  return head.find("-seal ") != std::string::npos || head.find("\nsha256 ") != std::string::npos ||
         head.find("\nbytes ") != std::string::npos;
}

/// Checks the seal of a whole file's bytes.
inline Result check(const char* bytes, std::size_t n) {
  Result r;
  if (!starts_sealed(bytes, n)) return r;
  if (n < kUserblock) return {Status::mismatch, "file shorter than its 512-byte seal (truncated)"};
  const std::size_t m = std::strlen(kMagic);
  if (std::memcmp(bytes, kMagic, m) != 0) return {Status::malformed, "unknown seal version"};
  const std::string block(bytes, kUserblock);
  const std::size_t h = block.find("sha256 ", m);
  if (h != m || block.size() < m + 7 + 64 + 1 || block[m + 7 + 64] != '\n')
    return {Status::malformed, "seal line 'sha256 <hex>' missing"};
  const std::string hex = block.substr(m + 7, 64);
  if (hex.find_first_not_of("0123456789abcdef") != std::string::npos) return {Status::malformed, "seal digest is not hex"};
  const std::size_t b = m + 7 + 64 + 1;
  if (block.compare(b, 6, "bytes ") != 0) return {Status::malformed, "seal line 'bytes <length>' missing"};
  const std::size_t e = block.find('\n', b + 6);
  if (e == std::string::npos || e == b + 6 || e - (b + 6) > 19) return {Status::malformed, "seal length unreadable"};
  const std::string digits = block.substr(b + 6, e - (b + 6));
  if (digits.find_first_not_of("0123456789") != std::string::npos) return {Status::malformed, "seal length is not a number"};
  const unsigned long long len = std::stoull(digits);
  for (std::size_t i = e + 1; i < kUserblock; ++i)
    if (block[i] != '\0') return {Status::mismatch, "seal block altered"};
  if (len != n - kUserblock)
    return {Status::mismatch, "file has " + std::to_string(n - kUserblock) + " bytes after the seal, the seal says " +
                                  digits + " (truncated or extended)"};
  const std::string got = sha256_hex(reinterpret_cast<const unsigned char*>(bytes) + kUserblock, n - kUserblock);
  if (got != hex) return {Status::mismatch, "SHA-256 of the content is " + got.substr(0, 12) + "..., the seal says " + hex.substr(0, 12) + "..."};
  return {Status::verified, ""};
}

}  // namespace dustcake::reader::seal
