// Tests of apps/io: OBJ and glTF meshes, images and atomic text files, on small files written
// here into a temporary directory.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <zlib.h>

#include <OpenImageIO/imageio.h>

#include "copvk/engine/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/triangle_mesh.h"
#include "support/files.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using copvk::io::TriangleMesh;
using copvk::test::error_message;
using copvk::test::read_file;
using copvk::test::TempDir;

namespace {

std::vector<float> vertex(const TriangleMesh& mesh, std::size_t i) {
  return {mesh.vertices[3 * i], mesh.vertices[3 * i + 1], mesh.vertices[3 * i + 2]};
}

const char* kSquareVertices =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n"
    "v 0.5 1.5 0\n";

}  // namespace

// ---------------------------------------------------------------------------------------------
// OBJ

TEST_CASE("OBJ: a single triangle", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("tri.obj", "# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const TriangleMesh mesh = copvk::io::load_mesh(file);
  REQUIRE(mesh.vertex_count() == 3);
  REQUIRE(mesh.face_count() == 1);
  CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2});
  CHECK(vertex(mesh, 1) == std::vector<float>{1, 0, 0});
}

TEST_CASE("OBJ: write_obj round-trips a mesh exactly", "[io]") {
  TempDir dir;
  TriangleMesh mesh;
  mesh.vertices = {0.1f, -2.5e-4f, 3.0f, 1.0f / 3.0f, 7e-8f, -0.25f, 12345.678f, 0, 1};
  mesh.faces = {0, 1, 2, 2, 1, 0};
  copvk::io::write_obj(dir / "out.obj", mesh);
  const TriangleMesh back = copvk::io::load_mesh(dir / "out.obj");
  CHECK(back.vertices == mesh.vertices);
  CHECK(back.faces == mesh.faces);
}

TEST_CASE("OBJ: polygons are fan-triangulated", "[io]") {
  TempDir dir;
  SECTION("quad -> 2 triangles") {
    const TriangleMesh mesh =
        copvk::io::load_mesh(dir.write("quad.obj", std::string(kSquareVertices) + "f 1 2 3 4\n"));
    CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
  }
  SECTION("pentagon -> 3 triangles") {
    const TriangleMesh mesh = copvk::io::load_mesh(
        dir.write("penta.obj", std::string(kSquareVertices) + "f 1 2 3 5 4\n"));
    CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 4, 0, 4, 3});
  }
}

TEST_CASE("OBJ: negative indices count back from the last vertex", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("neg.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
                                  "v 5 5 5\nf -4 -1 2\n");
  const TriangleMesh mesh = copvk::io::load_mesh(file);
  CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2, 0, 3, 1});
}

TEST_CASE("OBJ: i/t, i//n and i/t/n face vertices", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("forms.obj", std::string(kSquareVertices) +
                                                   "vt 0 0\nvt 1 0\nvt 1 1\n"
                                                   "vn 0 0 1\n"
                                                   "f 1/1 2/2 3/3\n"
                                                   "f 1//1 3//1 4//1\n"
                                                   "f 1/1/1 2/2/1 5/3/1\n"
                                                   "f -5/-3/-1 -4/-2/-1 -3/-1/-1\n");
  const TriangleMesh mesh = copvk::io::load_mesh(file);
  CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4, 0, 1, 2});
}

TEST_CASE("OBJ: CRLF line endings, tabs and extra vertex values", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("crlf.obj",
                                  "o thing\r\nv 0 0 0 1.0\r\nv\t1 0 0 0.5 0.5 0.5\r\n"
                                  "v +0 1 0\r\ng group\r\ns 1\r\nusemtl red\r\nf 1 2 3\r\n"
                                  "l 1 2\r\np 1\r\n");
  const TriangleMesh mesh = copvk::io::load_mesh(file);
  REQUIRE(mesh.vertex_count() == 3);
  CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2});
  CHECK(vertex(mesh, 2) == std::vector<float>{0, 1, 0});
}

