/// @file
/// @brief The links of an arm as the distance rows see them: capsules (a segment and a radius)
/// fixed in the arm's body frames, with the Jacobian of any point of a capsule.
///
/// Two sources of capsules:
/// - the paper's Fig. 1 (LinkGeometry's constructor): segments between consecutive distinct
///   joint-frame origins and the tip. For the PR2 arms of models/pr2_arms.urdf this gives four
///   links per arm: shoulder pan → lift (0.1 m), lift → elbow (the upper arm, 0.4 m), elbow →
///   wrist (the forearm, 0.321 m) and wrist → tool (0.18 m; the camera tip is at the tool frame).
///   Joints whose origins coincide (lift and upper-arm roll, elbow flex and forearm roll, wrist
///   flex and roll) start one link. These are the L_{ij} of the distances d_{i,j|i',j'} of eq.
///   (16).
/// - capsules fitted to enclose the URDF's collision shapes of each link (LinkGeometry::fitted(),
///   geometry/link_capsules.hpp), so that a capsule clearance >= d_min implies the same clearance
///   between the robot's own shapes.
///
/// Every capsule is fixed in one or two *body* frames of the arm: a joint frame as FK reports it
/// (ArmData::base_T_joint[body], after the joint's motion) or the base (body = -1, the frame
/// ArmModel::world_T_base() places). Capsules on the same body form one *group*: the distance set
/// has a row per pair of groups (see constraints/collision.hpp).
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// Which shapes the distance rows of eq. (16) keep apart.
enum class CollisionModel {
  Capsules,       ///< capsules fitted to enclose each link's URDF `<collision>` shapes (a link
                  ///< without any keeps its paper segment, radius link_radius): the clearance
                  ///< between the robot's own shapes is at least the rows' (the default).
  PaperSegments,  ///< the paper's Fig. 1: segments between joint origins, radius link_radius;
                  ///< no base and no self-collision. The clearance is between those segments.
  Mixed,          ///< the capsules screen; the rows near their clearance are measured on the
                  ///< convex pieces of the URDF's shapes (boxes, cylinders, spheres, mesh hulls;
                  ///< constraints/exact_rows.hpp): the same guarantee, without the capsules'
                  ///< extra volume, at a higher price per step.
};

/// @brief One capsule of an arm: the segment from P to Q, with a radius. P is fixed in the frame
/// of `start_body` at `start_local`, Q in the frame of `end_body` at `end_local` (body -1: the
/// arm's base frame).
///
/// Invariants: -1 <= start_body <= end_body < dof; radius >= 0 and finite. A paper segment has
/// 0 <= start_joint < end_joint <= dof: P is the origin of joint start_joint and Q that of joint
/// end_joint (the tip when end_joint == dof); a fitted capsule has start_joint = end_joint = -1
/// and start_body = end_body. When `rigid`, every point of the segment moves with joint frame
/// `body`, and point_jacobian(model, data, body, x, J) is the Jacobian of any point x of it.
struct LinkSegment {
  std::string name;                 ///< label: the URDF link it encloses without "_link", or, for
                                    ///< a paper segment, the child link of joint `body`.
  std::string link;                 ///< the URDF link it belongs to (the rules of a distance set
                                    ///< name it); for a paper segment, the child link of `body`.
  Index start_joint = 0;            ///< paper segment: joint whose origin is P; else -1.
  Index end_joint = 0;              ///< paper segment: joint whose origin is Q (dof: the tip).
  Index start_body = 0;             ///< frame P is fixed in (-1: the base).
  Index end_body = 0;               ///< frame Q is fixed in (-1: the base).
  Vec3 start_local = Vec3::Zero();  ///< P in the frame of start_body (fitted capsules).
  Vec3 end_local = Vec3::Zero();    ///< Q in the frame of end_body (fitted capsules).
  Index body = 0;                   ///< last joint that moves any point of the segment (-1: none);
                                    ///< its group in the distance set.
  bool rigid = true;                ///< false if a prismatic joint between P and Q changes its
                                    ///< length.
  double radius = 0.0;              ///< capsule radius, metres (0: a bare segment).
};

