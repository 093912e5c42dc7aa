"""Every error path of the Python module raises the library's own message, as a ValueError
(vpc.Error and its subclasses); an unknown option is a TypeError; a step never raises for an
expected outcome."""

import os

import numpy as np
import pytest

import vpc
from conftest import pr2_arms

S, Z = np.zeros(8), np.ones(4)


def cases(models_dir, source_dir):
    urdf = os.path.join(models_dir, "pr2_arms.urdf")

    def arm():
        return vpc.ArmModel.from_urdf_file(urdf, "torso_lift_link", "r_camera_optical_frame")

    def set_target_arm():
        vpc.VpcController([vpc.ArmTask(arm(), S, Z)]).set_target(3, S, Z)

    def simulator_reset():
        sim = vpc.Simulator([arm()], [vpc.SimulatedTarget(np.array([[0.0, 0.0, 1.0]]))])
        sim.reset([np.zeros(3)])

    return {
        "options_horizon": lambda: vpc.VpcOptions(horizon=0),
        "options_dt": lambda: vpc.VpcOptions(dt=-0.05),
        "controller_budget": lambda: vpc.ControllerOptions(max_step_evaluations=0),
        "intrinsics_fx": lambda: vpc.PixelIntrinsics(0, 500, 320, 240),
        "urdf_missing": lambda: vpc.ArmModel.from_urdf_file(
            os.path.join(models_dir, "missing.urdf"), "torso_lift_link", "r_camera_optical_frame"),
        "urdf_tip": lambda: vpc.ArmModel.from_urdf_file(urdf, "torso_lift_link", "no_such_link"),
        "obstacle_radius": lambda: vpc.Obstacle.sphere(np.array([0.5, 0.0, 0.0]), -1.0, "branch"),
        "task_size": lambda: vpc.VpcController([vpc.ArmTask(arm(), np.zeros(6), Z)]),
        "set_target_arm": set_target_arm,
        "simulator_reset": simulator_reset,
        "scenario": lambda: vpc.run_scenario(bad_scenario(source_dir)),
    }


def bad_scenario(source_dir):
    return os.path.join(source_dir, "tests", "apps", "bad", "broken_urdf.yaml")


def test_every_error_raises_the_cpp_message(models_dir, source_dir, reference):
    expected = {}
    for line in reference("errors", models_dir, bad_scenario(source_dir)):
        name, kind, message = line.split("\t", 2)
        expected[name] = (kind, message)
    python_cases = cases(models_dir, source_dir)
    assert set(expected) == set(python_cases)
    for name, call in python_cases.items():
        kind, message = expected[name]
        assert kind != "none", f"{name}: the C++ call did not throw"
        with pytest.raises(ValueError) as info:
            call()
        assert isinstance(info.value, vpc.Error), name
        assert type(info.value).__name__ == kind, name
        assert str(info.value) == message, name


def test_unknown_option_is_a_type_error():
    with pytest.raises(TypeError, match="no field 'horizn'; expected one of: horizon"):
        vpc.VpcOptions(horizn=5)
    with pytest.raises(TypeError):
        vpc.ControllerOptions(max_time=0.02)


def test_a_value_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError):
        vpc.VpcOptions(horizon="five")


def test_set_field_then_validate():
    o = vpc.VpcOptions()
    o.d_min = -1.0
    with pytest.raises(vpc.InvalidArgument, match="d_min"):
        o.validate()
    with pytest.raises(ValueError, match="d_min"):
        vpc.VpcController([vpc.ArmTask(pr2_arms(os.environ["VPC_MODELS_DIR"])[0], S, Z)], [], o)


def test_nested_options_are_checked(models_dir):
    c = vpc.ControllerOptions()
    c.strategy.precondition.regularization = 0.0  # modifies c in place
    assert c.strategy.precondition.regularization == 0.0
    with pytest.raises(vpc.InvalidArgument, match="regularization"):
        c.validate()


def test_bad_measurement_is_a_status_not_an_exception(models_dir):
    arm = pr2_arms(models_dir)[0]
    controller = vpc.VpcController([vpc.ArmTask(arm, S + 0.01, Z)])
    r = controller.step([vpc.ArmMeasurement(q=np.zeros(5), s=S)], 0.0)
    assert r.status == vpc.StepStatus.InvalidInput
    assert "q" in r.message
    assert all(np.all(c == 0.0) for c in r.command)
    r = controller.step([vpc.ArmMeasurement(q=np.zeros(7), s=np.full(8, np.nan))], 0.0)
    assert r.status == vpc.StepStatus.InvalidInput


def test_bad_pose_names_the_function():
    with pytest.raises(vpc.InvalidArgument, match="Obstacle.box"):
        vpc.Obstacle.box(np.zeros((4, 4)), np.array([0.1, 0.1, 0.1]))
    with pytest.raises(vpc.InvalidArgument, match="expected shape \\(N, 3\\)"):
        vpc.SimulatedTarget(np.zeros((4, 2)))


def test_run_scenario_output_folder_that_cannot_be_made(source_dir, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    scenario = os.path.join(source_dir, "examples", "scenarios", "5.2-collision-free.yaml")
    with pytest.raises(OSError, match="cannot create the output folder"):
        vpc.run_scenario(scenario, out=blocker / "sub")
