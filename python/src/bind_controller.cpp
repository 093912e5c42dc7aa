// The controllers of the Python module: the measurements, the step's result (numpy views of its
// vectors, no copies), VpcController and IbvsController, whose steps release the GIL.
#include "bindings.hpp"

namespace vpc::python {
namespace {

/// A list of numpy arrays viewing `vectors`, which `owner` keeps alive (no copy).
py::list views(const std::vector<VecX>& vectors, py::handle owner) {
  py::list out;
  for (const VecX& v : vectors) {
    out.append(py::array_t<double>({v.size()}, {static_cast<py::ssize_t>(sizeof(double))}, v.data(),
                                   owner));
  }
  return out;
}

void bind_enums(py::module_& m) {
  py::enum_<StepStatus>(m, "StepStatus", "The outcome of one controller step.")
      .value("Solved", StepStatus::Solved)
      .value("TerminalInfeasible", StepStatus::TerminalInfeasible)
      .value("TimeBudgetHit", StepStatus::TimeBudgetHit)
      .value("Infeasible", StepStatus::Infeasible)
      .value("InvalidInput", StepStatus::InvalidInput)
      .value("StateInfeasible", StepStatus::StateInfeasible)
      .value("SolverFailure", StepStatus::SolverFailure)
      .value("TargetLost", StepStatus::TargetLost);
  py::enum_<CommandSource>(m, "CommandSource", "Where the applied command comes from.")
      .value("Solution", CommandSource::Solution)
      .value("PreviousPlan", CommandSource::PreviousPlan)
      .value("Zero", CommandSource::Zero);
  py::enum_<SolverStatus>(m, "SolverStatus", "The last NLopt run's status.")
      .value("Converged", SolverStatus::Converged)
      .value("MaxEvaluations", SolverStatus::MaxEvaluations)
      .value("MaxTime", SolverStatus::MaxTime)
      .value("RoundoffLimited", SolverStatus::RoundoffLimited)
      .value("CallbackError", SolverStatus::CallbackError)
      .value("InvalidArguments", SolverStatus::InvalidArguments)
      .value("OutOfMemory", SolverStatus::OutOfMemory)
      .value("Failure", SolverStatus::Failure);
}

void bind_measurement(py::module_& m) {
  py::class_<ArmMeasurement>(m, "ArmMeasurement", "The measured state of one arm at time t.")
      .def(py::init([](VecX q, VecX s, std::optional<VecX> z, std::vector<bool> seen,
                       std::optional<double> captured_at) {
             return ArmMeasurement{std::move(q), std::move(s), z ? std::move(*z) : VecX(),
                                   std::move(seen), captured_at};
           }),
           py::arg("q"), py::arg("s"), py::arg("z") = py::none(),
           py::arg("seen") = std::vector<bool>{}, py::arg("captured_at") = py::none(),
           "q: dof joints; s: 2N normalised features; z: N depths (DepthPolicy.Real only); "
           "seen: N flags (empty: every point); captured_at: when the camera captured s.")
      .def_readwrite("q", &ArmMeasurement::q)
      .def_readwrite("s", &ArmMeasurement::s)
      .def_readwrite("z", &ArmMeasurement::z)
      .def_readwrite("seen", &ArmMeasurement::seen)
      .def_readwrite("captured_at", &ArmMeasurement::captured_at);
}

void bind_result(py::module_& m) {
  py::class_<StepResult>(m, "StepResult",
                         "The result of one step. Its arrays view the result's own memory.")
      .def(py::init<>(), "An empty result, to reuse with step(..., out=result).")
      .def_readonly("status", &StepResult::status)
      .def_readonly("source", &StepResult::source)
      .def_property_readonly(
          "command",
          [](py::object self) { return views(self.cast<const StepResult&>().command, self); },
          "the joint velocities to apply now, one array per arm, rad/s")
      .def_readonly("plan", &StepResult::plan, "the free inputs the command was taken from")
      .def_readonly("cost", &StepResult::cost)
      .def_readonly("max_violation", &StepResult::max_violation)
      .def_readonly("terminal_violation", &StepResult::terminal_violation)
      .def_readonly("worst_constraint", &StepResult::worst_constraint)
      .def_readonly("evaluations", &StepResult::evaluations)
      .def_readonly("coupled", &StepResult::coupled)
      .def_readonly("stalled", &StepResult::stalled)
      .def_readonly("stuck", &StepResult::stuck)
      .def_readonly("solve_time_s", &StepResult::solve_time_s)
      .def_readonly("solver_status", &StepResult::solver_status)
      .def_readonly("nlopt_code", &StepResult::nlopt_code)
      .def_readonly("message", &StepResult::message)
      .def_readonly("predicted_points", &StepResult::predicted_points)
      .def_readonly("outliers", &StepResult::outliers)
      .def_readonly("held_arms", &StepResult::held_arms)
      .def_readonly("held", &StepResult::held)
      .def_property_readonly("on_prediction", &StepResult::on_prediction)
      .def("__repr__", [](const StepResult& r) {
        return std::string("StepResult(") + to_string(r.status) + ", " + to_string(r.source) +
               ", cost=" + detail::to_text(r.cost) +
               ", evaluations=" + std::to_string(r.evaluations) + ")";
      });
}

py::dict counters(const StrategyCounters& c) {
  py::dict d;
  d["resolved_rate_starts"] = c.resolved_rate_starts;
  d["unshifted_starts"] = c.unshifted_starts;
  d["box_screened_solves"] = c.box_screened_solves;
  d["screening_resolves"] = c.screening_resolves;
  d["separated_solves"] = c.separated_solves;
  d["separated_fallbacks"] = c.separated_fallbacks;
  d["in_turn_solves"] = c.in_turn_solves;
  d["coupled_holds"] = c.coupled_holds;
  d["stalls"] = c.stalls;
  d["escape_steps"] = c.escape_steps;
  return d;
}

constexpr const char* kStepDoc =
    "One control step at time t (seconds) from every arm's ArmMeasurement. Never raises for an "
    "expected outcome: the result's status says what happened and its command is safe. Releases "
    "the GIL while it solves. With out=, writes into that StepResult (its arrays change with "
    "it) and returns it.";

template <typename Controller>
void def_step(py::class_<Controller>& c) {
  c.def(
      "step",
      [](Controller& self, const std::vector<ArmMeasurement>& m, double t, py::object out) {
        if (out.is_none()) {
          StepResult r;
          {
            py::gil_scoped_release release;
            self.step(m, t, r);
          }
          return py::cast(std::move(r));
        }
        StepResult& r = out.cast<StepResult&>();
        {
          py::gil_scoped_release release;
          self.step(m, t, r);
        }
        return out;
      },
      py::arg("measurements"), py::arg("t"), py::arg("out") = py::none(), kStepDoc);
}

void bind_vpc(py::module_& m) {
  m.def("steady_seconds", &steady_seconds, "The default clock of the deadline: wall time.");
  m.def("thread_cpu_seconds", &thread_cpu_seconds,
        "The calling thread's CPU time, seconds: a clock other work on the machine does not "
        "advance (reproducible runs).");
  py::class_<VpcController> c(
      m, "VpcController",
      "Receding-horizon VPC of several arms (paper 4.1). Not safe to step from two threads at "
      "once.");
  c.def(py::init<std::vector<ArmTask>, std::vector<Obstacle>, const VpcOptions&,
                 const ControllerOptions&>(),
        py::arg("tasks"), py::arg("obstacles") = std::vector<Obstacle>{},
        py::arg("options") = VpcOptions{}, py::arg("controller") = ControllerOptions{},
        "Raises ValueError naming the bad option or task.")
      .def(py::init<std::vector<ArmTask>, std::vector<Obstacle>, const VpcConfiguration&>(),
           py::arg("tasks"), py::arg("obstacles"), py::arg("configuration"),
           "From a whole configuration, e.g. vpc.paper_exact().");
  def_step(c);
  c.def("set_target", &VpcController::set_target, py::arg("arm"), py::arg("s_star"),
        py::arg("z_star"), "Gives arm `arm` (0-based) a new target; it starts cold.")
      .def("set_obstacles", &VpcController::set_obstacles, py::arg("obstacles"))
      .def("reset", &VpcController::reset, "Forgets the last plan: the next step starts cold.")
      .def(
          "set_clock",
          [](VpcController& self, std::optional<StepClock> clock, std::optional<StepClock> work) {
            self.set_clock(clock.value_or(StepClock{}), work.value_or(StepClock{}));
          },
          py::arg("clock") = py::none(), py::arg("work") = py::none(),
          "The clocks of the deadline and of an iteration's cost (callables returning seconds; "
          "None: wall time and the thread's CPU time). vpc.thread_cpu_seconds makes runs "
          "reproducible; a Python callable is called with the GIL held.")
      .def_property_readonly("dt", &VpcController::dt)
      .def_property_readonly("arms", &VpcController::arms)
      .def_property_readonly("has_plan", &VpcController::has_plan)
      .def_property_readonly(
          "options", [](const VpcController& self) { return self.problem().options(); },
          "the problem's VpcOptions (a copy)")
      .def_property_readonly(
          "controller_options", [](const VpcController& self) { return self.options(); },
          "the ControllerOptions (a copy)")
      .def_property_readonly("variables",
                             [](const VpcController& self) { return self.problem().variables(); })
      .def_property_readonly("counters",
                             [](const VpcController& self) { return counters(self.counters()); })
      .def(
          "task", [](const VpcController& self, Index a) { return self.task(a); }, py::arg("arm"),
          "arm `arm`'s ArmTask (a copy: set_target() changes the target)");
}

void bind_ibvs(py::module_& m) {
  py::class_<IbvsOptions> o(m, "IbvsOptions");
  Fields<IbvsOptions>(o, "IbvsOptions")
      .field("gain", &IbvsOptions::gain, "lambda > 0, 1/s")
      .finish();
  py::class_<IbvsController> c(m, "IbvsController",
                               "Classic IBVS of several arms: the baseline of the paper.");
  c.def(py::init<std::vector<ArmTask>, const VpcOptions&, const IbvsOptions&>(), py::arg("tasks"),
        py::arg("options") = VpcOptions{}, py::arg("ibvs") = IbvsOptions{});
  def_step(c);
  c.def("set_target", &IbvsController::set_target, py::arg("arm"), py::arg("s_star"),
        py::arg("z_star"))
      .def_property_readonly("dt", &IbvsController::dt)
      .def_property_readonly("arms", &IbvsController::arms);
}

}  // namespace

void bind_controller(py::module_& m) {
  bind_enums(m);
  bind_measurement(m);
  bind_result(m);
  bind_vpc(m);
  bind_ibvs(m);
}

}  // namespace vpc::python
