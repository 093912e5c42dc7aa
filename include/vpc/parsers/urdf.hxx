/// @file
/// @brief The definitions of <vpc/parsers/urdf.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <urdf_parser/urdf_parser.h>

#include <vpc/parsers/mesh_file.hpp>
#include <vpc/parsers/urdf.hpp>
#include <vpc/parsers/urdf_collision.hpp>

namespace vpc::detail {

/// The chain base_link -> tip_link of a urdfdom model, with the shapes `shapes` reads.
VPC_INLINE ChainDescription chain_from_model(const urdf::ModelInterface& model,
                                             const std::string& source,
                                             const std::string& base_link,
                                             const std::string& tip_link,
                                             const CollisionSource& shapes) {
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
    if (path.size() > model.links_.size()) {  // UrdfXml refuses cycles; a second guard
      raise<ModelError>(where,
                        in + ": the links above '" + tip_link + "' form a cycle; expected a tree");
    }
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
  chain.links = chain_links(model, source, base_link, {path.rbegin(), path.rend()}, shapes);
  return chain;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE ChainDescription parse_urdf_chain_string(const std::string& xml,
                                                    const std::string& base_link,
                                                    const std::string& tip_link,
                                                    const UrdfOptions& options,
                                                    const std::string& source_name) {
  const detail::UrdfXml checked(xml, source_name);  // before urdfdom: it loops on a cycle
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) {
    detail::raise<ModelError>(
        "urdf_chain", detail::where_in(source_name) +
                          ": the XML does not parse as a URDF robot; expected a valid <robot> "
                          "description (urdfdom prints the reason on the console)");
  }
  return detail::chain_from_model(
      *model, source_name, base_link, tip_link,
      {options.collision, options.base_dir, &options.packages, &checked});
}

VPC_INLINE ChainDescription parse_urdf_chain_file(const std::string& path,
                                                  const std::string& base_link,
                                                  const std::string& tip_link,
                                                  const UrdfOptions& options) {
  const std::string text = detail::read_file_bounded(path, "urdf_chain", "URDF");
  UrdfOptions own = options;
  if (own.base_dir.empty()) {
    own.base_dir = std::filesystem::path(path).parent_path().string();
    if (own.base_dir.empty()) own.base_dir = ".";
  }
  return parse_urdf_chain_string(text, base_link, tip_link, own, path);
}

}  // namespace vpc
