#!/usr/bin/env python3
"""vpc inside your own control loop, from Python, with the library's default options: the
counterpart of examples/05_embed_in_your_loop.cpp.

Task: two PR2 arms, each with a camera at its end effector, bring the four corners of a square
target to where a reference image has them (the paper's section 5.2, 5.3, 5.4 or 5.5 setup),
while the arms keep d >= 0.1 m from each other and from a branch, and every joint stays inside
its limits. Each period your robot gives its joint angles, your camera gives the corners in
pixels; they are converted to normalised coordinates through the camera intrinsics, vpc returns
joint velocities, and every status is handled. No vpc simulator is used: "your robot" and "your
camera" are the two small classes below (joints integrated from the commands, the corners
projected through pinhole intrinsics, in numpy); replace them by your drivers.

Usage: embed_in_your_loop.py [5.2|5.3|5.4|5.5] [models_dir] [--reproducible]
Prints the convergence time, the step times (median, slowest) and the constraint checks. With
--reproducible the deadline is out of reach, so that the step budget alone ends every step: the
same run on any machine, under any load.
"""

import os
import sys

import numpy as np

import vpc

CAMERA = vpc.PixelIntrinsics(500, 500, 320, 240)  # 640 x 480
SQUARE = np.array([[-0.05, -0.05, 1], [0.05, -0.05, 1], [0.05, 0.05, 1], [-0.05, 0.05, 1]])


class YourRobot:
    """Joint states in, velocity commands out."""

    def __init__(self, q):
        self.q = [qa.copy() for qa in q]

    def apply(self, dq, dt):
        for qa, dqa in zip(self.q, dq):
            qa += dt * dqa


class YourCamera:
    """A 0.1 m square 1 m in front of the camera at the goal, seen in pixels."""

    def __init__(self, arm, q_goal):
        self.arm = arm
        T = vpc.forward_kinematics(arm, q_goal).base_T_tip
        self.corners = SQUARE @ T[:3, :3].T + T[:3, 3]  # in the robot's base frame

    def in_camera(self, q):
        T = vpc.forward_kinematics(self.arm, q).base_T_tip
        return (self.corners - T[:3, 3]) @ T[:3, :3]  # the corners in the camera frame

    def pixels(self, q):
        p = self.in_camera(q)
        return np.column_stack([CAMERA.fx * p[:, 0] / p[:, 2] + CAMERA.cx,
                                CAMERA.fy * p[:, 1] / p[:, 2] + CAMERA.cy])

    def depths(self, q):
        """A depth camera's depths, or an estimate from the square's known side."""
        return self.in_camera(q)[:, 2]


def main(argv):
    reproducible = "--reproducible" in argv
    args = [a for a in argv if a != "--reproducible"]
    section = args[0] if args else "5.2"
    here = os.path.dirname(os.path.abspath(__file__))
    models = args[1] if len(args) > 1 else os.path.join(here, "..", "..", "models")
    q_init, q_star = vpc.pr2_paper_q_init(), vpc.pr2_paper_q_star_5_2()
    if section == "5.3":
        q_star = vpc.pr2_paper_q_star_5_3()
    if section == "5.5":
        q_init, q_star = vpc.pr2_paper_q_init_5_5(), vpc.pr2_paper_q_star_5_5()
    q_init, q_star = vpc.paper_to_urdf(q_init), vpc.paper_to_urdf(q_star)
    branch = []  # the paper's obstacle of sections 5.4 and 5.5
    if section in ("5.4", "5.5"):
        branch.append(vpc.Obstacle.sphere(np.array([0.79, -0.27, -0.08]), 0.0, "branch"))

    arms, cameras, tasks = [], [], []
    for a, side in enumerate("rl"):
        arm = vpc.ArmModel.from_urdf_file(os.path.join(models, "pr2_arms.urdf"),
                                          "torso_lift_link", f"{side}_camera_optical_frame")
        arms.append(arm)
        cameras.append(YourCamera(arm, q_star[7 * a:7 * a + 7]))
        # The goal: the corners where the reference image has them, at 1 m.
        s_star = CAMERA.features(cameras[a].pixels(q_star[7 * a:7 * a + 7]))
        tasks.append(vpc.ArmTask(arm, s_star, np.ones(4)))
    robot = YourRobot([q_init[0:7], q_init[7:14]])

    # The default options, with the paper's link segments (Fig. 1: section 5's figures), as on
    # a robot: each step ends at its budget of 40 evaluations, or at its 20 ms deadline on a
    # core delayed by other work. A reproducible run puts the deadline out of reach, read on the
    # thread's CPU time, so that only the budget ends a step.
    options = vpc.VpcOptions(collision_model=vpc.CollisionModel.PaperSegments)
    controller_options = vpc.ControllerOptions(max_time_s=1.0) if reproducible else None
    controller = vpc.VpcController(tasks, branch, options,
                                   controller_options or vpc.ControllerOptions())
    if reproducible:
        controller.set_clock(vpc.thread_cpu_seconds)
    dt = controller.dt
    check = vpc.DistanceSet(arms, branch)  # your own monitor: the paper's segments

    times, violations, late, fallbacks, held = [], 0, 0, 0, 0
    t, converged_at = 0.0, None
    result = vpc.StepResult()  # reused: its arrays are rewritten by each step
    while t < 25.0:
        measurements = [vpc.ArmMeasurement(q=robot.q[a], s=CAMERA.features(cameras[a].pixels(robot.q[a])),
                                           z=cameras[a].depths(robot.q[a]))
                        for a in range(2)]
        error = max(np.max(np.abs(m.s - task.s_star)) for m, task in zip(measurements, tasks))
        if error <= 1e-4:
            converged_at = t
            break
        r = controller.step(measurements, t, out=result)
        times.append(r.solve_time_s)
        if r.status in (vpc.StepStatus.Solved, vpc.StepStatus.TerminalInfeasible):
            pass  # TerminalInfeasible is safe: the goal is beyond this horizon
        elif r.status == vpc.StepStatus.TimeBudgetHit:  # the deadline stopped the solver: safe
            late += 1
        elif r.status in (vpc.StepStatus.Infeasible, vpc.StepStatus.SolverFailure):
            fallbacks += 1  # r.source: the rest of the last plan, or zero
        elif r.status == vpc.StepStatus.TargetLost:  # an arm holds, the others go on
            held += 1
        else:  # InvalidInput (a sensor fault) or StateInfeasible: the command is zero
            print(f"stopped at t = {t:.2f} s: {r.message}")
            return 2
        robot.apply(r.command, dt)
        # Your own safety monitor: the true distances and joint limits after the move.
        for arm, q in zip(arms, robot.q):
            if np.any(q > arm.upper_limits + 1e-9) or np.any(q < arm.lower_limits - 1e-9):
                violations += 1
        d = check.distances(robot.q, t + dt)
        if d.size and d.min() < 0.1 - 1e-6:
            violations += 1
        t += dt

    times.sort()
    status = "converged" if converged_at is not None else "not converged"
    print(f"{section}: {status} at t = {t:.2f} s; step median {1e3 * times[len(times) // 2]:.2f} ms, "
          f"slowest {1e3 * times[-1]:.2f} ms over {len(times)} steps; {late} deadline hits, "
          f"{fallbacks} fallbacks, {held} holds, {violations} violations")
    return 0 if converged_at is not None and violations == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
