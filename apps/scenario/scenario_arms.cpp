#include "scenario_arms.hpp"

#include <utility>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/core/error.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/simulation/square_target.hpp>

#include "report_format.hpp"
#include "yaml_reader.hpp"

namespace vpc::app::detail {

namespace {

/// Base-frame points seen by the camera at a configuration: features and depths, or the status
/// of the first point without an image (behind the camera, or coordinates too large).
struct Projection {
  ProjectionStatus status = ProjectionStatus::Ok;
  VecX s;          ///< 2N features (up to the first point without an image).
  VecX z;          ///< N depths (up to and including that point).
  Index bad = -1;  ///< that point, if any.
};

Projection project_points(const ArmModel<double>& model,
                          const VecX& q,
                          const std::vector<Vec3>& points) {
  ArmData<double> data(model);
  forward_kinematics(model, q, data);
  const Pose cam_T_base = data.base_T_tip.inverse();
  Projection p;
  p.s.resize(2 * static_cast<Index>(points.size()));
  p.z.resize(static_cast<Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 cam_p = cam_T_base * points[i];
    const Index k = static_cast<Index>(i);
    p.z(k) = cam_p.z();
    Vec2 si;
    const ProjectionStatus st = project(cam_p, &si);
    if (st != ProjectionStatus::Ok) {
      p.status = st;
      p.bad = k;
      return p;
    }
    p.s.segment<2>(2 * k) = si;
  }
  return p;
}

/// Why a target point has no image, for a message: `at` names the configuration.
std::string no_image(ProjectionStatus st, double depth, const std::string& at) {
  if (st == ProjectionStatus::BehindCamera) {
    return "is not in front of the camera at " + at + " (depth " + format_exact(depth) + " m)";
  }
  return std::string("has no image at ") + at + ": " + to_string(st) +
         " (are the coordinates too large?)";
}

/// Reads a joint vector written in `convention` for a model of `dof` joints; returns URDF values.
VecX read_joints(const Reader& r,
                 const YAML::Node& n,
                 const std::string& path,
                 Index dof,
                 JointConvention convention) {
  const VecX q = r.vector(n, path, dof);
  return convention == JointConvention::Pr2Paper ? VecX(paper_to_urdf(q)) : q;
}

/// Checks one arm's URDF joint vector against the model's limits.
void check_limits(const Reader& r,
                  const YAML::Node& n,
                  const std::string& path,
                  Index offset,
                  const ArmModel<double>& model,
                  const VecX& q_urdf,
                  JointConvention convention) {
  constexpr double kSlack = 1e-9;  // values printed as pi fractions land exactly on a limit.
  for (Index i = 0; i < model.dof(); ++i) {
    const double v = q_urdf(i);
    const double lo = model.lower_limits()(i), hi = model.upper_limits()(i);
    if (v < lo - kSlack || v > hi + kSlack) {
      std::string msg = "joint " + model.joint_name(i) + " = " + format_exact(v) + " rad";
      if (convention == JointConvention::Pr2Paper) msg += " (URDF convention, after paper_to_urdf)";
      msg += " is outside the model's limits [" + format_exact(lo) + ", " + format_exact(hi) + "]";
      r.fail(index_path(path, static_cast<std::size_t>(offset + i)), n, msg);
    }
  }
}

/// The square target `t` of arms[i] (`a`, at path `ap`): built at q_star.
ScenarioTarget read_square(const Reader& r,
                           const YAML::Node& a,
                           const YAML::Node& t,
                           const std::string& ap,
                           const std::string& p,
                           const ScenarioArm& arm) {
  ScenarioTarget target;
  for (const char* k : {"s_star", "z_star"}) {
    if (t[k].IsDefined()) {
      r.fail(child_path(p, k), t[k], "not allowed with 'square' (computed from the square)");
    }
  }
  const std::string sp = child_path(p, "square");
  const YAML::Node s = t["square"];
  r.check_map(s, sp, keys_of("arms[].target.square"));
  target.kind = TargetKind::Square;
  target.side =
      r.number_in(r.required(s, sp, "side"), child_path(sp, "side"), is_positive, "> 0 m");
  target.depth =
      r.number_in(r.required(s, sp, "depth"), child_path(sp, "depth"), is_positive, "> 0 m");
  if (!arm.q_star) {
    r.fail(child_path(ap, "q_star"), a,
           "missing required key: a square target is built at q_star (give it here or at the "
           "top level)");
  }
  ArmData<double> data(*arm.model);
  forward_kinematics(*arm.model, *arm.q_star, data);
  // A tiny depth or a huge side leaves the corners without a finite image.
  const std::string no_finite_image = "the square of side " + format_exact(target.side) +
                                      " m at depth " + format_exact(target.depth) +
                                      " m has no finite image (depth too small for the side)";
  try {
    const SquareTarget sq = square_target(data.base_T_tip, target.depth, target.side);
    target.points = sq.base_points;
    target.s_star = sq.s_star;
    target.z_star = sq.z_star;
  } catch (const vpc::Error&) {
    r.fail(sp, s, no_finite_image);
  }
  if (!target.s_star.allFinite() || !target.z_star.allFinite()) r.fail(sp, s, no_finite_image);
  return target;
}

/// The explicit points of the target `t` of arms[i] (at path `ap`), with s_star and z_star given
/// or seen at q_star.
ScenarioTarget read_points(const Reader& r,
                           const YAML::Node& t,
                           const std::string& p,
                           const ScenarioArm& arm) {
  ScenarioTarget target;
  target.kind = TargetKind::Points;
  const std::string pp = child_path(p, "points");
  const YAML::Node pts = t["points"];
  if (!pts.IsSequence() || pts.size() == 0) {
    r.fail(pp, pts,
           std::string("expected a non-empty list of [x, y, z] points, got ") +
               (pts.IsSequence() ? "an empty list" : node_kind(pts)));
  }
  if (pts.size() > kMaxTargetPoints) {
    r.fail(pp, pts,
           std::to_string(pts.size()) + " points; a target has at most " +
               std::to_string(kMaxTargetPoints));
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    target.points.push_back(r.vec3(pts[k], index_path(pp, k)));
  }
  const Index np = static_cast<Index>(target.points.size());
  Projection at_star;
  if (arm.q_star) {
    at_star = project_points(*arm.model, *arm.q_star, target.points);
    if (at_star.status != ProjectionStatus::Ok) {
      r.fail(index_path(pp, static_cast<std::size_t>(at_star.bad)), pts,
             "point " + no_image(at_star.status, at_star.z(at_star.bad), "q_star"));
    }
  }
  if (t["s_star"].IsDefined()) {
    target.s_star = r.vector(t["s_star"], child_path(p, "s_star"), 2 * np);
  } else if (arm.q_star) {
    target.s_star = at_star.s;
  } else {
    r.fail(child_path(p, "s_star"), t, "missing required key (or give q_star to compute it)");
  }
  if (t["z_star"].IsDefined()) {
    target.z_star = r.vector(t["z_star"], child_path(p, "z_star"), np);
    for (Index k = 0; k < np; ++k) {
      if (!(target.z_star(k) > 0.0)) {
        r.fail(
            index_path(child_path(p, "z_star"), static_cast<std::size_t>(k)), t["z_star"],
            "value " + format_exact(target.z_star(k)) + " is out of range; expected a depth > 0 m");
      }
    }
  } else if (arm.q_star) {
    target.z_star = at_star.z;
  } else {
    r.fail(child_path(p, "z_star"), t, "missing required key (or give q_star to compute it)");
  }
  return target;
}

}  // namespace

std::vector<std::optional<VecX>> read_joint_vectors(const Reader& r,
                                                    const YAML::Node& top,
                                                    const YAML::Node& arms,
                                                    const std::string& key,
                                                    const Scenario& sc) {
  const bool is_init = key == "q_init";
  const YAML::Node stacked = top[key];
  VecX q_all;
  if (stacked.IsDefined()) {
    q_all = read_joints(r, stacked, key, sc.total_dof(), sc.joint_convention);
  }
  std::vector<std::optional<VecX>> out;
  Index off = 0;
  for (std::size_t i = 0; i < sc.arms.size(); ++i) {
    const ScenarioArm& arm = sc.arms[i];
    const Index n = arm.model->dof();
    const YAML::Node own = arms[i][key];
    const std::string p = child_path(index_path("arms", i), key);
    std::optional<VecX> q;
    if (own.IsDefined()) {
      if (stacked.IsDefined()) {
        r.fail(p, own, "given both here and at the top level '" + key + "'; keep one");
      }
      q = read_joints(r, own, p, n, sc.joint_convention);
      check_limits(r, own, p, 0, *arm.model, *q, sc.joint_convention);
    } else if (stacked.IsDefined()) {
      q = VecX(q_all.segment(off, n));
      check_limits(r, stacked, key, off, *arm.model, *q, sc.joint_convention);
    } else if (is_init) {
      r.fail(p, arms[i], "missing required key (give q_init here or at the top level)");
    }
    out.push_back(std::move(q));
    off += n;
  }
  return out;
}

namespace {

/// One target node `t` at path `p` of arms[i] (`a`, at path `ap`), square or points.
ScenarioTarget read_one_target(const Reader& r,
                               const YAML::Node& a,
                               const YAML::Node& t,
                               const std::string& ap,
                               const std::string& p,
                               const ScenarioArm& arm) {
  const bool has_square = t["square"].IsDefined(), has_points = t["points"].IsDefined();
  if (has_square == has_points) {
    r.fail(p, t,
           has_square ? "give either 'square' or 'points', not both"
                      : "missing key; expected 'square' or 'points'");
  }
  return has_square ? read_square(r, a, t, ap, p, arm) : read_points(r, t, p, arm);
}

}  // namespace

ArmTarget read_target(const Reader& r,
                      const YAML::Node& a,
                      std::size_t i,
                      const VpcOptions& c,
                      const ScenarioArm& arm,
                      JointConvention convention) {
  const std::string ap = index_path("arms", i);
  ArmTarget out;
  YAML::Node t;
  std::string p;
  if (a["targets"].IsDefined()) {  // pick after pick: the first target, then the next ones
    const std::string tp = child_path(ap, "targets");
    const YAML::Node ts = a["targets"];
    if (a["target"].IsDefined()) r.fail(tp, ts, "give either 'target' or 'targets', not both");
    if (!ts.IsSequence() || ts.size() == 0 || ts.size() > kMaxTargets) {
      r.fail(tp, ts,
             "expected a list of 1 .. " + std::to_string(kMaxTargets) + " targets, taken in order");
    }
    for (std::size_t j = 0; j < ts.size(); ++j) {
      const std::string jp = index_path(tp, j);
      r.check_map(ts[j], jp, keys_of("arms[].targets[]"));
      ScenarioArm goal = arm;  // the target's own q_star, if it has one
      if (ts[j]["q_star"].IsDefined()) {
        const std::string qp = child_path(jp, "q_star");
        goal.q_star = read_joints(r, ts[j]["q_star"], qp, arm.model->dof(), convention);
        check_limits(r, ts[j]["q_star"], qp, 0, *arm.model, *goal.q_star, convention);
      }
      ScenarioTarget target = read_one_target(r, a, ts[j], ap, jp, goal);
      if (j == 0) {
        out.target = std::move(target);
        t = ts[j];
        p = jp;
      } else {
        // The controller takes a later target mid-run (set_target): check it here, with its path.
        if (target.points.size() != out.target.points.size()) {
          r.fail(jp, ts[j],
                 std::to_string(target.points.size()) + " points; expected " +
                     std::to_string(out.target.points.size()) + ", as many as the first target");
        }
        for (Index k = 0; k < target.s_star.size(); ++k) {
          const double d = target.s_star(k);
          if (d < c.image_min(k % 2) || d > c.image_max(k % 2)) {
            r.fail(jp, ts[j],
                   "desired feature " + std::to_string(k) + " = " + format_exact(d) +
                       " is outside the image bounds [" + format_exact(c.image_min(k % 2)) + ", " +
                       format_exact(c.image_max(k % 2)) + "]");
          }
        }
        out.next.push_back(std::move(target));
      }
    }
  } else {
    p = child_path(ap, "target");
    t = r.required(a, ap, "target");
    r.check_map(t, p, keys_of("arms[].target"));
    out.target = read_one_target(r, a, t, ap, p, arm);
  }
  const ScenarioTarget& target = out.target;
  // What the camera sees at q_init: every point must be in front of it.
  const Projection at_init = project_points(*arm.model, arm.q_init, target.points);
  out.s_init = at_init.s;
  out.z_init = at_init.z;
  if (at_init.status != ProjectionStatus::Ok) {
    r.fail(p, t,
           "target point " + std::to_string(at_init.bad) + " " +
               no_image(at_init.status, at_init.z(at_init.bad), "q_init"));
  }
  for (Index k = 0; k < out.s_init.size(); ++k) {
    const double v = out.s_init(k), d = target.s_star(k);
    if (v < c.image_min(k % 2) || v > c.image_max(k % 2)) {
      out.warnings.push_back(arm.name + ": target point " + std::to_string(k / 2) +
                             " is outside the image bounds at q_init (" + (k % 2 ? "Y" : "X") +
                             " = " + format_exact(v) + ")");
    }
    if (d < c.image_min(k % 2) || d > c.image_max(k % 2)) {
      out.warnings.push_back(arm.name + ": desired feature " + std::to_string(k) +
                             " is outside the image bounds (" + format_exact(d) + ")");
    }
  }
  return out;
}

}  // namespace vpc::app::detail
