#!/usr/bin/env python3
"""Writes docs/results.md from results/*/summary.json: the tables of scripts/results_table.py
with what they mean, the figures of the runs, and where the results differ from the paper.

Usage: results_page.py [RESULTS_DIR] [--out docs/results.md]   (bash scripts/main.sh runs it)

The sentences that carry a figure (the harvest's speed-up, what IBVS broke) are computed from the
same runs as the tables; the rest of the page says what the figures mean.
"""
import argparse
import datetime
import json
import os
import platform
import sys
import textwrap
from pathlib import Path

from machine import cpu_model, machine_line
from results_table import harvest_table, ibvs_table, paper_table

ROOT = Path(__file__).resolve().parent.parent

INTRO = """\
# Results

`bash scripts/main.sh` writes this page (`scripts/results_page.py`) from `results/*/summary.json`,
which `vpc_run` writes: one run per scenario file of `examples/scenarios/`, with the library's
defaults unless the file says otherwise.
- "violations" counts the applied steps at which a constraint failed *in the simulator's ground
  truth*: d_min between the arms and to the obstacle, the joint limits, the velocity bound.
- Convergence is a feature error ≤ 1e-4 (normalised) in every camera.
- Step times are wall times of every controller step on the machine named below. The last column
  counts the steps that ended more than 1 ms past their deadline (20 ms by default).
"""

PAPER_NOTE = """\
§5.1 runs the paper's literal problem (`preset: paper_exact`: its cost alone, every row, one
coupled solve) with the global model and real depth, and a 1 s deadline: its step times are what
that problem costs. §5.2–5.5 use the defaults.
"""

HARVEST_INTRO = """\
The same eight fruit (`examples/scenarios/harvest-two-arms.yaml`, four per arm, a branch among
them) are picked by two arms sharing the zone, and by the right arm alone taking them all
(`harvest-one-arm.yaml`). An arm moves to its next fruit once it has held the current one within
1e-3 for 0.5 s (`simulation.dwell_s`). `summary.json` gives each fruit's reach time, and
`picks.png` draws the sequence.
"""

IBVS_INTRO = """\
`vpc_run … --set controller.kind=ibvs` runs `vpc::IbvsController` on the same scenario, scored
by the same ground-truth checker. IBVS handles no constraint: its law q̇ = −λ (L J)⁺ (s − s*)
goes wherever the image error leads, through joint limits and past the obstacle.
"""


NOTES = """\
## Where the results differ from the paper, and why
- *Targets.* The paper does not give them. Each is a 0.1 m square centred on the optical axis
  1.0 m in front of the camera at q*, parallel to its image plane (docs/scenarios.md). A small,
  distant target pins the camera pose weakly, so convergence is a feature error ≤ 1e-4;
  `summary.json` also says how far each camera ended from the pose of the literal q*.
- *§5.3 and §5.4.* The PR2 wrist is spherical, so a camera pose fixes the wrist→tool segment. At
  the paper's q* of §5.3 the two segments are 0.074 m apart, and at its q* of §5.4 the right wrist
  is 0.092 m from the obstacle, for any joint values that give those poses: the literal goal
  poses break d_min. The image goals do not: vpc holds the arms at d_min and reaches them with
  the cameras a few centimetres from the literal poses.
- *§5.5.* The goal is reachable only with both shoulders swung further than the paper's q*
  (whose forearms intersect); the arms are held at d_min for the second half of the run.
- *§5.1.* Run with `preset: paper_exact` and the global model with real depth. Summed over the
  run, the quadratic prediction error of one feature point at the end of the horizon is exact
  (rounding) for the global model with real depth, smallest for RK4 among the z* models, and
  largest for Euler, as in the paper's Fig. 2–3.
- *Cost (eq. 11).* The paper sums from k+1 to k+Np−1 and applies the terminal constraint at
  k+Np−1, which leaves the last input without effect. vpc sums the Np predicted states and
  applies the terminal constraint to S(k+Np); it adds λ‖x‖² (λ = 1e-7) and the input rate
  ρ Σ‖u_j − u_{j−1}‖² (ρ = 1e-4), which is zero on a constant plan and so leaves the goal
  unchanged (docs/design.md).
- *Distances (eq. 16).* Every link of an arm against every link of every other arm, and every
  link against every obstacle (the paper's notation lists same-index pairs).
- *Terminal constraint (eq. 17).* The smooth form √(‖e‖² + ε²) ≤ √(δ² + ε²) per camera, the same
  set as ‖e‖ ≤ δ_tc = 0.5; when it cannot be met, the step is solved again without it and
  reported as `TerminalInfeasible`.

## Figures

`vpc_run` writes into `results/<scenario>/` the feature trajectories (paper Fig. 4, 7,
13a, 15), the arms in 3D (Fig. 5, 8, 12, 14), joints and velocities with their bounds (Fig. 6,
10, 11), distances with d_min (Fig. 9, 13b, 16), the prediction errors of §5.1 (Fig. 2, 3), the
picks of a target sequence (`picks.png`) and the animation `arms.gif`
(`scripts/plot_run.py`, `scripts/plot_picks.py`, `scripts/animate_run.py`).

| | |
|---|---|
| ![§5.5 distances](figures/5.5-distances.png) | ![§5.5 arms](figures/5.5-arms-3d.png) |
| §5.5: distances between the arms and to the obstacle (Fig. 16) | §5.5: initial and final arms (Fig. 14) |
| ![§5.2 right camera](figures/5.2-features-right.png) | ![§5.1 errors](figures/5.1-model-errors.png) |
| §5.2: features in the right camera (Fig. 4) | §5.1: prediction errors of the six models (Fig. 2) |

Each figure `docs/figures/<scenario>-<figure>.png` is `results/<scenario file>/<figure>.png` as
`bash scripts/main.sh` writes it.

The picks of the two-arm harvest:

![Picks of the two-arm harvest](figures/harvest-two-arms-picks.png)

## A million steps with vision faults

The randomized campaign `vpc_campaign`, faults injected between the simulator and the
controller, has its own page and its own result table: docs/campaigns.md.

"""


