// apps/io against the real meshes in ../shared/data (see shared_data.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/triangle_mesh.h"
#include "shared_data.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> files_with_extension(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ext) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool all_finite(const copvk::io::TriangleMesh& mesh) {
  return std::all_of(mesh.vertices.begin(), mesh.vertices.end(),
                     [](float v) { return std::isfinite(v); });
}

void check_mesh(const copvk::io::TriangleMesh& mesh) {
  CHECK(mesh.face_count() > 0);
  CHECK(all_finite(mesh));
  CHECK(std::all_of(mesh.faces.begin(), mesh.faces.end(),
                    [&](std::uint32_t i) { return i < mesh.vertex_count(); }));
}

}  // namespace

TEST_CASE("Data: EPIC mug", "[io][data]") {
  if (!shared_data_available()) return;
  std::vector<std::string> warnings;
  const auto mesh = copvk::io::load_mesh(kSharedData / "objects/epic/mug.obj", &warnings);
  CHECK(mesh.vertex_count() == 712);
  CHECK(mesh.face_count() == 1424);
  check_mesh(mesh);
  CHECK(warnings.size() == 1);  // its mtllib mug.mtl is absent
}

TEST_CASE("Data: every EPIC and HOT3D OBJ loads", "[io][data]") {
  if (!shared_data_available()) return;
  for (const char* dir : {"objects/epic", "objects/hot3d"}) {
    const std::vector<fs::path> files = files_with_extension(kSharedData / dir, ".obj");
    CHECK(!files.empty());
    for (const fs::path& file : files) {
      INFO(file.string());
      check_mesh(copvk::io::load_mesh(file));
    }
  }
}

TEST_CASE("Data: every YCB glTF loads without its textures", "[io][data]") {
  if (!shared_data_available()) return;
  const std::vector<fs::path> files = files_with_extension(kSharedData / "ycb", ".gltf");
  CHECK(!files.empty());
  for (const fs::path& file : files) {
    INFO(file.string());
    std::vector<std::string> warnings;
    const auto mesh = copvk::io::load_mesh(file, &warnings);
    CHECK(mesh.vertex_count() > 1000);
    check_mesh(mesh);
    CHECK(!warnings.empty());  // textures are absent
  }
}

TEST_CASE("Data: WebXR generic left hand (.glb)", "[io][data]") {
  if (!shared_data_available()) return;
  const auto mesh = copvk::io::load_mesh(kSharedData / "hands/webxr-generic-hand/left.glb");
  CHECK(mesh.vertex_count() > 0);
  check_mesh(mesh);
}
