// Tests of apps/io's glTF reader (.gltf and .glb), on files built here.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "copvk/engine/error.h"
#include "support/files.h"
#include "support/mesh_vertex.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using copvk::io::TriangleMesh;
using copvk::test::error_message;
using copvk::test::TempDir;
using copvk::test::vertex;

namespace {

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t chunk = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= static_cast<std::uint8_t>(bytes[i + 2]);
    out += alphabet[(chunk >> 18) & 63];
    out += alphabet[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
  }
  return out;
}

template <typename T>
std::string raw_bytes(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

constexpr int kFloat = 5126, kU8 = 5121, kU16 = 5123, kU32 = 5125;

// Builds a glTF document with one binary buffer, written as .gltf (data: URI) or .glb.
struct GltfBuilder {
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}}};
  std::string bin;

  int add_view(const std::string& bytes, int stride = 0, std::size_t lead_padding = 0) {
    while (bin.size() % 4 != 0) bin.push_back('\0');
    bin.append(lead_padding, '\x7f');  // junk the loader must skip via byteOffset
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) view["byteStride"] = stride;
    bin += bytes;
    doc["bufferViews"].push_back(view);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  int add_accessor(int view, int component_type, std::size_t count, const std::string& type,
                   std::size_t byte_offset = 0) {
    doc["accessors"].push_back({{"bufferView", view},
                                {"componentType", component_type},
                                {"count", count},
                                {"type", type},
                                {"byteOffset", byte_offset}});
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int add_positions(const std::vector<float>& xyz) {
    return add_accessor(add_view(raw_bytes(xyz)), kFloat, xyz.size() / 3, "VEC3");
  }

  std::string gltf_text() const {
    nlohmann::json out = doc;
    out["buffers"] = {{{"byteLength", bin.size()},
                       {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    return out.dump();
  }
  std::string glb_bytes() const {
    nlohmann::json out = doc;
    std::string padded_bin = bin;
    while (padded_bin.size() % 4 != 0) padded_bin.push_back('\0');
    out["buffers"] = {{{"byteLength", padded_bin.size()}}};
    std::string json = out.dump();
    while (json.size() % 4 != 0) json.push_back(' ');
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::uint32_t total = 12 + 8 + json.size() + 8 + padded_bin.size();
    return "glTF" + u32(2) + u32(total) + u32(json.size()) + u32(0x4E4F534A) + json +
           u32(padded_bin.size()) + u32(0x004E4942) + padded_bin;
  }
};

// A unit square (two triangles, u16 indices) under a translated parent and a scaled child.
GltfBuilder transformed_square() {
  GltfBuilder b;
  const int positions = b.add_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  const int indices = b.add_accessor(
      b.add_view(raw_bytes(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3})), kU16, 6, "SCALAR");
  b.doc["meshes"] = {
      {{"primitives", {{{"attributes", {{"POSITION", positions}}}, {"indices", indices}}}}}};
  b.doc["nodes"] = {{{"translation", {1, 2, 3}}, {"children", {1}}},
                    {{"scale", {2, 2, 2}}, {"mesh", 0}}};
  b.doc["scenes"] = {{{"nodes", {0}}}};
  b.doc["scene"] = 0;
  return b;
}

void check_transformed_square(const TriangleMesh& mesh) {
  REQUIRE(mesh.vertex_count() == 4);
  CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
  // world = translate(1, 2, 3) * scale(2)
  CHECK(vertex(mesh, 0) == std::vector<float>{1, 2, 3});
  CHECK(vertex(mesh, 1) == std::vector<float>{3, 2, 3});
  CHECK(vertex(mesh, 2) == std::vector<float>{3, 4, 3});
  CHECK(vertex(mesh, 3) == std::vector<float>{1, 4, 3});
}

}  // namespace

TEST_CASE("glTF: node transforms and u16 indices (.gltf with a data URI)", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("square.gltf", transformed_square().gltf_text());
  check_transformed_square(copvk::io::load_mesh(file));
}

TEST_CASE("glTF: the same content as .glb", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("square.GLB", transformed_square().glb_bytes());
  check_transformed_square(copvk::io::load_mesh(file));
}

TEST_CASE("glTF: rotation and matrix transforms", "[io]") {
  GltfBuilder b = transformed_square();
  const double h = std::sqrt(0.5);
  // Root 0: 90 degrees about z; child 1: matrix translating by (5, 0, 0), holding the mesh.
  b.doc["nodes"] = {{{"rotation", {0, 0, h, h}}, {"children", {1}}},
                    {{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1}}, {"mesh", 0}}};
  TempDir dir;
  const TriangleMesh mesh = copvk::io::load_mesh(dir.write("rot.gltf", b.gltf_text()));
  REQUIRE(mesh.vertex_count() == 4);
  // (1, 0, 0) -> translated (6, 0, 0) -> rotated (0, 6, 0)
  const std::vector<float> p = vertex(mesh, 1);
  CHECK(p[0] == Approx(0).margin(1e-6));
  CHECK(p[1] == Approx(6));
  CHECK(p[2] == Approx(0).margin(1e-6));
}

