// Tests of apps/io's OBJ reader and writer, on small files written here into a temporary
// directory.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "copvk/engine/error.h"
#include "io/triangle_mesh.h"
#include "support/files.h"
#include "support/mesh_vertex.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using copvk::io::TriangleMesh;
using copvk::test::error_message;
using copvk::test::TempDir;

namespace {

const char* kSquareVertices =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n"
    "v 0.5 1.5 0\n";

}  // namespace

TEST_CASE("OBJ: a single triangle", "[io]") {
  TempDir dir;
  const fs::path file = dir.write("tri.obj", "# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const TriangleMesh mesh = copvk::io::load_mesh(file);
  REQUIRE(mesh.vertex_count() == 3);
  REQUIRE(mesh.face_count() == 1);
  CHECK(mesh.faces == std::vector<std::uint32_t>{0, 1, 2});
  CHECK(copvk::test::vertex(mesh, 1) == std::vector<float>{1, 0, 0});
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
  CHECK(copvk::test::vertex(mesh, 2) == std::vector<float>{0, 1, 0});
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
