/// @file
/// @brief The resolved form of a scenario file (docs/scenarios.md): every default filled in,
/// every joint vector in the URDF convention, every target in F_b with its desired features; the
/// size limits the reader enforces, and the estimate of the controller a scenario builds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/control/ibvs_controller.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/camera_axes.hpp>
#include <vpc/parsers/mesh_file.hpp>
#include <vpc/parsers/urdf.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/simulation/closed_loop_types.hpp>

namespace vpc::app {

/// How joint vectors are written in the file.
enum class JointConvention {
  Urdf,      ///< the URDF convention of the model file, used as written.
  Pr2Paper,  ///< the paper's convention, converted by vpc::paper_to_urdf() (PR2 arms, 7 each).
};

/// Name of a JointConvention as written in the file ("urdf", "pr2_paper").
const char* to_string(JointConvention c);

/// @brief The `simulation` section: the closed-loop options and the measurement noise.
struct SimulationConfig {
  ClosedLoopOptions loop;          ///< duration (> 0), convergence_tolerance (>= 0),
                                   ///< stop_when_converged.
  double feature_noise_std = 0.0;  ///< std of Gaussian noise added to measured features, >= 0.
  std::uint64_t seed = 1;          ///< seed of the noise generator.
};

/// Which controller a scenario runs (`controller.kind`).
enum class ControllerKind {
  Vpc,   ///< vpc::VpcController, the paper's.
  Ibvs,  ///< vpc::IbvsController, the classical baseline (no constraint handled).
};

/// How a target was given.
enum class TargetKind {
  Square,  ///< `square: {side, depth}`, built at q_star by vpc::square_target().
  Points,  ///< explicit `points`, with `s_star`/`z_star` given or computed at q_star.
};

/// A resolved target: points in F_b and what the camera must see of them.
struct ScenarioTarget {
  TargetKind kind = TargetKind::Square;  ///< how it was given.
  double side = 0.0;                     ///< square side, metres (Square only).
  double depth = 0.0;                    ///< square distance z* along the optical axis (Square).
  std::vector<Vec3> points;              ///< the N points in F_b, metres.
  VecX s_star;                           ///< desired features (2N, normalised).
  VecX z_star;                           ///< desired depths (N, metres, > 0).
};

/// Name of a CameraAxes as written in the file ("auto", "optical", "x_forward").
const char* to_string(CameraAxes axes);

/// One resolved arm.
struct ScenarioArm {
  std::string name;              ///< label (`right`, `left`, ...).
  std::string model_file;        ///< absolute path of its URDF (its own, or the top-level one).
  std::string robot;             ///< the URDF's robot name.
  std::string base_link;         ///< the chain's base link, placed in F_b at base_xyz, base_rpy.
  std::string camera_link;       ///< the chain's tip: the camera, as camera_axes states.
  Vec3 base_xyz = Vec3::Zero();  ///< `base_pose.xyz`: the base link's origin in F_b, metres.
  Vec3 base_rpy = Vec3::Zero();  ///< `base_pose.rpy`: its URDF roll-pitch-yaw in F_b, rad.
  CameraAxes camera_axes = CameraAxes::Auto;  ///< how the camera link's axes are read.
  /// Chain base_link -> camera_link, with the URDF's collision shapes, placed in F_b
  /// (world_T_base() from base_pose); never null.
  std::shared_ptr<const ArmModel<double>> model;
  std::string srdf;  ///< absolute path of `srdf`; "" if none.
  /// The SRDF's disabled pairs between two links of this arm (given to the ArmTask and the
  /// ground truth); nullopt without an SRDF: the controller computes them from the model.
  std::optional<std::vector<DisabledPair>> self_disabled;
  VecX q_init;                               ///< initial joints, URDF convention.
  std::optional<VecX> q_star;                ///< desired joints, URDF convention, if given.
  ScenarioTarget target;                     ///< target and desired features.
  std::vector<ScenarioTarget> next_targets;  ///< `targets`: the ones after it (pick after
                                             ///< pick), taken once it held the one before.
  VecX s_init;                               ///< features of the target at q_init (2N, normalised).
  VecX z_init;  ///< depths of the target points at q_init (N, metres, > 0).
};

/// @brief A fully resolved scenario: every default filled in, every joint vector in the URDF
/// convention, every target in F_b with its desired features, every value range-checked.
struct Scenario {
  std::string name;         ///< `name`, default: the file's stem.
  std::string description;  ///< `description`, free text.
  std::string source_file;  ///< the scenario file, as given to load_scenario().
  std::string model_file;   ///< absolute path of the top-level URDF; "" when every arm has its own.
  PackageMap packages;  ///< `packages`: package name -> absolute folder (each checked to exist).
  JointConvention joint_convention = JointConvention::Urdf;  ///< how joint vectors were written.
  std::vector<ScenarioArm> arms;                             ///< at least one.
  std::vector<Obstacle> obstacles;                           ///< static obstacles in F_b.
  std::string preset;  ///< `preset`: "" (the library's defaults) or "paper_exact".
  ControllerKind kind = ControllerKind::Vpc;  ///< `controller.kind`.
  IbvsOptions ibvs;                           ///< `controller.ibvs_gain` (kind ibvs).
  VpcOptions controller;     ///< `controller`: the options of the VPC problem, with the top-level
                             ///< `clearances` in controller.clearances (arms by 0-based index).
  ControllerOptions solver;  ///< `solver`: NLopt and controller options.
  SimulationConfig simulation;         ///< `simulation`: closed-loop options, noise.
  bool model_comparison = false;       ///< §5.1: also compare the prediction models along the run.
  std::vector<std::string> overrides;  ///< the `key.path=value` overrides that were applied.
  std::vector<std::string> warnings;   ///< non-fatal remarks (e.g. a feature outside the image).

