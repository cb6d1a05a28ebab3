// Hostile mesh files (issue 16, items 2-5): each of these once read outside the model's folder,
// blocked, crashed or took gigabytes; each must now be refused with an InputError that names the
// file and the reason, in bounded time and memory. Every case is a regression input: it failed on
// the code before the confined file access and the pre-checks of mesh_io.cpp.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "capsule/common/error.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "simple_meshes.hpp"
#include "../support/run_program.hpp"

namespace fs = std::filesystem;
using capsule::InputError;
using capsule::geometry::read_mesh;
using Catch::Matchers::Contains;

namespace {

/// A scratch folder holding a model folder `model/` and, beside it, files the model must not reach.
class HostileDir {
 public:
  HostileDir() { fs::create_directories(scratch_ / "model"); }
  fs::path model(const std::string& name) const { return scratch_ / "model" / name; }
  fs::path outside(const std::string& name) const { return scratch_ / name; }

 private:
  capsule::test::ScratchDir scratch_{"hostile"};
};

void write_bytes(const fs::path& path, const std::string& bytes) { capsule::test::write_file(path, bytes); }

template <typename T>
void append(std::string& s, T value) {
  s.append(reinterpret_cast<const char*>(&value), sizeof value);
}

/// The unit tetrahedron as a glTF buffer: float32 positions, then uint16 indices (72 bytes).
std::string tetra_buffer() {
  const capsule::geometry::Mesh tetra = capsule::test::tetrahedron();
  std::string b;
  for (const auto& v : tetra.vertices_B)
    for (int k = 0; k < 3; ++k) append(b, static_cast<float>(v[k]));
  for (const auto& t : tetra.triangles)
    for (std::uint32_t i : t) append(b, static_cast<std::uint16_t>(i));
  return b;
}

/// A valid glTF of the tetrahedron whose buffer is at `uri` (relative to the .gltf), with
/// `nodes` as the node array and `extra` spliced into the top-level object.
std::string tetra_gltf(const std::string& uri, const std::string& nodes = R"([{"mesh": 0}])",
                       const std::string& extra = "") {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": )" + nodes + R"(,
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"uri": ")" + uri + R"(", "byteLength": 72}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
               {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}])" + extra + "}";
}

const char* kTetraObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

}  // namespace

TEST_CASE("mesh_io hostile: the confinement lets a model read what lies in its own folder") {
  HostileDir dir;
  fs::create_directories(dir.model("sub"));
  write_bytes(dir.model("sub/tetra.bin"), tetra_buffer());
  write_bytes(dir.model("tetra.gltf"), tetra_gltf("sub/tetra.bin"));
  CHECK(read_mesh(dir.model("tetra.gltf")).num_triangles() == 4);
  // A material library beside the OBJ is allowed; one that is missing is no error (assimp
  // falls back to its default material, and capsule uses none).
  write_bytes(dir.model("mat.mtl"), "newmtl a\nKd 1 1 1\n");
  write_bytes(dir.model("with_mtl.obj"), std::string("mtllib mat.mtl\nmtllib missing.mtl\nusemtl a\n") + kTetraObj);
  CHECK(read_mesh(dir.model("with_mtl.obj")).num_triangles() == 4);
}

TEST_CASE("mesh_io hostile: files outside the model's folder are not read") {
  HostileDir dir;
  write_bytes(dir.outside("secret.bin"), tetra_buffer());
  SECTION("a glTF buffer URI with ../") {
    write_bytes(dir.model("up.gltf"), tetra_gltf("../secret.bin"));
    CHECK_THROWS_WITH(read_mesh(dir.model("up.gltf")), Contains("up.gltf") && Contains("outside the model's folder"));
  }
  SECTION("a symbolic link in the folder that points out of it") {
    fs::create_symlink(dir.outside("secret.bin"), dir.model("link.bin"));
    write_bytes(dir.model("link.gltf"), tetra_gltf("link.bin"));
    CHECK_THROWS_WITH(read_mesh(dir.model("link.gltf")), Contains("link.gltf") && Contains("outside the model's folder"));
  }
  SECTION("an OBJ material library ../secret.mtl") {
    write_bytes(dir.outside("secret.mtl"), "newmtl a\nKd 1 1 1\n");
    write_bytes(dir.model("up.obj"), std::string("mtllib ../secret.mtl\n") + kTetraObj);
    CHECK_THROWS_WITH(read_mesh(dir.model("up.obj")), Contains("up.obj") && Contains("outside the model's folder"));
  }
}

