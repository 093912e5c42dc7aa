"""Fixtures of the Python module's tests. ctest (python/tests/CMakeLists.txt) sets PYTHONPATH to
the build's package and names the files the tests use in VPC_* environment variables."""

import os
import subprocess

import numpy as np
import pytest

import vpc

SECTIONS = ("5.2", "5.3", "5.4", "5.5")


def env_path(name):
    value = os.environ.get(name, "")
    if not value:
        pytest.skip(f"{name} is not set (run the tests through ctest)")
    return value


@pytest.fixture(scope="session")
def models_dir():
    return env_path("VPC_MODELS_DIR")


@pytest.fixture(scope="session")
def source_dir():
    return env_path("VPC_SOURCE_DIR")


@pytest.fixture(scope="session")
def reference():
    """Runs the C++ reference program (reference_loop.cpp) and returns its stdout lines."""
    exe = env_path("VPC_REFERENCE_LOOP")

    def run(*args):
        out = subprocess.run([exe, *map(str, args)], check=True, capture_output=True, text=True)
        return out.stdout.splitlines()

    return run


def pr2_arms(models_dir):
    urdf = os.path.join(models_dir, "pr2_arms.urdf")
    return [vpc.ArmModel.from_urdf_file(urdf, "torso_lift_link", f"{side}_camera_optical_frame")
            for side in ("r", "l")]


def paper_setup(section, models_dir):
    """Section `section`'s arms, tasks, targets, start and branch, built as reference_loop.cpp
    builds them: the 0.1 m square 1 m in front of each camera at its goal."""
    q_init, q_star = vpc.pr2_paper_q_init(), vpc.pr2_paper_q_star_5_2()
    if section == "5.3":
        q_star = vpc.pr2_paper_q_star_5_3()
    if section == "5.5":
        q_init, q_star = vpc.pr2_paper_q_init_5_5(), vpc.pr2_paper_q_star_5_5()
    q_init, q_star = vpc.paper_to_urdf(q_init), vpc.paper_to_urdf(q_star)
    branch = []
    if section in ("5.4", "5.5"):
        branch = [vpc.Obstacle.sphere(np.array([0.79, -0.27, -0.08]), 0.0, "branch")]
    arms = pr2_arms(models_dir)
    tasks, targets, q0 = [], [], []
    for a, arm in enumerate(arms):
        goal = vpc.forward_kinematics(arm, q_star[7 * a:7 * a + 7])
        square = vpc.square_target(goal.base_T_tip, 1.0, 0.1)
        tasks.append(vpc.ArmTask(arm, square.s_star, square.z_star))
        targets.append(vpc.SimulatedTarget(square.base_points))
        q0.append(q_init[7 * a:7 * a + 7])
    return arms, tasks, targets, q0, branch


def reproducible_controller(tasks, branch):
    """The default options with the paper's segments, the deadline out of reach on the thread's
    CPU time: the evaluation budget alone ends every step."""
    controller = vpc.VpcController(
        tasks, branch, vpc.VpcOptions(collision_model=vpc.CollisionModel.PaperSegments),
        vpc.ControllerOptions(max_time_s=1.0))
    controller.set_clock(vpc.thread_cpu_seconds)
    return controller
