/// @file
/// @brief Reads a serial kinematic chain from a URDF file or string with urdfdom: the joints
/// between a base link and a tip link, fixed joints folded into their neighbours.
///
/// This is the only header of the library that includes urdfdom. The result, ChainDescription, is
/// plain data (Eigen only); ArmModel (arm_kinematics.hpp) is built from it.
#pragma once

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <urdf_parser/urdf_parser.h>

#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>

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
  Pose last_T_tip = Pose::Identity();  ///< last joint frame (or base if no joint) to the tip link.
  /// Every link that moves with the chain or its base, with its collision shapes: the base link
  /// and the links fixed to it, each link of the chain, and the links fixed to those (a gripper,
  /// a camera housing, a tool), in chain order. Links reached through a variable joint off the
  /// chain (another arm, a finger) are not in it.
  std::vector<LinkCollision> links;
};

namespace detail {

inline Pose to_pose(const urdf::Pose& p) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return T;
}

inline std::string where_in(const std::string& source) { return "URDF '" + source + "'"; }

inline ChainDescription chain_from_model(const urdf::ModelInterface& model,
                                         const std::string& source,
                                         const std::string& base_link,
                                         const std::string& tip_link) {
  const char* where = "urdf_chain";
  const std::string in = where_in(source);
  if (!model.getLink(base_link)) {
    raise<ModelError>(where, in + ": base link '" + base_link +
                                 "' not found; expected the name of a <link> of the model "
                                 "(check its spelling)");
  }
  urdf::LinkConstSharedPtr link = model.getLink(tip_link);
  if (!link) {
    raise<ModelError>(where, in + ": tip link '" + tip_link +
                                 "' not found; expected the name of a <link> of the model "
                                 "(check its spelling)");
  }

  // Walk from the tip up to the base, collecting the joints on the way.
  std::vector<urdf::JointConstSharedPtr> path;
  while (link->name != base_link) {
    if (!link->parent_joint) {
      raise<ModelError>(where, in + ": tip link '" + tip_link + "' is not below base link '" +
                                   base_link + "' (reached root '" + link->name + "')");
    }
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
    if (!link) raise<ModelError>(where, in + ": broken parent link of '" + path.back()->name + "'");
  }

  ChainDescription chain;
  chain.source = source;
  chain.base_link = base_link;
  chain.tip_link = tip_link;
  Pose pending = Pose::Identity();  // fixed transforms since the last variable joint
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Joint& j = **it;
    const Pose origin = to_pose(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    if (j.mimic) {
      raise<ModelError>(where, in + ": joint '" + j.name +
                                   "' is a mimic joint, which vpc does not support; expected "
                                   "independent revolute, continuous or prismatic joints");
    }
    ChainJoint cj;
    cj.name = j.name;
    cj.parent_link = j.parent_link_name;
    cj.child_link = j.child_link_name;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
        cj.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        cj.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        cj.type = JointType::Prismatic;
        break;
      default:
        raise<ModelError>(where, in + ": joint '" + j.name +
                                     "' has an unsupported type (floating, planar or unknown); "
                                     "expected revolute, continuous, prismatic or fixed");
    }
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-12) || !axis.allFinite()) {
      raise<ModelError>(where, in + ": joint '" + j.name + "' has axis " + vector_text(axis) +
                                   "; expected a finite, non-zero direction (e.g. 0 0 1)");
    }
    cj.axis = axis.normalized();
    cj.parent_T_joint = pending * origin;
    pending = Pose::Identity();
    if (cj.type != JointType::Continuous) {
      if (!j.limits) {
        raise<ModelError>(where, in + ": joint '" + j.name +
                                     "' has no <limit>; expected one "
                                     "for a revolute or prismatic joint");
      }
      cj.lower = j.limits->lower;
      cj.upper = j.limits->upper;
      if (!(cj.lower <= cj.upper)) {
        std::ostringstream os;
        os << in << ": joint '" << j.name << "' has lower limit " << to_text(cj.lower)
           << " above its upper limit " << to_text(cj.upper)
           << "; expected lower <= upper (swap the two values in its <limit>)";
        raise<ModelError>(where, os.str());
      }
    }
    if (j.limits && j.limits->velocity > 0.0) cj.velocity_limit = j.limits->velocity;
    chain.joints.push_back(cj);
  }
  chain.last_T_tip = pending;
  return chain;
}

}  // namespace detail

/// @brief Reads the chain base_link -> tip_link of a URDF held in memory.
/// @param[in] xml          URDF text.
/// @param[in] base_link    name of the base link (results are expressed in its frame).
/// @param[in] tip_link     name of the tip link; must be a descendant of base_link.
/// @param[in] source_name  name used in error messages.
/// @throws vpc::ModelError if the XML does not parse, a link is absent, the tip is not below the
///         base, or a joint on the chain is not revolute, continuous, prismatic or fixed.
inline ChainDescription parse_urdf_chain_string(const std::string& xml,
                                                const std::string& base_link,
                                                const std::string& tip_link,
                                                const std::string& source_name = "<string>") {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) {
    detail::raise<ModelError>(
        "urdf_chain", detail::where_in(source_name) +
                          ": the XML does not parse as a URDF robot; expected a valid <robot> "
                          "description (urdfdom prints the reason on the console)");
  }
  return detail::chain_from_model(*model, source_name, base_link, tip_link);
}

/// @brief Reads the chain base_link -> tip_link of a URDF file.
/// @throws vpc::ModelError if the file cannot be read, and as parse_urdf_chain_string().
inline ChainDescription parse_urdf_chain_file(const std::string& path,
                                              const std::string& base_link,
                                              const std::string& tip_link) {
  std::ifstream file(path);
  if (!file) {
    detail::raise<ModelError>(
        "urdf_chain", detail::where_in(path) + ": cannot open the file (missing or unreadable)");
  }
  std::stringstream text;
  text << file.rdbuf();
  return parse_urdf_chain_string(text.str(), base_link, tip_link, path);
}

}  // namespace vpc
