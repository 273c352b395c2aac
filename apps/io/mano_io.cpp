#include "io/mano_io.h"

#include <cmath>

#include "io/errors.h"
#include "io/npz.h"

namespace copvk::io {

ManoModel load_mano_npz(const std::filesystem::path& path) {
  const auto members = read_npz(path);
  const auto get = [&](const std::string& key, std::vector<std::size_t> shape,
                       const std::string& expected) -> const NpyArray& {
    const auto it = members.find(key);
    if (it == members.end())
      fail_file(path, "has no '" + key + "' array (expected " + expected +
                          "; convert MANO's .pkl with scripts/mano_to_npz.py)");
    bool ok = it->second.shape.size() == shape.size();
    for (std::size_t d = 0; ok && d < shape.size(); ++d)
      ok = shape[d] == 0 ? it->second.shape[d] > 0 : it->second.shape[d] == shape[d];
    if (!ok)
      fail_file(path,
                "'" + key + "' has shape " + it->second.shape_text() + "; expected " + expected);
    for (double x : it->second.values)
      if (!std::isfinite(x)) fail_file(path, "'" + key + "' holds a non-finite value");
    return it->second;
  };
  ManoModel m;
  m.v_template = get("v_template", {0, 3}, "(V, 3)").values;
  const std::size_t V = m.vertex_count();
  m.shapedirs = get("shapedirs", {V, 3, 10}, "(V, 3, 10)").values;
  m.posedirs = get("posedirs", {V, 3, 135}, "(V, 3, 135)").values;
  m.J_regressor = get("J_regressor", {16, V}, "(16, V)").values;
  m.weights = get("weights", {V, 16}, "(V, 16)").values;
  m.hands_components = get("hands_components", {45, 45}, "(45, 45)").values;
  m.hands_mean = get("hands_mean", {45}, "(45,)").values;
  const auto& tree = get("kintree_table", {2, 16}, "(2, 16)").values;
  for (int j = 0; j < 16; ++j) {
    const double parent = tree[j], id = tree[16 + j];
    if (id != j)
      fail_file(path,
                "kintree_table lists joint " + std::to_string(id) + " at " + std::to_string(j));
    const int p = j == 0 ? -1 : static_cast<int>(parent);
    if (j > 0 && (p < 0 || p >= j))
      fail_file(path, "kintree_table gives joint " + std::to_string(j) + " the parent " +
                          std::to_string(parent) + "; expected an earlier joint");
    m.parents.push_back(p);
  }
  for (double x : get("f", {0, 3}, "(F, 3)").values) {
    if (x < 0 || x >= double(V) || x != std::floor(x))
      fail_file(path,
                "'f' uses vertex " + std::to_string(x) + "; the model has " + std::to_string(V));
    m.faces.push_back(static_cast<std::uint32_t>(x));
  }
  return m;
}

}  // namespace copvk::io
