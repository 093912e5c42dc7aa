// The rows of CollisionModel::Mixed: capsules screen, the convex pieces of the URDF's shapes
// decide. Each piece pair against FCL's own primitives and against brute force; the rows'
// gradients against finite differences; the guarantee (no row above the true distance between
// the URDF's shapes, ShapeTruth) at random configurations; the PR2 start poses feasible (two
// arms, and a third arm), and the UR5's tool-down pose clear of its self-collision clearance.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <vpc/constraints/collision.hpp>
#include <vpc/geometry/convex_pieces.hpp>
#include <vpc/geometry/link_capsules.hpp>
#include <vpc/geometry/self_collision.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/simulation/shape_truth.hpp>

#include "support/num_diff.hpp"
#include "support/random.hpp"

namespace {

using vpc::ArmData;
using vpc::ArmModel;
using vpc::CollisionModel;
using vpc::DistancePairKind;
using vpc::DistanceSet;
using vpc::Index;
using vpc::MatX;
using vpc::Pose;
using vpc::Vec3;
using vpc::VecX;

const std::string kMixedModels = VPC_MODELS_DIR;

ArmModel<double> mixed_arm(const std::string& file,
                           const std::string& base,
                           const std::string& tip) {
  return ArmModel<double>::from_urdf_file(kMixedModels + "/" + file, base, tip);
}

// A scene of arms with the distance set of one collision model, as the controller builds it
// (problem/collision_setup.hpp), and the ground truth with the same pairs and clearances.
struct MixedScene {
  std::vector<ArmModel<double>> models;
  std::vector<const ArmModel<double>*> ptrs;
  std::vector<std::vector<vpc::DisabledPair>> disabled;
  std::unique_ptr<DistanceSet> set;
  std::unique_ptr<vpc::ShapeTruth> truth;

  MixedScene(std::vector<ArmModel<double>> m, CollisionModel model) : models(std::move(m)) {
    std::vector<vpc::LinkGeometry<double>> links;
    for (const ArmModel<double>& a : models) {
      ptrs.push_back(&a);
      links.push_back(vpc::link_capsules(a, model, 0.0));
      disabled.push_back(vpc::disabled_self_pairs(a, links.back(), 0.02));
    }
    vpc::DistanceSetOptions o;
    o.self_collision = true;
    o.d_min = 0.1;
    o.self_d_min = 0.02;
    o.self_disabled = disabled;
    o.exact_shapes = model == CollisionModel::Mixed;
    set = std::make_unique<DistanceSet>(ptrs, links, std::vector<vpc::Obstacle>{}, o);
    vpc::ShapeTruthOptions t;  // the rows' clearances: the slacks compare
    t.d_min = o.d_min;
    t.self_d_min = o.self_d_min;
    t.self_disabled = disabled;
    truth = std::make_unique<vpc::ShapeTruth>(ptrs, std::vector<vpc::Obstacle>{}, t);
  }

  std::vector<ArmData<double>> fk(const VecX& q) const {
    std::vector<ArmData<double>> data;
    Index off = 0;
    for (const ArmModel<double>& a : models) {
      data.emplace_back(a);
      vpc::forward_kinematics(a, q.segment(off, a.dof()), data.back());
      off += a.dof();
    }
    return data;
  }
  static std::vector<const ArmData<double>*> pointers(const std::vector<ArmData<double>>& d) {
    std::vector<const ArmData<double>*> p;
    for (const ArmData<double>& x : d) p.push_back(&x);
    return p;
  }
  VecX rows(const VecX& q, VecX* d_min = nullptr, MatX* J = nullptr) const {
    const std::vector<ArmData<double>> data = fk(q);
    VecX d(set->size()), clearance(set->size());
    MatX J_local(set->size(), set->total_dof());
    set->compute(pointers(data), 0.0, d, &clearance, J_local);
    if (d_min != nullptr) *d_min = clearance;
    if (J != nullptr) *J = J_local;
    return d;
  }
  vpc::ShapeClearances measure(const VecX& q) const {
    const std::vector<ArmData<double>> data = fk(q);
    return truth->measure(pointers(data), 0.0);
  }
  // The least row value of a kind (+inf: none).
  double least(const VecX& d, DistancePairKind kind) const {
    double m = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < set->size(); ++i) {
      if (set->pair(i).kind == kind) m = std::min(m, d(i));
    }
    return m;
  }
};