TEST_CASE("glTF: a skinned mesh ignores its node's transform and loads in its bind pose", "[io]") {
  GltfBuilder b;
  const int positions = b.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", positions}}}}}}}};
  b.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}, {"translation", {5, 0, 0}}},
                    {{"translation", {0, 2, 0}}},
                    {{"mesh", 0}, {"translation", {0, 0, 3}}}};
  b.doc["skins"] = {{{"joints", {1}}}};
  b.doc["scenes"] = {{{"nodes", {0, 1, 2}}}};
  TempDir dir;
  const TriangleMesh mesh = copvk::io::load_mesh(dir.write("skinned.gltf", b.gltf_text()));
  REQUIRE(mesh.vertex_count() == 6);
  CHECK(vertex(mesh, 1) == std::vector<float>{1, 0, 0});  // skinned: not moved by (5, 0, 0)
  CHECK(vertex(mesh, 4) == std::vector<float>{1, 0, 3});  // the same mesh unskinned: moved
}

TEST_CASE("glTF: byteStride, byteOffset, u8/u32 indices, strips, fans, no indices", "[io]") {
  GltfBuilder b;
  // Positions interleaved with a junk float (stride 16), after 8 junk bytes in the buffer view.
  const std::vector<float> interleaved = {0, 0, 0, -9, 1, 0, 0, -9, 1, 1, 0, -9, 0, 1, 0, -9};
  const int view = b.add_view(std::string(8, '\x7f') + raw_bytes(interleaved), 16);
  const int positions = b.add_accessor(view, kFloat, 4, "VEC3", 8);
  const int u8 = b.add_accessor(b.add_view(raw_bytes(std::vector<std::uint8_t>{9, 0, 1, 2}), 0, 4),
                                kU8, 3, "SCALAR", 1);
  const int u32 = b.add_accessor(b.add_view(raw_bytes(std::vector<std::uint32_t>{0, 1, 2, 3})),
                                 kU32, 4, "SCALAR");
  const int three = b.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  auto primitive = [&](int position_accessor, int indices, int mode) {
    nlohmann::json p = {{"attributes", {{"POSITION", position_accessor}}}, {"mode", mode}};
    if (indices >= 0) p["indices"] = indices;
    return p;
  };
  b.doc["meshes"] = {
      {{"primitives",
        {primitive(positions, u8, 4), primitive(positions, u32, 5), primitive(positions, u32, 6),
         primitive(three, -1, 4), primitive(positions, -1, 1)}}}};
  // No "scene": scene 0 is used.
  b.doc["nodes"] = {{{"mesh", 0}}};
  b.doc["scenes"] = {{{"nodes", {0}}}};

  TempDir dir;
  std::vector<std::string> warnings;
  const TriangleMesh mesh = copvk::io::load_mesh(dir.write("prims.gltf", b.gltf_text()), &warnings);
  REQUIRE(mesh.vertex_count() == 15);  // the line primitive (mode 1) is skipped
  CHECK(vertex(mesh, 2) == std::vector<float>{1, 1, 0});
  CHECK(vertex(mesh, 14) == std::vector<float>{0, 1, 0});
  CHECK(mesh.faces == std::vector<std::uint32_t>{
                          0, 1, 2,              // u8 triangle list
                          4, 5, 6, 5, 7, 6,     // u32 strip: the odd triangle keeps the winding
                          9, 10, 8, 10, 11, 8,  // u32 fan
                          12, 13, 14});         // non-indexed
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Contains("mode 1"));
}

