// The .npy reader and writer, on files written here byte by byte as NumPy lays them out.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>

#include <zlib.h>

#include "io/npy.h"
#include "io/npz.h"
#include "support/files.h"

using namespace copvk;
using Catch::Matchers::Contains;
using test::error_message;
using test::TempDir;

namespace {

// A version-1 .npy file with the given header dict and raw data, padded as NumPy pads it.
std::string npy_bytes(const std::string& dict, const std::string& data, int version = 1) {
  std::string header = dict;
  const std::size_t prefix = version == 1 ? 10 : 12;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(version);
  out += '\0';
  const std::uint32_t n = static_cast<std::uint32_t>(header.size());
  out += static_cast<char>(n & 0xff);
  out += static_cast<char>((n >> 8) & 0xff);
  if (version > 1) {
    out += static_cast<char>((n >> 16) & 0xff);
    out += static_cast<char>(n >> 24);
  }
  return out + header + data;
}

template <typename T>
std::string raw(std::initializer_list<T> values) {
  std::string s;
  for (T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof(T));
  return s;
}

}  // namespace

TEST_CASE(".npy: float32 and float64 round trips keep shape and values", "[io]") {
  TempDir dir;
  const std::vector<double> values = {0.5, -1.25, 3.0, 1e-3, 7.0, -0.0};
  for (auto type : {io::NpyType::Float32, io::NpyType::Float64}) {
    io::write_npy(dir / "a.npy", {2, 1, 3}, values, type);
    const io::NpyArray a = io::read_npy(dir / "a.npy");
    CHECK(a.type == type);
    CHECK(a.shape == std::vector<std::size_t>{2, 1, 3});
    CHECK(a.shape_text() == "(2, 1, 3)");
    for (std::size_t i = 0; i < values.size(); ++i)
      CHECK(a.values[i] == Approx(values[i]).epsilon(type == io::NpyType::Float32 ? 1e-7 : 0));
  }
  io::write_npy(dir / "empty.npy", {0, 4, 4}, {});
  CHECK(io::read_npy(dir / "empty.npy").size() == 0);
  io::write_npy(dir / "one.npy", {3}, {1, 2, 3});
  CHECK(io::read_npy(dir / "one.npy").shape_text() == "(3,)");
  CHECK(dir.entries().size() == 3);  // no temporary files left behind
}

TEST_CASE(".npy: int32, int64, format version 2 and NaN as NumPy writes them", "[io]") {
  TempDir dir;
  dir.write("i4.npy", npy_bytes("{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }",
                                raw<std::int32_t>({-7, 0, 2147483647})));
  const auto i4 = io::read_npy(dir / "i4.npy");
  CHECK(i4.type == io::NpyType::Int32);
  CHECK(i4.values == std::vector<double>{-7, 0, 2147483647});
  dir.write("i8.npy", npy_bytes("{'descr': '<i8', 'fortran_order': False, 'shape': (1, 2), }",
                                raw<std::int64_t>({-5, 1ll << 40}), 2));
  const auto i8 = io::read_npy(dir / "i8.npy");
  CHECK(i8.shape == std::vector<std::size_t>{1, 2});
  CHECK(i8.values == std::vector<double>{-5, double(1ll << 40)});
  dir.write("nan.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }",
                                 raw<float>({std::nanf(""), 1.5f})));
  const auto nan = io::read_npy(dir / "nan.npy");
  CHECK(std::isnan(nan.values[0]));
  CHECK(nan.values[1] == 1.5);
}

