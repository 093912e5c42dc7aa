"""The loop of sections 5.2-5.5 through the Python module gives the commands of the same loop in
C++ (reference_loop.cpp), to 1e-12."""

import numpy as np
import pytest

import vpc
from conftest import SECTIONS, paper_setup, reproducible_controller

STEPS = 60


@pytest.mark.parametrize("section", SECTIONS)
def test_commands_match_cpp(section, models_dir, reference):
    expected = [line.split() for line in reference(section, models_dir, STEPS)]
    assert len(expected) == STEPS
    arms, tasks, targets, q0, branch = paper_setup(section, models_dir)
    controller = reproducible_controller(tasks, branch)
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    for k in range(STEPS):
        r = controller.step(sim.measurements(), sim.time)
        assert int(r.status) == int(expected[k][1]), f"step {k}: {r.message}"
        command = np.concatenate(r.command)
        want = np.array([float(v) for v in expected[k][2:]])
        assert command.shape == want.shape == (14,)
        np.testing.assert_allclose(command, want, rtol=0, atol=1e-12, err_msg=f"step {k}")
        sim.step(r.command, controller.dt)


def test_measurements_by_hand_match_the_simulator(models_dir):
    """The loop built from ArmMeasurement objects, as a user's loop builds them, steps as the one
    built by Simulator.measurements()."""
    arms, tasks, targets, q0, branch = paper_setup("5.2", models_dir)
    a, b = reproducible_controller(tasks, branch), reproducible_controller(tasks, branch)
    sim = vpc.Simulator(arms, targets)
    sim.reset(q0)
    for _ in range(5):
        by_hand = []
        for arm in range(2):
            c = sim.measure(arm)
            by_hand.append(vpc.ArmMeasurement(q=sim.q(arm), s=c.s, z=c.z))
        ra = a.step(by_hand, sim.time)
        rb = b.step(sim.measurements(), sim.time)
        for ca, cb in zip(ra.command, rb.command):
            np.testing.assert_array_equal(ca, cb)
        sim.step(ra.command, a.dt)
