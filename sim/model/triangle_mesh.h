// Triangle meshes read from files (STL, OBJ, COLLADA, ... through assimp), for mesh collision
// (physics) and drawing (render). Vertices are in metres in the mesh file's frame, already
// multiplied by the scale they were loaded with.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bunnysim {

/// An indexed triangle list: every three entries of `indices` are one triangle, counter-clockwise
/// seen from outside (the side its normals point to).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;  ///< vertex positions, m
  std::vector<Eigen::Vector3f> normals;     ///< unit normal per vertex (same size as vertices_m)
  std::vector<std::uint32_t> indices;       ///< 3 per triangle, into vertices_m
  /// Colour per vertex (rgba, 0..1) when the file gives one: its vertex colours, or else the
  /// diffuse colour of each sub-mesh's material. Empty when the file gives no colour at all (then
  /// the URDF material colour applies); sub-meshes without a colour get 0.7 grey.
  std::vector<Eigen::Vector4f> colors_rgba;

  [[nodiscard]] std::size_t triangle_count() const { return indices.size() / 3; }
  /// Axis-aligned bounds of the vertices (empty box when there are none).
  [[nodiscard]] Eigen::AlignedBox3d bounds_m() const;
};

/// Reads every triangle of the mesh file at `path` (all sub-meshes, node transforms applied),
/// multiplying vertex positions by `scale` (a negative product flips the winding, so the
/// triangles still face outwards). Throws SimError naming the file when it is missing, when assimp
/// cannot read it (with assimp's reason), when a vertex is not finite or when it holds no
/// triangles.
TriangleMesh load_triangle_mesh(const std::string& path,
                                const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// `mesh` with its vertices multiplied by `scale` (normals and winding adjusted accordingly).
TriangleMesh scale_triangle_mesh(const TriangleMesh& mesh, const Eigen::Vector3d& scale);

}  // namespace bunnysim