TEST_CASE("mesh_io hostile: a FIFO named by the model is refused, not opened (no hang)") {
  HostileDir dir;
  REQUIRE(::mkfifo(dir.model("pipe").c_str(), 0600) == 0);
  SECTION("glTF buffer") {
    write_bytes(dir.model("fifo.gltf"), tetra_gltf("pipe"));
    CHECK_THROWS_WITH(read_mesh(dir.model("fifo.gltf")), Contains("fifo.gltf") && Contains("not a regular file"));
  }
  SECTION("OBJ mtllib") {
    write_bytes(dir.model("fifo.obj"), std::string("mtllib pipe\n") + kTetraObj);
    CHECK_THROWS_WITH(read_mesh(dir.model("fifo.obj")), Contains("fifo.obj") && Contains("not a regular file"));
  }
}

TEST_CASE("mesh_io hostile: deep glTF nesting is refused before assimp recurses into it") {
  HostileDir dir;
  write_bytes(dir.model("tetra.bin"), tetra_buffer());
  SECTION("a node chain 20,000 deep (assimp's recursion overflowed the stack)") {
    std::string nodes = "[";
    constexpr int kChain = 20000;
    for (int i = 0; i < kChain; ++i) {
      if (i > 0) nodes += ",";
      nodes += i + 1 < kChain ? "{\"children\": [" + std::to_string(i + 1) + "]}" : "{\"mesh\": 0}";
    }
    nodes += "]";
    write_bytes(dir.model("chain.gltf"), tetra_gltf("tetra.bin", nodes));
    CHECK_THROWS_WITH(read_mesh(dir.model("chain.gltf")), Contains("chain.gltf") && Contains("node hierarchy deeper than"));
  }
  SECTION("JSON nested 200,000 deep") {
    constexpr int kDepth = 200000;
    const std::string extra = R"(, "extras": )" + std::string(kDepth, '[') + std::string(kDepth, ']');
    write_bytes(dir.model("nested.gltf"), tetra_gltf("tetra.bin", R"([{"mesh": 0}])", extra));
    CHECK_THROWS_WITH(read_mesh(dir.model("nested.gltf")), Contains("nested.gltf") && Contains("nested deeper than"));
  }
}

TEST_CASE("mesh_io hostile: a GLB chunk longer than the file is refused before anything is allocated") {
  HostileDir dir;
  // 52 bytes: the header says 52 (the whole file), the JSON chunk says 0xFFFFFFF0 bytes.
  std::string glb = "glTF";
  append(glb, std::uint32_t{2});
  append(glb, std::uint32_t{52});
  append(glb, std::uint32_t{0xFFFFFFF0u});
  glb += "JSON";
  glb += std::string(52 - glb.size(), ' ');
  write_bytes(dir.model("huge_chunk.glb"), glb);
  CHECK_THROWS_WITH(read_mesh(dir.model("huge_chunk.glb")), Contains("huge_chunk.glb") && Contains("JSON chunk says 4294967280 bytes"));
}

TEST_CASE("mesh_io hostile: a PLY element without properties is refused (its count is not looped over)") {
  HostileDir dir;
  // 301 bytes in the issue's report; the count alone made the pre-check loop 1e18 times.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement pad 1000000000000000000\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  for (int i = 0; i < 9; ++i) append(ply, static_cast<float>(i % 4 == 0 ? 1 : 0));
  ply += '\3';
  for (int i = 0; i < 3; ++i) append(ply, std::int32_t{i});
  write_bytes(dir.model("pad.ply"), ply);
  CHECK_THROWS_WITH(read_mesh(dir.model("pad.ply")), Contains("pad.ply") && Contains("'pad' has no properties"));
}

