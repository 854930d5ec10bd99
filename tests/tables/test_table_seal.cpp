// The content seal of HDF5 tables: SHA-256 against the FIPS 180-4 test vectors, every written table is
// sealed, every changed byte is caught by both readers before HDF5 parses the file, and random mutations
// of a sealed table never load.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <cstdint>
#include <fstream>
#include <random>
#include <string>

#include "dustcake_test_source_dir.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/reader/dustcake_table.h"
#include "dustcake/reader/seal.hpp"
#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/io.hpp"
#include "tables/table_fixtures.hpp"

using namespace dustcake;
using dustcake::test::TempPath;
namespace seal = dustcake::reader::seal;

namespace {

std::string sha(const std::string& s) {
  return seal::sha256_hex(reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

/// Plain (non-atomic, unsynced) write: the loops below write thousands of files.
void put(const std::string& path, const std::string& bytes) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(o.good());
}

/// Library reader and SPH reader on the file: how many of the two accept it.
int accepted_by(const std::string& path) {
  int n = 0;
  try {
    (void)tables::read_table(path);
    ++n;
  } catch (const Error&) {
  }
  int err = 0;
  char msg[512];
  if (dustcake_table* t = dustcake_table_open_ex(path.c_str(), &err, msg, sizeof msg)) {
    dustcake_table_close(t);
    ++n;
  }
  return n;
}

/// The mutation kinds of the fuzz replay (tests/fuzz/replay_main.cpp): bit flips, byte overwrites,
/// truncation, insertion.
std::string mutate(const std::string& base, std::mt19937_64& rng) {
  std::string s = base;
  const int kind = static_cast<int>(rng() % 4);
  const size_t n = rng() % s.size();
  if (kind == 0) {
    for (int k = 0; k < 1 + static_cast<int>(rng() % 8); ++k) s[rng() % s.size()] ^= static_cast<char>(1u << (rng() % 8));
  } else if (kind == 1) {
    for (int k = 0; k < 1 + static_cast<int>(rng() % 16); ++k) s[rng() % s.size()] = static_cast<char>(rng() & 0xff);
  } else if (kind == 2) {
    s.resize(n);
  } else {
    s.insert(n, std::string(1 + rng() % 32, static_cast<char>(rng() & 0xff)));
  }
  return s;
}

}  // namespace

TEST_CASE("seal: SHA-256 of the FIPS 180-4 / NIST test vectors") {
  CHECK(sha("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");  // 56 bytes: two padding blocks
  CHECK(sha("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu") ==
        "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  CHECK(sha(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("seal: a written table is sealed, both readers verify it and report it") {
  TempPath p("sealed.h5");
  const tables::Table t = tables::synthetic_demo_table(11, "seal test");
  tables::write_hdf5(t, p.path);
  const std::string bytes = io::read_file(p.path);
  REQUIRE(bytes.size() > seal::kUserblock);
  CHECK(bytes.compare(0, 16, "dustcake-seal 1\n") == 0);
  // The digest in the header is the SHA-256 of everything after the 512-byte user block.
  CHECK(bytes.find(sha(bytes.substr(seal::kUserblock))) == 23);
  CHECK(bytes.find("bytes " + std::to_string(bytes.size() - seal::kUserblock) + "\n") != std::string::npos);
  CHECK(bytes.compare(seal::kUserblock, 4, "\x89HDF") == 0);
  tables::ReadReport report;
  const tables::Table back = tables::read_table(p.path, &report);
  CHECK(report.sealed);
  CHECK(report.note.empty());
  dustcake::test::check_same_table(t, back, true);
  int err = 0;
  dustcake_table* r = dustcake_table_open(p.path.c_str(), &err);
  REQUIRE(r);
  CHECK(dustcake_table_checksum_verified(r) == 1);
  dustcake_table_close(r);
  // HDF5 itself reads the sealed file (the seal is an ordinary HDF5 user block).
  const hid_t f = H5Fopen(p.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(f >= 0);
  hid_t fcpl = H5Fget_create_plist(f);
  hsize_t ub = 0;
  H5Pget_userblock(fcpl, &ub);
  CHECK(ub == seal::kUserblock);
  H5Pclose(fcpl);
  H5Fclose(f);
}

TEST_CASE("seal: every changed byte is refused by both readers (checksum), every removed tail too") {
  TempPath p("flip.h5"), q("flipped.h5");
  tables::write_hdf5(tables::synthetic_demo_table(12, "flip test"), p.path);
  const std::string good = io::read_file(p.path);
  int tried = 0, accepted = 0;
  // Every byte of the seal block, then ~400 bytes spread over the content (an odd stride, so every
  // structure of the file is hit somewhere).
  const size_t stride = (good.size() / 400) | 1;
  MESSAGE("file " << good.size() << " bytes, content stride " << stride);
  for (size_t i = 0; i < good.size(); i += i < seal::kUserblock ? 1 : stride) {
    std::string b = good;
    b[i] = static_cast<char>(b[i] ^ 0x10);
    put(q.path, b);
    ++tried;
    accepted += accepted_by(q.path);
  }
  CHECK(tried > 900);
  CHECK(accepted == 0);
  // A flip in the content names the checksum.
  std::string b = good;
  b[good.size() / 2] ^= 1;
  put(q.path, b);
  CHECK_THROWS_WITH_AS((void)tables::read_table(q.path), doctest::Contains("content checksum mismatch"), IoError);
  int err = 0;
  CHECK(dustcake_table_open(q.path.c_str(), &err) == nullptr);
  CHECK(err == DUSTCAKE_ERR_CHECKSUM);
  // Truncated anywhere, or extended.
  for (size_t keep : {size_t{100}, size_t{511}, size_t{512}, good.size() / 2, good.size() - 1}) {
    put(q.path, good.substr(0, keep));
    CHECK(accepted_by(q.path) == 0);
  }
  put(q.path, good + std::string(8, '\0'));
  CHECK(accepted_by(q.path) == 0);
}

TEST_CASE("seal: 400 random mutations of a sealed table: none loads (fuzz-replay mutation kinds)") {
  TempPath p("mut.h5"), q("mutated.h5");
  tables::write_hdf5(tables::synthetic_demo_table(13, "mutation test"), p.path);
  const std::string good = io::read_file(p.path);
  std::mt19937_64 rng(7);
  int accepted = 0, identical = 0;
  for (int m = 0; m < 400; ++m) {
    const std::string s = mutate(good, rng);
    if (s == good) {
      ++identical;  // e.g. a byte overwritten with its own value
      continue;
    }
    put(q.path, s);
    accepted += accepted_by(q.path);
  }
  MESSAGE("mutations identical to the original: " << identical);
  CHECK(accepted == 0);
}

TEST_CASE("seal: a deliberate edit is refused until resealed, reseal refuses invalid content and unsealed files") {
  TempPath p("edit.h5");
  tables::write_hdf5(tables::synthetic_demo_table(14, "edit test"), p.path);
  {
    const hid_t f = H5Fopen(p.path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t g = H5Gopen2(f, "/material", H5P_DEFAULT);
    const hid_t a = H5Aopen(g, "preparation", H5P_DEFAULT);
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const char* v = "edited by hand";
    REQUIRE(H5Awrite(a, type, &v) >= 0);
    H5Tclose(type);
    H5Aclose(a);
    H5Gclose(g);
    H5Fclose(f);
  }
  CHECK_THROWS_WITH_AS((void)tables::read_hdf5(p.path), doctest::Contains("checksum"), IoError);
  tables::ReadReport report;
  CHECK(tables::read_hdf5(p.path, &report, false).material.preparation == "edited by hand");
  CHECK_FALSE(report.sealed);
  CHECK(report.note.find("not verified") != std::string::npos);
  tables::reseal_hdf5(p.path);
  CHECK(tables::read_hdf5(p.path).material.preparation == "edited by hand");
  // Content that breaks a load rule is not resealed.
  {
    const hid_t f = H5Fopen(p.path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/grid/phi", H5P_DEFAULT);
    H5Fclose(f);
  }
  CHECK_THROWS_AS(tables::reseal_hdf5(p.path), IoError);
  // A file without a seal block cannot be resealed in place.
  TempPath c("plain.csv");
  tables::write_csv(tables::synthetic_demo_table(14, "x"), c.path);
  CHECK_THROWS_AS(tables::reseal_hdf5(c.path), IoError);
}

TEST_CASE("seal: an unsealed (older) table still loads, with a note, the SPH reader says it is unverified") {
  // The formerly shipped 1.0.0 tables were written before seals.
  const std::string path = std::string(DUSTCAKE_SOURCE_DIR) + "/tests/data/tables-1.0.0/silica-pd08/table.h5";
  REQUIRE(io::read_file(path).compare(0, 4, "\x89HDF") == 0);
  tables::ReadReport report;
  const tables::Table t = tables::read_table(path, &report);
  CHECK_FALSE(report.sealed);
  CHECK(report.note.find("no content checksum") != std::string::npos);
  CHECK(t.phi.size() > 2);
  int err = 0;
  dustcake_table* r = dustcake_table_open(path.c_str(), &err);
  REQUIRE(r);
  CHECK(dustcake_table_checksum_verified(r) == 0);
  dustcake_table_close(r);
  // Written again, it is sealed, with the same content.
  TempPath p("resealed.h5");
  tables::write_hdf5(t, p.path);
  tables::ReadReport again;
  dustcake::test::check_same_table(t, tables::read_table(p.path, &again), true);
  CHECK(again.sealed);
}
