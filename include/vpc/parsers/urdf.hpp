/// @file
/// @brief Reads a serial kinematic chain from a URDF file or string: the joints between a base
/// link and a tip link, fixed joints folded into their neighbours, and the collision shapes of
/// the links that move with it.
///
/// The declarations here are plain data (Eigen and the standard library). urdfdom, tinyxml2 and
/// assimp are included only by the definitions (urdf.hxx, through parsers/urdf_collision.hpp and
/// parsers/mesh_file.hpp): built with VPC_COMPILED, a file that includes this header or
/// kinematics/arm_kinematics.hpp sees none of them; header-only, the definitions and the
/// libraries come with the header. ArmModel (kinematics/arm_kinematics.hpp) is built from a
/// ChainDescription, and checks that its tip is a camera's optical frame
/// (kinematics/camera_axes.hpp).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/parsers/file_read.hpp>

namespace vpc {

/// Kind of a variable joint of a chain.
enum class JointType {
  Revolute,    ///< rotation about the axis, with position limits.
  Continuous,  ///< rotation about the axis, without position limits.
  Prismatic,   ///< translation along the axis, with position limits.
};

/// One variable joint of a chain, with the fixed joints before it folded in.
struct ChainJoint {
  std::string name;                        ///< URDF joint name.
  std::string parent_link;                 ///< URDF link this joint hangs from.
  std::string child_link;                  ///< URDF link moved by this joint.
  JointType type = JointType::Revolute;    ///< kind of motion.
  Pose parent_T_joint = Pose::Identity();  ///< previous joint frame (or base link) to this joint's
                                           ///< frame at q = 0; includes the folded fixed joints.
  Vec3 axis = Vec3::UnitZ();               ///< unit axis, in this joint's frame.
  double lower = -std::numeric_limits<double>::infinity();          ///< position limit (rad or m).
  double upper = std::numeric_limits<double>::infinity();           ///< position limit (rad or m).
  double velocity_limit = std::numeric_limits<double>::infinity();  ///< |q_dot| bound; inf if none.
};

/// A serial chain from base_link to tip_link, read from a URDF.
///
/// Invariant: joints are in chain order from the base; every axis is a unit vector; lower <= upper.
struct ChainDescription {
  std::string source;                  ///< file path, or "<string>" for a URDF given in memory.
  std::string base_link;               ///< frame all results are expressed in.
  std::string tip_link;                ///< end of the chain (for vpc: the camera optical frame).
  std::vector<ChainJoint> joints;      ///< the variable joints, base to tip.
  Pose last_T_tip = Pose::Identity();  ///< last joint frame (or base if no joint) to the tip
                                       ///< link (to its optical frame after CameraAxes::XForward).
  /// Every link that moves with the chain or its base, with its collision shapes: the base link
  /// and the links fixed to it, each link of the chain, and the links fixed to those (a gripper,
  /// a camera housing, a tool), in chain order. Links reached through a variable joint off the
  /// chain (another arm, a finger) are not in it. Each link's shapes are empty when it has no
  /// `<collision>`, or when the chain was read with UrdfOptions::collision = false.
  std::vector<LinkCollision> links;
};

/// @brief How the axes of a chain's tip link relate to its camera, whose frame vpc takes as an
/// optical frame (ROS REP 103 `*_optical_frame`): z forward along the optical axis, x right, y
/// down in the image.
enum class CameraAxes {
  Auto,      ///< the tip must be named as an optical frame (`*optical_frame`, `*_optical`), and is
             ///< used as is; any other name is refused (state Optical or XForward instead).
  Optical,   ///< the tip's z axis is the optical axis, x right, y down: used as is.
  XForward,  ///< the tip's x axis looks forward, z up (a ROS camera link, a tool frame): vpc
             ///< appends the fixed rotation to its optical frame, rpy = (-pi/2, 0, -pi/2).
};

/// @brief How a URDF is read. The defaults read the collision shapes, with no ROS package.
struct UrdfOptions {
  PackageMap packages;    ///< folders of the ROS packages `package://NAME/...` mesh names use.
  std::string base_dir;   ///< folder of relative mesh names; empty: the URDF file's folder (a
                          ///< URDF given as a string then accepts no relative mesh name).
  bool collision = true;  ///< read the `<collision>` shapes (false: kinematics only; `links`
                          ///< still lists the links, with empty shapes).
  CameraAxes camera_axes = CameraAxes::Auto;  ///< the tip's axes, for ArmModel::from_urdf_*
                                              ///< (the chain parsers read a chain to any link).
};

/// @brief Reads the chain base_link -> tip_link of a URDF held in memory, and the collision
/// shapes of the links that move with it (ChainDescription::links).
/// @param[in] xml          URDF text.
/// @param[in] base_link    name of the base link (results are expressed in its frame).
/// @param[in] tip_link     name of the tip link; must be a descendant of base_link.
/// @param[in] options      mesh folders and packages, whether to read the shapes (camera_axes is
///                         not used here: see apply_camera_axes()).
/// @param[in] source_name  name used in error messages.
/// @throws vpc::ModelError if the XML does not parse, the joints do not form a tree (a cycle, a
///         link with two parent joints), a link is absent, the tip is not below the base, a joint
///         on the chain is not revolute, continuous, prismatic or fixed, or a collision shape of a
///         listed link does not parse, is invalid or its mesh cannot be read
///         (read_link_collision()).
VPC_INLINE ChainDescription parse_urdf_chain_string(const std::string& xml,
                                                    const std::string& base_link,
                                                    const std::string& tip_link,
                                                    const UrdfOptions& options,
                                                    const std::string& source_name = "<string>");

/// @brief As the overload above, with the default UrdfOptions (shapes read, no package, no
/// base folder for relative mesh names).
inline ChainDescription parse_urdf_chain_string(const std::string& xml,
                                                const std::string& base_link,
                                                const std::string& tip_link,
                                                const std::string& source_name = "<string>") {
  return parse_urdf_chain_string(xml, base_link, tip_link, UrdfOptions{}, source_name);
}

/// @brief Reads the chain base_link -> tip_link of a URDF file; relative mesh names are relative
/// to the file's folder unless options.base_dir says otherwise.
/// @throws vpc::ModelError if the file cannot be read (missing, not a regular file, over 64 MiB),
///         and as parse_urdf_chain_string().
VPC_INLINE ChainDescription parse_urdf_chain_file(const std::string& path,
                                                  const std::string& base_link,
                                                  const std::string& tip_link,
                                                  const UrdfOptions& options = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/parsers/urdf.hxx>
#endif
