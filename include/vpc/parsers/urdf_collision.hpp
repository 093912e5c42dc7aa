/// @file
/// @brief The collision geometry of a URDF chain: which links move with the chain (and which body
/// of it moves each), and each link's `<collision>` shapes, read with urdfdom; mesh files through
/// parsers/mesh_file.hpp. tinyxml2 reads the same text for what urdfdom lets through: joints that
/// do not form a tree, and `<collision>` elements it drops.
///
/// parse_urdf_chain_file() and parse_urdf_chain_string() (parsers/urdf.hpp) call these to
/// fill ChainDescription::links; a user calls read_link_collision() only to read the shapes of a
/// urdfdom model of their own.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/parsers/file_read.hpp>
#include <vpc/parsers/mesh_file.hpp>

namespace vpc {

namespace detail {

VPC_INLINE Pose to_pose(const urdf::Pose& p);

/// The message of a vpc::Error without its "[vpc] where: " prefix, to wrap it in a context.
VPC_INLINE std::string without_vpc_prefix(const std::string& what);

/// Meshes already read while reading one URDF, by file and scale: a file that several links
/// name is read once and shared.
using MeshCache = std::map<std::string, std::shared_ptr<const TriangleMesh>>;

/// Throws ModelError "<in>: <what> = <value>; expected a finite value > 0 m" unless value is so.
VPC_INLINE void check_dimension(const std::string& in, const char* what, double value);

}  // namespace detail

/// @brief The `<collision>` shapes of one URDF link, in file order, in the link's frame.
/// @param[in] link      the urdfdom link.
/// @param[in] source    the URDF's name, for messages.
/// @param[in] base_dir  folder of relative mesh names (see resolve_resource()).
/// @param[in] packages  package folders for `package://` mesh names.
/// @param[in,out] cache meshes read so far, shared by the calls for one URDF (a file named by
///                      several links is read once); nullptr: none shared.
/// @return one CollisionShape per `<collision>`: a box's half extents (the URDF gives full
///         sizes), a cylinder's radius and length (along its z axis), a sphere's radius, or a
///         mesh read with read_mesh_file() and the URDF's `scale`; each with its `<origin>`.
/// @throws vpc::ModelError naming the URDF, the link and the element (its index from 1 and its
///         kind) for a dimension that is not finite and > 0, a non-finite origin, or a mesh that
///         cannot be resolved or read (the reason of resolve_resource() or read_mesh_file()).
VPC_INLINE std::vector<CollisionShape> read_link_collision(const urdf::Link& link,
                                                           const std::string& source,
                                                           const std::string& base_dir,
                                                           const PackageMap& packages,
                                                           detail::MeshCache* cache = nullptr);

namespace detail {

/// @brief A URDF text as tinyxml2 reads it, for what urdfdom does not check.
///
/// urdfdom accepts joints that form a cycle (a link its own ancestor), which sends a walk up the
/// tree into an endless loop and leaks the model, and a link that is the child of two joints. It
/// also drops a `<collision>` it cannot read (a number that does not parse, a `<geometry>` without
/// a shape) and still returns the model, printing the reason on the console: a link would silently
/// lose a shape. vpc reads the joints and counts the `<collision>` elements itself, and refuses
/// such a file.
class UrdfXml {
 public:
  /// @throws vpc::ModelError naming the source if the XML does not parse, a link is the child of
  ///         two joints or of itself, or the joints form a cycle.
  UrdfXml(const std::string& xml, const std::string& source);

  /// @throws vpc::ModelError naming the link and the line of the first `<collision>` urdfdom
  ///         does not read, if urdfdom's link holds fewer shapes than the file.
  void check_collisions(const urdf::Link& link) const;

 private:
  std::string source_;
  tinyxml2::XMLDocument doc_;
  std::map<std::string, std::vector<const tinyxml2::XMLElement*>> collisions_;
};

/// Where ChainDescription::links reads the shapes from; collision = false lists the links only.
struct CollisionSource {
  bool collision = true;
  std::string base_dir;
  const PackageMap* packages = nullptr;
  const UrdfXml* xml = nullptr;  ///< the URDF as tinyxml2 reads it, to check urdfdom dropped none.
};

/// @brief The links that move with the chain `path` (its joints, base to tip) or with its base:
/// base_link and each link of the chain, each followed by the links hanging from it through
/// fixed joints only (depth first). A link reached through a variable joint off the chain is
/// left out, with everything below it.
/// @throws vpc::ModelError as read_link_collision(), and for a broken link tree.
VPC_INLINE std::vector<LinkCollision> chain_links(
    const urdf::ModelInterface& model,
    const std::string& source,
    const std::string& base_link,
    const std::vector<urdf::JointConstSharedPtr>& path,
    const CollisionSource& from);

}  // namespace detail
}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/parsers/urdf_collision.hxx>
#endif