std::vector<ArmModel<double>> pr2_arms() {
  return {mixed_arm("pr2_arms.urdf", "torso_lift_link", "r_camera_optical_frame"),
          mixed_arm("pr2_arms.urdf", "torso_lift_link", "l_camera_optical_frame")};
}

VecX pr2_start() { return vpc::paper_to_urdf(vpc::pr2_paper_q_init()); }

Pose random_piece_pose(vpc::test::Random& rng, double spread) {
  Pose p = Pose::Identity();
  p.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(rng.vector(4, -1, 1))).normalized().toRotationMatrix();
  p.translation() = rng.vec3(-spread, spread);
  return p;
}

// Points on the surface of a box (a grid of n x n per face), shape frame.
std::vector<Vec3> box_surface(const Vec3& half, int n) {
  std::vector<Vec3> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Vec3 p;
          p(axis) = side * half(axis);
          p((axis + 1) % 3) = (2.0 * i / n - 1.0) * half((axis + 1) % 3);
          p((axis + 2) % 3) = (2.0 * j / n - 1.0) * half((axis + 2) % 3);
          out.push_back(p);
        }
      }
    }
  }
  return out;
}

vpc::LinkCollision one_shape_link(const vpc::CollisionShape& s) {
  vpc::LinkCollision l;
  l.link = "piece";
  l.body = 0;
  l.shapes = {s};
  return l;
}

// A box piece is the box: its GJK distance is FCL's between native boxes, and brute force over
// the two surfaces (a grid of spacing h) is above it by at most h. A cylinder piece is its
// circumscribed prism: within 0.48 % of the radius below FCL's native cylinder distance.
TEST(MixedPieces, DistancesMatchFclAndBruteForce) {
  vpc::CollisionShape box;
  box.kind = vpc::ShapeKind::Box;
  box.half_extents = Vec3(0.1, 0.05, 0.03);
  vpc::CollisionShape cyl;
  cyl.kind = vpc::ShapeKind::Cylinder;
  cyl.radius = 0.05;
  cyl.length = 0.2;
  const vpc::ConvexPiece pb = vpc::detail::make_convex_piece(one_shape_link(box), box, "box", {});
  const vpc::ConvexPiece pc = vpc::detail::make_convex_piece(one_shape_link(cyl), cyl, "cyl", {});
  const fcl::Boxd fbox(2.0 * box.half_extents);
  const fcl::Cylinderd fcyl(cyl.radius, cyl.length);
  const std::vector<Vec3> surface = box_surface(box.half_extents, 16);
  vpc::test::Random rng(7);
  int measured = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Pose wa = random_piece_pose(rng, 0.0), wb = random_piece_pose(rng, 0.3);
    fcl::DistanceRequestd request(true, false);
    request.gjk_solver_type = fcl::GST_LIBCCD;
    request.distance_tolerance = 1e-12;
    fcl::DistanceResultd rbox, rcyl;
    const double box_box = fcl::distance(&fbox, fcl::Transform3d(wa.matrix()), &fbox,
                                         fcl::Transform3d(wb.matrix()), request, rbox);
    const double box_cyl = fcl::distance(&fbox, fcl::Transform3d(wa.matrix()), &fcyl,
                                         fcl::Transform3d(wb.matrix()), request, rcyl);
    if (box_box <= 0.0 || box_cyl <= 0.0) continue;
    ++measured;
    const vpc::FclShapeDistance d_box = vpc::fcl_link_distance(pb.shapes, wa, pb.shapes, wb);
    const vpc::FclShapeDistance d_cyl = vpc::fcl_link_distance(pb.shapes, wa, pc.shapes, wb);
    EXPECT_NEAR(d_box.distance, box_box, 1e-9);
    EXPECT_LE(d_cyl.distance, box_cyl + 1e-9);
    EXPECT_GE(d_cyl.distance, box_cyl - cyl.radius * 0.0049);
    // Witnesses on the pieces, the normal along them.
    EXPECT_NEAR((d_box.point_a - d_box.point_b).norm(), d_box.distance, 1e-9);
    EXPECT_NEAR((d_box.point_a - d_box.point_b).normalized().dot(d_box.normal), 1.0, 1e-9);
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& p : surface) {
      for (const Vec3& q : surface) brute = std::min(brute, (wa * p - wb * q).squaredNorm());
      if (brute == 0.0) break;
    }
    const double h = 2.0 * box.half_extents.maxCoeff() / 16.0;
    EXPECT_GE(std::sqrt(brute), d_box.distance - 1e-9);
    EXPECT_LE(std::sqrt(brute), d_box.distance + 2.0 * h);
  }
  EXPECT_GE(measured, 10);
}

