#!/usr/bin/env python3
"""The overhead of a controller step called from Python, against the same step in C++, on the
loop of section 5.2 (the paper's setup, default options with its segments, the deadline out of
reach so that the budget ends every step).

For every step the call is timed from Python (time.perf_counter around controller.step) and the
step inside C++ on the controller's own clock (StepResult.solve_time_s, wall time): their
difference is what the binding adds (the measurements' conversion, the GIL, the result's
object). Also timed: building the two ArmMeasurement objects from numpy arrays, and reading the
commands. Prints a Markdown table of medians over every step of every repetition, from this one
run, with the machine and the date.

Usage: PYTHONPATH=build/release/python taskset -c 0 python3 python/benchmarks/step_overhead.py
       [--repetitions 5] [--models models]
"""

import argparse
import datetime
import os
import statistics
import sys
import time

import numpy as np

import vpc

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import machine  # noqa: E402


def setup(models):
    arms = [vpc.ArmModel.from_urdf_file(os.path.join(models, "pr2_arms.urdf"), "torso_lift_link",
                                        f"{side}_camera_optical_frame") for side in "rl"]
    q_init = vpc.paper_to_urdf(vpc.pr2_paper_q_init())
    q_star = vpc.paper_to_urdf(vpc.pr2_paper_q_star_5_2())
    tasks, targets = [], []
    for a, arm in enumerate(arms):
        goal = vpc.forward_kinematics(arm, q_star[7 * a:7 * a + 7]).base_T_tip
        square = vpc.square_target(goal, 1.0, 0.1)
        tasks.append(vpc.ArmTask(arm, square.s_star, square.z_star))
        targets.append(vpc.SimulatedTarget(square.base_points))
    return arms, tasks, targets, [q_init[:7], q_init[7:]]


def run(models):
    arms, tasks, targets, q0 = setup(models)
    controller = vpc.VpcController(
        tasks, [], vpc.VpcOptions(collision_model=vpc.CollisionModel.PaperSegments),
        vpc.ControllerOptions(max_time_s=1.0))
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    result = vpc.StepResult()
    call, inner, build, read = [], [], [], []
    for _ in range(103):  # section 5.2 converges after 103 steps
        raw = [(sim.q(a), sim.measure(a).s) for a in range(2)]
        t0 = time.perf_counter()
        m = [vpc.ArmMeasurement(q=q, s=s) for q, s in raw]
        t1 = time.perf_counter()
        controller.step(m, sim.time, out=result)
        t2 = time.perf_counter()
        command = result.command
        t3 = time.perf_counter()
        build.append(t1 - t0)
        call.append(t2 - t1)
        read.append(t3 - t2)
        inner.append(result.solve_time_s)
        sim.step(command, controller.dt)
    return call, inner, build, read


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--models", default=os.path.join(HERE, "..", "..", "models"))
    args = parser.parse_args(argv)
    call, inner, build, read = [], [], [], []
    for _ in range(args.repetitions):
        c, i, b, r = run(args.models)
        call += c
        inner += i
        build += b
        read += r
    us = 1e6
    overhead = [c - i for c, i in zip(call, inner)]
    median = statistics.median
    print(machine.machine_line(machine.cpu_model("unknown CPU"), os.cpu_count(),
                               f"{datetime.date.today().isoformat()}, {len(call)} steps"))
    print()
    print("| section 5.2, per step | median, µs |")
    print("|---|---:|")
    print(f"| the step in C++ (StepResult.solve_time_s) | {us * median(inner):.1f} |")
    print(f"| the call from Python (controller.step) | {us * median(call):.1f} |")
    print(f"| what the binding adds (call - step, per step) | {us * median(overhead):.1f} |")
    print(f"| two ArmMeasurement from numpy | {us * median(build):.1f} |")
    print(f"| reading StepResult.command | {us * median(read):.1f} |")
    print(f"| ratio, call / step | {median(call) / median(inner):.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