TEST_CASE("OBJ: extension is matched case-insensitively", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("TRI.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK(copvk::io::load_mesh(file).face_count() == 1);
}

TEST_CASE("OBJ: a missing mtllib is a warning", "[io]") {
  TempDir dir;
  const fs::path file = dir.write(
      "mat.obj", "mtllib absent.mtl\nmtllib here.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  dir.write("here.mtl", "newmtl red\n");
  std::vector<std::string> warnings;
  const TriangleMesh mesh = copvk::io::load_mesh(file, &warnings);
  CHECK(mesh.face_count() == 1);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Contains(file.string() + ":1:") && Contains("absent.mtl"));
  // Without a warnings list the load still succeeds.
  CHECK(copvk::io::load_mesh(file).face_count() == 1);
}

TEST_CASE("OBJ: a material library outside the OBJ's folder is never looked up", "[io][hostile]") {
  TempDir dir;
  dir.write("outside.mtl", "newmtl red\n");
  fs::create_directory(dir / "mesh");
  const fs::path file =
      dir.write("mesh/mat.obj", "mtllib ../outside.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::vector<std::string> warnings;
  CHECK(copvk::io::load_mesh(file, &warnings).face_count() == 1);
  // The same warning as for a missing file: whether the outside one exists is not told.
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Contains("../outside.mtl") && Contains("not found"));
}

TEST_CASE("OBJ: vertex and triangle counts beyond the limits are refused as they are read",
          "[io][hostile]") {
  TempDir dir;
  std::string vertices;
  for (std::size_t i = 0; i <= copvk::io::kMaxMeshVertices; ++i) vertices += "v 0 0 0\n";
  const fs::path many = dir.write("many.obj", vertices);
  CHECK_THAT(error_message([&] { copvk::io::load_mesh(many); }),
             Contains(many.string() + ":250001:") && Contains("more than 250000 vertices"));
  // One polygon of 250,003 corners fans into 250,001 triangles.
  std::string polygon = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (std::size_t i = 0; i < copvk::io::kMaxMeshFaces + 3; ++i)
    polygon += " " + std::to_string(1 + i % 3);
  const fs::path fan = dir.write("fan.obj", polygon + "\n");
  CHECK_THAT(error_message([&] { copvk::io::load_mesh(fan); }),
             Contains(fan.string() + ":4:") && Contains("more than 250000 triangles"));
}

TEST_CASE("OBJ: errors name the file, the line and what was expected", "[io]") {
  TempDir dir;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  auto load_error = [&](const std::string& content) {
    const fs::path file = dir.write("bad.obj", content);
    return error_message([&] { copvk::io::load_mesh(file); });
  };
  const std::string name = (dir / "bad.obj").string();

  SECTION("malformed number") {
    const std::string message = load_error("v 0 0 0\nv 1 zero 0\n");
    CHECK_THAT(message, Contains(name + ":2:") && Contains("malformed number 'zero'"));
  }
  SECTION("too few coordinates") {
    CHECK_THAT(load_error("v 0 0\n"), Contains(name + ":1:") && Contains("expected 'v x y z'"));
  }
  SECTION("non-finite coordinate") {
    CHECK_THAT(load_error(tri + "v nan 0 0\n"), Contains(name + ":4:") && Contains("not finite"));
    CHECK_THAT(load_error(tri + "v 1e999 0 0\n"), Contains(name + ":4:") && Contains("not finite"));
  }
  SECTION("index 0") {
    CHECK_THAT(load_error(tri + "f 0 1 2\n"), Contains(name + ":4:") && Contains("index 0"));
  }
  SECTION("index out of range") {
    CHECK_THAT(load_error(tri + "f 1 2 3\n\nf 1 2 900\n"),
               Contains(name + ":6: face index 900 is out of range (the file has 3 vertices)"));
    CHECK_THAT(load_error(tri + "f -4 1 2\n"), Contains(name + ":4:") && Contains("-4"));
  }
  SECTION("malformed face vertex") {
    CHECK_THAT(load_error(tri + "f 1 2 x\n"), Contains(name + ":4:") && Contains("'x'"));
    CHECK_THAT(load_error(tri + "f 1 2 3/1/1/1\n"), Contains(name + ":4:"));
    CHECK_THAT(load_error(tri + "f 1 2 3/a\n"), Contains(name + ":4:"));
  }
  SECTION("face with fewer than 3 vertices") {
    CHECK_THAT(load_error(tri + "f 1 2\n"),
               Contains(name + ":4:") && Contains("2 vertices (expected at least 3)"));
  }
  SECTION("no faces") { CHECK_THAT(load_error(tri), Contains(name) && Contains("no faces")); }
  SECTION("unreadable file") {
    const fs::path missing = dir / "missing.obj";
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(missing); }),
               Contains(missing.string()) && Contains("not found"));
  }
  SECTION("unsupported extension") {
    const fs::path ply = dir.write("mesh.ply", "ply\n");
    CHECK_THAT(error_message([&] { copvk::io::load_mesh(ply); }),
               Contains(ply.string()) && Contains(".obj, .gltf or .glb"));
  }
}