  /// Number of arms.
  std::size_t arm_count() const { return arms.size(); }
  /// Sum of the arms' dof.
  Index total_dof() const;
  /// The initial joints of every arm stacked arm after arm (URDF convention).
  VecX stacked_q_init() const;
};

// ------------------------------------------------------------------------------------------------
// Size limits
// ------------------------------------------------------------------------------------------------

/// @name Size limits of a scenario
/// Checked by the reader, each with a message naming the key. They keep the reading itself
/// bounded, and the controller vpc_run builds from a scenario of a modest size: its dense
/// matrices grow as horizon² (§5.4's two arms, by controller_size(): about 220 MB at horizon
/// 100, 22 GB at horizon 1000).
/// @{
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;  ///< scenario file, 1 MiB.
inline constexpr std::size_t kMaxModelBytes = std::size_t{16} << 20;    ///< URDF file, 16 MiB.
inline constexpr long long kMaxHorizon = 100;         ///< controller.horizon: 1 .. 100.
inline constexpr double kMaxPeriods = 100000;         ///< periods of a run, duration / dt.
inline constexpr std::size_t kMaxArms = 8;            ///< entries of `arms`.
inline constexpr std::size_t kMaxTargetPoints = 100;  ///< points of one target.
inline constexpr std::size_t kMaxObstacles = 100;     ///< entries of `obstacles`.
inline constexpr std::size_t kMaxTargets = 100;       ///< entries of one arm's `targets`.
inline constexpr std::size_t kMaxClearances = 1000;   ///< entries of `clearances`.
inline constexpr std::size_t kMaxPackages = 100;      ///< entries of `packages`.
/// Dense matrices of the controller, estimated by controller_size(): 1 GiB.
inline constexpr double kMaxControllerBytes = 1024.0 * 1024.0 * 1024.0;
/// @}

/// @brief The size of the controller vpc_run builds for a scenario (VpcProblem, VpcController
/// and NLopt), estimated without building it.
struct ControllerSize {
  Index rows = 0;       ///< constraint rows, an upper bound of VpcProblem::rows() (continuous
                        ///< joints have no limit rows).
  Index variables = 0;  ///< VpcProblem::variables(): horizon times the total dof.
  Index distances = 0;  ///< distance pairs per step (vpc::DistanceSet::size()), an upper bound:
                        ///< the self-collision pairs the controller leaves out by computing
                        ///< them from the model are counted.
  double bytes = 0.0;   ///< dense matrices: the constraint Jacobian and the solver's copy
                        ///< (rows x variables each), the Gauss-Newton Hessian and its factor
                        ///< (variables² each) and each arm's prediction Jacobian.
};

/// @brief Estimates the controller of `sc` (see ControllerSize), with the distance set its
/// VpcProblem builds (the same capsules and clearances; the self-collision pairs of the SRDF
/// left out, those computed from the model kept).
/// @throws vpc::Error if the distance pairs cannot be built from the arms and obstacles (a
///         clearance naming a link or an obstacle that does not exist, names `clearances[i]`).
ControllerSize controller_size(const Scenario& sc);

}  // namespace vpc::app
