/// @file
/// @brief The definitions of <vpc/parsers/urdf_collision.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/parsers/urdf_collision.hpp>

namespace vpc::detail {

VPC_INLINE UrdfXml::UrdfXml(const std::string& xml, const std::string& source) : source_(source) {
  const char* where = "urdf_chain";
  if (doc_.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    raise<ModelError>(where, where_in(source) + ", line " + std::to_string(doc_.ErrorLineNum()) +
                                 ": the XML does not parse (" + doc_.ErrorStr() +
                                 "); expected a valid <robot> description");
  }
  const tinyxml2::XMLElement* robot = doc_.RootElement();
  if (robot == nullptr) return;
  for (const tinyxml2::XMLElement* l = robot->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr) continue;
    std::vector<const tinyxml2::XMLElement*>& list = collisions_[name];
    for (const tinyxml2::XMLElement* c = l->FirstChildElement("collision"); c != nullptr;
         c = c->NextSiblingElement("collision")) {
      list.push_back(c);
    }
  }
  // The tree: one parent joint per link, and no link its own ancestor.
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> joint, parent
  const auto link_of = [](const tinyxml2::XMLElement* j, const char* tag) {
    const tinyxml2::XMLElement* e = j->FirstChildElement(tag);
    const char* link = e != nullptr ? e->Attribute("link") : nullptr;
    return std::string(link != nullptr ? link : "");
  };
  for (const tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const std::string joint = name != nullptr ? name : "";
    const std::string parent = link_of(j, "parent"), child = link_of(j, "child");
    if (parent.empty() || child.empty()) continue;  // urdfdom refuses it
    const std::string at =
        where_in(source) + ", line " + std::to_string(j->GetLineNum()) + ": joint '" + joint + "'";
    if (parent == child) {
      raise<ModelError>(
          where, at + " has link '" + child + "' as its parent and its child; expected two links");
    }
    const auto [it, added] = parent_of.emplace(child, std::make_pair(joint, parent));
    if (!added) {
      raise<ModelError>(where, at + ": link '" + child + "' is already the child of joint '" +
                                   it->second.first +
                                   "'; expected a tree (one parent joint per link)");
    }
  }
  for (const auto& entry : parent_of) {
    std::string link = entry.first;
    for (std::size_t steps = 0; parent_of.count(link) > 0; ++steps) {
      if (steps > parent_of.size()) {
        raise<ModelError>(where, where_in(source) + ": link '" + entry.first +
                                     "' is its own ancestor (its joints form a cycle, through "
                                     "joint '" +
                                     entry.second.first + "'); expected a tree");
      }
      link = parent_of.at(link).second;
    }
  }
}

VPC_INLINE void UrdfXml::check_collisions(const urdf::Link& link) const {
  const auto it = collisions_.find(link.name);
  const std::size_t in_file = it == collisions_.end() ? 0 : it->second.size();
  if (in_file == link.collision_array.size()) return;
  std::string at = "one of its <collision> elements";
  for (std::size_t i = 0; it != collisions_.end() && i < it->second.size(); ++i) {
    // Each element alone in a robot of its own: the one urdfdom drops is the culprit.
    tinyxml2::XMLPrinter printer(nullptr, true);
    it->second[i]->Accept(&printer);
    const urdf::ModelInterfaceSharedPtr one = urdf::parseURDF(
        std::string("<robot name=\"r\"><link name=\"l\">") + printer.CStr() + "</link></robot>");
    if (!one || one->getLink("l") == nullptr || one->getLink("l")->collision_array.empty()) {
      at = "<collision> " + std::to_string(i + 1) + " (line " +
           std::to_string(it->second[i]->GetLineNum()) + ")";
      break;
    }
  }
  raise<ModelError>(
      "urdf_collision",
      where_in(source_) + ": link '" + link.name + "', " + at +
          " cannot be read (urdfdom drops it and prints why on the console); expected a "
          "<geometry> holding one <box size=\"x y z\">, <cylinder radius length>, <sphere "
          "radius> or <mesh filename>, with numbers that parse, and an <origin xyz rpy> of three "
          "numbers each");
}

VPC_INLINE Pose to_pose(const urdf::Pose& p) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return T;
}

