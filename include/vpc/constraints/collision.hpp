/// @file
/// @brief The distance set of the overlapping-workspace constraint, paper eq. (16): every link of
/// every arm against every link of every other arm, every link against every obstacle and, for
/// the robot's own shapes, the links of one arm that can meet each other; each distance with its
/// gradient with respect to the stacked joint vector of all arms.
///
/// The paper writes d = [d_{1,1|2,1}, ..., d_{1,m_q|2,m_q}], i.e. only links of the same index on
/// the two arms. A forearm can hit the other arm's upper arm as well, so vpc constrains *all* pairs
/// of links of different arms (4 x 4 = 16 for two PR2 arms) plus all link–obstacle pairs.
///
/// A *link* of the set is a group: the capsules of an arm fixed in one body frame
/// (geometry/link_geometry.hpp; a paper segment is a group of its own). Each row is a pair of
/// groups (or a group and an obstacle), and its value is that of its *active member*: the pair of
/// capsules (or capsule and obstacle) with the least slack d_k - d_min_k, each member having the
/// clearance the rules give it (constraints/pair_rules.hpp). Members the rules or the disabled
/// self-collision pairs leave out are not measured, and a row without members is not in the set;
/// pairs that no joint can move (two bases, a base and a static obstacle, two capsules of one
/// body) are never in it, nor an arm against the base of another arm on the same base (the two
/// arms of one robot share its torso: that pair is the arm's own self-collision pair).
///
/// Gradients come from the point Jacobians at the closest points of the active member (envelope
/// theorem): for d = |x_a - x_b| - r_a - r_b with closest points x_a, x_b and
/// n = (x_a - x_b) / |x_a - x_b|, d(d)/dq = n^T (J_a(x_a) - J_b(x_b)); for an obstacle,
/// normal^T J(x). A distance of 0 (crossing axes) has no gradient; its row is zero (see
/// distance_normal()). Where the active member changes, or the closest points jump (parallel
/// axes), the gradient is that of one side: the row is continuous, its gradient piecewise.
#pragma once

#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpc/constraints/exact_rows.hpp>
#include <vpc/constraints/pair_rules.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/fcl_distance.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// Kind of a pair of the distance set.
enum class DistancePairKind {
  ArmArm,         ///< a link of one arm and a link of another arm.
  ArmObstacle,    ///< a link of an arm and an obstacle.
  SelfCollision,  ///< two links of one arm.
};

/// One distance of the set: which links (and obstacle) it measures, and its label.
struct DistancePair {
  DistancePairKind kind = DistancePairKind::ArmArm;  ///< arm–arm, arm–obstacle or self.
  Index arm_a = 0;      ///< first arm (0-based, in the order given to DistanceSet).
  Index link_a = 0;     ///< link (group) of arm_a, an index of DistanceSet::groups(arm_a).
  Index arm_b = -1;     ///< second arm (ArmArm: > arm_a; SelfCollision: arm_a), else -1.
  Index link_b = -1;    ///< link (group) of arm_b (SelfCollision: > link_a), else -1.
  Index obstacle = -1;  ///< obstacle index (ArmObstacle), else -1.
  std::string label;    ///< "link_a|link_b" or "link_a|obstacle name", for logs and messages.
};

/// A link of the distance set: the capsules of one arm fixed in one body frame.
struct LinkGroup {
  std::string name;            ///< label: the name of its first capsule.
  Index body = 0;              ///< the body frame (-1: the base).
  std::vector<Index> members;  ///< its capsules, indices of the arm's LinkGeometry.
};

/// Options of DistanceSet, in the style of fcl::DistanceRequest.
struct DistanceSetOptions {
  bool inter_arm = true;        ///< include every link pair of different arms.
  bool obstacles = true;        ///< include every link–obstacle pair.
  bool self_collision = false;  ///< include the link pairs of one arm not in self_disabled (the
                                ///< capsules fitted to shapes; not the paper's segments).
  double link_radius = 0.0;     ///< radius of every link capsule when the links are generated, m.
  double d_min = 0.0;           ///< clearance of the arm–arm and arm–obstacle pairs no rule
                                ///< names, m (VpcOptions::d_min).
  double self_d_min = 0.0;      ///< clearance of the self-collision pairs no rule names, m.
  std::vector<PairRule> rules;  ///< clearances and exclusions per pair.
  /// Per arm (empty, or one list per arm): the URDF link pairs never checked for self-collision.
  std::vector<std::vector<DisabledPair>> self_disabled;
  FclDistanceOptions fcl;  ///< options of the FCL queries (boxes, cylinders, capsules).
  /// CollisionModel::Mixed: the rows whose capsule slack is below exact_screen take the value of
  /// the URDF shapes' convex pieces (constraints/exact_rows.hpp) instead of the capsules'.
  bool exact_shapes = false;
  double exact_screen = 0.05;  ///< capsule slack (m) below which a row is measured exactly.
};

