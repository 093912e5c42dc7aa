"""The types of the Python module and the shapes of its arrays; results that view C++ memory."""

import copy
import threading

import numpy as np
import pytest

import vpc
from conftest import paper_setup, pr2_arms, reproducible_controller


def test_arm_model(models_dir):
    arm = pr2_arms(models_dir)[0]
    assert arm.dof == 7
    assert arm.base_link == "torso_lift_link"
    assert arm.tip_link == "r_camera_optical_frame"
    assert len(arm.joint_names) == 7
    for v in (arm.lower_limits, arm.upper_limits, arm.velocity_limits):
        assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (7,)
    assert np.all(arm.lower_limits <= arm.upper_limits)
    assert arm.world_T_base.shape == (4, 4)
    moved = arm.placed(np.diag([1.0, 1.0, 1.0, 1.0]) + np.eye(4, k=3) * 0.0)
    assert moved.dof == 7


def test_forward_kinematics_and_projection(models_dir):
    arm = pr2_arms(models_dir)[0]
    q = vpc.paper_to_urdf(vpc.pr2_paper_q_init())[:7]
    data = vpc.forward_kinematics(arm, q)
    T = data.base_T_tip
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    assert data.origins.shape == (3, 7)
    assert len(data.base_T_joint) == 7
    J = vpc.camera_jacobian(arm, data)
    assert J.shape == (6, 7)
    status, s = vpc.project(np.array([0.1, -0.2, 2.0]))
    assert status == vpc.ProjectionStatus.Ok
    np.testing.assert_array_equal(s, [0.05, -0.1])
    status, s = vpc.project(np.array([0.1, 0.2, -1.0]))
    assert status == vpc.ProjectionStatus.BehindCamera and np.all(np.isnan(s))


