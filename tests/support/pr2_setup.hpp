// Shared set-up of the tests and benchmarks: the PR2 arms of models/pr2_arms.urdf, the paper's
// configurations in the model's convention, square targets at z* = 1 m in front of a camera, and
// the scene of the closed-loop tests (the two PR2 arms of section 5.2 and their targets).
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

namespace vpc::test {

inline const std::string& models_dir() {
  static const std::string dir = VPC_MODELS_DIR;
  return dir;
}

/// The problem of the section 5.2-5.5 files, the paper's figures: the defaults with the desired
/// depth z* and every input free (Nc = Np = 5: 35 variables per PR2 arm).
inline VpcOptions section5_options() {
  VpcOptions o;
  o.depth = DepthPolicy::Desired;
  o.control_horizon = 0;
  return o;
}

/// One PR2 arm of models/pr2_arms.urdf, kinematics only: the tests of the paper's problem model
/// its links as the paper's segments (the default collision model on an arm without shapes).
inline ArmModel<double> pr2_arm(const std::string& side) {
  UrdfOptions kinematics;
  kinematics.collision = false;
  return ArmModel<double>::from_urdf_file(models_dir() + "/pr2_arms.urdf", "torso_lift_link",
                                          side + "_camera_optical_frame", kinematics);
}

/// One PR2 arm of models/pr2_arms.urdf with its collision shapes.
inline ArmModel<double> pr2_arm_shapes(const std::string& side) {
  return ArmModel<double>::from_urdf_file(models_dir() + "/pr2_arms.urdf", "torso_lift_link",
                                          side + "_camera_optical_frame");
}

/// Target of `model` seen at the goal configuration q_star (square of 0.1 m at 1 m).
inline SquareTarget target_at(const ArmModel<double>& model,
                              const VecX& q_star,
                              double depth = 1.0,
                              double side = 0.1) {
  ArmData<double> data(model);
  forward_kinematics(model, q_star, data);
  return square_target(data.base_T_tip, depth, side);
}

/// URDF joint vector of one PR2 arm (arm 0 = right, 1 = left) of a 14-vector in paper convention.
inline VecX pr2_urdf(const VecX& paper14, int arm) {
  return paper_to_urdf(paper14).segment(7 * arm, 7);
}

/// Arms with their tasks, simulated targets and start joints: what a controller and a Simulator
/// of a closed-loop test are built from (index a of each vector is arm a).
struct ArmScene {
  std::vector<ArmTask> tasks;
  std::vector<ArmModel<double>> models;
  std::vector<SimulatedTarget> targets;
  std::vector<VecX> q0;  ///< start joints (URDF convention)

  /// Adds an arm that starts at q_start and whose target is seen at q_star (URDF convention).
  void add_arm(ArmModel<double> model, const VecX& q_start, const VecX& q_star) {
    const SquareTarget t = target_at(model, q_star);
    tasks.push_back({model, t.s_star, t.z_star});
    targets.push_back({t.base_points, {}});
    models.push_back(std::move(model));
    q0.push_back(q_start);
  }

  /// Lifts the URDF's velocity limits of every arm, so that the later inputs reach the paper's
  /// 5 rad/s (tests of a solver path that the paper's problem takes).
  void without_velocity_limits() {
    for (std::size_t a = 0; a < models.size(); ++a) {
      ChainDescription chain = models[a].chain();
      for (ChainJoint& j : chain.joints) j.velocity_limit = std::numeric_limits<double>::infinity();
      models[a] = ArmModel<double>(chain).placed(models[a].world_T_base());
      tasks[a].model = models[a];
    }
  }

  /// The measurement of every arm of `sim` now: its joints, true features and depths (every
  /// point seen, captured now).
  std::vector<ArmMeasurement> measure(Simulator& sim) const {
    std::vector<ArmMeasurement> m;
    for (Index a = 0; a < sim.arms(); ++a) {
      const CameraMeasurement cm = sim.measure(a);
      m.push_back({sim.q(a), cm.s, cm.z});
    }
    return m;
  }
};

/// The two PR2 arms of sections 5.2-5.5 (arm 0 = right, 1 = left), their targets seen at q_star
/// (paper convention, 14 values). Start: q = 0, or q_init (paper convention, 14 values).
struct TwoPr2Arms : ArmScene {
  explicit TwoPr2Arms(const VecX& q_star = pr2_paper_q_star_5_2()) {
    for (int a = 0; a < 2; ++a) {
      add_arm(pr2_arm(a == 0 ? "r" : "l"), VecX::Zero(7), pr2_urdf(q_star, a));
    }
  }
  TwoPr2Arms(const VecX& q_star, const VecX& q_init) {
    for (int a = 0; a < 2; ++a) {
      add_arm(pr2_arm(a == 0 ? "r" : "l"), pr2_urdf(q_init, a), pr2_urdf(q_star, a));
    }
  }
};

}  // namespace vpc::test
