/// @file
/// @brief The exact side of the rows of CollisionModel::Mixed: for a row of the distance set
/// (constraints/collision.hpp), the least-slack pair of convex pieces of the URDF's collision
/// shapes (geometry/convex_pieces.hpp), measured by FCL, with its witness points and normal.
///
/// The distance set screens with its capsules: a row whose capsule slack is at least the screen
/// distance keeps the capsules' value (a lower bound on the true distance, since the capsules
/// enclose the shapes); the others are measured here. So the exact queries run only for the
/// rows near their clearance, and every value stays a lower bound on the distance between the
/// URDF's shapes (pieces contain their shapes; GJK's error is below 1e-9 m at the default
/// tolerance).
///
/// The value and its gradient, for SLSQP:
/// - Apart: FCL's GJK distance between the closest pieces, d = |p_a - p_b|, with witness points
///   p_a, p_b (world frame) and n = (p_a - p_b) / d; d(d)/dq = n^T (J_a(p_a) - J_b(p_b)) (the
///   envelope theorem, as the capsule rows). Between two convex pieces the difference p_a - p_b
///   is unique, so n varies continuously; the witness points may jump where faces are parallel,
///   which changes only the rotational part of the gradient (a subgradient either side).
/// - Overlapping, a hull (box or mesh piece) against any piece: the signed distance -depth by the
///   separating-axis test (polytope_penetration.hpp), with its witnesses and normal, so the value
///   stays continuous through 0 and the gradient pushes the pieces apart. FCL's EPA is not used:
///   libfcl 0.7.0 aborts on an assertion in it.
/// - Overlapping without a hull (two spheres): no normal; the row falls back to its capsules'
///   value (negative there, a lower bound), which has one.
/// - Where the active piece pair changes, the row is the minimum of its pairs: continuous, with a
///   kink. Where a row crosses the screen distance, its value jumps from the capsules' up to the
///   exact one; the row then has a slack of at least the screen distance on both sides, so it is
///   not active for the solver.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpc/constraints/pair_rules.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/convex_pieces.hpp>
#include <vpc/geometry/fcl_shape_distance.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// One row as ExactRows sees it: two bodies of two arms (or of one: self), or a body and an
/// obstacle.
struct ExactRowSpec {
  bool self = false;    ///< two bodies of one arm (the self-collision clearance and list).
  Index arm_a = 0;      ///< first arm.
  Index body_a = -1;    ///< its body (-1: the base).
  Index arm_b = -1;     ///< second arm (-1: an obstacle).
  Index body_b = -1;    ///< its body.
  Index obstacle = -1;  ///< the obstacle (-1: none).
};

/// The options of ExactRows: the clearances of the distance set, and FCL's.
struct ExactRowsOptions {
  double d_min = 0.0;           ///< arm-arm and arm-obstacle clearance no rule names, m.
  double self_d_min = 0.0;      ///< self-collision clearance no rule names, m.
  std::vector<PairRule> rules;  ///< clearances and exclusions per pair of links.
  std::vector<std::vector<DisabledPair>> self_disabled;  ///< per arm, or empty.
  FclShapesOptions fcl;                                  ///< FCL options.
};

/// The active piece pair of a row: its distance (signed), clearance, witnesses and normal.
struct ExactMember {
  double distance = std::numeric_limits<double>::infinity();  ///< metres.
  double d_min = 0.0;                                         ///< its clearance, metres.
  Vec3 point_a = Vec3::Zero();  ///< witness on arm_a's piece, world frame.
  Vec3 point_b = Vec3::Zero();  ///< witness on arm_b's piece or the obstacle.
  Vec3 normal = Vec3::Zero();   ///< d(distance)/d(translation of a), unit.
  Index body_a = -1;            ///< body of arm_a's piece.
  Index body_b = -1;            ///< body of arm_b's piece (an obstacle: unused).
};

/// @brief Adds sign * n^T J(x) to `row`, J(x) the linear-velocity Jacobian of the point x (world
/// frame) fixed in body `body` of the arm (-1: the base, a zero row).
template <typename Derived>
void add_body_point_gradient(const ArmModel<double>& model,
                             const ArmData<double>& data,
                             Index body,
                             const Vec3& x,
                             const Vec3& n,
                             double sign,
                             Eigen::MatrixBase<Derived> const& row) {
  LinkSegment point;  // a rigid segment of one point of the body: s = 0 gives J(x)
  point.start_joint = point.end_joint = -1;
  point.start_body = point.end_body = point.body = body;
  add_link_point_gradient(model, data, point, 0.0, x, n, sign, row);
}

/// @brief The exact members of the rows of a distance set: per arm, the convex pieces of its
/// collision shapes, and per row the piece pairs with their clearances.
///
/// Invariant: one list of members per row given to the constructor; a row with no member (a
/// body without shapes, or every pair excluded) is not exact (has() false).
class ExactRows {
 public:
  ExactRows() = default;

  /// @param[in] models     the arms (not null, outliving this object).
  /// @param[in] obstacles  the obstacles of the set, in its order.
  /// @param[in] rows       the rows, in the set's order.
  /// @param[in] options    clearances and FCL options.
  /// @throws vpc::InvalidArgument for a bad collision shape (convex_pieces()).
  ExactRows(const std::vector<const ArmModel<double>*>& models,
            const std::vector<Obstacle>& obstacles,
            const std::vector<ExactRowSpec>& rows,
            ExactRowsOptions options);

  /// Whether row i has exact members.
  bool has(std::size_t i) const { return i < members_.size() && !members_[i].empty(); }
  /// The pieces of arm a.
  const std::vector<ConvexPiece>& pieces(std::size_t a) const { return pieces_[a]; }

  /// @brief The member of row i with the least slack at `data` (FK done), obstacles at t.
  /// @return false if the row is not exact, or its active pair overlaps without a normal (two
  ///         primitives without a hull): the caller keeps its capsules' value then.
  bool evaluate(std::size_t i,
                const std::vector<const ArmData<double>*>& data,
                double t,
                ExactMember* out) const;

 private:
  struct Member {
    Index a = 0, b = -1;  // pieces of arm_a and arm_b (-1: the obstacle)
    double d_min = 0.0;
  };

  const ConvexPiece& piece(Index arm, Index i) const {
    return pieces_[static_cast<std::size_t>(arm)][static_cast<std::size_t>(i)];
  }

  bool disabled(Index arm, const std::string& l1, const std::string& l2) const;

  std::vector<Member> make_members(const ExactRowSpec& r) const;

  ExactRowsOptions options_;
  std::vector<std::vector<ConvexPiece>> pieces_;
  std::vector<FclLinkShapes> obstacle_shapes_;
  std::vector<Obstacle> obstacles_;
  std::vector<ExactRowSpec> specs_;
  std::vector<std::vector<Member>> members_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/constraints/exact_rows.hxx>
#endif
