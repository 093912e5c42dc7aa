// Moved controllers step exactly as the originals would have (issue 35: a VpcController moved
// into a std::optional read freed memory, its solver holding references into the object it was
// built in): moved into an optional with the source destroyed, relocated by a vector's growth,
// and by move assignment; the same for IbvsController, Simulator and VpcProblem. The classes
// whose members refer to their siblings are neither copied nor moved, at compile time. These
// tests run under ASan+UBSan too (bash scripts/test.sh asan).
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/pr2_setup.hpp"

namespace {
namespace controller_moves {

using vpc::test::screened_options;
using vpc::test::TwoPr2Arms;

static_assert(std::is_move_constructible_v<vpc::VpcController> &&
                  std::is_move_assignable_v<vpc::VpcController>,
              "VpcController is movable");
static_assert(!std::is_copy_constructible_v<vpc::VpcController> &&
                  !std::is_copy_assignable_v<vpc::VpcController>,
              "VpcController is not copyable (its solvers are NLopt objects)");
static_assert(std::is_move_constructible_v<vpc::IbvsController> &&
                  std::is_move_assignable_v<vpc::IbvsController>,
              "IbvsController is movable");
static_assert(std::is_move_constructible_v<vpc::Simulator> &&
                  std::is_move_assignable_v<vpc::Simulator> &&
                  std::is_copy_constructible_v<vpc::Simulator>,
              "Simulator is movable and copyable (it refers to nothing outside itself)");
static_assert(std::is_move_constructible_v<vpc::VpcProblem> &&
                  std::is_move_assignable_v<vpc::VpcProblem> &&
                  !std::is_copy_constructible_v<vpc::VpcProblem>,
              "VpcProblem is movable, not copyable (its arms live on the heap)");
// Refused at compile time: the view refers to the working set beside it, and an NLopt object
// has one owner.
static_assert(!std::is_move_constructible_v<vpc::detail::StepSolver> &&
                  !std::is_move_assignable_v<vpc::detail::StepSolver> &&
                  !std::is_copy_constructible_v<vpc::detail::StepSolver>,
              "StepSolver is neither moved nor copied");
static_assert(!std::is_move_constructible_v<vpc::NloptSolver> &&
                  !std::is_copy_constructible_v<vpc::NloptSolver>,
              "NloptSolver is neither moved nor copied");

// The §5.3 scene with an obstacle, so that every row group is in the problem.
struct MoveScene {
  TwoPr2Arms s{vpc::pr2_paper_q_star_5_3(), vpc::pr2_paper_q_init()};
  std::vector<vpc::Obstacle> obstacles{
      vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "branch")};
  vpc::VpcController make() const {
    return vpc::VpcController(s.tasks, obstacles, vpc::VpcOptions{}, screened_options(60));
  }
};

// Steps `moved` and `twin` (built alike) side by side from the same states for `steps` periods:
// every result is the same, bit for bit.
void expect_same_steps(vpc::VpcController& moved,
                       vpc::VpcController& twin,
                       const MoveScene& scene,
                       int steps) {
  vpc::Simulator sim(scene.s.models, scene.s.targets);
  sim.reset(scene.s.q0);
  vpc::StepResult a, b;
  for (int k = 0; k < steps; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const auto m = scene.s.measure(sim);
    moved.step(m, sim.time(), a);
    twin.step(m, sim.time(), b);
    ASSERT_EQ(a.status, b.status) << a.message;
    ASSERT_EQ(a.evaluations, b.evaluations);
    ASSERT_EQ(a.plan, b.plan);
    ASSERT_EQ(a.cost, b.cost);
    sim.step(a.command, 0.05);
  }
  EXPECT_EQ(moved.counters().in_turn_solves, twin.counters().in_turn_solves);
}

// Into an optional, the source destroyed (the case of the issue: on the stack, then on the heap
// after steps taken before the move): the moved one goes on as the source would have.
TEST(ControllerMoves, AControllerMovedIntoAnOptionalStepsAsTheOriginal) {
  const MoveScene scene;
  vpc::VpcController twin = scene.make();
  std::optional<vpc::VpcController> held;
  {
    vpc::VpcController source = scene.make();
    held.emplace(std::move(source));
  }  // the source's scope ends here
  expect_same_steps(*held, twin, scene, 30);
  held.reset();
  twin.reset();
  {
    auto source = std::make_unique<vpc::VpcController>(scene.make());
    vpc::VpcController other_twin = scene.make();
    expect_same_steps(*source, other_twin, scene, 3);
    held.emplace(std::move(*source));
    source.reset();  // its storage is freed here
    other_twin.reset();
    held->reset();
    expect_same_steps(*held, other_twin, scene, 30);
  }
}

// A vector that grows relocates its controllers; each then steps as its twin.
TEST(ControllerMoves, ControllersRelocatedByAGrowingVectorStepAsTheOriginals) {
  const MoveScene scene;
  std::vector<vpc::VpcController> controllers;
  controllers.reserve(1);
  controllers.push_back(scene.make());
  const vpc::VpcController* before = controllers.data();
  for (int i = 0; i < 4; ++i) controllers.push_back(scene.make());
  ASSERT_NE(controllers.data(), before) << "the vector did not relocate";
  vpc::VpcController twin = scene.make();
  expect_same_steps(controllers.front(), twin, scene, 20);
  vpc::VpcController other_twin = scene.make();
  expect_same_steps(controllers.back(), other_twin, scene, 20);
}

// Move assignment over a controller that has stepped: the target steps as the source would have.
TEST(ControllerMoves, AControllerMoveAssignedStepsAsTheOriginal) {
  const MoveScene scene;
  vpc::VpcController target = scene.make(), twin = scene.make();
  vpc::VpcController spare = scene.make();
  expect_same_steps(target, spare, scene, 5);  // state to overwrite
  {
    vpc::VpcController source = scene.make();
    target = std::move(source);
  }
  expect_same_steps(target, twin, scene, 30);
}

// IBVS: its resolved rates refer to the tasks' models, which it holds.
TEST(ControllerMoves, AnIbvsControllerMovedStepsAsTheOriginal) {
  const MoveScene scene;
  const auto make = [&] { return vpc::IbvsController(scene.s.tasks); };
  vpc::IbvsController twin = make(), assigned = make();
  std::optional<vpc::IbvsController> held;
  {
    vpc::IbvsController source = make();
    held.emplace(std::move(source));
  }
  {
    vpc::IbvsController source = make();
    assigned = std::move(source);
  }
  std::vector<vpc::IbvsController> grown;
  grown.reserve(1);
  grown.push_back(make());
  grown.push_back(make());
  vpc::Simulator sim(scene.s.models, scene.s.targets);
  sim.reset(scene.s.q0);
  for (int k = 0; k < 20; ++k) {
    const auto m = scene.s.measure(sim);
    const vpc::StepResult r = twin.step(m, sim.time());
    for (vpc::IbvsController* c : {&*held, &assigned, &grown.front()}) {
      const vpc::StepResult a = c->step(m, sim.time());
      ASSERT_EQ(a.status, r.status);
      ASSERT_EQ(a.plan, r.plan);
    }
    sim.step(r.command, 0.05);
  }
}

// A simulator moved, copied and assigned measures and steps as the original.
TEST(ControllerMoves, ASimulatorMovedOrCopiedStepsAsTheOriginal) {
  const MoveScene scene;
  vpc::SimulatorOptions so;
  so.feature_noise_std = 1e-3;  // the noise generator's state moves with it
  vpc::Simulator original(scene.s.models, scene.s.targets, so);
  original.reset(scene.s.q0);
  vpc::Simulator copy = original;
  vpc::Simulator assigned(scene.s.models, scene.s.targets);
  assigned = original;
  std::optional<vpc::Simulator> moved;
  {
    vpc::Simulator source = original;
    moved.emplace(std::move(source));
  }
  const std::vector<vpc::VecX> dq(2, vpc::VecX::Constant(7, 0.1));
  for (int k = 0; k < 10; ++k) {
    const vpc::CameraMeasurement m = original.measure(0);
    for (vpc::Simulator* s : {&copy, &assigned, &*moved}) {
      ASSERT_EQ(s->measure(0).s, m.s);
      s->step(dq, 0.05);
    }
    original.step(dq, 0.05);
  }
}

// A problem moved keeps its arms and distance set: it evaluates as one built alike.
TEST(ControllerMoves, AProblemMovedEvaluatesAsTheOriginal) {
  const MoveScene scene;
  const auto make = [&] {
    return vpc::VpcProblem(scene.s.tasks, scene.obstacles, vpc::VpcOptions{});
  };
  vpc::VpcProblem twin = make();
  std::optional<vpc::VpcProblem> moved;
  {
    vpc::VpcProblem source = make();
    moved.emplace(std::move(source));
  }
  std::vector<vpc::VecX> q = scene.s.q0, s, z;
  for (const vpc::ArmTask& t : scene.s.tasks) {
    s.push_back(t.s_star * 1.1);
    z.push_back(t.z_star);
  }
  moved->set_state(q, s, z, 0.0);
  twin.set_state(q, s, z, 0.0);
  const vpc::VecX x = vpc::VecX::Constant(twin.variables(), 0.05);
  const vpc::Evaluation& a = moved->evaluate(x, true);
  const vpc::Evaluation& b = twin.evaluate(x, true);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.c, b.c);
  EXPECT_EQ(a.J, b.J);
}

}  // namespace controller_moves
}  // namespace
