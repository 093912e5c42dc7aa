/// @file
/// @brief The ground truth of the distance constraints on the robot's own collision shapes: the
/// exact clearances between the URDF's shapes (meshes and primitives, FCL), of the arms, to the
/// obstacles and within each arm, independently of the controller's representation of them.
///
/// The pairs are those the controller's rows promise to keep apart (constraints/collision.hpp):
/// every link of an arm against every link of every other arm (not two bases, not an arm against
/// the base it shares with the other), every link against every obstacle (not a base against a
/// static one), and the link pairs of one arm that its self-collision list does not disable;
/// each with the clearance the rules give it, and without the pairs they leave out. A body whose
/// links have no `<collision>` is measured as its paper segments (capsules of the paper's radius,
/// at least 1 nm).
#pragma once

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <vpc/constraints/pair_rules.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/fcl_shape_distance.hpp>
#include <vpc/geometry/fcl_shapes.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// Which pairs a ShapeTruth measures, and their clearances (as the controller's options).
struct ShapeTruthOptions {
  bool inter_arm = true;        ///< the links of different arms.
  bool obstacles = true;        ///< the links and the obstacles.
  bool self_collision = true;   ///< the link pairs of one arm not disabled.
  double d_min = 0.1;           ///< clearance of the arm-arm and arm-obstacle pairs, m.
  double self_d_min = 0.0;      ///< clearance of the self-collision pairs, m.
  double paper_radius = 0.0;    ///< radius of the paper segments of shapeless bodies, m.
  std::vector<PairRule> rules;  ///< clearances and exclusions per pair.
  /// Per arm (empty, or one list per arm): the URDF link pairs not checked for self-collision.
  std::vector<std::vector<DisabledPair>> self_disabled;
  FclShapesOptions fcl;  ///< FCL options.
};

/// The true clearances of one instant, per kind of pair (+infinity: no pair of that kind).
struct ShapeClearances {
  double arms = std::numeric_limits<double>::infinity();  ///< least distance between two arms.
  std::vector<double> obstacle;  ///< per arm, its least distance to an obstacle.
  std::vector<double> self;      ///< per arm, its least distance between two of its links.
  /// Least slack distance - clearance of every measured pair (< 0: a clearance is not kept), and
  /// the pair, e.g. "arm 1 r_forearm_link | arm 2 l_forearm_link".
  double slack = std::numeric_limits<double>::infinity();
  std::string slack_pair;
  double arms_slack = std::numeric_limits<double>::infinity();      ///< least slack, arm-arm.
  double obstacle_slack = std::numeric_limits<double>::infinity();  ///< least slack, obstacles.
  double self_slack = std::numeric_limits<double>::infinity();      ///< least slack, self.

  /// The least distance of any arm to an obstacle.
  double min_obstacle() const { return least(obstacle); }
  /// The least distance between two links of one arm, over the arms.
  double min_self() const { return least(self); }

 private:
  static double least(const std::vector<double>& v);
};

/// @brief The exact clearances between the URDF's collision shapes of several arms and a set of
/// obstacles, measured at the arms' true configurations.
///
/// State: the FCL geometry of every link and obstacle, built once, and the list of measured
/// pairs grouped by kind and clearance (fcl_minimum_distance() runs once per group, exact and
/// best first). measure() keeps nothing between calls.
class ShapeTruth {
 public:
  /// @param[in] models     the arms (placed in one world frame), in order; not null, outliving
  ///                       this object.
  /// @param[in] obstacles  the obstacles.
  /// @param[in] options    the pairs and clearances (the controller's).
  /// @throws vpc::InvalidArgument for a null model, a shape out of range, or a list of disabled
  ///         pairs per arm of the wrong size.
  ShapeTruth(std::vector<const ArmModel<double>*> models,
             std::vector<Obstacle> obstacles,
             ShapeTruthOptions options = {});

  /// Number of arms.
  Index arms() const { return static_cast<Index>(models_.size()); }
  /// Number of measured pairs.
  Index pairs() const;

  /// @brief The clearances at the arms' configurations `data` (FK done by the caller, in the
  /// models' order), obstacles at time t.
  /// @throws vpc::InvalidArgument for a data vector of the wrong size or a null entry.
  ShapeClearances measure(const std::vector<const ArmData<double>*>& data, double t) const;

 private:
  enum class Kind { Arms, Obstacle, Self };
  // One measured pair: link i of arm a, and link j of arm b (b = -1: obstacle j).
  struct Pair {
    Index arm_a = 0, link_a = 0, arm_b = -1, link_b = 0;
  };
  // The pairs of one kind and one clearance (and one arm for the obstacles and self pairs, so
  // that each arm's least distance comes out).
  struct Group {
    Kind kind = Kind::Arms;
    double d_min = 0.0;
    Index arm = -1;
    std::vector<Pair> pairs;
  };

  // A URDF link of an arm, as measured: its shapes, or its paper segment, and its name.
  struct Link {
    std::string name;
    FclLinkShapes shapes;
  };

  std::vector<Link> arm_links(const ArmModel<double>& model) const;

  static bool shared_base(const ArmModel<double>& a, const ArmModel<double>& b) {
    return a.base_link() == b.base_link() && a.world_T_base().matrix() == b.world_T_base().matrix();
  }

  bool self_disabled(std::size_t arm, const std::string& l1, const std::string& l2) const;

  void add(Kind kind, Index arm, double d_min, const Pair& p);

  void build_groups();

  FclLinkPair pose(const Pair& p,
                   const std::vector<const ArmData<double>*>& data,
                   const std::vector<Pose>& obstacle_poses) const;

  std::string label(const Pair& p) const;

  // The least distance of the group's kind, per arm where the kind has one.
  static void least_per_arm(const Group& g, double d, ShapeClearances& out);

  std::vector<const ArmModel<double>*> models_;
  ShapeTruthOptions options_;
  std::vector<std::vector<Link>> links_;  // per arm, its measured links
  std::vector<Obstacle> obstacles_;
  std::vector<FclLinkShapes> obstacle_shapes_;
  std::vector<Group> groups_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/simulation/shape_truth.hxx>
#endif