TEST_CASE(".npy: what the reader rejects, by name", "[io]") {
  TempDir dir;
  const std::string f4 = raw<float>({1, 2});
  dir.write("big.npy", npy_bytes("{'descr': '>f4', 'fortran_order': False, 'shape': (2,), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "big.npy"); }),
             Contains("big.npy") && Contains("'>f4'") && Contains("little-endian float32"));
  dir.write("obj.npy", npy_bytes("{'descr': '|O', 'fortran_order': False, 'shape': (2,), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "obj.npy"); }), Contains("'|O'"));
  dir.write("f16.npy", npy_bytes("{'descr': '<f2', 'fortran_order': False, 'shape': (2,), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "f16.npy"); }), Contains("'<f2'"));
  dir.write("fortran.npy",
            npy_bytes("{'descr': '<f4', 'fortran_order': True, 'shape': (1, 2), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "fortran.npy"); }),
             Contains("fortran.npy") && Contains("Fortran order"));
  dir.write("short.npy",
            npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "short.npy"); }),
             Contains("holds 8 bytes of data; shape (3,) needs 12"));
  dir.write("long.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "long.npy"); }),
             Contains("holds 8 bytes of data; shape (1,) needs 4"));
  dir.write("badshape.npy",
            npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, x), }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "badshape.npy"); }),
             Contains("'x', not a dimension"));
  dir.write("noshape.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, }", f4));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "noshape.npy"); }),
             Contains("no 'shape' entry"));
  dir.write("text.npy", "just text");
  CHECK_THAT(error_message([&] { io::read_npy(dir / "text.npy"); }), Contains("not a .npy file"));
  dir.write("v9.npy",
            npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", f4, 9));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "v9.npy"); }), Contains("format version 9"));
  CHECK_THAT(error_message([&] { io::read_npy(dir / "missing.npy"); }),
             Contains("missing.npy") && Contains("cannot open"));
}

namespace {

// A zip archive as Python's zipfile writes one, members stored or raw-deflated; with `zip64`
// the central directory gives the sizes in a zip64 extra block, as NumPy's savez does.
std::string zip_bytes(const std::vector<std::pair<std::string, std::string>>& members,
                      bool deflated, bool zip64) {
  std::string out, directory;
  const auto put = [](std::string& s, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  for (const auto& [name, data] : members) {
    std::string packed = data;
    if (deflated) {
      z_stream z{};
      deflateInit2(&z, 6, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
      packed.assign(deflateBound(&z, data.size()), '\0');
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
      z.avail_in = static_cast<uInt>(data.size());
      z.next_out = reinterpret_cast<Bytef*>(packed.data());
      z.avail_out = static_cast<uInt>(packed.size());
      deflate(&z, Z_FINISH);
      packed.resize(z.total_out);
      deflateEnd(&z);
    }
    const std::uint32_t crc = crc32(0, reinterpret_cast<const Bytef*>(data.data()), data.size());
    const std::size_t local = out.size();
    put(out, 0x04034b50, 4), put(out, 20, 2), put(out, 0, 2), put(out, deflated ? 8 : 0, 2);
    put(out, 0, 4), put(out, crc, 4), put(out, packed.size(), 4), put(out, data.size(), 4);
    put(out, name.size(), 2), put(out, 0, 2);
    out += name + packed;
    put(directory, 0x02014b50, 4), put(directory, 20, 2), put(directory, 20, 2);
    put(directory, 0, 2), put(directory, deflated ? 8 : 0, 2), put(directory, 0, 4);
    put(directory, crc, 4);
    put(directory, zip64 ? 0xffffffff : packed.size(), 4);
    put(directory, zip64 ? 0xffffffff : data.size(), 4);
    put(directory, name.size(), 2), put(directory, zip64 ? 20 : 0, 2), put(directory, 0, 2);
    put(directory, 0, 2), put(directory, 0, 2), put(directory, 0, 4);
    put(directory, local, 4);
    directory += name;
    if (zip64)
      put(directory, 1, 2), put(directory, 16, 2), put(directory, data.size(), 8),
          put(directory, packed.size(), 8);
  }
  const std::size_t at = out.size();
  out += directory;
  put(out, 0x06054b50, 4), put(out, 0, 2), put(out, 0, 2), put(out, members.size(), 2);
  put(out, members.size(), 2), put(out, directory.size(), 4), put(out, at, 4), put(out, 0, 2);
  return out;
}

}  // namespace

TEST_CASE(".npz: stored, deflated and zip64 members as NumPy writes them", "[io]") {
  TempDir dir;
  const std::string a = npy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }",
                                  raw<double>({1, 2, 3, 4}));
  const std::string b = npy_bytes("{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }",
                                  raw<std::int32_t>({7, 8, 9}));
  for (bool deflate : {false, true})
    for (bool zip64 : {false, true}) {
      INFO("deflate " << deflate << " zip64 " << zip64);
      dir.write("m.npz", zip_bytes({{"v_template.npy", a}, {"f.npy", b}}, deflate, zip64));
      const auto members = io::read_npz(dir / "m.npz");
      REQUIRE(members.size() == 2);
      CHECK(members.at("v_template").shape == std::vector<std::size_t>{2, 2});
      CHECK(members.at("v_template").values[3] == 4);
      CHECK(members.at("f").values == std::vector<double>{7, 8, 9});
    }
  dir.write("bad.npz", zip_bytes({{"x.npy", "not an array"}}, false, false));
  CHECK_THAT(error_message([&] { io::read_npz(dir / "bad.npz"); }),
             Contains("bad.npz:x.npy") && Contains("not a .npy file"));
  dir.write("text.npz", "hello, this is not a zip archive at all");
  CHECK_THAT(error_message([&] { io::read_npz(dir / "text.npz"); }), Contains("not an .npz file"));
  std::string cut = zip_bytes({{"v.npy", a}}, true, false);
  cut.resize(cut.size() - 30);
  dir.write("cut.npz", cut);
  CHECK_THAT(error_message([&] { io::read_npz(dir / "cut.npz"); }), Contains("cut.npz"));
}

