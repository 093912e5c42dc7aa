#include "scenario_robot.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <utility>

#include <vpc/core/error.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/camera_axes.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/parsers/srdf.hpp>
#include <vpc/parsers/urdf.hpp>

#include "report_format.hpp"
#include "yaml_reader.hpp"

namespace vpc::app::detail {

namespace {

/// `text` with every `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

/// Whether a library message is about the collision shapes of a URDF (a mesh that cannot be
/// found or read, an unknown package, a bad dimension).
bool is_collision_error(const std::string& what) {
  return what.rfind("[vpc] urdf_collision:", 0) == 0;
}

/// Reads `base_pose` of arms[i] (`a`, at path `p`) into arm.base_xyz and arm.base_rpy; returns
/// world_T_base.
Pose read_base_pose(const Reader& r, const YAML::Node& a, const std::string& p, ScenarioArm& arm) {
  Pose world_T_base = Pose::Identity();
  if (!a["base_pose"].IsDefined()) return world_T_base;
  const std::string bp = child_path(p, "base_pose");
  const YAML::Node b = a["base_pose"];
  r.check_map(b, bp, keys_of("arms[].base_pose"));
  if (b["xyz"].IsDefined()) arm.base_xyz = r.vec3(b["xyz"], child_path(bp, "xyz"));
  if (b["rpy"].IsDefined()) arm.base_rpy = r.vec3(b["rpy"], child_path(bp, "rpy"));
  world_T_base.translation() = arm.base_xyz;
  world_T_base.linear() = rpy_rotation(arm.base_rpy);
  return world_T_base;
}

/// The SRDF of arms[i] (`a`, at path `p`): its disabled pairs between two links of the arm with
/// collision shapes (the links its self-collision rows can name), with a warning when it has none.
std::optional<std::vector<DisabledPair>> read_srdf(const Reader& r,
                                                   const YAML::Node& a,
                                                   const std::string& p,
                                                   const ModelText& model,
                                                   ArmRobot& out) {
  const std::string sp = child_path(p, "srdf");
  const YAML::Node n = a["srdf"];
  const std::string given = r.string(n, sp);
  if (given.empty()) r.fail(sp, n, "empty path; expected the SRDF file of the robot");
  const std::string joined = joined_path(r, given);
  std::vector<DisabledPair> pairs;
  try {
    pairs = read_srdf_disabled_pairs(joined, urdf_link_names_string(model.xml, model.path));
  } catch (const vpc::Error& e) {
    r.fail(sp, n, strip_vpc_prefix(e.what()) + relative_note(given));
  }
  out.arm.srdf = absolute_path(joined);
  // An SRDF describes the whole robot: keep the pairs of this arm's links (of another arm's, or
  // of links without a shape, there is no row to leave out).
  std::set<std::string> links;  // the arm's links with collision shapes: those rows can name
  for (const LinkCollision& l : out.arm.model->chain().links) {
    if (!l.shapes.empty()) links.insert(l.link);
  }
  std::vector<DisabledPair> kept;
  for (DisabledPair& d : pairs) {
    if (links.count(d.link1) > 0 && links.count(d.link2) > 0) kept.push_back(std::move(d));
  }
  if (!pairs.empty() && kept.empty()) {
    out.warnings.push_back(sp + ": none of the " + std::to_string(pairs.size()) + " pairs of '" +
                           out.arm.srdf + "' is between two links of arm '" + out.arm.name + "' (" +
                           out.arm.base_link + " -> " + out.arm.camera_link +
                           "): every pair of its links is checked");
  }
  return kept;
}

}  // namespace

Mat3 rpy_rotation(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

TopModel read_top_model(const Reader& r, const YAML::Node& top) {
  // lookup(): a valid undefined node when there is none (yaml-cpp cannot assign an invalid one).
  TopModel t{std::nullopt, lookup(top, "model_file")};
  if (t.node.IsDefined()) t.model = read_model_file(r, t.node, "model_file");
  return t;
}

void check_model_files(const Reader& r, const YAML::Node& arms, const TopModel& top) {
  if (top.model) return;
  std::size_t first_without = arms.size();
  bool any = false;
  for (std::size_t i = 0; i < arms.size(); ++i) {
    if (lookup(arms[i], "model_file").IsDefined()) {
      any = true;
    } else if (first_without == arms.size()) {
      first_without = i;
    }
  }
  if (!any) {
    r.fail("model_file", top.node,
           "missing required key (or give a model_file to each arm, arms[i].model_file)");
  }
  if (first_without < arms.size()) {
    r.fail(child_path(index_path("arms", first_without), "model_file"), arms[first_without],
           "missing required key: there is no top-level model_file; give this arm's model file, "
           "or one at the top level for the arms without their own");
  }
}

PackageMap read_packages(const Reader& r, const YAML::Node& top) {
  namespace fs = std::filesystem;
  PackageMap out;
  const YAML::Node n = top["packages"];
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsMap()) {
    r.fail("packages", n,
           std::string("expected a mapping of package names to folders ({NAME: folder, ...}), "
                       "got ") +
               node_kind(n));
  }
  if (n.size() > kMaxPackages) {
    r.fail("packages", n,
           std::to_string(n.size()) + " packages; a scenario has at most " +
               std::to_string(kMaxPackages));
  }
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) {
      r.fail("packages", it->first,
             std::string("keys must be package names, got a key that is ") + node_kind(it->first));
    }
    const std::string name = it->first.Scalar();
    const std::string kp = child_path("packages", name.empty() ? "''" : name);
    if (name.empty() || name.find('/') != std::string::npos) {
      r.fail(kp, it->first,
             "package name " + quote_text(name) +
                 " is not a ROS package name; expected the NAME of package://NAME/... (no '/')");
    }
    if (out.count(name) > 0) r.fail(kp, it->first, "duplicate key");
    const std::string given = r.string(it->second, kp);
    if (given.empty()) r.fail(kp, it->second, "empty path; expected the package's folder");
    const std::string joined = joined_path(r, given);
    std::error_code ec;
    const fs::file_status st = fs::status(joined, ec);
    if (!fs::exists(st)) {
      r.fail(kp, it->second, "folder '" + joined + "' does not exist" + relative_note(given));
    }
    if (!fs::is_directory(st)) {
      r.fail(kp, it->second, "'" + joined + "' is not a folder" + relative_note(given));
    }
    out[name] = absolute_path(joined);
  }
  return out;
}

