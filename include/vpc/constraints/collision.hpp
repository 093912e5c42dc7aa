/// @file
/// @brief The distance set of the overlapping-workspace constraint, paper eq. (16): every link of
/// every arm against every link of every other arm, and every link against every obstacle, each
/// with its gradient with respect to the stacked joint vector of all arms.
///
/// The paper writes d = [d_{1,1|2,1}, ..., d_{1,m_q|2,m_q}], i.e. only links of the same index on
/// the two arms. A forearm can hit the other arm's upper arm as well, so vpc constrains *all* pairs
/// of links of different arms (4 x 4 = 16 for two PR2 arms) plus all link–obstacle pairs.
///
/// Gradients come from the point Jacobians at the closest points (envelope theorem): for
/// d = |x_a - x_b| - r_a - r_b with closest points x_a, x_b and n = (x_a - x_b) / |x_a - x_b|,
/// d(d)/dq = n^T (J_a(x_a) - J_b(x_b)); for an obstacle, normal^T J(x). A distance of 0 (crossing
/// links) has no gradient; its row is zero (see distance_normal()).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/fcl_distance.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// Kind of a pair of the distance set.
enum class DistancePairKind {
  ArmArm,       ///< a link of one arm and a link of another arm.
  ArmObstacle,  ///< a link of an arm and an obstacle.
};

/// One distance of the set: which links (and obstacle) it measures, and its label.
struct DistancePair {
  DistancePairKind kind = DistancePairKind::ArmArm;  ///< arm–arm or arm–obstacle.
  Index arm_a = 0;      ///< first arm (0-based, in the order given to DistanceSet).
  Index link_a = 0;     ///< link of arm_a (index in its LinkGeometry).
  Index arm_b = -1;     ///< second arm (ArmArm), else -1; arm_b > arm_a.
  Index link_b = -1;    ///< link of arm_b (ArmArm), else -1.
  Index obstacle = -1;  ///< obstacle index (ArmObstacle), else -1.
  std::string label;    ///< "link_a|link_b" or "link_a|obstacle name", for logs and messages.
};

/// Options of DistanceSet, in the style of fcl::DistanceRequest.
struct DistanceSetOptions {
  bool inter_arm = true;     ///< include every link pair of different arms.
  bool obstacles = true;     ///< include every link–obstacle pair.
  double link_radius = 0.0;  ///< radius of every link capsule when the links are generated, m.
  FclDistanceOptions fcl;    ///< options of the FCL queries (boxes, cylinders, capsules).
};

/// @brief The distances d (metres, signed: negative = overlap) and their Jacobian J_d_q that
/// eq. (16) bounds from below, for n arms sharing a base frame and a set of obstacles.
///
/// Invariants: size() pairs in a fixed order — inter-arm pairs first (arm a < arm b, then link of
/// a, then link of b), then link–obstacle pairs (arm, link, obstacle); J_d_q has size() rows and
/// total_dof() columns, the arms' joints stacked in the order of the models (arm 1 first). The
/// arm models must outlive the set. compute() allocates nothing on the heap except inside FCL for
/// box, cylinder and capsule obstacles; sphere obstacles (the paper's point) are native.
class DistanceSet {
 public:
  /// @brief Distance set with links generated from the models (all of radius
  /// options.link_radius).
  /// @param[in] models     the arms, in the order of the stacked joint vector; not null.
  /// @param[in] obstacles  the obstacles (validated by their factories).
  /// @param[in] options    which pairs, link radius, FCL options.
  /// @throws vpc::InvalidArgument for a null model or a bad radius.
  DistanceSet(std::vector<const ArmModel<double>*> models,
              std::vector<Obstacle> obstacles,
              const DistanceSetOptions& options = {})
      : DistanceSet(
            models, make_links(models, options.link_radius), std::move(obstacles), options) {}

