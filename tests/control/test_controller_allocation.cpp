// After the first step, a step writes into the caller's StepResult without any heap allocation:
// none in vpc, in Eigen, in FCL or in the C++ library. NLopt's C core allocates its own work
// arrays per run; the counter (support/allocation_counter.hpp, which puts this file into
// vpc_tests_alloc) counts those apart.

#include <vector>

#include <gtest/gtest.h>
#include <nlopt.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/allocation_counter.hpp"
#include "support/controller_setup.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::test::capped;
using vpc::test::count_allocations;
using vpc::test::nlopt_allocations;
using vpc::test::screened_options;
using vpc::test::section5_options;
using vpc::test::TwoPr2Arms;

std::vector<double> g_kept;  // filled inside a count: an allocation no optimiser removes

// The counter sees an allocation in the library's compiled code (paper_to_urdf() returns a new
// vector), and one of the C++ library.
TEST(ControllerAllocation, TheCounterSeesTheLibrarysAllocations) {
  const vpc::VecX q = vpc::pr2_paper_q_init();
  EXPECT_EQ(count_allocations([&] { (void)vpc::paper_to_urdf(q); }), 1);
  EXPECT_EQ(count_allocations([] { g_kept.assign(5, 1.0); }), 1);
  EXPECT_EQ(count_allocations([] {}), 0);
}

// NLopt's own allocations, made by its SLSQP for every run, are counted apart: a run of
// min (x - 1)^2 allocates in NLopt only.
TEST(ControllerAllocation, NLoptsOwnAllocationsAreCountedApart) {
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 1);
  ASSERT_NE(opt, nullptr);
  const auto f = [](unsigned, const double* x, double* g, void*) {
    if (g != nullptr) g[0] = 2 * (x[0] - 1);
    return (x[0] - 1) * (x[0] - 1);
  };
  ASSERT_EQ(nlopt_set_min_objective(opt, f, nullptr), NLOPT_SUCCESS);
  ASSERT_EQ(nlopt_set_maxeval(opt, 20), NLOPT_SUCCESS);
  double x = 3, value = 0;
  EXPECT_EQ(count_allocations([&] { (void)nlopt_optimize(opt, &x, &value); }), 0);
  EXPECT_GT(nlopt_allocations(), 0);
  EXPECT_NEAR(x, 1, 1e-6);  // it ran
  nlopt_destroy(opt);
}

// Every row given to the solver on the library's default problem, and the §5.2-5.5 setting:
// screening, the box rows left out, the arms solved one by one.
TEST(ControllerAllocation, AStepAfterTheFirstAllocatesNothing) {
  TwoPr2Arms s;
  const std::vector<vpc::Obstacle> obstacles = {
      vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")};
  for (const bool screened : {false, true}) {
    SCOPED_TRACE(screened ? "screened, arms separated" : "every row");
    const vpc::VpcOptions o = screened ? section5_options() : vpc::VpcOptions{};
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
  vpc::VpcController controller(s.tasks, {}, section5_options(), co);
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
    sim.step(r.command, section5_options().dt);
  }
}

}  // namespace
