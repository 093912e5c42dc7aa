"""The Python examples: embed_in_your_loop.py converges on sections 5.2-5.5 with the figures of
the C++ example 05, and run_and_plot.py runs a scenario file and plots it; vpc.run_scenario
gives vpc_run's summary."""

import json
import os
import re
import subprocess
import sys

import pytest

import vpc
from conftest import SECTIONS, env_path

LINE = re.compile(r"^(?P<section>\S+): (?P<outcome>converged|not converged) at t = (?P<t>[\d.]+) s; "
                  r".* over (?P<steps>\d+) steps; .* (?P<violations>\d+) violations$")


def parse(output):
    match = LINE.match(output.strip().splitlines()[-1])
    assert match, output
    return match.groupdict()


@pytest.mark.parametrize("section", SECTIONS)
def test_embed_in_your_loop_matches_example_05(section, models_dir, source_dir):
    cpp = subprocess.run([env_path("VPC_EXAMPLE_05"), section, models_dir, "--reproducible"],
                         capture_output=True, text=True)
    script = os.path.join(source_dir, "examples", "python", "embed_in_your_loop.py")
    py = subprocess.run([sys.executable, script, section, models_dir, "--reproducible"],
                        capture_output=True, text=True)
    assert py.returncode == 0, py.stdout + py.stderr
    assert cpp.returncode == 0, cpp.stdout + cpp.stderr
    ours, theirs = parse(py.stdout), parse(cpp.stdout)
    for key in ("section", "outcome", "t", "steps", "violations"):
        assert ours[key] == theirs[key], (key, py.stdout, cpp.stdout)


# The deadline out of reach: the evaluation budget alone ends every step, so that the runs are
# the same on any machine under any load.
REPRODUCIBLE = "solver.max_time_s=1.0"


def scenario(source_dir, name):
    return os.path.join(source_dir, "examples", "scenarios", name)


def test_run_and_plot(source_dir, tmp_path):
    script = os.path.join(source_dir, "examples", "python", "run_and_plot.py")
    png = tmp_path / "plot.png"
    out = subprocess.run([sys.executable, script, scenario(source_dir, "5.2-collision-free.yaml"),
                          "--out", str(tmp_path / "run"), "--png", str(png), "--set", REPRODUCIBLE],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "converged yes" in out.stdout
    assert png.stat().st_size > 10000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_scenario_gives_vpc_runs_summary(source_dir, tmp_path):
    path = scenario(source_dir, "5.4-external-collision.yaml")
    summary = vpc.run_scenario(path, out=tmp_path / "py", sets=[REPRODUCIBLE])
    assert summary["exit_code"] == 0 and summary["failures"] == []
    assert summary["output_dir"] == str(tmp_path / "py")
    with open(tmp_path / "py" / "summary.json") as f:
        written = json.load(f)
    assert {k: v for k, v in summary.items() if k in written} == written
    run = subprocess.run([env_path("VPC_RUN"), path, "--out", str(tmp_path / "cpp"), "--quiet",
                          "--no-plots", "--set", REPRODUCIBLE], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    with open(tmp_path / "cpp" / "summary.json") as f:
        cpp = json.load(f)
    for key in ("scenario", "converged", "steps", "min_d_arms", "min_d_obstacle",
                "ground_truth_violations", "final_feature_error"):
        assert summary[key] == cpp[key], key
    assert summary["converged"] and summary["ground_truth_violations"] == 0


def test_run_scenario_overrides(source_dir, tmp_path):
    path = scenario(source_dir, "5.2-collision-free.yaml")
    summary = vpc.run_scenario(path, out=tmp_path, sets={"simulation.duration": 1.0})
    assert summary["exit_code"] == 1 and not summary["converged"]
    assert "did not converge within 1 s" in summary["failures"][0]
    with pytest.raises(vpc.ScenarioError, match="controller.horizon"):
        vpc.run_scenario(path, out=tmp_path, sets=["controller.horizon=0"])
