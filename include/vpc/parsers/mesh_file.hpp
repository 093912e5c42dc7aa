/// @file
/// @brief Mesh files of robot descriptions: resolving the names a URDF gives them
/// (resolve_resource()) and reading STL, OBJ and COLLADA files into a closed TriangleMesh
/// (read_mesh_file()) with assimp.
///
/// This is the only header of the library that includes assimp. Assimp reads some forty formats,
/// each a parser exposed to the file's bytes; vpc hands it only the three that robot descriptions
/// use, identified by the file's extension, and serves it the one file it was asked for (already
/// read, bounded in size): a file the mesh refers to (an OBJ's material library, a texture) is not
/// opened. A COLLADA file is checked with tinyxml2 before assimp reads it
/// (parsers/collada_check.hpp says why).
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/parsers/collada_check.hpp>
#include <vpc/parsers/file_read.hpp>
#include <vpc/parsers/mesh_weld.hpp>

namespace vpc {

/// Largest mesh file read_mesh_file() reads: 64 MiB.
inline constexpr std::uintmax_t kMaxMeshFileBytes = detail::kMaxModelFileBytes;
/// Most triangles read_mesh_file() takes from one file, over every mesh and node instance (a
/// binary STL of kMaxMeshFileBytes holds 1.3 million).
inline constexpr std::size_t kMaxMeshTriangles = std::size_t{1} << 21;

/// @brief The file a URDF's `<mesh filename>` names.
/// @param[in] filename  as the URDF writes it: a path relative to `base_dir`, an absolute path,
///                      `file:///abs/path`, or `package://NAME/rest` (`packages[NAME]/rest`).
/// @param[in] base_dir  folder of relative names (the URDF file's folder); may be empty when no
///                      name is relative.
/// @param[in] packages  package folders for `package://` names.
/// @return the path of the file (not checked to exist: read_mesh_file() does).
/// @throws vpc::ModelError naming `filename` if it is empty, has another URI scheme (http://,
///         model://), is a `package://` name without a package or a path, names a package the map
///         lacks (the message lists the map's packages), is a `file://` URI whose path is not
///         absolute, or is relative while base_dir is empty.
VPC_INLINE std::string resolve_resource(const std::string& filename,
                                        const std::string& base_dir,
                                        const PackageMap& packages);

namespace detail {

/// An assimp stream over bytes vpc read (read-only).
class BytesIOStream final : public Assimp::IOStream {
 public:
  explicit BytesIOStream(const std::string& bytes) : bytes_(bytes) {}
  size_t Read(void* buffer, size_t size, size_t count) override;
  size_t Write(const void*, size_t, size_t) override { return 0; }
  aiReturn Seek(size_t offset, aiOrigin origin) override;
  size_t Tell() const override { return pos_; }
  size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  const std::string& bytes_;
  size_t pos_ = 0;
};

/// An assimp file system that serves one file, already read, and no other.
class OneFileIOSystem final : public Assimp::IOSystem {
 public:
  OneFileIOSystem(std::string name, const std::string& bytes)
      : name_(std::move(name)), bytes_(bytes) {}
  using Assimp::IOSystem::Exists;
  using Assimp::IOSystem::Open;
  bool Exists(const char* file) const override { return file != nullptr && name_ == file; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!Exists(file) || mode == nullptr || mode[0] != 'r') return nullptr;
    return new BytesIOStream(bytes_);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

 private:
  std::string name_;
  const std::string& bytes_;
};

/// True if some mesh of the scene has a face of 3 or more corners (read before assimp validates
/// the scene: every pointer is checked).
VPC_INLINE bool has_faces(const aiScene& scene);

/// The lower-case extension of `path` (".stl"), or "".
VPC_INLINE std::string lower_extension(const std::string& path);

/// Every triangle of the scene, each node's meshes moved by the node's transform (accumulated
/// from the root) and then scaled: 3 corners per triangle, in metres.
VPC_INLINE std::vector<Vec3> scene_corners(const aiScene& scene,
                                           const Vec3& scale,
                                           const std::string& in);

}  // namespace detail

/// @brief Reads a closed triangle mesh from an STL (binary or ASCII), OBJ or COLLADA (.dae) file.
///
/// Every mesh of the file's scene is taken, each moved by its node's transform, and their
/// triangles form one mesh (points and lines are skipped). Coordinates are the file's own, as
/// the URDF convention has them: in the link's frame, in metres, times `scale`. STL and OBJ carry
/// no unit (metres). A COLLADA file's `<unit meter>` is applied (a file in millimetres comes out
/// in metres) and its `<up_axis>` is ignored: assimp would otherwise rotate a Z_UP file to Y_UP,
/// while ROS's tools (RViz, MoveIt) read the coordinates as written. Vertices closer than 1e-6 of
/// the mesh's size are merged and the triangles that merging flattens are dropped.
/// @param[in] path   the file (its extension, in any case, gives the format).
/// @param[in] scale  the URDF's `<mesh scale>`, per axis of the mesh frame; finite, > 0.
/// @return the mesh, with TriangleMesh's invariants (closed, finite, every vertex used).
/// @throws vpc::ModelError naming the file if it is missing or unreadable, larger than
///         kMaxMeshFileBytes (64 MiB), empty, of another extension, not of its extension's format
///         (assimp's reason, or for COLLADA the checks of detail::check_collada()), holds no
///         triangle or more than kMaxMeshTriangles, has a non-finite coordinate, or is not closed
///         (the message counts the edges that bound one triangle only, or more than two); or if
///         `scale` is not finite and > 0.
VPC_INLINE TriangleMesh read_mesh_file(const std::string& path, const Vec3& scale = Vec3::Ones());

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/parsers/mesh_file.hxx>
#endif