TEST_CASE(".npz: zip64 offsets near 2^64 and short zip64 blocks never read outside the file",
          "[io][hostile]") {
  // Found by fuzz_npy: a local-header offset of 2^64 - 2 wrapped the bounds check.
  const auto archive = [](std::uint64_t local, int extra_len) {
    std::string out;
    const auto put = [&](std::uint64_t v, int n) {
      for (int i = 0; i < n; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
    };
    put(0x04034b50, 4), put(20, 2), put(0, 2), put(0, 2), put(0, 4), put(0, 4), put(1, 4);
    put(1, 4), put(5, 2), put(0, 2);
    out += "v.npyx";
    const std::size_t directory = out.size();
    put(0x02014b50, 4), put(20, 2), put(20, 2), put(0, 2), put(0, 2), put(0, 4), put(0, 4);
    put(1, 4), put(1, 4), put(5, 2), put(extra_len, 2), put(0, 2), put(0, 2), put(0, 2), put(0, 4);
    put(0xffffffff, 4);
    out += "v.npy";
    put(1, 2), put(extra_len - 4, 2);
    if (extra_len >= 12) put(local, 8);
    const std::size_t size = out.size() - directory;
    put(0x06054b50, 4), put(0, 2), put(0, 2), put(1, 2), put(1, 2), put(size, 4), put(directory, 4);
    put(0, 2);
    return out;
  };
  TempDir dir;
  dir.write("wrap.npz", archive(std::uint64_t(-2), 12));
  CHECK_THAT(error_message([&] { io::read_npz(dir / "wrap.npz"); }),
             Contains("wrap.npz") && Contains("truncated"));
  dir.write("short.npz", archive(0, 4));
  CHECK_THAT(error_message([&] { io::read_npz(dir / "short.npz"); }),
             Contains("short.npz") && Contains("zip64 block lacks a field"));
}

TEST_CASE(".npz: a member that claims to inflate beyond the limits is refused before allocating",
          "[io][hostile]") {
  TempDir dir;
  const std::string a = npy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }",
                                  raw<double>({1, 2, 3, 4}));
  std::string zip = zip_bytes({{"v.npy", a}}, true, false);
  // The central directory's uncompressed size (offset 24 in its entry): 4 GB from 100 bytes.
  const std::size_t entry = zip.find(std::string("PK\x01\x02", 4));
  REQUIRE(entry != std::string::npos);
  for (int i = 0; i < 4; ++i) zip[entry + 24 + i] = static_cast<char>(i < 3 ? 0xf0 : 0xff);
  dir.write("bomb.npz", zip);
  CHECK_THAT(error_message([&] { io::read_npz(dir / "bomb.npz"); }),
             Contains("bomb.npz") && Contains("claims to inflate to") && Contains("from"));
}