// The guarantee: no row of the mixed set is above the true distance between the URDF's shapes
// (ShapeTruth: FCL on the shapes themselves), per kind, at random configurations; and the rows
// are tight: within 2 mm (the prisms of the cylinders) of it where the truth is near d_min.
TEST(MixedRows, NeverAboveTheTrueDistanceAndTight) {
  struct Case {
    const char* name;
    std::vector<ArmModel<double>> models;
  };
  std::vector<Case> cases;
  cases.push_back({"pr2", pr2_arms()});
  cases.push_back({"ur5", {mixed_arm("ur5.urdf", "base_link", "camera_optical_frame")}});
  vpc::test::Random rng(11);
  for (Case& c : cases) {
    SCOPED_TRACE(c.name);
    const MixedScene s(c.models, CollisionModel::Mixed);
    Index dof = 0;
    for (const auto& m : s.models) dof += m.dof();
    int tight = 0;
    for (int trial = 0; trial < vpc::test::test_trials(150); ++trial) {
      const VecX q = rng.vector(dof, -2.5, 2.5);
      VecX d_min;
      const VecX d = s.rows(q, &d_min);
      const vpc::ShapeClearances truth = s.measure(q);
      double slack = std::numeric_limits<double>::infinity();
      for (Index i = 0; i < d.size(); ++i) slack = std::min(slack, d(i) - d_min(i));
      EXPECT_LE(s.least(d, DistancePairKind::ArmArm), truth.arms + 1e-9) << "trial " << trial;
      EXPECT_LE(s.least(d, DistancePairKind::SelfCollision), truth.min_self() + 1e-9)
          << "trial " << trial;
      EXPECT_LE(slack, truth.slack + 1e-9) << "trial " << trial;
      if (truth.slack > 0.0 && truth.slack < 0.03) {
        ++tight;
        EXPECT_GE(slack, truth.slack - 2e-3) << "trial " << trial;
      }
    }
    EXPECT_GE(tight, 3);
  }
}

// Every exactly measured row's gradient against central differences of FK and the rows, at
// random configurations; rows whose one-sided differences disagree (a switch of active piece
// pair or of screening within h) are skipped, a few at most.
TEST(MixedRows, GradientsMatchFiniteDifferences) {
  const MixedScene s(pr2_arms(), CollisionModel::Mixed);
  const MixedScene caps(pr2_arms(), CollisionModel::Capsules);
  vpc::test::Random rng(5);
  int checked = 0, skipped = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const VecX q = pr2_start() + rng.vector(14, -0.6, 0.6);
    MatX J;
    const VecX d = s.rows(q, nullptr, &J);
    const VecX dc = caps.rows(q);
    const double h = 1e-6;
    const MatX num = vpc::test::numerical_jacobian([&](const VecX& x) { return s.rows(x); }, q, h);
    MatX forward(d.size(), 14);
    for (Index j = 0; j < 14; ++j) forward.col(j) = (s.rows(q + h * VecX::Unit(14, j)) - d) / h;
    for (Index i = 0; i < d.size(); ++i) {
      if (std::abs(d(i) - dc(i)) < 1e-9) continue;  // the capsules' value (their own tests)
      if ((num.row(i) - forward.row(i)).cwiseAbs().maxCoeff() > 1e-4) {
        ++skipped;
        continue;
      }
      ++checked;
      for (Index j = 0; j < 14; ++j) {
        EXPECT_NEAR(J(i, j), num(i, j), 1e-5) << s.set->label(i) << " joint " << j;
      }
    }
  }
  EXPECT_GE(checked, 30);
  EXPECT_LE(skipped, checked / 5);
}