// ---------------------------------------------------------------------------------------------
// glTF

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

TEST_CASE("Images: PNG round trip is 8-bit", "[io]") {
  TempDir dir;
  const fs::path file = dir / "mask.png";
  const std::vector<float> values = {0.0f, 0.5f, 1.0f, 0.25f, -1.0f, 2.0f};
  copvk::io::write_gray_image(file, 3, 2, values);
  CHECK(dir.entries() == std::vector<std::string>{"mask.png"});  // no temporary file left
  const copvk::io::Image image = copvk::io::read_image(file);
  REQUIRE(image.width == 3);
  REQUIRE(image.height == 2);
  REQUIRE(image.channels == 1);
  REQUIRE(image.pixels.size() == 6);
  for (std::size_t i = 0; i < values.size(); ++i) {
    CHECK(image.pixels[i] == Approx(std::clamp(values[i], 0.0f, 1.0f)).margin(1.0 / 255));
  }
  CHECK(image.pixels[2] == 1.0f);
}

namespace {

// A PNG whose header claims width x height 8-bit grey pixels and whose data is a token: what
// a decompression bomb looks like before its pixels are read.
std::string png_header_only(std::uint32_t width, std::uint32_t height) {
  const auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = std::uint32_t(
        crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return be32(std::uint32_t(data.size())) + body + be32(crc);
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};
  const std::string idat = {'\x78', '\x9c', '\x03', '\x00', '\x00', '\x00', '\x00', '\x01'};
  return "\x89PNG\r\n\x1a\n" + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", "");
}

}  // namespace

TEST_CASE("Images: sizes are checked from the header, before any pixel is read", "[io][hostile]") {
  TempDir dir;
  const fs::path bomb = dir.write("bomb.png", png_header_only(30000, 30000));
  CHECK_THAT(error_message([&] {
               copvk::io::read_image(bomb, copvk::io::ImageSize{854, 480});
             }),
             Contains(bomb.string()) && Contains("is 30000x30000; expected the camera's 854x480"));
  CHECK_THAT(error_message([&] { copvk::io::read_image(bomb); }),
             Contains(bomb.string()) && Contains("at most 134217728 pixels"));
  REQUIRE(mkfifo((dir / "pipe.png").c_str(), 0600) == 0);
  CHECK_THAT(error_message([&] { copvk::io::read_image(dir / "pipe.png"); }),
             Contains("is a FIFO"));
}

