// After the first step, a step writes into the caller's StepResult without any allocation in
// vpc: no operator new, no Eigen heap allocation (EIGEN_RUNTIME_NO_MALLOC makes one throw inside
// the callbacks, which would show as a callback error). NLopt's C core allocates its own work
// arrays with malloc, which this counter does not see (docs/benchmarks.md). The counter,
// support/allocation_counter.hpp, puts this file into vpc_tests_alloc (tests/CMakeLists.txt).

// clang-format off
#include "support/allocation_counter.hpp"  // first: it configures Eigen
// clang-format on

#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::test::capped;
using vpc::test::rate_options;
using vpc::test::screened_options;
using vpc::test::TwoPr2Arms;

// The Eigen configuration reaches the library's own code (vpc_compiled_alloc): an Eigen heap
// allocation in a function compiled there (paper_to_urdf() returns a new vector) is refused
// while allocations are counted, as in this file's own code. A library compiled without it would
// allocate through malloc, unseen.
TEST(ControllerAllocation, EigenRefusesTheLibrarysAllocationsToo) {
  const vpc::VecX q = vpc::pr2_paper_q_init();
  EXPECT_THROW(count_allocations([&] { (void)vpc::paper_to_urdf(q); }), std::logic_error);
  EXPECT_EQ(vpc::paper_to_urdf(q).size(), 14);  // allowed again after the count
}

// Every row given to the solver, and the §5.2-5.5 setting: screening, the box rows left out, the
// arms solved one by one.
TEST(ControllerAllocation, AStepAfterTheFirstAllocatesNothing) {
  TwoPr2Arms s;
  const std::vector<vpc::Obstacle> obstacles = {
      vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")};
  for (const bool screened : {false, true}) {
    SCOPED_TRACE(screened ? "screened, arms separated" : "every row");
    const vpc::VpcOptions o = screened ? rate_options() : vpc::VpcOptions{};
    const vpc::ControllerOptions co = screened ? screened_options(40) : capped(40);
    vpc::VpcController controller(s.tasks, obstacles, o, co);
    vpc::Simulator sim(s.models, s.targets);
    sim.reset(s.q0);
    std::vector<vpc::ArmMeasurement> m = s.measure(sim);
    vpc::StepResult r;
    for (int k = 0; k < 6; ++k) {
      for (vpc::Index a = 0; a < sim.arms(); ++a) {
        const vpc::CameraMeasurement cm = sim.measure(a);
        m[static_cast<std::size_t>(a)].q = sim.q(a);  // same sizes: no allocation
        m[static_cast<std::size_t>(a)].s = cm.s;
        m[static_cast<std::size_t>(a)].z = cm.z;
      }
      const auto step = [&] { controller.step(m, sim.time(), r); };
      if (k < 2) {
        step();
      } else {
        const long news = count_allocations(step);
        EXPECT_EQ(news, 0) << "step " << k << ": " << r.message;
        EXPECT_NE(r.solver_status, vpc::SolverStatus::CallbackError) << r.message;
        EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
      }
      sim.step(r.command, o.dt);
    }
    if (screened) {
      EXPECT_GE(controller.counters().separated_solves, 6);
    }
  }
}

// Points taken from the prediction (one unseen, the others through the outlier gate) add no
// allocation to a step.
TEST(ControllerAllocation, AStepOnPredictedPointsAllocatesNothing) {
  TwoPr2Arms s;
  vpc::ControllerOptions co = screened_options(40);
  co.outlier_gate = 0.05;
  vpc::VpcController controller(s.tasks, {}, rate_options(), co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  m[0].seen = {true, true, true, true};
  vpc::StepResult r;
  for (int k = 0; k < 6; ++k) {
    for (vpc::Index a = 0; a < sim.arms(); ++a) {
      const vpc::CameraMeasurement cm = sim.measure(a);
      m[static_cast<std::size_t>(a)].q = sim.q(a);
      m[static_cast<std::size_t>(a)].s = cm.s;
      m[static_cast<std::size_t>(a)].z = cm.z;
    }
    m[0].seen[1] = k == 0;  // point 2 of arm 1 hidden after the first step
    const auto step = [&] { controller.step(m, sim.time(), r); };
    if (k < 2) {
      step();
    } else {
      const long news = count_allocations(step);
      EXPECT_EQ(news, 0) << "step " << k << ": " << r.message;
      EXPECT_EQ(r.predicted_points, 1) << r.message;
      EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    }
    sim.step(r.command, rate_options().dt);
  }
}

}  // namespace
