/// @file
/// @brief The definitions of <vpc/parsers/mesh_file.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/parsers/mesh_file.hpp>

namespace vpc::detail {

VPC_INLINE size_t BytesIOStream::Read(void* buffer, size_t size, size_t count) {
  if (size == 0 || buffer == nullptr) return 0;
  const size_t n = std::min(count, (bytes_.size() - pos_) / size);
  std::memcpy(buffer, bytes_.data() + pos_, n * size);
  pos_ += n * size;
  return n;
}

VPC_INLINE aiReturn BytesIOStream::Seek(size_t offset, aiOrigin origin) {
  size_t base = 0;
  if (origin == aiOrigin_CUR) base = pos_;
  if (origin == aiOrigin_END) base = bytes_.size();
  if (offset > bytes_.size() - base) return AI_FAILURE;
  pos_ = base + offset;
  return AI_SUCCESS;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE std::string resolve_resource(const std::string& filename,
                                        const std::string& base_dir,
                                        const PackageMap& packages) {
  const char* where = "resolve_resource";
  const std::string in = "mesh file name '" + filename + "'";
  const std::string forms =
      "expected a path (relative to the URDF's folder, or absolute), file:///absolute/path or "
      "package://NAME/path";
  if (filename.empty()) detail::raise<ModelError>(where, "empty mesh file name; " + forms);
  const std::size_t colon = filename.find("://");
  if (colon != std::string::npos) {
    const std::string scheme = filename.substr(0, colon);
    const std::string rest = filename.substr(colon + 3);
    if (scheme == "file") {
      if (rest.empty() || rest.front() != '/') {
        detail::raise<ModelError>(where, in +
                                             ": a file:// URI needs an absolute path (three "
                                             "slashes: file:///path); " +
                                             forms);
      }
      return rest;
    }
    if (scheme == "package") {
      const std::size_t slash = rest.find('/');
      const std::string name = rest.substr(0, slash);
      if (name.empty() || slash == std::string::npos || slash + 1 == rest.size()) {
        detail::raise<ModelError>(where, in + ": no package name or no path in it; " + forms);
      }
      const auto it = packages.find(name);
      if (it == packages.end()) {
        std::string known;
        for (const auto& p : packages) known += (known.empty() ? "'" : ", '") + p.first + "'";
        detail::raise<ModelError>(
            where, in + ": package '" + name + "' is not in the package map (" +
                       (known.empty() ? std::string("the map is empty") : "it has " + known) +
                       "); expected the package's folder in the map (UrdfOptions::packages)");
      }
      if (it->second.empty()) {
        detail::raise<ModelError>(where, in + ": package '" + name +
                                             "' maps to an empty folder name; expected its folder");
      }
      // Joined as text: a path operator/ would let "package://p//abs" escape to "/abs".
      return it->second + "/" + rest.substr(slash + 1);
    }
    detail::raise<ModelError>(where,
                              in + ": URI scheme '" + scheme + "://' is not supported; " + forms);
  }
  if (filename.front() == '/') return filename;
  if (base_dir.empty()) {
    detail::raise<ModelError>(
        where, in + " is relative and no base folder is known (a URDF given as a string); "
                    "expected UrdfOptions::base_dir, the folder the URDF's mesh names are relative "
                    "to, or an absolute or package:// name");
  }
  return (std::filesystem::path(base_dir) / filename).string();
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE bool has_faces(const aiScene& scene) {
  if (scene.mMeshes == nullptr) return false;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh* mesh = scene.mMeshes[i];
    if (mesh == nullptr || mesh->mFaces == nullptr || mesh->mVertices == nullptr) continue;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices >= 3) return true;
    }
  }
  return false;
}

VPC_INLINE std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