TEST_CASE("glTF: without scenes every mesh is loaded untransformed", "[io]") {
  GltfBuilder b = transformed_square();
  b.doc.erase("scenes");
  b.doc.erase("scene");
  TempDir dir;
  const TriangleMesh mesh = copvk::io::load_mesh(dir.write("noscene.gltf", b.gltf_text()));
  REQUIRE(mesh.vertex_count() == 4);
  CHECK(vertex(mesh, 2) == std::vector<float>{1, 1, 0});
}

TEST_CASE("glTF: images are never loaded, missing ones are warnings", "[io]") {
  GltfBuilder b = transformed_square();
  b.doc["images"] = {{{"uri", "missing%20texture.png"}},
                     {{"uri", "present.png"}},
                     {{"uri", "data:image/png;base64," + base64("not really a png")}}};
  TempDir dir;
  dir.write("present.png", "not read");
  const fs::path file = dir.write("textured.gltf", b.gltf_text());
  std::vector<std::string> warnings;
  check_transformed_square(copvk::io::load_mesh(file, &warnings));
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Contains(file.string()) && Contains("missing%20texture.png"));
}

TEST_CASE("glTF: errors name the file", "[io]") {
  TempDir dir;
  SECTION("malformed JSON") {
    const fs::path file = dir.write("broken.gltf", "{\"asset\": ");
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(file); }), Contains(file.string()));
  }
  SECTION("missing .bin buffer") {
    nlohmann::json doc = transformed_square().doc;
    doc["buffers"] = {{{"byteLength", 60}, {"uri", "absent.bin"}}};
    const fs::path file = dir.write("nobin.gltf", doc.dump());
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(file); }), Contains(file.string()));
  }
  SECTION("missing file") {
    const fs::path file = dir / "absent.glb";
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(file); }),
               Contains(file.string()) && Contains("not found"));
  }
  SECTION("index out of range") {
    GltfBuilder b = transformed_square();
    b.bin.clear();
    b.doc["bufferViews"] = nlohmann::json::array();
    b.doc["accessors"] = nlohmann::json::array();
    b.add_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    b.add_accessor(b.add_view(raw_bytes(std::vector<std::uint16_t>{0, 1, 7, 0, 2, 3})), kU16, 6,
                   "SCALAR");
    const fs::path file = dir.write("badindex.gltf", b.gltf_text());
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(file); }),
               Contains(file.string()) && Contains("mesh 0 primitive 0 index accessor 1") &&
                   Contains("out of range"));
  }
  SECTION("sparse accessor") {
    GltfBuilder b = transformed_square();
    b.doc["accessors"][0]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", 1}, {"componentType", kU16}}},
                                       {"values", {{"bufferView", 0}}}};
    const fs::path file = dir.write("sparse.gltf", b.gltf_text());
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(file); }),
               Contains(file.string()) && Contains("sparse"));
  }
  SECTION("no triangles") {
    GltfBuilder b = transformed_square();
    b.doc["meshes"][0]["primitives"][0]["mode"] = 0;
    const fs::path file = dir.write("points.gltf", b.gltf_text());
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(file); }),
               Contains(file.string()) && Contains("no triangles"));
  }
}