/// @brief The distances d (metres, signed: negative = overlap), their clearances d_min and their
/// Jacobian J_d_q that eq. (16) bounds, d >= d_min, for n arms placed in one world frame and a
/// set of obstacles.
///
/// Invariants: size() pairs in a fixed order — inter-arm pairs first (arm a < arm b, then link of
/// a, then link of b), then link–obstacle pairs (arm, link, obstacle), then self-collision pairs
/// (arm, link i < link j); J_d_q has size() rows and total_dof() columns, the arms' joints
/// stacked in the order of the models (arm 1 first). The arm models must outlive the set.
/// compute() allocates nothing on the heap except inside FCL for box, cylinder and capsule
/// obstacles; sphere obstacles (the paper's point) are native.
class DistanceSet {
 public:
  /// @brief Distance set with the paper's links generated from the models (all of radius
  /// options.link_radius).
  /// @param[in] models     the arms, in the order of the stacked joint vector; not null.
  /// @param[in] obstacles  the obstacles (validated by their factories).
  /// @param[in] options    which pairs, link radius, clearances, FCL options.
  /// @throws vpc::InvalidArgument for a null model, a bad radius, or a rule as below.
  DistanceSet(std::vector<const ArmModel<double>*> models,
              std::vector<Obstacle> obstacles,
              const DistanceSetOptions& options = {})
      : DistanceSet(
            models, make_links(models, options.link_radius), std::move(obstacles), options) {}

  /// @brief Distance set with the given link geometries (fitted capsules, per-link radii, names).
  /// @param[in] models     the arms; not null.
  /// @param[in] links      one LinkGeometry per arm, built for that arm's model.
  /// @param[in] obstacles  the obstacles.
  /// @param[in] options    which pairs, clearances, FCL options (link_radius is not used here).
  /// @throws vpc::InvalidArgument for a null model, a geometry that does not match its model, a
  ///         clearance that is not finite and >= 0, a rule naming an arm, link or obstacle that
  ///         does not exist, or a disabled pair naming a link the arm does not have.
  DistanceSet(std::vector<const ArmModel<double>*> models,
              std::vector<LinkGeometry<double>> links,
              std::vector<Obstacle> obstacles,
              const DistanceSetOptions& options = {});

  /// Number of distances.
  Index size() const { return static_cast<Index>(pairs_.size()); }
  /// Number of arms.
  Index arms() const { return static_cast<Index>(models_.size()); }
  /// Columns of J_d_q: the joints of all arms.
  Index total_dof() const { return total_dof_; }
  /// Column of arm a's first joint in J_d_q. @throws vpc::InvalidArgument if arm is out of range.
  Index dof_offset(Index arm) const {
    return offsets_[checked(arm, arms(), "DistanceSet::dof_offset", "arm")];
  }
  /// Pair i (which links, which obstacle, label). @throws vpc::InvalidArgument if out of range.
  const DistancePair& pair(Index i) const {
    return pairs_[checked(i, size(), "DistanceSet::pair", "pair")];
  }
  /// Label of pair i, e.g. "r_upper_arm_roll|l_forearm_roll". @throws as pair().
  const std::string& label(Index i) const {
    return pairs_[checked(i, size(), "DistanceSet::label", "pair")].label;
  }
  /// The capsules of arm a. @throws vpc::InvalidArgument if arm is out of range.
  const LinkGeometry<double>& links(Index arm) const {
    return links_[checked(arm, arms(), "DistanceSet::links", "arm")];
  }
  /// The links (groups of capsules) of arm a. @throws vpc::InvalidArgument if out of range.
  const std::vector<LinkGroup>& groups(Index arm) const {
    return groups_[checked(arm, arms(), "DistanceSet::groups", "arm")];
  }
  /// The obstacles, with their FCL geometry.
  const std::vector<FclObstacle>& obstacles() const { return obstacles_; }
  /// The options.
  const DistanceSetOptions& options() const { return options_; }