VPC_INLINE std::vector<Vec3> scene_corners(const aiScene& scene,
                                           const Vec3& scale,
                                           const std::string& in) {
  const char* where = "read_mesh_file";
  std::vector<Vec3> corners;
  if (scene.mRootNode == nullptr) return corners;
  const auto to_eigen = [](const aiMatrix4x4& m) {
    Eigen::Matrix4d T;
    T << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
        m.d4;
    return T;
  };
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack{
      {scene.mRootNode, to_eigen(scene.mRootNode->mTransformation)}};
  std::size_t triangles = 0;
  while (!stack.empty()) {
    const aiNode* node = stack.back().first;
    const Eigen::Matrix4d T = stack.back().second;
    stack.pop_back();
    const std::string at = in + ", node '" + node->mName.C_Str() + "'";
    if (!T.allFinite() || !(T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).isZero(1e-6)) {
      raise<ModelError>(where, at + ": its transform is not a finite affine map; expected a "
                                    "finite rigid (or scaled) transform");
    }
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes == nullptr || node->mMeshes[i] >= scene.mNumMeshes) {
        raise<ModelError>(where, at + ": refers to a mesh the file does not hold");
      }
      const aiMesh& mesh = *scene.mMeshes[node->mMeshes[i]];
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines bound no volume
        if (++triangles > kMaxMeshTriangles) {
          raise<ModelError>(where, in + ": more than " + std::to_string(kMaxMeshTriangles) +
                                       " triangles (counting each node's instance); expected "
                                       "at most that many (vpc's bound)");
        }
        for (unsigned k = 0; k < 3; ++k) {
          const unsigned v = face.mIndices[k];
          if (v >= mesh.mNumVertices) {
            raise<ModelError>(where, at + ": a face refers to vertex " + std::to_string(v) +
                                         " of a mesh of " + std::to_string(mesh.mNumVertices));
          }
          const aiVector3D& a = mesh.mVertices[v];
          const Vec3 p = (T.topLeftCorner<3, 3>() * Vec3(a.x, a.y, a.z) + T.block<3, 1>(0, 3))
                             .cwiseProduct(scale);
          if (!p.allFinite()) {
            raise<ModelError>(where, at + ": vertex " + std::to_string(v) + " = " +
                                         vector_text(Vec3(a.x, a.y, a.z)) + " is " +
                                         vector_text(p) +
                                         " m once transformed and scaled; expected finite "
                                         "coordinates");
          }
          corners.push_back(p);
        }
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      if (node->mChildren == nullptr || node->mChildren[c] == nullptr) continue;
      stack.emplace_back(node->mChildren[c], T * to_eigen(node->mChildren[c]->mTransformation));
    }
  }
  return corners;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE TriangleMesh read_mesh_file(const std::string& path, const Vec3& scale) {
  const char* where = "read_mesh_file";
  const std::string in = "mesh file '" + path + "'";
  if (!scale.allFinite() || !(scale.array() > 0.0).all()) {
    detail::raise<ModelError>(where, in + ": scale = " + detail::vector_text(scale) +
                                         "; expected finite factors > 0 (the URDF <mesh scale>)");
  }
  const std::string ext = detail::lower_extension(path);
  const char* format = ext == ".stl"   ? "STL (binary or ASCII)"
                       : ext == ".obj" ? "Wavefront OBJ"
                       : ext == ".dae" ? "COLLADA"
                                       : nullptr;
  if (format == nullptr) {
    detail::raise<ModelError>(where, in + ": unknown mesh format (extension '" + ext +
                                         "'); expected a .stl, .obj or .dae file");
  }
  const std::string bytes = detail::read_file_bounded(path, where, "mesh file", kMaxMeshFileBytes);
  if (bytes.empty()) {
    detail::raise<ModelError>(where,
                              in + ": the file is empty (0 bytes); expected a " + format + " file");
  }

  if (ext == ".dae") detail::check_collada(bytes, in);

  Assimp::Importer importer;
  importer.SetIOHandler(new detail::OneFileIOSystem(path, bytes));  // the importer owns it
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Read without post-processing first, to tell a file without any face from a broken one:
  // assimp's validation reports both alike.
  const aiScene* scene = importer.ReadFile(path, 0u);
  if (scene != nullptr && !detail::has_faces(*scene)) {
    detail::raise<ModelError>(where, in + ": no triangles (the file holds no mesh, or only points "
                                          "and lines); expected a closed triangle mesh");
  }
  if (scene != nullptr) {
    scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                         aiProcess_JoinIdenticalVertices);
  }
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.size() > 300) why = why.substr(0, 300) + "...";
    for (char& c : why) c = std::iscntrl(static_cast<unsigned char>(c)) ? ' ' : c;
    detail::raise<ModelError>(where, in + ": not a valid " + format + " file (assimp: " + why +
                                         "); expected a well-formed " + format + " file");
  }
  return detail::weld_triangles(path, detail::scene_corners(*scene, scale, in));
}

}  // namespace vpc