TEST_CASE("Images and text: a write the disk refuses never reaches the target's name",
          "[io][hostile]") {
  // A file-size limit makes writes fail as a full disk does (EFBIG instead of ENOSPC), in a
  // child process so that the limit stays there.
  TempDir dir;
  const auto fails_in_child = [&](const std::function<void()>& write) {
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{4096, 4096};
      setrlimit(RLIMIT_FSIZE, &limit);
      try {
        write();
      } catch (const copvk::Error&) {
        _exit(0);
      }
      _exit(1);
    }
    int status = 0;
    waitpid(child, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  };
  std::vector<float> noise(200 * 200 * 3);
  std::uint32_t state = 12345;  // xorshift: noise a PNG cannot compress below the limit
  for (float& v : noise) {
    state ^= state << 13, state ^= state >> 17, state ^= state << 5;
    v = float(state % 256) / 255.0f;
  }
  CHECK(fails_in_child([&] { copvk::io::write_rgb_png(dir / "overlay.png", 200, 200, noise); }));
  CHECK(fails_in_child(
      [&] { copvk::io::write_text_file_atomic(dir / "poses.json", std::string(10000, 'x')); }));
  CHECK(dir.entries().empty());  // neither the targets nor temporary files
  copvk::io::write_rgb_png(dir / "overlay.png", 200, 200, noise);  // without the limit: fine
  CHECK(copvk::io::read_image(dir / "overlay.png").width == 200);
}

