#pragma once
// NumPy .npy arrays (format versions 1-3): little-endian float32, float64, int32 or int64 in C
// order. Anything else (big-endian, Fortran order, other types, object arrays) is a clear error
// naming the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace copvk::io {

enum class NpyType { Float32, Float64, Int32, Int64 };

// The largest .npy (or .npz, or member of one) copvk reads (docs/format.md, "Untrusted
// input"): hands of 100,000 frames fit many times over.
inline constexpr std::uintmax_t kMaxNpyBytes = std::uintmax_t{1} << 30;

struct NpyArray {
  NpyType type = NpyType::Float64;
  std::vector<std::size_t> shape;
  std::vector<double> values;  // C order, converted to double (int64 beyond 2^53 loses digits)

  std::size_t size() const;
  // "(F, V, 3)" as NumPy prints a shape.
  std::string shape_text() const;
};

NpyArray read_npy(const std::filesystem::path& path);
// The same from the bytes of a .npy file (an .npz member); `shown_as` names it in errors.
NpyArray parse_npy(std::string_view bytes, const std::filesystem::path& shown_as);

// Writes `values` (C order) as float32 or float64 with the given shape, atomically.
void write_npy(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
               const std::vector<double>& values, NpyType type = NpyType::Float32);

}  // namespace copvk::io
