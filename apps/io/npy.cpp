#include "io/npy.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <numeric>
#include <sstream>
#include <string_view>

#include "io/atomic_file.h"
#include "io/errors.h"
#include "io/input_file.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;
static_assert(std::endian::native == std::endian::little,
              "the .npy code assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";

std::size_t item_size(NpyType t) { return t == NpyType::Float32 || t == NpyType::Int32 ? 4 : 8; }

// The value of `key` in the header dict, as written: 'descr': '<f4' gives "'<f4'".
std::string dict_value(const fs::path& path, const std::string& header, const std::string& key) {
  const std::string quoted = "'" + key + "'";
  const std::size_t at = header.find(quoted);
  if (at == std::string::npos) fail_file(path, "the .npy header has no '" + key + "' entry");
  std::size_t p = header.find(':', at + quoted.size());
  if (p == std::string::npos) fail_file(path, "the .npy header entry '" + key + "' has no value");
  ++p;
  while (p < header.size() && header[p] == ' ') ++p;
  std::size_t end = p;
  if (p < header.size() && header[p] == '(') {
    end = header.find(')', p);
    if (end == std::string::npos) fail_file(path, "the .npy header's shape has no closing ')'");
    ++end;
  } else if (p < header.size() && (header[p] == '\'' || header[p] == '"')) {
    end = header.find(header[p], p + 1);
    if (end == std::string::npos)
      fail_file(path, "the .npy header's '" + key + "' is unterminated");
    ++end;
  } else {
    while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  }
  return header.substr(p, end - p);
}

NpyType parse_type(const fs::path& path, const std::string& descr) {
  const std::string d = descr.size() >= 2 ? descr.substr(1, descr.size() - 2) : descr;
  if (d == "<f4") return NpyType::Float32;
  if (d == "<f8") return NpyType::Float64;
  if (d == "<i4") return NpyType::Int32;
  if (d == "<i8") return NpyType::Int64;
  fail_file(path, "array type " + descr +
                      " is not supported; expected little-endian float32, float64, int32 or "
                      "int64 ('<f4', '<f8', '<i4', '<i8')");
}

std::vector<std::size_t> parse_shape(const fs::path& path, const std::string& text) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')')
    fail_file(path, "the .npy shape " + text + " is not a tuple");
  std::vector<std::size_t> shape;
  std::stringstream in(text.substr(1, text.size() - 2));
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a == std::string::npos) continue;  // "(3,)" ends in an empty item
    const std::string number = item.substr(a, b - a + 1);
    if (number.find_first_not_of("0123456789") != std::string::npos || number.size() > 18)
      fail_file(path, "the .npy shape " + text + " holds '" + number + "', not a dimension");
    shape.push_back(std::stoull(number));
  }
  return shape;
}

}  // namespace

std::size_t NpyArray::size() const {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

std::string NpyArray::shape_text() const {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

NpyArray parse_npy(std::string_view bytes, const fs::path& path) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view(kMagic, 6))
    fail_file(path, "not a .npy file (it does not start with \\x93NUMPY)");
  const int version = byte(6);
  if (version < 1 || version > 3)
    fail_file(path, ".npy format version " + std::to_string(version) +
                        " is not supported; expected 1, 2 or 3");
  std::size_t header_size = 0, header_start = 10;
  if (version == 1) {
    header_size = byte(8) | (byte(9) << 8);
  } else {
    if (bytes.size() < 12) fail_file(path, "the .npy header is truncated");
    header_size = byte(8) | (byte(9) << 8) | (byte(10) << 16) | (std::size_t(byte(11)) << 24);
    header_start = 12;
  }
  if (header_size > (1u << 20) || header_start + header_size > bytes.size())
    fail_file(path, "the .npy header is truncated or too long");
  const std::string header(bytes.substr(header_start, header_size));

  NpyArray a;
  a.type = parse_type(path, dict_value(path, header, "descr"));
  const std::string order = dict_value(path, header, "fortran_order");
  if (order != "False")
    fail_file(path, "the array is in Fortran order; expected C order (fortran_order False)");
  a.shape = parse_shape(path, dict_value(path, header, "shape"));
  std::size_t n = 1;
  for (std::size_t d : a.shape) {
    if (d != 0 && n > (std::size_t(1) << 40) / d)
      fail_file(path, "the .npy shape " + a.shape_text() + " is implausibly large");
    n *= d;
  }
  const std::size_t need = n * item_size(a.type), have = bytes.size() - header_start - header_size;
  if (have != need)
    fail_file(path, "holds " + std::to_string(have) + " bytes of data; shape " + a.shape_text() +
                        " needs " + std::to_string(need));
  const char* raw = bytes.data() + header_start + header_size;
  a.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = raw + i * item_size(a.type);
    switch (a.type) {
      case NpyType::Float32: {
        float v;
        std::memcpy(&v, p, 4);
        a.values[i] = v;
        break;
      }
      case NpyType::Float64:
        std::memcpy(&a.values[i], p, 8);
        break;
      case NpyType::Int32: {
        std::int32_t v;
        std::memcpy(&v, p, 4);
        a.values[i] = v;
        break;
      }
      case NpyType::Int64: {
        std::int64_t v;
        std::memcpy(&v, p, 8);
        a.values[i] = double(v);
        break;
      }
    }
  }
  return a;
}

NpyArray read_npy(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_file(path, "cannot open the .npy file (file not found)");
  const std::vector<unsigned char> data = read_input_file(path, ".npy array", kMaxNpyBytes);
  return parse_npy(std::string_view(reinterpret_cast<const char*>(data.data()), data.size()), path);
}

void write_npy(const fs::path& path, const std::vector<std::size_t>& shape,
               const std::vector<double>& values, NpyType type) {
  if (type != NpyType::Float32 && type != NpyType::Float64)
    fail_file(path, "write_npy writes float32 or float64 only");
  NpyArray a;
  a.shape = shape;
  if (a.size() != values.size())
    fail_file(path, "shape " + a.shape_text() + " holds " + std::to_string(a.size()) +
                        " values, not " + std::to_string(values.size()));
  std::string header = "{'descr': '" + std::string(type == NpyType::Float32 ? "<f4" : "<f8") +
                       "', 'fortran_order': False, 'shape': " + a.shape_text() + ", }";
  // Version 1: the magic, version and length take 10 bytes; pad so the data starts at a
  // multiple of 64, ending the header with a newline.
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out(kMagic, 6);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  for (double v : values) {
    if (type == NpyType::Float32) {
      const float f = static_cast<float>(v);
      out.append(reinterpret_cast<const char*>(&f), 4);
    } else {
      out.append(reinterpret_cast<const char*>(&v), 8);
    }
  }
  write_text_file_atomic(path, out);
}

}  // namespace copvk::io
