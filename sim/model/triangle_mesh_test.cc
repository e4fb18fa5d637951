// Triangle meshes through assimp: a known cube, scaling (mirroring keeps triangles facing out),
// and files that cannot be used.
#include "sim/model/triangle_mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {
namespace {

const std::string kMeshDir = std::string(BUNNYSIM_SOURCE_DIR) + "/tests/data/urdf/meshes";

// Every triangle of a mesh around the origin faces away from it: (b − a) × (c − a) · centroid > 0,
// and its vertex normals agree with that face.
void expect_outward(const TriangleMesh& mesh) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3f a = mesh.vertices_m[mesh.indices[3 * t]];
    const Eigen::Vector3f b = mesh.vertices_m[mesh.indices[3 * t + 1]];
    const Eigen::Vector3f c = mesh.vertices_m[mesh.indices[3 * t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const Eigen::Vector3f centroid = (a + b + c) / 3.0f;
    EXPECT_GT(n.dot(centroid), 0.0f) << "triangle " << t;
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(mesh.normals[mesh.indices[3 * t + k]].dot(n.normalized()), 0.99f)
          << "triangle " << t;
    }
  }
}

TEST(TriangleMeshTest, LoadsTheUnitCube) {
  const TriangleMesh mesh = load_triangle_mesh(kMeshDir + "/unit_cube.stl");
  // 6 faces × 2 triangles; flat faces keep their own normals, so 6 × 4 corners after joining.
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.vertices_m.size(), 24u);
  ASSERT_EQ(mesh.normals.size(), mesh.vertices_m.size());
  for (const Eigen::Vector3f& n : mesh.normals) {
    EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
  }
  for (const std::uint32_t i : mesh.indices) {
    EXPECT_LT(i, mesh.vertices_m.size());
  }
  const Eigen::AlignedBox3d box = mesh.bounds_m();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-0.5, -0.5, -0.5)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE(mesh.colors_rgba.empty());  // an STL carries no colour
  expect_outward(mesh);
}

TEST(TriangleMeshTest, ScaleMultipliesVerticesAndMirroringKeepsTrianglesOutward) {
  const TriangleMesh mesh =
      load_triangle_mesh(kMeshDir + "/unit_cube.stl", Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(mesh.bounds_m().max().isApprox(Eigen::Vector3d(0.05, 0.1, 0.15), 1e-6));
  expect_outward(mesh);
  const TriangleMesh mirrored = scale_triangle_mesh(mesh, Eigen::Vector3d(-1, 1, 1));
  EXPECT_TRUE(mirrored.bounds_m().max().isApprox(Eigen::Vector3d(0.05, 0.1, 0.15), 1e-6));
  expect_outward(mirrored);
}

class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("bunnysim_mesh_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
    std::string file = (path_ / name).string();
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

void expect_mesh_error(const std::string& path, const std::string& phrase) {
  try {
    (void)load_triangle_mesh(path);
    FAIL() << path << " loaded";
  } catch (const SimError& e) {
    EXPECT_EQ(e.context().file, path);
    EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}

TEST(TriangleMeshTest, UnusableFilesAreNamed) {
  expect_mesh_error(kMeshDir + "/no_such_mesh.stl", "mesh file not found");
  expect_mesh_error(kMeshDir + "/garbage.stl", "cannot read mesh: ");
  const TempDir dir;
  // Vertices but no faces: assimp's validation refuses it.
  expect_mesh_error(dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "cannot read mesh: ");
  // Only a polyline: readable, yet no triangle to collide with or draw.
  expect_mesh_error(dir.write("line.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n"), "no triangles");
}

/// A binary STL of one triangle (a, b, c), normal +z.
std::string binary_stl(const std::array<std::array<float, 3>, 3>& corners) {
  std::string stl(80, '\0');
  const auto put = [&stl](const auto& value) {
    stl.append(reinterpret_cast<const char*>(&value), sizeof value);
  };
  put(std::uint32_t{1});
  put(std::array<float, 3>{0.0f, 0.0f, 1.0f});
  for (const auto& corner : corners)
    put(corner);
  put(std::uint16_t{0});
  return stl;
}

// A fuzzed mesh with a NaN or infinite coordinate: refused at load, before the renderer or ODE
// (whose collision with such a mesh aborts the process) sees it.
TEST(TriangleMeshTest, NonFiniteVerticesAreRefused) {
  const TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  expect_mesh_error(dir.write("nan.stl", binary_stl({{{nan, 0, 0}, {1, 0, 0}, {0, 1, 0}}})),
                    "mesh has a vertex that is not finite (nan, 0, 0)");
  expect_mesh_error(dir.write("inf.stl", binary_stl({{{0, 0, 0}, {1, 0, 0}, {0, inf, 0}}})),
                    "mesh has a vertex that is not finite (0, inf, 0)");
  EXPECT_EQ(load_triangle_mesh(dir.write("ok.stl", binary_stl({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}})))
                .triangle_count(),
            1u);
}

TEST(TriangleMeshTest, ObjMaterialColourBecomesVertexColour) {
  const TempDir dir;
  (void)dir.write("red.mtl", "newmtl red\nKd 1 0 0\n");
  const std::string obj =
      dir.write("triangle.obj", "mtllib red.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const TriangleMesh mesh = load_triangle_mesh(obj);
  ASSERT_EQ(mesh.triangle_count(), 1u);
  ASSERT_EQ(mesh.colors_rgba.size(), mesh.vertices_m.size());
  EXPECT_TRUE(mesh.colors_rgba[0].isApprox(Eigen::Vector4f(1, 0, 0, 1)));
}

}  // namespace
}  // namespace bunnysim