/// @brief The capsules of one arm: the paper's segments generated from its ArmModel, or capsules
/// added one by one (LinkGeometry::fitted() in geometry/link_capsules.hpp); radii and names
/// overridable.
///
/// Invariant of the paper's segments: links() in chain order; a link per pair of consecutive
/// distinct origins, plus one from the last distinct origin to the tip when the tip is not at
/// that origin. A joint's origin is the same as its predecessor's when its offset is at most
/// `min_length` and it is not prismatic (a prismatic joint moves its own origin along its axis).
template <typename Scalar = double>
class LinkGeometry {
 public:
  /// An arm with no capsule yet (add_capsule(), add_paper_segments() fill it).
  static LinkGeometry empty(const ArmModel<Scalar>& model) {
    LinkGeometry g(model);
    g.links_.clear();
    return g;
  }

  /// @brief Builds the paper's links of `model`.
  /// @param[in] model       the arm (its chain gives the joint offsets and types).
  /// @param[in] radius      radius of every link, metres (finite, >= 0).
  /// @param[in] min_length  joint offsets at or below this length (metres) are not links.
  /// @throws vpc::InvalidArgument if radius or min_length is negative or not finite.
  explicit LinkGeometry(const ArmModel<Scalar>& model,
                        double radius = 0.0,
                        double min_length = 1e-9)
      : dof_(model.dof()) {
    check_radius("LinkGeometry", radius);
    VPC_CHECK(std::isfinite(min_length) && min_length >= 0.0, "LinkGeometry",
              "min_length = " + detail::to_text(min_length) +
                  "; expected a finite length >= 0 m (joint offsets up to it are not links)");
    const auto is_prismatic = [&](Index i) { return model.joint_type(i) == JointType::Prismatic; };
    Index start = 0;
    for (Index k = 1; k <= dof_; ++k) {
      // Offset from the previous joint's origin to origin k (the tip when k == dof).
      const double offset = k < dof_
                                ? static_cast<double>(model.parent_T_joint(k).translation().norm())
                                : static_cast<double>(model.last_T_tip().translation().norm());
      // A prismatic joint k moves its own origin (FK reports origins after the joint's motion).
      const bool distinct = offset > min_length || (k < dof_ && is_prismatic(k));
      if (!distinct) continue;
      LinkSegment link;
      link.start_joint = start;
      link.end_joint = k;
      link.start_body = start;
      link.end_body = k < dof_ ? k : dof_ - 1;
      link.body = k < dof_ && is_prismatic(k) ? k : k - 1;
      link.rigid = !(k < dof_ && is_prismatic(k));  // the joints in between are revolute
      link.radius = radius;
      link.link = model.chain().joints[static_cast<std::size_t>(link.body)].child_link;
      link.name = link_name(link.link);
      links_.push_back(std::move(link));
      start = k;
    }
  }

  /// Number of links.
  Index size() const { return static_cast<Index>(links_.size()); }
  /// Number of joints of the arm the links were built for.
  Index dof() const { return dof_; }
  /// All links, in chain order.
  const std::vector<LinkSegment>& links() const { return links_; }
  /// @brief Link i. @throws vpc::InvalidArgument if i is out of range.
  const LinkSegment& link(Index i) const {
    check_index("LinkGeometry::link", i);
    return links_[static_cast<std::size_t>(i)];
  }
  /// Index of the link with this name, or -1.
  Index find(const std::string& name) const {
    for (std::size_t i = 0; i < links_.size(); ++i) {
      if (links_[i].name == name) return static_cast<Index>(i);
    }
    return -1;
  }

  /// @brief Sets the radius of link i. @throws vpc::InvalidArgument (index, radius < 0, NaN).
  LinkGeometry& set_radius(Index i, double radius) {
    check_index("LinkGeometry::set_radius", i);
    check_radius("LinkGeometry::set_radius", radius);
    links_[static_cast<std::size_t>(i)].radius = radius;
    return *this;
  }
  /// @brief Sets the radius of the link called `name`. @throws vpc::InvalidArgument if absent.
  LinkGeometry& set_radius(const std::string& name, double radius) {
    const Index i = find(name);
    VPC_CHECK(i >= 0, "LinkGeometry::set_radius",
              "no link named '" + name + "'; expected one of " + names());
    return set_radius(i, radius);
  }
  /// @brief Sets the radius of every link. @throws vpc::InvalidArgument if radius < 0 or NaN.
  LinkGeometry& set_radius(double radius) {
    check_radius("LinkGeometry::set_radius", radius);
    for (LinkSegment& l : links_) l.radius = radius;
    return *this;
  }
  /// @brief Renames link i (labels of the distance set). @throws vpc::InvalidArgument (index).
  LinkGeometry& set_name(Index i, std::string name) {
    check_index("LinkGeometry::set_name", i);
    links_[static_cast<std::size_t>(i)].name = std::move(name);
    return *this;
  }