  /// @brief Distance set with the given link geometries (per-link radii and names).
  /// @param[in] models     the arms; not null.
  /// @param[in] links      one LinkGeometry per arm, built for that arm's model.
  /// @param[in] obstacles  the obstacles.
  /// @param[in] options    which pairs and FCL options (link_radius is not used here).
  /// @throws vpc::InvalidArgument for a null model or a geometry that does not match its model.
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
    }
    total_dof_ = offset;
    for (Obstacle& o : obstacles) obstacles_.emplace_back(std::move(o), options_.fcl);
    build_pairs();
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
  /// The links of arm a. @throws vpc::InvalidArgument if arm is out of range.
  const LinkGeometry<double>& links(Index arm) const {
    return links_[checked(arm, arms(), "DistanceSet::links", "arm")];
  }
  /// The obstacles, with their FCL geometry.
  const std::vector<FclObstacle>& obstacles() const { return obstacles_; }
  /// The options.
  const DistanceSetOptions& options() const { return options_; }

  /// @brief Every distance and its gradient at the arms' configurations in `data`, obstacles at
  /// time t.
  /// @param[in]  data   FK results of each arm (forward_kinematics() done by the caller), in
  ///                    the order of the models; not null.
  /// @param[in]  t      time at which moving obstacles are evaluated, seconds.
  /// @param[out] d      size() distances, metres (surface to surface, negative when overlapping).
  /// @param[out] J_d_q  size() x total_dof() Jacobian d(d)/dq; rows of zero distances are zero.
  /// @throws vpc::InvalidArgument on size mismatches, a null data or a non-finite t (checked
  ///         before any work). The configurations are not scanned for NaN (hot path: the
  ///         controller validates its measurements); a non-finite configuration gives NaN rows.
  /// @note Paper eq. (16). No heap allocation for sphere obstacles.
  void compute(const std::vector<const ArmData<double>*>& data,
               double t,
               Eigen::Ref<VecX> d,
               Eigen::Ref<MatX> J_d_q) const {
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
    J_d_q.setZero();
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      const DistancePair& pr = pairs_[p];
      const Index row = static_cast<Index>(p);
      const std::size_t a = static_cast<std::size_t>(pr.arm_a);
      const LinkSegment& la = links_[a].links()[static_cast<std::size_t>(pr.link_a)];
      const ArmData<double>& da = *data[a];
      const Vec3 a0 = links_[a].start(da, pr.link_a), a1 = links_[a].end(da, pr.link_a);
      if (pr.kind == DistancePairKind::ArmArm) {
        const std::size_t b = static_cast<std::size_t>(pr.arm_b);
        const LinkSegment& lb = links_[b].links()[static_cast<std::size_t>(pr.link_b)];
        const ArmData<double>& db = *data[b];
        const SegmentDistance<double> r = segment_segment_distance(
            a0, a1, links_[b].start(db, pr.link_b), links_[b].end(db, pr.link_b));
        d(row) = r.distance - la.radius - lb.radius;
        Vec3 n;
        if (distance_normal(r.closest_a, r.closest_b, &n)) {
          add_link_point_gradient(*models_[a], da, la, r.s, r.closest_a, n, 1.0,
                                  J_d_q.row(row).segment(offsets_[a], models_[a]->dof()));
          add_link_point_gradient(*models_[b], db, lb, r.t, r.closest_b, n, -1.0,
                                  J_d_q.row(row).segment(offsets_[b], models_[b]->dof()));
        }
      } else {
        const LinkObstacleDistance r =
            obstacles_[static_cast<std::size_t>(pr.obstacle)].distance(a0, a1, la.radius, t);
        d(row) = r.distance;
        if (r.normal_defined) {
          add_link_point_gradient(*models_[a], da, la, r.t, r.link_p, r.normal, 1.0,
                                  J_d_q.row(row).segment(offsets_[a], models_[a]->dof()));
        }
      }
    }
  }

 private:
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

  void build_pairs() {
    const Index n = arms();
    if (options_.inter_arm) {
      for (Index a = 0; a < n; ++a) {
        for (Index b = a + 1; b < n; ++b) {
          for (Index i = 0; i < links(a).size(); ++i) {
            for (Index j = 0; j < links(b).size(); ++j) {
              DistancePair p;
              p.kind = DistancePairKind::ArmArm;
              p.arm_a = a;
              p.link_a = i;
              p.arm_b = b;
              p.link_b = j;
              p.label = links(a).link(i).name + "|" + links(b).link(j).name;
              pairs_.push_back(std::move(p));
            }
          }
        }
      }
    }
    if (options_.obstacles) {
      for (Index a = 0; a < n; ++a) {
        for (Index i = 0; i < links(a).size(); ++i) {
          for (std::size_t o = 0; o < obstacles_.size(); ++o) {
            DistancePair p;
            p.kind = DistancePairKind::ArmObstacle;
            p.arm_a = a;
            p.link_a = i;
            p.obstacle = static_cast<Index>(o);
            p.label = links(a).link(i).name + "|" + obstacles_[o].obstacle().name;
            pairs_.push_back(std::move(p));
          }
        }
      }
    }
  }

  std::vector<const ArmModel<double>*> models_;
  std::vector<LinkGeometry<double>> links_;
  std::vector<FclObstacle> obstacles_;
  DistanceSetOptions options_;
  std::vector<Index> offsets_;
  Index total_dof_ = 0;
  std::vector<DistancePair> pairs_;
};

}  // namespace vpc