def pick_time(s):
    times = [t for arm in s.get("reach_times_s", []) for t in arm if t is not None]
    return max(times) if times else None


def harvest_sentence(runs):
    by_name = {s["scenario"]: s for s in runs if s.get("controller", "vpc") == "vpc"}
    one, two = by_name.get("harvest one arm"), by_name.get("harvest two arms")
    if not one or not two or not pick_time(one) or not pick_time(two):
        return ""
    return wrap(f"Two arms pick the {two['targets_reached']} fruit "
                f"{pick_time(one) / pick_time(two):.2f}× faster than one. They come "
                f"{two['min_d_arms']:.3f} m from each other and {two['min_d_obstacle']:.3f} m "
                f"from the branch (d_min is 0.1 m), with {two['ground_truth_violations']} "
                "violations.")


def ibvs_sentence(runs):
    ibvs = {s["scenario"]: s for s in runs if s.get("controller") == "ibvs"}
    vpc = {s["scenario"]: s for s in runs if s.get("controller", "vpc") == "vpc" and
           s["scenario"] in ibvs}
    if not ibvs:
        return ""

    def counts(group):
        return (sum(1 for s in group.values() if s["converged"]),
                sum(1 for s in group.values() if s["ground_truth_violations"] > 0))

    (ic, ib), (vc, vb) = counts(ibvs), counts(vpc)
    return wrap(f"Of these {len(ibvs)} scenarios, IBVS converges in {ic} and breaks a constraint "
                f"in the ground truth in {ib}; VPC converges in {vc} and breaks one in {vb}.")


def wrap(text):
    return textwrap.fill(text, width=98) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="?", default="results")
    parser.add_argument("--out", default=str(ROOT / "docs" / "results.md"))
    args = parser.parse_args(argv)
    runs = [json.loads(p.read_text()) for p in sorted(Path(args.results).glob("*/summary.json"))]
    if not runs:
        print(f"results_page: no */summary.json under {args.results}", file=sys.stderr)
        return 2
    cpu = cpu_model(platform.processor() or platform.machine())
    when = f"{datetime.date.today().isoformat()} (`bash scripts/main.sh`)"
    parts = [INTRO, machine_line(cpu, os.cpu_count(), when) + "\n"]
    for title, intro, table, after in (
            ("The paper's section 5", "", paper_table(runs), PAPER_NOTE),
            ("The harvest: two arms against one", HARVEST_INTRO, harvest_table(runs),
             harvest_sentence(runs)),
            ("VPC against classical IBVS", IBVS_INTRO, ibvs_table(runs), ibvs_sentence(runs))):
        if not table:
            continue
        parts.append(f"## {title}\n")
        if intro:
            parts.append(intro)
        parts.append("\n".join(table) + "\n")
        if after:
            parts.append(after)
    parts.append(NOTES)
    Path(args.out).write_text("\n".join(parts))
    print(f"results_page: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