  /// @brief Start P of link i at the configuration of `data` (base frame).
  /// @throws vpc::InvalidArgument if i is out of range or data is for another arm (O(1)).
  Vector3<Scalar> start(const ArmData<Scalar>& data, Index i) const {
    check_index("LinkGeometry::start", i);
    check_data("LinkGeometry::start", data);
    const LinkSegment& l = links_[static_cast<std::size_t>(i)];
    if (l.start_joint >= 0) return data.origins.col(l.start_joint);
    return frame(data, l.start_body) * l.start_local.template cast<Scalar>();
  }
  /// @brief End Q of link i at the configuration of `data` (base frame).
  /// @throws vpc::InvalidArgument if i is out of range or data is for another arm (O(1)).
  Vector3<Scalar> end(const ArmData<Scalar>& data, Index i) const {
    check_index("LinkGeometry::end", i);
    check_data("LinkGeometry::end", data);
    return end_point(data, links_[static_cast<std::size_t>(i)]);
  }

  /// @brief End Q of `link` (a link of this geometry's arm) at `data`; no index check (hot path).
  static Vector3<Scalar> end_point(const ArmData<Scalar>& data, const LinkSegment& l) {
    if (l.start_joint >= 0) {
      const Index k = l.end_joint;
      return k < data.origins.cols() ? Vector3<Scalar>(data.origins.col(k))
                                     : Vector3<Scalar>(data.base_T_tip.translation());
    }
    return frame(data, l.end_body) * l.end_local.template cast<Scalar>();
  }

  /// @brief The frame of `body` in F_b at `data`: joint frame body, or the base for -1.
  static const Isometry3<Scalar>& frame(const ArmData<Scalar>& data, Index body) {
    return body < 0 ? data.world_T_base : data.base_T_joint[static_cast<std::size_t>(body)];
  }

  /// @brief Appends a capsule fixed in one body frame (a capsule fitted to a link's shapes).
  /// @param[in] link    the URDF link it encloses (named by the distance set's rules).
  /// @param[in] body    its body frame, -1 (the base) .. dof - 1.
  /// @param[in] a, b    the ends of its axis segment in that frame, metres (finite).
  /// @param[in] radius  its radius, metres (finite, >= 0).
  /// @throws vpc::InvalidArgument for a body out of range or a bad dimension, naming the link.
  LinkGeometry& add_capsule(
      const std::string& link, Index body, const Vec3& a, const Vec3& b, double radius) {
    const char* where = "LinkGeometry::add_capsule";
    VPC_CHECK(body >= -1 && body < dof_, where,
              "link '" + link + "': body " + std::to_string(body) +
                  " out of range; expected -1 .. " + std::to_string(dof_ - 1) + " (-1: the base)");
    VPC_CHECK(a.allFinite() && b.allFinite(), where,
              "link '" + link + "': capsule ends " + detail::vector_text(a) + ", " +
                  detail::vector_text(b) + "; expected finite points in metres");
    check_radius(where, radius);
    LinkSegment l;
    l.link = link;
    l.name = link_name(link);
    l.start_joint = l.end_joint = -1;
    l.start_body = l.end_body = l.body = body;
    l.start_local = a;
    l.end_local = b;
    l.radius = radius;
    links_.push_back(std::move(l));
    return *this;
  }

  /// @brief The paper segments of `model` whose body is `body`, appended (a body without
  /// collision shapes keeps them); radius as given.
  LinkGeometry& add_paper_segments(const ArmModel<Scalar>& model, Index body, double radius) {
    const LinkGeometry paper(model, radius);
    for (const LinkSegment& l : paper.links()) {
      if (l.body == body) links_.push_back(l);
    }
    return *this;
  }

  /// Comma-separated link names, for messages.
  std::string names() const {
    std::string s;
    for (const LinkSegment& l : links_) s += (s.empty() ? "'" : ", '") + l.name + "'";
    return s.empty() ? "(none)" : s;
  }

