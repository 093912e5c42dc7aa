// A closed loop in which the paper's segments let two UR5 arms come closer than d_min on their
// own collision shapes, and the default fitted capsules do not: both checked in the ground truth
// on the URDF's shapes (ShapeTruth, FCL), at every applied step.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/simulation/shape_truth.hpp>
#include <vpc/vpc.hpp>

namespace {

// Two models/ur5.urdf arms 0.8 m apart facing each other, started at one configuration (the
// camera looking down on its own side) and sent to goals past the middle of the cell: the forearms
// cross (example 06, models/ur5.urdf, seed 1, pair 1).
struct UrCrossingCell {
  std::vector<vpc::ArmModel<double>> arms;
  vpc::VecX start =
      (vpc::VecX(6) << -1.0850, -1.6385, 1.5027, -0.6696, -1.0752, -0.1772).finished();
  vpc::VecX goal[2] = {
      (vpc::VecX(6) << -0.582554, -1.756374, 1.856359, -1.593004, -0.873293, -0.587696).finished(),
      (vpc::VecX(6) << -0.764486, -1.769074, 1.528213, -1.592595, -1.131301, -0.219689).finished()};

  UrCrossingCell() {
    const auto arm = vpc::ArmModel<double>::from_urdf_file(
        std::string(VPC_MODELS_DIR) + "/ur5.urdf", "base_link", "camera_optical_frame");
    arms.push_back(arm.placed(vpc::Pose::Identity()));
    arms.push_back(arm.placed(vpc::Pose(Eigen::Translation3d(0.8, 0, 0)) *
                              Eigen::AngleAxisd(M_PI, vpc::Vec3::UnitZ())));
  }

  struct Outcome {
    bool converged = false;
    double least_slack = 1e9;  // true distance - clearance, least over the states reached
    std::string pair;
  };

  // The loop with the default options but `model`; a 1 s deadline leaves every solve to its
  // evaluation cap, so that the outcome does not depend on the machine.
  Outcome run(vpc::CollisionModel model) const {
    vpc::VpcOptions options;
    options.collision_model = model;
    vpc::ControllerOptions controller_options;
    controller_options.max_time_s = 1.0;
    std::vector<vpc::ArmTask> tasks;
    std::vector<vpc::SimulatedTarget> targets;
    for (int a = 0; a < 2; ++a) {
      vpc::ArmData<double> d(arms[a]);
      vpc::forward_kinematics(arms[a], goal[a], d);
      const vpc::SquareTarget t = vpc::square_target(d.base_T_tip, 0.25, 0.05);
      tasks.push_back({arms[a], t.s_star, t.z_star});
      targets.push_back({t.base_points, {}});
    }
    vpc::VpcController controller(tasks, {}, options, controller_options);
    // The ground truth: the URDF's shapes, d_min between the arms, the capsule model's
    // self-collision pairs (the same in both runs).
    vpc::VpcOptions defaults;
    vpc::VpcController capsules(tasks, {}, defaults);
    vpc::ShapeTruthOptions truth_options;
    truth_options.d_min = defaults.d_min;
    truth_options.self_d_min = defaults.self_d_min;
    truth_options.self_disabled = capsules.problem().distance_set().options().self_disabled;
    const vpc::ShapeTruth truth({&arms[0], &arms[1]}, {}, truth_options);
    vpc::Simulator robot(arms, targets);
    robot.reset({start, start});
    std::vector<vpc::ArmMeasurement> m(2);
    vpc::StepResult r;
    Outcome out;
    for (int k = 0; k < 400; ++k) {
      const vpc::ShapeClearances c = truth.measure({&robot.data(0), &robot.data(1)}, 0.0);
      if (c.slack < out.least_slack) out.least_slack = c.slack, out.pair = c.slack_pair;
      double error = 0.0;
      for (int a = 0; a < 2; ++a) {
        const vpc::CameraMeasurement cm = robot.measure(a);
        m[a] = {robot.q(a), cm.s, cm.z};
        error = std::max(error, (cm.s - tasks[a].s_star).cwiseAbs().maxCoeff());
      }
      if (error <= 1e-4) {
        out.converged = true;
        break;
      }
      controller.step(m, k * controller.dt(), r);
      EXPECT_NE(r.status, vpc::StepStatus::StateInfeasible) << r.message;
      EXPECT_NE(r.status, vpc::StepStatus::InvalidInput) << r.message;
      robot.step(r.command, controller.dt());
    }
    return out;
  }
};

TEST(ShapeModelLoop, UrCrossingCellBreakDminWithPaperSegmentsNotWithCapsules) {
  const UrCrossingCell cell;
  const UrCrossingCell::Outcome paper = cell.run(vpc::CollisionModel::PaperSegments);
  // The paper's segments (joint origins, radius 0) keep d >= 0.1 m between the segments, but the
  // real links are thicker: on their shapes the arms come centimetres closer than d_min.
  EXPECT_LT(paper.least_slack, -0.005) << paper.pair;
  const UrCrossingCell::Outcome shapes = cell.run(vpc::CollisionModel::Capsules);
  EXPECT_GE(shapes.least_slack, -1e-6) << shapes.pair;
  EXPECT_TRUE(shapes.converged);
}

}  // namespace