VPC_INLINE std::string without_vpc_prefix(const std::string& what) {
  if (what.rfind("[vpc] ", 0) != 0) return what;
  const std::size_t colon = what.find(": ");
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

VPC_INLINE void check_dimension(const std::string& in, const char* what, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  raise<ModelError>("urdf_collision",
                    in + ": " + what + " = " + to_text(value) + "; expected a finite value > 0 m");
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE std::vector<CollisionShape> read_link_collision(const urdf::Link& link,
                                                           const std::string& source,
                                                           const std::string& base_dir,
                                                           const PackageMap& packages,
                                                           detail::MeshCache* cache) {
  std::vector<CollisionShape> shapes;
  detail::MeshCache own_cache;
  detail::MeshCache& meshes = cache != nullptr ? *cache : own_cache;
  for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
    const urdf::CollisionSharedPtr& c = link.collision_array[i];
    std::string in = detail::where_in(source) + ": link '" + link.name + "', <collision> " +
                     std::to_string(i + 1);
    if (c && !c->name.empty()) in += " '" + c->name + "'";
    if (!c || !c->geometry) {
      detail::raise<ModelError>(
          "urdf_collision", in + " has no <geometry>; expected a box, cylinder, sphere or mesh");
    }
    CollisionShape shape;
    shape.link_T_shape = detail::to_pose(c->origin);
    if (!shape.link_T_shape.matrix().allFinite()) {
      detail::raise<ModelError>("urdf_collision",
                                in + ": <origin> is not finite; expected finite xyz and rpy");
    }
    const urdf::Geometry& g = *c->geometry;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(g);
        in += " <box>";
        shape.kind = ShapeKind::Box;
        detail::check_dimension(in, "size x", box.dim.x);
        detail::check_dimension(in, "size y", box.dim.y);
        detail::check_dimension(in, "size z", box.dim.z);
        shape.half_extents = 0.5 * Vec3(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(g);
        in += " <cylinder>";
        shape.kind = ShapeKind::Cylinder;
        detail::check_dimension(in, "radius", cyl.radius);
        detail::check_dimension(in, "length", cyl.length);
        shape.radius = cyl.radius;
        shape.length = cyl.length;
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(g);
        in += " <sphere>";
        shape.kind = ShapeKind::Sphere;
        detail::check_dimension(in, "radius", sphere.radius);
        shape.radius = sphere.radius;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        in += " <mesh filename='" + m.filename + "'>";
        shape.kind = ShapeKind::Mesh;
        const Vec3 scale(m.scale.x, m.scale.y, m.scale.z);
        if (!scale.allFinite() || !(scale.array() > 0.0).all()) {
          detail::raise<ModelError>(
              "urdf_collision",
              in + ": scale = " + detail::vector_text(scale) + "; expected finite factors > 0");
        }
        try {
          const std::string path = resolve_resource(m.filename, base_dir, packages);
          const std::string key = path + "\n" + detail::vector_text(scale);
          auto it = meshes.find(key);
          if (it == meshes.end()) {
            it =
                meshes
                    .emplace(key, std::make_shared<const TriangleMesh>(read_mesh_file(path, scale)))
                    .first;
          }
          shape.mesh = it->second;
        } catch (const ModelError& e) {
          detail::raise<ModelError>("urdf_collision",
                                    in + ": " + detail::without_vpc_prefix(e.what()));
        }
        break;
      }
      default:
        detail::raise<ModelError>("urdf_collision",
                                  in + ": unknown geometry; expected a box, cylinder, sphere "
                                       "or mesh");
    }
    shapes.push_back(std::move(shape));
  }
  return shapes;
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE std::vector<LinkCollision> chain_links(
    const urdf::ModelInterface& model,
    const std::string& source,
    const std::string& base_link,
    const std::vector<urdf::JointConstSharedPtr>& path,
    const CollisionSource& from) {
  std::set<std::string> on_chain{base_link};
  for (const auto& j : path) on_chain.insert(j->child_link_name);
  const PackageMap no_packages;
  MeshCache cache;

  std::vector<LinkCollision> links;
  const auto add = [&](const std::string& name, Index body, const Pose& body_T_link) {
    const urdf::LinkConstSharedPtr link = model.getLink(name);
    if (!link) raise<ModelError>("urdf_collision", where_in(source) + ": no link '" + name + "'");
    if (links.size() >= model.links_.size()) {  // UrdfXml refuses cycles; a second guard
      raise<ModelError>("urdf_collision", where_in(source) + ": link '" + name +
                                              "' is reached twice; expected a tree of links");
    }
    if (!body_T_link.matrix().allFinite()) {
      raise<ModelError>("urdf_collision",
                        where_in(source) + ": link '" + name +
                            "': the fixed joints from its body give a non-finite transform; "
                            "expected finite <origin> values whose sums stay finite");
    }
    LinkCollision lc;
    lc.link = name;
    lc.body = body;
    lc.body_T_link = body_T_link;
    if (from.collision && from.xml != nullptr) from.xml->check_collisions(*link);
    if (from.collision) {
      lc.shapes =
          read_link_collision(*link, source, from.base_dir,
                              from.packages != nullptr ? *from.packages : no_packages, &cache);
    }
    links.push_back(std::move(lc));
    return link;
  };
  // The link `root` of the chain, then its fixed subtree off the chain, depth first in
  // urdfdom's order of child joints.
  const auto add_with_fixed = [&](const std::string& root, Index body, const Pose& body_T_root) {
    std::vector<std::pair<std::string, Pose>> stack{{root, body_T_root}};
    while (!stack.empty()) {
      const std::pair<std::string, Pose> top = stack.back();
      stack.pop_back();
      const urdf::LinkConstSharedPtr link = add(top.first, body, top.second);
      for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
        const urdf::Joint& j = **it;
        if (j.type != urdf::Joint::FIXED || on_chain.count(j.child_link_name) > 0) continue;
        stack.emplace_back(j.child_link_name,
                           top.second * to_pose(j.parent_to_joint_origin_transform));
      }
    }
  };
  Index body = -1;
  Pose body_T_link = Pose::Identity();
  add_with_fixed(base_link, body, body_T_link);
  for (const auto& j : path) {
    if (j->type == urdf::Joint::FIXED) {
      body_T_link = body_T_link * to_pose(j->parent_to_joint_origin_transform);
    } else {
      ++body;  // the joint's frame after its motion is its child link's frame
      body_T_link = Pose::Identity();
    }
    add_with_fixed(j->child_link_name, body, body_T_link);
  }
  return links;
}

}  // namespace vpc::detail
