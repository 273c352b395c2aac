#pragma once
// NumPy .npz archives (np.savez, np.savez_compressed): a zip file of .npy members, stored or
// deflated, with zip64 sizes as NumPy writes them. Members are keyed by name without ".npy".
#include <filesystem>
#include <map>
#include <string>

#include "io/npy.h"

namespace copvk::io {

std::map<std::string, NpyArray> read_npz(const std::filesystem::path& path);

}  // namespace copvk::io
