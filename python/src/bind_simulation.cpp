// The simulation part of the Python module: the ground-truth simulator, the paper's square
// target, and run_scenario (the vpc_run program's run, apps/scenario/scenario_run.hpp).
#include "bindings.hpp"
#include "scenario.hpp"
#include "scenario_run.hpp"

namespace vpc::python {
namespace {

void bind_simulator(py::module_& m) {
  py::class_<SimulatorOptions> o(m, "SimulatorOptions");
  Fields<SimulatorOptions>(o, "SimulatorOptions")
      .field("feature_noise_std", &SimulatorOptions::feature_noise_std,
             "std of the Gaussian noise on X and Y, normalised")
      .field("seed", &SimulatorOptions::seed, "seed of the noise (re-applied by reset())")
      .finish();

  py::class_<SimulatedTarget>(m, "SimulatedTarget", "A target of N points seen by one camera.")
      .def(py::init([](const Eigen::Ref<const Eigen::MatrixXd>& points, py::object motion) {
             SimulatedTarget t{to_points(points, "SimulatedTarget"), {}};
             if (!motion.is_none()) {
               t.motion = [f = PythonCallable(motion.cast<py::function>())](double time) {
                 return to_pose(f.call<Eigen::Matrix4d>(time), "SimulatedTarget motion");
               };
             }
             return t;
           }),
           py::arg("points"), py::arg("motion") = py::none(),
           "points: (N, 3) in the base frame, metres; motion(t): an optional 4x4 pose applied "
           "to them at time t.")
      .def_property_readonly("points", [](const SimulatedTarget& t) { return to_array(t.points); });

  py::class_<CameraMeasurement>(m, "CameraMeasurement", "One camera's measurement.")
      .def_readonly("s", &CameraMeasurement::s, "2N features, NaN for a point without image")
      .def_readonly("z", &CameraMeasurement::z, "N true depths, metres")
      .def_readonly("status", &CameraMeasurement::status);

  py::class_<Simulator>(m, "Simulator",
                        "The ground truth of the simulations: joints that integrate their "
                        "velocity exactly, cameras at their true pose, exact projection.")
      .def(
          py::init<std::vector<ArmModel<double>>, std::vector<SimulatedTarget>, SimulatorOptions>(),
          py::arg("arms"), py::arg("targets"), py::arg("options") = SimulatorOptions{})
      .def("reset", &Simulator::reset, py::arg("q0"), py::arg("t0") = 0.0)
      .def("step", &Simulator::step, py::arg("dq"), py::arg("dt"), "q += dq dt, t += dt.")
      .def("measure", &Simulator::measure, py::arg("arm"))
      .def(
          "measurements",
          [](Simulator& sim) {
            std::vector<ArmMeasurement> out;
            for (Index a = 0; a < sim.arms(); ++a) {
              const CameraMeasurement c = sim.measure(a);
              out.push_back({sim.q(a), c.s, c.z});
            }
            return out;
          },
          "Every arm's ArmMeasurement now (joints, features, depths).")
      .def("set_target", &Simulator::set_target, py::arg("arm"), py::arg("target"))
      .def("q", &Simulator::q, py::arg("arm"))
      .def("data", &Simulator::data, py::arg("arm"))
      .def(
          "target_points",
          [](const Simulator& s, Index arm, double t) { return to_array(s.target_points(arm, t)); },
          py::arg("arm"), py::arg("t"))
      .def_property_readonly("time", &Simulator::time)
      .def_property_readonly("arms", &Simulator::arms);

  py::class_<SquareTarget>(m, "SquareTarget")
      .def_property_readonly("base_points",
                             [](const SquareTarget& t) { return to_array(t.base_points); })
      .def_readonly("s_star", &SquareTarget::s_star)
      .def_readonly("z_star", &SquareTarget::z_star);
  m.def(
      "square_target",
      [](const Eigen::Matrix4d& T, double depth, double side) {
        return square_target(to_pose(T, "square_target"), depth, side);
      },
      py::arg("base_T_camera"), py::arg("depth"), py::arg("side"),
      "The paper's target: a square of `side` at `depth` along the camera's optical axis, and "
      "what the camera sees of it there.");
}

void bind_run(py::module_& m) {
  py::register_exception<app::ScenarioError>(m, "ScenarioError", m.attr("Error"));
  m.def(
      "_run_scenario",
      [](const std::string& path, const std::string& out, const std::vector<std::string>& sets,
         bool quiet) {
        app::RunRequest request;
        request.scenario = path;
        request.out = out;
        request.sets = sets;
        request.quiet = quiet;
        request.plots = false;
        app::RunOutcome outcome;
        {
          py::gil_scoped_release release;
          outcome = app::run_scenario(request);
        }
        return py::make_tuple(outcome.code, outcome.out, outcome.summary_json, outcome.warnings,
                              outcome.failures);
      },
      py::arg("path"), py::arg("out"), py::arg("sets"), py::arg("quiet"),
      "vpc.run_scenario's C++ part: (code, output folder, summary.json, warnings, failures).");
}

}  // namespace

void bind_simulation(py::module_& m) {
  bind_simulator(m);
  bind_run(m);
}

}  // namespace vpc::python
