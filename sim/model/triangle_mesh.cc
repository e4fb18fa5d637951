#include "sim/model/triangle_mesh.h"

#include <assimp/material.h>
#include <assimp/mesh.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

// Smooth normals are averaged only across edges flatter than this, so a box keeps sharp edges.
constexpr float kMaxSmoothingAngleDeg = 45.0f;
// Colour given to sub-meshes without one when another sub-mesh has a colour (URDF's default).
const Eigen::Vector4f kDefaultColor(0.7f, 0.7f, 0.7f, 1.0f);

SimError mesh_error(const std::string& path, const std::string& message) {
  ErrorContext context;
  context.file = path;
  return SimError(message, context);
}

// The diffuse colour of a material, when the file set one (assimp's stand-in material has none).
bool material_color(const aiScene& scene, unsigned int material_index, Eigen::Vector4f* rgba) {
  if (material_index >= scene.mNumMaterials) return false;
  const aiMaterial* material = scene.mMaterials[material_index];
  aiString name;
  if (material->Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
      std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) {
    return false;
  }
  aiColor4D color;
  if (material->Get(AI_MATKEY_COLOR_DIFFUSE, color) != AI_SUCCESS) return false;
  *rgba = Eigen::Vector4f(color.r, color.g, color.b, color.a);
  return true;
}

}  // namespace

Eigen::AlignedBox3d TriangleMesh::bounds_m() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& v : vertices_m) {
    box.extend(v.cast<double>());
  }
  return box;
}

TriangleMesh scale_triangle_mesh(const TriangleMesh& mesh, const Eigen::Vector3d& scale) {
  TriangleMesh out = mesh;
  const Eigen::Vector3f s = scale.cast<float>();
  for (Eigen::Vector3f& v : out.vertices_m) {
    v = v.cwiseProduct(s);
  }
  // Normals transform with the inverse transpose of the scale: n' ∝ S⁻¹ n.
  const Eigen::Vector3f s_inv = s.cwiseInverse();
  for (Eigen::Vector3f& n : out.normals) {
    const Eigen::Vector3f scaled = n.cwiseProduct(s_inv);
    const float norm = scaled.norm();
    if (norm > 0.0f) n = scaled / norm;
  }
  // A mirroring scale turns counter-clockwise triangles clockwise: swap two corners back.
  if (s.prod() < 0.0f) {
    for (std::size_t t = 0; t + 2 < out.indices.size(); t += 3) {
      std::swap(out.indices[t + 1], out.indices[t + 2]);
    }
  }
  return out;
}

TriangleMesh load_triangle_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw mesh_error(path, "mesh file not found (expected a readable mesh file)");
  }

  // Read through assimp: polygons triangulated, node transforms baked in, shared vertices joined;
  // sub-meshes are split by primitive type and those without triangles skipped below.
  Assimp::Importer importer;
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, kMaxSmoothingAngleDeg);
  const unsigned int flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                             aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                             aiProcess_SortByPType | aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 ||
      scene->mRootNode == nullptr) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "the file is incomplete";
    throw mesh_error(path, "cannot read mesh: " + reason);
  }

  // Gather the sub-meshes into one indexed list.
  TriangleMesh mesh;
  std::vector<Eigen::Vector4f> colors;
  bool any_color = false;
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* sub = scene->mMeshes[m];
    if ((sub->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const auto base = static_cast<std::uint32_t>(mesh.vertices_m.size());
    Eigen::Vector4f sub_color = kDefaultColor;
    const bool has_vertex_colors = sub->HasVertexColors(0);
    const bool has_material_color = material_color(*scene, sub->mMaterialIndex, &sub_color);
    any_color = any_color || has_vertex_colors || has_material_color;
    for (unsigned int v = 0; v < sub->mNumVertices; ++v) {
      const aiVector3D& p = sub->mVertices[v];
      // assimp reads "nan" and "1e999" as numbers; neither can be drawn or collided with.
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        char text[96];
        std::snprintf(text, sizeof text, "(%g, %g, %g)", p.x, p.y, p.z);
        throw mesh_error(path, std::string("mesh has a vertex that is not finite ") + text +
                                   " (expected finite coordinates)");
      }
      mesh.vertices_m.emplace_back(p.x, p.y, p.z);
      if (sub->HasNormals()) {
        const aiVector3D& n = sub->mNormals[v];
        mesh.normals.emplace_back(n.x, n.y, n.z);
      } else {
        mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
      }
      if (has_vertex_colors) {
        const aiColor4D& c = sub->mColors[0][v];
        colors.emplace_back(c.r, c.g, c.b, c.a);
      } else {
        colors.push_back(sub_color);
      }
    }
    for (unsigned int f = 0; f < sub->mNumFaces; ++f) {
      const aiFace& face = sub->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned int k = 0; k < 3; ++k) {
        mesh.indices.push_back(base + face.mIndices[k]);
      }
    }
  }
  if (mesh.indices.empty()) {
    throw mesh_error(path, "mesh has no triangles (expected a surface mesh)");
  }
  if (any_color) mesh.colors_rgba = std::move(colors);

  if (scale != Eigen::Vector3d::Ones()) return scale_triangle_mesh(mesh, scale);
  return mesh;
}

}  // namespace bunnysim