TEST_CASE("mesh_io hostile: an OBJ with more material switches than the stated bound is refused") {
  HostileDir dir;
  // 60,000 `usemtl` lines once took 2.1 GB (assimp makes a mesh record per switch).
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  for (int i = 0; i < 60000; ++i) obj += "usemtl m" + std::to_string(i % 2) + "\nf 1 3 2\n";
  write_bytes(dir.model("switches.obj"), obj);
  CHECK_THROWS_WITH(read_mesh(dir.model("switches.obj")), Contains("switches.obj") && Contains("usemtl"));
}

TEST_CASE("mesh_io hostile: a write that fails leaves the earlier file and reports it") {
  // /dev/full fails every write with ENOSPC, as a full file system does. Reached through a
  // link named like a mesh file, it is written in place (a device is never renamed over),
  // and the failure must surface: assimp's own file output had reported success.
  HostileDir dir;
  const capsule::geometry::Mesh tetra = capsule::test::tetrahedron();
  for (const char* name : {"full.stl", "full.obj", "full.ply", "full.glb"}) {
    CAPTURE(name);
    const fs::path link = dir.model(name);
    fs::create_symlink("/dev/full", link);
    CHECK_THROWS_WITH(capsule::geometry::write_mesh(tetra, link), Contains(name) && Contains("write failed"));
    CHECK(fs::is_symlink(fs::symlink_status(link)));  // the link still names the device
    CHECK(fs::is_character_file(fs::status(link)));
  }
}

TEST_CASE("mesh_io hostile: an output path that is a device is written in place, not replaced") {
  HostileDir dir;
  const fs::path link = dir.model("null.stl");
  fs::create_symlink("/dev/null", link);
  capsule::geometry::write_mesh(capsule::test::tetrahedron(), link);
  CHECK(fs::is_character_file(fs::status("/dev/null")));
  CHECK(fs::is_symlink(fs::symlink_status(link)));
  // Nothing was left beside it (no temporary).
  CHECK(std::distance(fs::directory_iterator(dir.model("")), fs::directory_iterator()) == 1);
}

TEST_CASE("mesh_io hostile: messages name the real fault") {
  HostileDir dir;
  SECTION("an ASCII STL with classic Mac (CR-only) line ends") {
    const std::string stl =
        "solid x\r facet normal 0 0 1\r  outer loop\r   vertex 0 0 0\r   vertex 1 0 0\r   vertex 0 1 0\r"
        "  endloop\r endfacet\rendsolid x\r";
    write_bytes(dir.model("cr.stl"), stl);
    CHECK_THROWS_WITH(read_mesh(dir.model("cr.stl")), Contains("cr.stl") && Contains("carriage return") &&
                                                           Contains("LF or CRLF"));
  }
  SECTION("a glTF node whose matrix is all zeros") {
    write_bytes(dir.model("tetra.bin"), tetra_buffer());
    write_bytes(dir.model("zero.gltf"), tetra_gltf("tetra.bin", R"([{"mesh": 0, "matrix": [0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0]}])"));
    CHECK_THROWS_WITH(read_mesh(dir.model("zero.gltf")), Contains("zero.gltf") && Contains("singular"));
  }
}

TEST_CASE("mesh_io hostile: glTF line loops and strips are refused before assimp reads them") {
  // tests/fuzz found a GLB whose line-loop primitive made assimp 5.2 read through a null pointer
  // (tests/fuzz/regressions/mesh_glb/); a line primitive carries no triangle in any case.
  HostileDir dir;
  write_bytes(dir.model("tetra.bin"), tetra_buffer());
  for (const char* mode : {"2", "3"}) {
    CAPTURE(mode);
    std::string g = tetra_gltf("tetra.bin");
    const std::string tri = R"("indices": 1})";
    g.replace(g.find(tri), tri.size(), std::string(R"("indices": 1, "mode": )") + mode + "}");
    write_bytes(dir.model("lines.gltf"), g);
    CHECK_THROWS_WITH(read_mesh(dir.model("lines.gltf")), Contains("lines.gltf") && Contains("line"));
  }
}