def test_camera_jacobian_against_finite_differences(models_dir):
    """The camera twist's Jacobian, through the bindings, against central differences of the
    camera pose along each joint."""
    arm = pr2_arms(models_dir)[0]
    q = vpc.paper_to_urdf(vpc.pr2_paper_q_init())[:7]
    T = vpc.forward_kinematics(arm, q).base_T_tip
    J = vpc.camera_jacobian(arm, vpc.forward_kinematics(arm, q))
    h = 1e-6
    for i in range(7):
        dq = np.zeros(7)
        dq[i] = h
        Tp = vpc.forward_kinematics(arm, q + dq).base_T_tip
        Tm = vpc.forward_kinematics(arm, q - dq).base_T_tip
        R = T[:3, :3]
        v = R.T @ (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)  # in the camera frame
        W = R.T @ (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
        w = np.array([W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(J[:, i], np.concatenate([v, w]), atol=1e-6)


def test_intrinsics():
    k = vpc.PixelIntrinsics(500, 400, 320, 240)
    assert (k.fx, k.fy, k.cx, k.cy) == (500, 400, 320, 240)
    np.testing.assert_allclose(k.to_pixels(np.array([0.1, -0.1])), [370, 200])
    np.testing.assert_allclose(k.to_normalized(np.array([370.0, 200.0])), [0.1, -0.1])
    s = k.features(np.array([[370.0, 200.0], [320.0, 240.0]]))
    assert s.shape == (4,)
    np.testing.assert_allclose(s, [0.1, -0.1, 0.0, 0.0])
    status, px = k.project_to_pixels(np.array([0.2, 0.2, 2.0]))
    assert status == vpc.ProjectionStatus.Ok
    np.testing.assert_allclose(px, [370, 280])


def test_options_defaults_keywords_and_repr():
    o = vpc.VpcOptions()
    assert (o.horizon, o.dt, o.d_min) == (5, 0.05, 0.1)
    assert o.model == vpc.PredictionModel.LocalRK4
    assert (o.depth, o.control_horizon) == (vpc.DepthPolicy.Real, 3)
    assert o.image_min.shape == (2,)
    o = vpc.VpcOptions(horizon=8, dt=0.02, model=vpc.PredictionModel.Global)
    assert (o.horizon, o.dt, o.model) == (8, 0.02, vpc.PredictionModel.Global)
    assert "horizon=8" in repr(o)
    c = vpc.ControllerOptions(max_time_s=0.5, stall_escape=None)
    assert c.max_time_s == 0.5 and c.stall_escape is None and c.target_motion is None
    assert c.max_step_evaluations == 40
    assert c.strategy.arms == vpc.ArmSplit.InTurn
    assert isinstance(c.strategy.precondition, vpc.Preconditioning)
    d = copy.deepcopy(c)
    d.max_time_s = 0.1
    assert c.max_time_s == 0.5
    rule = vpc.PairRule(a=vpc.LinkMatch(arm=0, link="base_link"), obstacle="table", d_min=None)
    o = vpc.VpcOptions(clearances=[rule])
    assert o.clearances[0].obstacle == "table" and o.clearances[0].d_min is None


def test_paper_exact():
    cfg = vpc.paper_exact()
    assert isinstance(cfg, vpc.VpcConfiguration)
    assert cfg.problem.collision_model == vpc.CollisionModel.PaperSegments
    assert cfg.problem.input_weight == 0.0 and cfg.problem.input_rate_weight == 0.0
    assert cfg.controller.strategy.screening is None


def test_step_result_types_and_views(models_dir):
    arms, tasks, targets, q0, branch = paper_setup("5.2", models_dir)
    controller = reproducible_controller(tasks, branch)
    assert controller.arms == 2 and controller.dt == 0.05 and not controller.has_plan
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    m = sim.measurements()
    assert all(isinstance(x, vpc.ArmMeasurement) for x in m)
    assert m[0].q.shape == (7,) and m[0].s.shape == (8,) and m[0].z.shape == (4,)
    r = controller.step(m, 0.0)
    assert isinstance(r, vpc.StepResult)
    assert isinstance(r.status, vpc.StepStatus) and isinstance(r.source, vpc.CommandSource)
    # The budget of 40 evaluations ends the step at a feasible, re-checked point.
    assert r.status == vpc.StepStatus.TimeBudgetHit and r.source == vpc.CommandSource.Solution
    assert isinstance(r.command, list) and len(r.command) == 2
    for c in r.command:
        assert isinstance(c, np.ndarray) and c.dtype == np.float64 and c.shape == (7,)
        assert np.all(np.abs(c) <= 0.2 + 1e-9)
    assert r.plan.shape == (controller.variables,)
    assert r.evaluations > 0 and r.cost > 0.0 and r.solve_time_s > 0.0
    assert isinstance(r.solver_status, vpc.SolverStatus)
    assert r.held == [False, False] and not r.on_prediction
    # The command arrays view the result's memory: no copy, and they keep the result alive.
    first, again = r.command[0], r.command[0]
    assert np.shares_memory(first, again)
    del r
    assert first.shape == (7,) and np.all(np.isfinite(first))
    counters = controller.counters
    assert set(counters) >= {"resolved_rate_starts", "stalls", "escape_steps"}
    assert controller.has_plan


def test_step_into_a_reused_result(models_dir):
    arms, tasks, targets, q0, branch = paper_setup("5.2", models_dir)
    controller = reproducible_controller(tasks, branch)
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    out = vpc.StepResult()
    assert controller.step(sim.measurements(), 0.0, out=out) is out
    assert out.status == vpc.StepStatus.TimeBudgetHit and len(out.command) == 2


def test_set_target_and_obstacles(models_dir):
    arms, tasks, targets, q0, branch = paper_setup("5.2", models_dir)
    controller = reproducible_controller(tasks, branch)
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    controller.step(sim.measurements(), 0.0)
    controller.set_target(0, tasks[0].s_star * 0.5, tasks[0].z_star)
    controller.set_obstacles([vpc.Obstacle.capsule(np.eye(4), 0.02, 0.4, "branch")])
    r = controller.step(sim.measurements(), 0.05)
    assert r.source == vpc.CommandSource.Solution, r.message


def test_ibvs_controller(models_dir):
    arms, tasks, targets, q0, _ = paper_setup("5.2", models_dir)
    ibvs = vpc.IbvsController(tasks, vpc.VpcOptions(), vpc.IbvsOptions(gain=0.5))
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    r = ibvs.step(sim.measurements(), 0.0)
    assert r.status == vpc.StepStatus.Solved, r.message
    assert [c.shape for c in r.command] == [(7,), (7,)]


def test_simulator(models_dir):
    arms, tasks, targets, q0, _ = paper_setup("5.2", models_dir)
    sim = vpc.Simulator(arms, targets, vpc.SimulatorOptions(feature_noise_std=0.0, seed=3))
    sim.reset(q0)
    assert sim.arms == 2 and sim.time == 0.0
    c = sim.measure(0)
    assert c.status == vpc.ProjectionStatus.Ok and c.s.shape == (8,) and c.z.shape == (4,)
    sim.step([np.full(7, 0.1), np.zeros(7)], 0.5)
    assert sim.time == 0.5
    np.testing.assert_allclose(sim.q(0), q0[0] + 0.05)
    assert sim.target_points(0, 0.5).shape == (4, 3)
    moving = vpc.SimulatedTarget(targets[0].points, motion=lambda t: np.eye(4))
    sim.set_target(0, moving)
    np.testing.assert_allclose(sim.target_points(0, 1.0), targets[0].points)


def test_python_clock_is_called(models_dir):
    arms, tasks, targets, q0, branch = paper_setup("5.2", models_dir)
    controller = vpc.VpcController(
        tasks, branch, vpc.VpcOptions(collision_model=vpc.CollisionModel.PaperSegments))
    calls = []

    def clock():
        calls.append(threading.get_ident())
        return 0.0  # time stands still: the budget ends the step

    controller.set_clock(clock)
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    r = controller.step(sim.measurements(), 0.0)
    assert calls and r.solve_time_s == 0.0
    assert r.status == vpc.StepStatus.TimeBudgetHit and r.evaluations == 40, r.message


def test_steps_from_two_threads_at_once(models_dir):
    """Two controllers stepped from two threads (the GIL is released while each solves) give the
    commands they give one after the other."""
    def run(results, key):
        arms, tasks, targets, q0, branch = paper_setup("5.3", models_dir)
        controller = reproducible_controller(tasks, branch)
        sim = vpc.Simulator(arms, targets)
        sim.reset(q0)
        commands = []
        for _ in range(20):
            r = controller.step(sim.measurements(), sim.time)
            commands.append(np.concatenate(r.command))
            sim.step(r.command, controller.dt)
        results[key] = np.array(commands)

    alone = {}
    run(alone, "a")
    together = {}
    threads = [threading.Thread(target=run, args=(together, k)) for k in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_array_equal(together["a"], alone["a"])
    np.testing.assert_array_equal(together["b"], alone["a"])


def test_version():
    assert vpc.__version__.count(".") == 2


def test_distance_set(models_dir):
    """The safety monitor: the distances of the paper's segments; a point obstacle put on a
    joint origin of the right arm is at distance 0 from it."""
    arms, _, _, q0, _ = paper_setup("5.2", models_dir)
    check = vpc.DistanceSet(arms)
    d = check.distances(q0)
    assert d.shape == (check.size,) and check.size == len(check.labels) > 0
    assert np.all(d > 0.0)
    elbow = vpc.forward_kinematics(arms[0], q0[0]).origins[:, 3]
    on_it = vpc.DistanceSet(arms, [vpc.Obstacle.sphere(elbow, 0.0, "on the elbow")])
    d = on_it.distances(q0)
    assert on_it.size > check.size and d.min() < 1e-12
    assert any("on the elbow" in label for label in on_it.labels)
    with pytest.raises(vpc.InvalidArgument, match="one per arm"):
        check.distances(q0[:1])


def test_moving_obstacle_called_while_the_step_solves(models_dir):
    """A moving obstacle's Python motion is called by the step (with the GIL released around
    it), at the times of the horizon."""
    arms, tasks, targets, q0, _ = paper_setup("5.4", models_dir)
    times = []

    def pose(t):
        times.append(t)
        T = np.eye(4)
        T[:3, 3] = [0.79, -0.27, -0.08 + 0.01 * t]
        return T

    branch = vpc.Obstacle.sphere(np.zeros(3), 0.0, "branch").with_motion(pose)
    np.testing.assert_allclose(branch.pose_at(2.0)[:3, 3], [0.79, -0.27, -0.06])
    controller = reproducible_controller(tasks, [branch])
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    r = controller.step(sim.measurements(), 0.0)
    assert r.source == vpc.CommandSource.Solution, r.message
    assert max(times) >= 0.2  # the horizon's last state, Np T_s = 0.25 s ahead
    del controller, branch  # the last references drop the callable under the GIL