TEST_CASE("glTF: hostile files fail cleanly, naming the file", "[io][hostile]") {
  TempDir dir;
  const auto refuses = [&](const fs::path& file, const std::string& expected) {
    const std::string message = error_message([&] { copvk::io::load_mesh(file); });
    CHECK_THAT(message, Contains(file.string()) && Contains(expected));
  };
  SECTION("a byteOffset near 2^64 does not wrap the bounds check") {
    GltfBuilder b = transformed_square();
    b.doc["accessors"][0]["byteOffset"] = std::uint64_t(-8);
    b.doc["bufferViews"][0]["byteStride"] = 12;
    refuses(dir.write("offset.gltf", b.gltf_text()), "bytes but its bufferView has 48");
  }
  SECTION("a count of 2^62 + 1") {
    GltfBuilder b = transformed_square();
    b.doc["accessors"][0]["count"] = (std::uint64_t(1) << 62) + 1;
    refuses(dir.write("count.gltf", b.gltf_text()), "bytes but its bufferView has 48");
  }
  SECTION("extras nested 100,000 deep") {
    GltfBuilder b = transformed_square();
    std::string text = b.gltf_text();
    text.insert(text.size() - 1,
                ",\"extras\": " + std::string(100000, '[') + std::string(100000, ']'));
    refuses(dir.write("deep.gltf", text), "deeper than 128 levels");
    GltfBuilder g = transformed_square();
    g.doc["extras"] = nlohmann::json::array();
    nlohmann::json* at = &g.doc["extras"];
    for (int i = 0; i < 200; ++i) at = &at->emplace_back(nlohmann::json::array());
    refuses(dir.write("deep.glb", g.glb_bytes()), "deeper than 128 levels");
  }
  SECTION("a node graph that doubles at every level") {
    GltfBuilder b = transformed_square();
    b.doc["nodes"] = nlohmann::json::array();
    for (int i = 0; i < 40; ++i) b.doc["nodes"].push_back({{"children", {i + 1, i + 1}}});
    b.doc["nodes"].push_back({{"mesh", 0}});
    refuses(dir.write("dag.gltf", b.gltf_text()), "node 40 is reached twice");
  }
  SECTION("a node chain deeper than 256 levels") {
    GltfBuilder b = transformed_square();
    b.doc["nodes"] = nlohmann::json::array();
    for (int i = 0; i < 300; ++i) b.doc["nodes"].push_back({{"children", {i + 1}}});
    b.doc["nodes"].push_back({{"mesh", 0}});
    refuses(dir.write("chain.gltf", b.gltf_text()), "at most 256 are accepted");
  }
  SECTION("a cycle") {
    GltfBuilder b = transformed_square();
    b.doc["nodes"][1]["children"] = {0};
    refuses(dir.write("cycle.gltf", b.gltf_text()), "node 0 is reached twice");
  }
  SECTION("buffers outside the glTF file's folder, or not regular files") {
    fs::create_directories(dir / "model");
    GltfBuilder b = transformed_square();
    dir.write("outside.bin", b.bin);
    dir.write("model/inside.bin", b.bin);
    const auto with_uri = [&](const std::string& uri) {
      nlohmann::json doc = b.doc;
      doc["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", uri}}};
      return dir.write("model/m.gltf", doc.dump());
    };
    CHECK(copvk::io::load_mesh(with_uri("inside.bin")).face_count() == 2);
    refuses(with_uri("../outside.bin"), "outside the glTF file's folder");
    refuses(with_uri("%2e%2e/outside.bin"), "m.gltf");
    refuses(with_uri((dir / "outside.bin").string()), "glTF load failed");
    fs::create_symlink(dir / "outside.bin", dir / "model" / "link.bin");
    refuses(with_uri("link.bin"), "outside the glTF file's folder");
    REQUIRE(mkfifo((dir / "model" / "fifo.bin").c_str(), 0600) == 0);
    refuses(with_uri("fifo.bin"), "is a FIFO");
  }
  SECTION("the glTF file itself a FIFO") {
    REQUIRE(mkfifo((dir / "pipe.gltf").c_str(), 0600) == 0);
    refuses(dir / "pipe.gltf", "is a FIFO");
  }
}

// ---------------------------------------------------------------------------------------------
// Images and atomic writes