TEST_CASE("Images: a 16-bit PNG reads as its values over 65535, byte order included", "[io]") {
  // Written by hand (PNG 1.2): one row of three 16-bit grey pixels, big-endian in the file.
  const auto chunk = [](std::string& png, const char* type, const std::string& data) {
    const auto be32 = [](std::uint32_t v) {
      return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    const std::string body = std::string(type, 4) + data;
    png += be32(std::uint32_t(data.size())) + body +
           be32(std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
  };
  const std::string row{'\0', '\x00', '\x00', '\x01', '\x02', '\xff', '\xff'};  // filter 0
  uLongf packed_size = compressBound(row.size());
  std::string packed(packed_size, '\0');
  REQUIRE(compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                   reinterpret_cast<const Bytef*>(row.data()), row.size()) == Z_OK);
  packed.resize(packed_size);
  std::string png = "\x89PNG\r\n\x1a\n";
  chunk(png, "IHDR", std::string{0, 0, 0, 3, 0, 0, 0, 1, 16, 0, 0, 0, 0});
  chunk(png, "IDAT", packed);
  chunk(png, "IEND", "");
  TempDir dir;
  const auto image = copvk::io::read_image(dir.write("deep.png", png), copvk::io::ImageSize{3, 1});
  REQUIRE(image.channels == 1);
  CHECK(image.pixels[0] == 0.0f);
  CHECK(image.pixels[1] == Approx(0x0102 / 65535.0).epsilon(1e-6));
  CHECK(image.pixels[2] == 1.0f);
}

TEST_CASE("Images: EXR and TIFF round trips are exact 32-bit float", "[io]") {
  const std::string name = GENERATE(as<std::string>{}, "depth.exr", "depth.tif", "depth.TIFF");
  TempDir dir;
  const fs::path file = dir / name;
  const std::vector<float> values = {0.0f, 0.1f, -3.5f, 1e-7f, 12345.678f, 1.0f, 0.333333f, 7.0f};
  copvk::io::write_gray_image(file, 4, 2, values);
  CHECK(dir.entries() == std::vector<std::string>{name});
  const copvk::io::Image image = copvk::io::read_image(file);
  CHECK(image.width == 4);
  CHECK(image.height == 2);
  CHECK(image.channels == 1);
  CHECK(image.pixels == values);
}

TEST_CASE("Images: overwriting an existing file replaces it", "[io]") {
  TempDir dir;
  const fs::path file = dir / "mask.exr";
  copvk::io::write_gray_image(file, 1, 1, {1.0f});
  copvk::io::write_gray_image(file, 2, 1, {2.0f, 3.0f});
  CHECK(copvk::io::read_image(file).pixels == std::vector<float>{2.0f, 3.0f});
  CHECK(dir.entries().size() == 1);
}

TEST_CASE("Images: errors name the file", "[io]") {
  TempDir dir;
  SECTION("unsupported extension") {
    const fs::path file = dir / "mask.bmp";
    CHECK_THAT(error_message([&] { copvk::io::write_gray_image(file, 1, 1, {0.0f}); }),
               Contains(file.string()) && Contains(".png, .exr, .tif or .tiff"));
    CHECK(dir.entries().empty());
  }
  SECTION("wrong value count") {
    const fs::path file = dir / "mask.png";
    CHECK_THAT(error_message([&] { copvk::io::write_gray_image(file, 2, 2, {0.0f}); }),
               Contains(file.string()) && Contains("expected 4"));
  }
  SECTION("missing directory") {
    const fs::path file = dir / "no" / "such" / "mask.png";
    CHECK_THAT(error_message([&] { copvk::io::write_gray_image(file, 1, 1, {0.0f}); }),
               Contains(file.string()));
    CHECK(dir.entries().empty());
  }
  SECTION("reading a missing file") {
    const fs::path file = dir / "absent.png";
    CHECK_THAT(error_message([&] { copvk::io::read_image(file); }),
               Contains(file.string()) && Contains("not found"));
  }
  SECTION("reading a file that is not an image") {
    const fs::path file = dir.write("fake.png", "this is text");
    CHECK_THAT(error_message([&] { copvk::io::read_image(file); }), Contains(file.string()));
  }
}

TEST_CASE("Images: JPEG, PNG, TIFF and OpenEXR told by their first bytes, nothing else decoded",
          "[io][hostile]") {
  TempDir dir;
  // Written by OpenImageIO itself, as a user's tool would.
  const auto write = [&](const std::string& name) {
    const fs::path file = dir / name;
    auto out = OIIO::ImageOutput::create(file.string());
    REQUIRE(out);
    std::vector<unsigned char> pixels(16 * 8 * 3);
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = (i % 3 == 0) ? 200 : 0;
    REQUIRE(out->open(file.string(), OIIO::ImageSpec(16, 8, 3, OIIO::TypeDesc::UINT8)));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
    out->close();
    return file;
  };
  const auto frame = copvk::io::read_image(write("frame.jpg"), copvk::io::ImageSize{16, 8});
  CHECK(frame.channels == 3);
  CHECK(frame.pixels[0] == Approx(200 / 255.0).margin(0.03));  // lossy
  // A JPEG named .png is still read as the JPEG it is.
  fs::copy_file(dir / "frame.jpg", dir / "named.png");
  CHECK(copvk::io::read_image(dir / "named.png").width == 16);
  // A BMP or a camera-raw file never reaches a decoder, whatever it is named.
  const fs::path bmp = write("mask.bmp");
  fs::copy_file(bmp, dir / "mask-bmp.png");
  for (const fs::path& file : {bmp, dir / "mask-bmp.png"})
    CHECK_THAT(
        error_message([&] { copvk::io::read_image(file); }),
        Contains(file.string()) &&
            Contains("is not a PNG, JPEG, TIFF or OpenEXR image (judged by its first bytes)"));
}

TEST_CASE("Atomic text files", "[io]") {
  TempDir dir;
  const fs::path file = dir / "result.json";
  copvk::io::write_text_file_atomic(file, "first");
  copvk::io::write_text_file_atomic(file, "{\"second\": true}\n");
  CHECK(read_file(file) == "{\"second\": true}\n");
  CHECK(dir.entries() == std::vector<std::string>{"result.json"});

  const fs::path nowhere = dir / "missing_dir" / "result.json";
  CHECK_THAT(error_message([&] { copvk::io::write_text_file_atomic(nowhere, "x"); }),
             Contains(nowhere.string()));
}
