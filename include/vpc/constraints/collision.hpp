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
              const DistanceSetOptions& options = {})
      : models_(std::move(models)), links_(std::move(links)), options_(options) {
    const char* where = "DistanceSet";
    VPC_CHECK_SIZE(where, "link geometries (one per arm)", static_cast<long>(models_.size()),
                   static_cast<long>(links_.size()));
    Index offset = 0;
    for (std::size_t a = 0; a < models_.size(); ++a) {
      VPC_CHECK(models_[a] != nullptr, where, "model of arm " + std::to_string(a + 1) + " is null");
      VPC_CHECK_SIZE(where, ("joints of the link geometry of arm " + std::to_string(a + 1)).c_str(),
                     models_[a]->dof(), links_[a].dof());
      offsets_.push_back(offset);
      offset += models_[a]->dof();
      groups_.push_back(make_groups(links_[a]));
    }
    total_dof_ = offset;
    for (Obstacle& o : obstacles) obstacles_.emplace_back(std::move(o), options_.fcl);
    validate_options();
    build_pairs();
    if (options_.exact_shapes) build_exact();
  }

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
               Eigen::Ref<MatX> J_d_q) const {
    check_compute(data, t, d, J_d_q);
    if (d_min != nullptr) VPC_CHECK_SIZE("DistanceSet::compute", "d_min", size(), d_min->size());
    J_d_q.setZero();
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      const Member m = active_member(p, data, t);
      const Index row = static_cast<Index>(p);
      d(row) = m.distance;
      if (d_min != nullptr) (*d_min)(row) = m.d_min;
      if (exact_ && m.distance - m.d_min < options_.exact_screen &&
          exact_row(p, data, t, row, d, d_min, J_d_q)) {
        continue;
      }
      if (!m.normal_defined) continue;
      const std::size_t a = static_cast<std::size_t>(m.arm_a);
      add_link_point_gradient(*models_[a], *data[a], capsule(a, m.capsule_a), m.s, m.x_a, m.normal,
                              1.0, J_d_q.row(row).segment(offsets_[a], models_[a]->dof()));
      if (m.obstacle >= 0) continue;
      const std::size_t b = static_cast<std::size_t>(m.arm_b);
      add_link_point_gradient(*models_[b], *data[b], capsule(b, m.capsule_b), m.t, m.x_b, m.normal,
                              -1.0, J_d_q.row(row).segment(offsets_[b], models_[b]->dof()));
    }
  }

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
                 Eigen::Ref<MatX>& J_d_q) const {
    ExactMember e;
    if (!exact_->evaluate(p, data, t, &e)) return false;
    const DistancePair& pr = pairs_[p];
    d(row) = e.distance;
    if (d_min != nullptr) (*d_min)(row) = e.d_min;
    const std::size_t a = static_cast<std::size_t>(pr.arm_a);
    add_body_point_gradient(*models_[a], *data[a], e.body_a, e.point_a, e.normal, 1.0,
                            J_d_q.row(row).segment(offsets_[a], models_[a]->dof()));
    if (pr.obstacle >= 0) return true;
    const std::size_t b = static_cast<std::size_t>(pr.arm_b);
    add_body_point_gradient(*models_[b], *data[b], e.body_b, e.point_b, e.normal, -1.0,
                            J_d_q.row(row).segment(offsets_[b], models_[b]->dof()));
    return true;
  }

  // The exact members of every row (CollisionModel::Mixed); a paper segment's group has none.
  void build_exact() {
    const auto body = [&](Index arm, Index group) {
      const LinkGroup& g = groups_[static_cast<std::size_t>(arm)][static_cast<std::size_t>(group)];
      return capsule(static_cast<std::size_t>(arm), g.members.front()).start_joint < 0 ? g.body
                                                                                       : Index{-2};
    };
    std::vector<ExactRowSpec> specs;
    for (const DistancePair& p : pairs_) {
      ExactRowSpec s;
      s.self = p.kind == DistancePairKind::SelfCollision;
      s.arm_a = p.arm_a;
      s.body_a = body(p.arm_a, p.link_a);
      s.arm_b = p.arm_b;
      s.body_b = p.arm_b >= 0 ? body(p.arm_b, p.link_b) : -1;
      s.obstacle = p.obstacle;
      specs.push_back(s);
    }
    std::vector<Obstacle> obstacles;
    for (const FclObstacle& o : obstacles_) obstacles.push_back(o.obstacle());
    exact_ = std::make_shared<const ExactRows>(
        models_, obstacles, specs,
        ExactRowsOptions{options_.d_min, options_.self_d_min, options_.rules,
                         options_.self_disabled, FclShapesOptions{}});
  }

  const LinkSegment& capsule(std::size_t arm, Index i) const {
    return links_[arm].links()[static_cast<std::size_t>(i)];
  }

  void check_compute(const std::vector<const ArmData<double>*>& data,
                     double t,
                     const Eigen::Ref<VecX>& d,
                     const Eigen::Ref<MatX>& J_d_q) const {
    const char* where = "DistanceSet::compute";
    VPC_CHECK(std::isfinite(t), where,
              "t = " + detail::to_text(t) + "; expected a finite time in s");
    VPC_CHECK_SIZE(where, "arm data (one per arm)", static_cast<long>(models_.size()),
                   static_cast<long>(data.size()));
    VPC_CHECK_SIZE(where, "distance vector d", size(), d.size());
    VPC_CHECK_SIZE(where, "rows of J_d_q", size(), J_d_q.rows());
    VPC_CHECK_SIZE(where, "columns of J_d_q", total_dof_, J_d_q.cols());
    for (std::size_t a = 0; a < data.size(); ++a) {
      VPC_CHECK(data[a] != nullptr, where, "data of arm " + std::to_string(a + 1) + " is null");
      VPC_CHECK_SIZE(where, "joints of the arm data", models_[a]->dof(), data[a]->q.size());
    }
  }

  // The member of row p with the least slack d - d_min at `data` and t.
  Member active_member(std::size_t p,
                       const std::vector<const ArmData<double>*>& data,
                       double t) const {
    const DistancePair& pr = pairs_[p];
    const std::size_t a = static_cast<std::size_t>(pr.arm_a);
    const ArmData<double>& da = *data[a];
    Member best;
    double best_slack = std::numeric_limits<double>::infinity();
    bool first = true;
    for (const MemberPair& mp : rows_[p].members) {
      const LinkSegment& la = capsule(a, mp.capsule_a);
      const Vec3 a0 = links_[a].start(da, mp.capsule_a), a1 = links_[a].end(da, mp.capsule_a);
      Member m;
      m.arm_a = pr.arm_a;
      m.capsule_a = mp.capsule_a;
      m.d_min = mp.d_min;
      if (pr.kind == DistancePairKind::ArmObstacle) {
        const LinkObstacleDistance r =
            obstacles_[static_cast<std::size_t>(pr.obstacle)].distance(a0, a1, la.radius, t);
        m.obstacle = pr.obstacle;
        m.distance = r.distance;
        m.s = r.t;
        m.x_a = r.link_p;
        m.normal = r.normal;
        m.normal_defined = r.normal_defined;
      } else {
        const std::size_t b = static_cast<std::size_t>(pr.arm_b);
        const ArmData<double>& db = *data[b];
        const LinkSegment& lb = capsule(b, mp.capsule_b);
        const SegmentDistance<double> r = segment_segment_distance(
            a0, a1, links_[b].start(db, mp.capsule_b), links_[b].end(db, mp.capsule_b));
        m.arm_b = pr.arm_b;
        m.capsule_b = mp.capsule_b;
        m.distance = r.distance - la.radius - lb.radius;
        m.s = r.s;
        m.t = r.t;
        m.x_a = r.closest_a;
        m.x_b = r.closest_b;
        m.normal_defined = distance_normal(r.closest_a, r.closest_b, &m.normal);
      }
      const double slack = m.distance - m.d_min;
      if (first || slack < best_slack || std::isnan(slack)) {
        best = m;
        best_slack = slack;
        first = false;
        if (std::isnan(slack)) break;  // a non-finite configuration: report it as such
      }
    }
    return best;
  }

  static std::size_t checked(Index i, Index n, const char* where, const char* what) {
    VPC_CHECK(i >= 0 && i < n, where,
              std::string(what) + " index " + std::to_string(i) + " out of range; expected 0 .. " +
                  std::to_string(n - 1));
    return static_cast<std::size_t>(i);
  }

  static std::vector<LinkGeometry<double>> make_links(const std::vector<const ArmModel<double>*>& m,
                                                      double radius) {
    VPC_CHECK(std::isfinite(radius) && radius >= 0.0, "DistanceSet",
              "options.link_radius = " + detail::to_text(radius) +
                  "; expected a finite radius >= 0 m (0 for bare segments)");
    std::vector<LinkGeometry<double>> links;
    for (std::size_t a = 0; a < m.size(); ++a) {
      VPC_CHECK(m[a] != nullptr, "DistanceSet",
                "model of arm " + std::to_string(a + 1) + " is null");
      links.emplace_back(*m[a], radius);
    }
    return links;
  }

  // The groups of an arm: its capsules by body, in the order of their first capsule; a paper
  // segment is a group of its own (two segments share a body where a prismatic joint stretches
  // the first).
  static std::vector<LinkGroup> make_groups(const LinkGeometry<double>& links) {
    std::vector<LinkGroup> groups;
    for (Index i = 0; i < links.size(); ++i) {
      const LinkSegment& l = links.links()[static_cast<std::size_t>(i)];
      auto g = std::find_if(groups.begin(), groups.end(), [&](const LinkGroup& x) {
        return l.start_joint < 0 && x.body == l.body &&
               links.links()[static_cast<std::size_t>(x.members.front())].start_joint < 0;
      });
      if (g == groups.end()) {
        groups.push_back({l.name, l.body, {}});
        g = groups.end() - 1;
      }
      g->members.push_back(i);
    }
    return groups;
  }

  void validate_options() const {
    const char* where = "DistanceSet";
    VPC_CHECK(
        std::isfinite(options_.d_min) && options_.d_min >= 0.0, where,
        "options.d_min = " + detail::to_text(options_.d_min) + "; expected a finite value >= 0 m");
    VPC_CHECK(std::isfinite(options_.self_d_min) && options_.self_d_min >= 0.0, where,
              "options.self_d_min = " + detail::to_text(options_.self_d_min) +
                  "; expected a finite value >= 0 m");
    VPC_CHECK(options_.self_disabled.empty() || options_.self_disabled.size() == models_.size(),
              where,
              "options.self_disabled has " + std::to_string(options_.self_disabled.size()) +
                  " lists; expected none or one per arm (" + std::to_string(models_.size()) + ")");
    const auto has_link = [&](const LinkMatch& m) {
      if (m.link.empty()) return true;
      for (std::size_t a = 0; a < links_.size(); ++a) {
        if (m.arm >= 0 && static_cast<std::size_t>(m.arm) != a) continue;
        for (const LinkSegment& l : links_[a].links()) {
          if (l.link == m.link) return true;
        }
      }
      return false;
    };
    for (std::size_t r = 0; r < options_.rules.size(); ++r) {
      const PairRule& rule = options_.rules[r];
      const std::string what = detail::rule_text(options_.rules, r);
      VPC_CHECK(!rule.d_min || (std::isfinite(*rule.d_min) && *rule.d_min >= 0.0), where,
                what + ": d_min = " + detail::to_text(rule.d_min ? *rule.d_min : 0.0) +
                    "; expected a finite clearance >= 0 m, or none to leave the pairs out");
      for (const LinkMatch* m : {&rule.a, &rule.b}) {
        VPC_CHECK(m->arm >= -1 && m->arm < arms(), where,
                  what + ": arm " + std::to_string(m->arm) +
                      " out of range; expected -1 (any) .. " + std::to_string(arms() - 1));
        VPC_CHECK(has_link(*m), where,
                  what + ": no arm" + (m->arm >= 0 ? " " + std::to_string(m->arm + 1) : "") +
                      " has a link '" + m->link +
                      "' with collision geometry; expected a URDF "
                      "link name of the arm's chain (" +
                      link_names(m->arm) + ")");
      }
      if (!rule.obstacle.empty() && rule.obstacle != "*") {
        bool found = false;
        for (const FclObstacle& o : obstacles_) found = found || o.obstacle().name == rule.obstacle;
        VPC_CHECK(found, where,
                  what + ": no obstacle is named '" + rule.obstacle +
                      "'; expected the name of an obstacle, or \"*\" for any");
      }
    }
    for (std::size_t a = 0; a < options_.self_disabled.size(); ++a) {
      for (const DisabledPair& dp : options_.self_disabled[a]) {
        for (const std::string* l : {&dp.link1, &dp.link2}) {
          VPC_CHECK(has_link({static_cast<Index>(a), *l}), where,
                    "arm " + std::to_string(a + 1) + ": disabled self-collision pair '" + dp.link1 +
                        "' / '" + dp.link2 + "' names link '" + *l +
                        "', which the arm does not have; expected one of " +
                        link_names(static_cast<Index>(a)));
        }
      }
    }
  }

  // The URDF links of arm `arm` (-1: every arm) that have capsules, for messages.
  std::string link_names(Index arm) const {
    std::string s;
    for (std::size_t a = 0; a < links_.size(); ++a) {
      if (arm >= 0 && static_cast<std::size_t>(arm) != a) continue;
      for (const LinkSegment& l : links_[a].links()) {
        const std::string q = "'" + l.link + "'";
        if (s.find(q) == std::string::npos) s += (s.empty() ? "" : ", ") + q;
      }
    }
    return s.empty() ? "none" : s;
  }

  // Whether arms a and b stand on one base: the same base link, placed at the same pose.
  bool shared_base(Index a, Index b) const {
    const ArmModel<double>& ma = *models_[static_cast<std::size_t>(a)];
    const ArmModel<double>& mb = *models_[static_cast<std::size_t>(b)];
    return ma.base_link() == mb.base_link() &&
           ma.world_T_base().matrix() == mb.world_T_base().matrix();
  }

  bool self_disabled(std::size_t arm, const std::string& l1, const std::string& l2) const {
    if (options_.self_disabled.empty()) return false;
    for (const DisabledPair& dp : options_.self_disabled[arm]) {
      if ((dp.link1 == l1 && dp.link2 == l2) || (dp.link1 == l2 && dp.link2 == l1)) return true;
    }
    return false;
  }

  // Adds the row of groups (a, i) and (b, j) with the members the rules keep, if any.
  void add_link_row(DistancePairKind kind, Index a, Index i, Index b, Index j) {
    const LinkGroup& ga = groups_[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)];
    const LinkGroup& gb = groups_[static_cast<std::size_t>(b)][static_cast<std::size_t>(j)];
    if (ga.body < 0 && gb.body < 0) return;  // two bases: nothing moves them
    // Arms on one base (the two arms of one robot, rooted at its torso) share the base's shapes:
    // an arm against the other's base is against its own, a self-collision pair.
    const bool self = kind == DistancePairKind::SelfCollision;
    if (!self && (ga.body < 0 || gb.body < 0) && shared_base(a, b)) return;
    Row row;
    for (const Index ca : ga.members) {
      for (const Index cb : gb.members) {
        const LinkSegment& sa = capsule(static_cast<std::size_t>(a), ca);
        const LinkSegment& sb = capsule(static_cast<std::size_t>(b), cb);
        const std::string &la = sa.link, &lb = sb.link;
        // The paper's segments have no volume to collide with their own arm.
        if (self && (sa.start_joint >= 0 || sb.start_joint >= 0)) continue;
        if (self && self_disabled(static_cast<std::size_t>(a), la, lb)) continue;
        const std::optional<double> dmin = detail::rule_clearance(
            options_.rules, a, la, b, lb, nullptr, self ? options_.self_d_min : options_.d_min);
        if (dmin) row.members.push_back({ca, cb, *dmin});
      }
    }
    if (row.members.empty()) return;
    DistancePair p;
    p.kind = kind;
    p.arm_a = a;
    p.link_a = i;
    p.arm_b = b;
    p.link_b = j;
    p.label = ga.name + "|" + gb.name;
    pairs_.push_back(std::move(p));
    rows_.push_back(std::move(row));
  }

  void build_pairs() {
    const Index n = arms();
    const auto group_count = [&](Index a) {
      return static_cast<Index>(groups_[static_cast<std::size_t>(a)].size());
    };
    for (Index a = 0; options_.inter_arm && a < n; ++a) {
      for (Index b = a + 1; b < n; ++b) {
        for (Index i = 0; i < group_count(a); ++i) {
          for (Index j = 0; j < group_count(b); ++j) {
            add_link_row(DistancePairKind::ArmArm, a, i, b, j);
          }
        }
      }
    }
    for (Index a = 0; options_.obstacles && a < n; ++a) {
      for (Index i = 0; i < group_count(a); ++i) {
        const LinkGroup& g = groups_[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)];
        for (std::size_t o = 0; o < obstacles_.size(); ++o) {
          const Obstacle& obstacle = obstacles_[o].obstacle();
          if (g.body < 0 && !obstacle.motion) continue;  // a base and a static obstacle
          Row row;
          for (const Index c : g.members) {
            const std::string& l = capsule(static_cast<std::size_t>(a), c).link;
            const std::optional<double> dmin = detail::rule_clearance(
                options_.rules, a, l, -1, "", &obstacle.name, options_.d_min);
            if (dmin) row.members.push_back({c, -1, *dmin});
          }
          if (row.members.empty()) continue;
          DistancePair p;
          p.kind = DistancePairKind::ArmObstacle;
          p.arm_a = a;
          p.link_a = i;
          p.obstacle = static_cast<Index>(o);
          p.label = g.name + "|" + obstacle.name;
          pairs_.push_back(std::move(p));
          rows_.push_back(std::move(row));
        }
      }
    }
    for (Index a = 0; options_.self_collision && a < n; ++a) {
      for (Index i = 0; i < group_count(a); ++i) {
        for (Index j = i + 1; j < group_count(a); ++j) {
          add_link_row(DistancePairKind::SelfCollision, a, i, a, j);
        }
      }
    }
  }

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