// The PR2 arms at their start pose (the paper's q_init): the capsules of the two shoulders
// overlap, the shapes are 0.12 m apart; the mixed rows give every row a positive slack, with and
// without the third arm of models/third_arm.urdf.
TEST(MixedRows, Pr2StartPoseIsFeasible) {
  std::vector<ArmModel<double>> three = pr2_arms();
  three.push_back(mixed_arm("third_arm.urdf", "torso_lift_link", "c_camera_optical_frame"));
  for (const bool third : {false, true}) {
    SCOPED_TRACE(third ? "pr2 + third arm" : "pr2");
    const std::vector<ArmModel<double>> models = third ? three : pr2_arms();
    VecX q(third ? 17 : 14);
    q.head(14) = pr2_start();
    if (third) q.tail(3).setZero();
    const MixedScene mixed(models, CollisionModel::Mixed);
    const MixedScene caps(models, CollisionModel::Capsules);
    VecX d_min, c_min;
    const VecX d = mixed.rows(q, &d_min);
    const VecX c = caps.rows(q, &c_min);
    EXPECT_LT((c - c_min).minCoeff(), -0.1);  // the capsules: infeasible
    EXPECT_GT((d - d_min).minCoeff(), 0.0);
    const vpc::ShapeClearances truth = mixed.measure(q);
    // The shoulders' cylinders (r = 0.26 m) as 32-sided prisms: 1.3 mm wider at most.
    EXPECT_NEAR(mixed.least(d, DistancePairKind::ArmArm), truth.arms, 2e-3);
    EXPECT_GE(mixed.least(d, DistancePairKind::ArmArm), 0.11);
  }
}

// The UR5 with its tool pointing down: the capsule of wrist_1 (a sphere round its box) comes
// within 0.02 m of the tool's; the mixed self rows keep self_d_min.
TEST(MixedRows, Ur5ToolDownKeepsSelfClearance) {
  const std::vector<ArmModel<double>> ur5 = {
      mixed_arm("ur5.urdf", "base_link", "camera_optical_frame")};
  const MixedScene mixed(ur5, CollisionModel::Mixed);
  const MixedScene caps(ur5, CollisionModel::Capsules);
  const double half_pi = 1.57079632679489662;
  for (const double wrist : {-half_pi, -1.2, -1.9}) {
    VecX q(6);
    q << 0.0, -half_pi, half_pi, wrist, -half_pi, 0.0;
    VecX d_min;
    const VecX d = mixed.rows(q, &d_min);
    EXPECT_GE(mixed.least(d, DistancePairKind::SelfCollision), 0.02) << "wrist_1 " << wrist;
    EXPECT_GE((d - d_min).minCoeff(), 0.0) << "wrist_1 " << wrist;
    EXPECT_LE(mixed.least(d, DistancePairKind::SelfCollision), mixed.measure(q).min_self() + 1e-9);
  }
  VecX q(6);
  q << 0.0, -half_pi, half_pi, -half_pi, -half_pi, 0.0;
  EXPECT_LT(caps.least(caps.rows(q), DistancePairKind::SelfCollision), 0.02);  // the capsules
}

}  // namespace