  /// @brief Every distance, its clearance and its gradient at the arms' configurations in
  /// `data`, obstacles at time t.
  /// @param[in]  data   FK results of each arm (forward_kinematics() done by the caller), in
  ///                    the order of the models; not null.
  /// @param[in]  t      time at which moving obstacles are evaluated, seconds.
  /// @param[out] d      size() distances, metres (surface to surface, negative when overlapping):
  ///                    each row's active member.
  /// @param[out] d_min  size() clearances of those members, metres (nullptr: not wanted).
  /// @param[out] J_d_q  size() x total_dof() Jacobian d(d)/dq; rows of zero distances are zero.
  /// @throws vpc::InvalidArgument on size mismatches, a null data or a non-finite t (checked
  ///         before any work). The configurations are not scanned for NaN (hot path: the
  ///         controller validates its measurements); a non-finite configuration gives NaN rows.
  /// @note Paper eq. (16). No heap allocation for sphere obstacles.
  void compute(const std::vector<const ArmData<double>*>& data,
               double t,
               Eigen::Ref<VecX> d,
               VecX* d_min,
               Eigen::Ref<MatX> J_d_q) const;

  /// The same without the clearances.
  void compute(const std::vector<const ArmData<double>*>& data,
               double t,
               Eigen::Ref<VecX> d,
               Eigen::Ref<MatX> J_d_q) const {
    compute(data, t, d, nullptr, J_d_q);
  }

 private:
  // One measured pair of a row: two capsules, or a capsule and an obstacle, with its clearance.
  struct MemberPair {
    Index capsule_a = 0, capsule_b = -1;  // capsules of arm_a and arm_b (-1: an obstacle)
    double d_min = 0.0;
  };
  // A row: its members. Every member of a row has the row's arms and obstacle.
  struct Row {
    std::vector<MemberPair> members;
  };
  // The active member of a row at one configuration.
  struct Member {
    Index arm_a = 0, arm_b = -1, obstacle = -1, capsule_a = 0, capsule_b = -1;
    double distance = 0.0, d_min = 0.0;
    double s = 0.0, t = 0.0;  // parameters of the closest points on the two axes
    Vec3 x_a = Vec3::Zero(), x_b = Vec3::Zero(), normal = Vec3::Zero();
    bool normal_defined = false;
  };

  // Row `row` (pair p) from its exact members, if they give it a value with a gradient.
  bool exact_row(std::size_t p,
                 const std::vector<const ArmData<double>*>& data,
                 double t,
                 Index row,
                 Eigen::Ref<VecX>& d,
                 VecX* d_min,
                 Eigen::Ref<MatX>& J_d_q) const;

  // The exact members of every row (CollisionModel::Mixed); a paper segment's group has none.
  void build_exact();

  const LinkSegment& capsule(std::size_t arm, Index i) const {
    return links_[arm].links()[static_cast<std::size_t>(i)];
  }

  void check_compute(const std::vector<const ArmData<double>*>& data,
                     double t,
                     const Eigen::Ref<VecX>& d,
                     const Eigen::Ref<MatX>& J_d_q) const;

  // The member of row p with the least slack d - d_min at `data` and t.
  Member active_member(std::size_t p,
                       const std::vector<const ArmData<double>*>& data,
                       double t) const;

  static std::size_t checked(Index i, Index n, const char* where, const char* what);

  static std::vector<LinkGeometry<double>> make_links(const std::vector<const ArmModel<double>*>& m,
                                                      double radius);

  // The groups of an arm: its capsules by body, in the order of their first capsule; a paper
  // segment is a group of its own (two segments share a body where a prismatic joint stretches
  // the first).
  static std::vector<LinkGroup> make_groups(const LinkGeometry<double>& links);

  void validate_options() const;

  // The URDF links of arm `arm` (-1: every arm) that have capsules, for messages.
  std::string link_names(Index arm) const;

  // Whether arms a and b stand on one base: the same base link, placed at the same pose.
  bool shared_base(Index a, Index b) const;

  bool self_disabled(std::size_t arm, const std::string& l1, const std::string& l2) const;

  // Adds the row of groups (a, i) and (b, j) with the members the rules keep, if any.
  void add_link_row(DistancePairKind kind, Index a, Index i, Index b, Index j);

  void build_pairs();

  std::vector<const ArmModel<double>*> models_;
  std::vector<LinkGeometry<double>> links_;
  std::vector<std::vector<LinkGroup>> groups_;
  std::vector<FclObstacle> obstacles_;
  DistanceSetOptions options_;
  std::vector<Index> offsets_;
  Index total_dof_ = 0;
  std::vector<DistancePair> pairs_;
  std::vector<Row> rows_;
  std::shared_ptr<const ExactRows> exact_;  // CollisionModel::Mixed, else null
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/constraints/collision.hxx>
#endif