 private:
  static std::string link_name(const std::string& urdf_link) {
    const std::string suffix = "_link";
    if (urdf_link.size() > suffix.size() &&
        urdf_link.compare(urdf_link.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return urdf_link.substr(0, urdf_link.size() - suffix.size());
    }
    return urdf_link;
  }
  void check_index(const char* where, Index i) const {
    VPC_CHECK(i >= 0 && i < size(), where,
              "link index " + std::to_string(i) + " out of range; expected 0 .. " +
                  std::to_string(size() - 1) + " (the arm has " + std::to_string(size()) +
                  " links)");
  }
  void check_data(const char* where, const ArmData<Scalar>& data) const {
    VPC_CHECK_SIZE(where, "ArmData joints (built for another arm?)", dof_, data.origins.cols());
  }
  static void check_radius(const char* where, double radius) {
    VPC_CHECK(std::isfinite(radius) && radius >= 0.0, where,
              "radius = " + detail::to_text(radius) + "; expected a finite radius >= 0 m");
  }

  Index dof_ = 0;
  std::vector<LinkSegment> links_;
};

/// @brief Adds sign * n^T J_x to `row`, where J_x (3 x dof, base frame) is the linear-velocity
/// Jacobian of the point x = (1 - s) P + s Q of a link, s held fixed: J_x = (1 - s) J_P + s J_Q
/// with J_P, J_Q the point Jacobians of the ends (exact also for links stretched by a prismatic
/// joint; for a rigid link it equals point_jacobian() at x with the link's body).
/// @param[in]     model  the arm.
/// @param[in]     data   FK results at the configuration (axes, origins, tip).
/// @param[in]     link   the link.
/// @param[in]     s      parameter of the point on the link, in [0, 1].
/// @param[in]     x      the point (1 - s) P + s Q, base frame.
/// @param[in]     n      the direction (for a distance: its derivative with respect to x).
/// @param[in]     sign   +1 or -1.
/// @param[in,out] row    1 x dof row the product is added to (a block of the distance Jacobian).
/// @throws vpc::InvalidArgument if row is not 1 x dof, data is for another arm, or the link's
///         joints are beyond the model's (O(1) checks; s, x and n are not scanned: hot path).
/// @note No allocation. The gradient of a distance: paper eq. (16) with the point Jacobians of the
///       closest points (envelope theorem: the closest-point parameters are held fixed).
template <typename Scalar, typename Derived>
void add_link_point_gradient(const ArmModel<Scalar>& model,
                             const ArmData<Scalar>& data,
                             const LinkSegment& link,
                             Scalar s,
                             const Vector3<Scalar>& x,
                             const Vector3<Scalar>& n,
                             Scalar sign,
                             Eigen::MatrixBase<Derived> const& row) {
  constexpr const char* kWhere = "add_link_point_gradient";
  VPC_CHECK_SIZE(kWhere, "rows of the gradient row", 1, row.rows());
  VPC_CHECK_SIZE(kWhere, "columns of the gradient row (one per joint)", model.dof(), row.cols());
  VPC_CHECK_SIZE(kWhere, "ArmData joints (built for another arm?)", model.dof(),
                 data.origins.cols());
  VPC_CHECK(link.start_body >= -1 && link.end_joint <= model.dof() && link.end_body < model.dof(),
            kWhere,
            "link '" + link.name + "' spans joints " + std::to_string(link.start_joint) + " .. " +
                std::to_string(link.end_joint) + "; expected joints 0 .. " +
                std::to_string(model.dof()) + " of this arm (a link of another arm?)");
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(row);  // Eigen's writable-expression idiom
  const Vector3<Scalar> q_end = LinkGeometry<Scalar>::end_point(data, link);
  // Joints up to start_body move P and Q alike: the column of point x itself.
  for (Index j = 0; j <= link.start_body; ++j) {
    const Vector3<Scalar> a = data.axes.col(j);
    const Scalar v = model.joint_type(j) == JointType::Prismatic
                         ? a.dot(n)
                         : a.dot((x - data.origins.col(j)).cross(n));  // n . (a x (x - o))
    out(0, j) += sign * v;
  }
  // Joints after start_body move Q only: weight s.
  for (Index j = link.start_body + 1; j <= link.end_body; ++j) {
    const Vector3<Scalar> a = data.axes.col(j);
    const Scalar v = model.joint_type(j) == JointType::Prismatic
                         ? a.dot(n)
                         : a.dot((q_end - data.origins.col(j)).cross(n));
    out(0, j) += sign * s * v;
  }
}

}  // namespace vpc