ArmRobot read_arm_robot(
    const Reader& r, const YAML::Node& a, std::size_t i, const TopModel& top, const Scenario& sc) {
  const std::string p = index_path("arms", i);
  r.check_map(a, p, keys_of("arms[]"));
  ArmRobot out;
  ScenarioArm& arm = out.arm;
  arm.name = a["name"].IsDefined() ? r.string(a["name"], child_path(p, "name"))
                                   : "arm" + std::to_string(i);
  for (const ScenarioArm& other : sc.arms) {
    if (other.name == arm.name) {
      r.fail(child_path(p, "name"), a["name"], "duplicate arm name '" + arm.name + "'");
    }
  }
  arm.base_link = r.string(r.required(a, p, "base_link"), child_path(p, "base_link"));
  arm.camera_link = r.string(r.required(a, p, "camera_link"), child_path(p, "camera_link"));

  // The model file: the arm's own, else the top-level one (check_model_files() made sure of one).
  std::optional<ModelText> own;
  if (a["model_file"].IsDefined()) {
    own = read_model_file(r, a["model_file"], child_path(p, "model_file"));
    out.warnings = own->warnings;
  }
  const ModelText& model = own ? *own : *top.model;
  const std::string model_key = own ? child_path(p, "model_file") : "model_file";
  const YAML::Node model_node = own ? a["model_file"] : top.node;
  arm.model_file = model.path;
  arm.robot = model.robot;
  if (a["camera_axes"].IsDefined()) {
    const std::string axes =
        r.choice(a["camera_axes"], child_path(p, "camera_axes"), {"auto", "optical", "x_forward"});
    arm.camera_axes = axes == "optical"     ? CameraAxes::Optical
                      : axes == "x_forward" ? CameraAxes::XForward
                                            : CameraAxes::Auto;
  }
  const Pose world_T_base = read_base_pose(r, a, p, arm);

  const std::string chain_text = "the chain " + arm.base_link + " -> " + arm.camera_link;
  // Name the link the model rejects when the message says which one it is.
  const auto chain_error = [&](const vpc::Error& e) {
    const std::string why = strip_vpc_prefix(e.what());
    const char* key = why.find("base link") != std::string::npos  ? "base_link"
                      : why.find("tip link") != std::string::npos ? "camera_link"
                                                                  : nullptr;
    r.fail(key ? child_path(p, key) : p, key ? a[key] : a,
           "cannot build " + chain_text + ": " + why);
  };
  ChainDescription chain;
  try {
    UrdfLog log;          // the file parsed once already: nothing new to report.
    UrdfOptions options;  // with the URDF's collision shapes
    options.packages = sc.packages;
    options.base_dir = std::filesystem::path(model.path).parent_path().string();
    chain = parse_urdf_chain_string(model.xml, arm.base_link, arm.camera_link, options, model.path);
  } catch (const vpc::Error& e) {
    if (is_collision_error(e.what())) {
      r.fail(model_key, model_node,
             "cannot read the collision shapes of " + chain_text + ": " +
                 replaced(strip_vpc_prefix(e.what()), "UrdfOptions::packages",
                          "the scenario's packages"));
    }
    chain_error(e);
  }
  if (chain.joints.empty()) {
    r.fail(child_path(p, "camera_link"), a["camera_link"],
           chain_text + " has no moving joint; an arm needs at least one");
  }
  if (arm.camera_axes == CameraAxes::Auto && !is_optical_frame_name(arm.camera_link)) {
    r.fail(child_path(p, "camera_link"), a["camera_link"],
           "tip link '" + arm.camera_link +
               "' is not named as an optical frame (*optical_frame, *_optical); state its axes "
               "with " +
               child_path(p, "camera_axes") +
               ": optical (its z axis is the optical axis) or x_forward (its x axis looks "
               "forward, z up)");
  }
  std::optional<ArmModel<double>> at_base;
  try {
    at_base.emplace(apply_camera_axes(std::move(chain), arm.camera_axes));
  } catch (const vpc::Error& e) {
    chain_error(e);
  }
  try {
    arm.model = std::make_shared<const ArmModel<double>>(at_base->placed(world_T_base));
  } catch (const vpc::Error& e) {
    r.fail(child_path(p, "base_pose"), a["base_pose"], strip_vpc_prefix(e.what()));
  }
  if (sc.joint_convention == JointConvention::Pr2Paper && arm.model->dof() != kPr2ArmDof) {
    r.fail(child_path(p, "camera_link"), a["camera_link"],
           "joint_convention pr2_paper needs 7-joint PR2 arms; " + chain_text + " has " +
               std::to_string(arm.model->dof()));
  }
  // Arms in one frame F_b: one base link, or each base placed (as VpcProblem requires).
  for (std::size_t j = 0; j < sc.arms.size(); ++j) {
    const ScenarioArm& other = sc.arms[j];
    if (other.base_link != arm.base_link && other.model->at_origin() && arm.model->at_origin()) {
      r.fail(child_path(p, "base_link"), a["base_link"],
             "base link '" + arm.base_link + "' differs from " +
                 child_path(index_path("arms", j), "base_link") + " '" + other.base_link +
                 "' and neither arm has a base_pose; give each arm's base_pose in the common "
                 "frame F_b, or base both on one link");
    }
  }
  if (a["srdf"].IsDefined()) arm.self_disabled = read_srdf(r, a, p, model, out);
  return out;
}

}  // namespace vpc::app::detail
