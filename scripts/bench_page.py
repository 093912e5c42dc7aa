#!/usr/bin/env python3
"""The benchmarks page of a vpc_bench run: docs/benchmarks.md and its figure
(docs/figures/step_scaling.png), written by scripts/bench_table.py --markdown/--figure. The
tables are bench_table.py's; this module adds the machine line, the list of solver strategies with
what each buys in the run, the fixed text of the page and the scaling figure (matplotlib, Agg).
"""

import math
import re
import sys

from bench_table import (algorithm_table, all_table, by_scenario, controller_table, ipopt_table,
                         scaling_entries, scaling_table, slsqp_rows_table, step_ms)
from machine import cpu_model, machine_line


def fit_slope(points):
    """Least-squares slope and intercept of log(time) against log(variables)."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x and y and x > 0 and y > 0]
    if len(pts) < 2:
        return None, None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None, None
    slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return slope, my - slope * mx


def scaling_plot(results, path):
    """Log-log plot of the median step against the free variables, one series per number of
    arms, with the fitted line. Returns (slope, whether the figure was written)."""
    entries = scaling_entries(results)
    points = [(r.counter("variables"), step_ms(r)) for _, _, _, r in entries]
    slope, intercept = fit_slope(points)
    if not path or not entries:
        return slope, False
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench_table.py: matplotlib missing: no figure", file=sys.stderr)
        return slope, False
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    markers = {1: "o", 2: "s", 3: "^"}
    for arms in sorted({e[0] for e in entries}):
        xs = [r.counter("variables") for a, _, _, r in entries if a == arms]
        ys = [step_ms(r) for a, _, _, r in entries if a == arms]
        ax.scatter(xs, ys, marker=markers.get(arms, "x"), label=f"{arms} arm(s)")
    if slope is not None:
        lo = min(p[0] for p in points)
        hi = max(p[0] for p in points)
        xs = [lo * (hi / lo) ** (k / 20) for k in range(21)]
        ax.plot(xs, [math.exp(intercept) * x ** slope for x in xs], "k--",
                label=f"fit: time ∝ variables^{slope:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("free variables (arms × joints × Nc)")
    ax.set_ylabel("median controller step (ms)")
    ax.set_title("VpcController::step() against the problem size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return slope, True


def ratio_range(pairs):
    """'a–b×' over the scenarios of (numerator, denominator) results, with the scenarios."""
    vals = []
    for s, num, den in pairs:
        if num is not None and den is not None and den.seconds() and num.seconds():
            vals.append((s, num.seconds() / den.seconds()))
    if not vals:
        return None
    lo, hi = min(v for _, v in vals), max(v for _, v in vals)

    def x(v):
        return f"{v:.0f}" if v >= 100 else f"{v:.1f}" if v >= 10 else f"{v:.2f}"

    each = ", ".join(f"§{s} {x(v)}×" for s, v in vals)
    return f"{x(lo)}–{x(hi)}× ({each})" if len(vals) > 1 else f"{x(lo)}× ({each})"


def strategies(results):
    """The levers of SolverStrategy and what each buys in this run."""
    warm = by_scenario(results, "BM_ControllerStep")
    out = []

    def pair(prefix):
        other = by_scenario(results, prefix)
        return [(s, other.get(s), warm.get(s)) for s in sorted(other)]

    r = ratio_range(pair("BM_ControllerStepCold"))
    if r:
        out.append("**Warm start** (`WarmStart::ShiftedOrUnshifted`, with the resolved-rate cold "
                   "start where no plan is held): a step started cold at the same states takes "
                   f"{r} the warm step.")
    algo = {}
    for x in results:
        m = re.match(r"BM_ControllerStepAlgorithm/([^/]+)/([^/]+)(/precondition:0)?$", x.name)
        if m and not x.error:
            algo[(m.group(1), m.group(2), m.group(3) is None)] = x
    pre = [(s, algo.get((s, "SLSQP", False)), algo.get((s, "SLSQP", True)))
           for s in sorted({k[0] for k in algo})]
    r = ratio_range(pre)
    if r:
        out.append("**Preconditioning** (`SolverStrategy::precondition`, the Gauss-Newton Hessian "
                   "of the cost; it also enables box screening and the arm split): SLSQP in the "
                   f"problem's own variables, without screening of the box or arm split, takes {r} "
                   "the preconditioned step.")
    r = ratio_range(pair("BM_ControllerStepUnscreened"))
    if r:
        out.append("**Row screening** (`SolverStrategy::screening`; without it the arm split is "
                   f"off too): SLSQP given every row takes {r} the screened step.")
    r = ratio_range(pair("BM_ControllerStepCoupled"))
    if r:
        out.append("**Arms solved apart** (`SolverStrategy::arms`): every solve on the whole "
                   f"problem (`ArmSplit::Never`) takes {r} the default step.")
    r = ratio_range(pair("BM_ControllerStepWhileApart"))
    if r:
        out.append("**Arms in turn** (`ArmSplit::InTurn`, the default): the whole problem wherever "
                   "an arm-arm row is near active (`ArmSplit::WhileApart`) takes "
                   f"{r} the default step, which takes the arms in turn there.")
    sweep = {(a, n, c): x for a, n, c, x in scaling_entries(results)}
    mb = []
    for arms in (1, 2, 3):
        full, blocked = sweep.get((arms, 20, 20)), sweep.get((arms, 20, 3))
        if full and blocked and step_ms(full) and step_ms(blocked):
            mb.append(f"{step_ms(full) / step_ms(blocked):.1f}× with {arms} arm" +
                      ("s" if arms > 1 else ""))
    if mb:
        out.append("**Move blocking** (`VpcOptions::control_horizon`): at Np = 20, a step with "
                   "every input free (Nc = Np) takes " + ", ".join(mb) +
                   " the step with Nc = 3 (scaling table).")
    for alg in ("MMA", "CCSAQ"):
        r = ratio_range([(s, algo.get((s, alg, True)), algo.get((s, "SLSQP", True)))
                         for s in sorted({k[0] for k in algo})])
        if r:
            out.append(f"**Algorithm** LD_{alg} instead of LD_SLSQP (same strategy): {r} the "
                       "SLSQP step (the algorithm table has their cost and violations).")
    ip = by_scenario(results, "BM_ControllerStepIpopt")
    r = ratio_range([(s, ip.get(s), warm.get(s)) for s in sorted(ip)])
    if r:
        line = ("**All of it against a general NLP solver**: IPOPT on the whole problem (every "
                f"row, L-BFGS Hessian, same start) takes {r} the vpc step for its 100 iterations")
        reach = []
        for s in sorted(ip):
            t, w = ip[s].counter("reached_ms"), warm.get(s)
            if t is not None and t >= 0 and w is not None and w.seconds():
                reach.append(f"§{s} {t * 1e-3 / w.seconds():.0f}×")
        if reach:
            line += ("; the time until its iterate first comes within 1e-4 of the vpc cost, "
                     "feasible: " + ", ".join(reach))
        out.append(line + " (IPOPT table).")
    return "\n".join(f"- {line}" for line in out)


def bench_machine_line(context, reps):
    """The machine line of a vpc_bench run, from its context (Google Benchmark's JSON)."""
    date = str(context.get("date", "?"))[:10]  # the day only
    load_avg = context.get("load_avg")
    load = f", load average {', '.join(f'{x:.2f}' for x in load_avg)}" if load_avg else ""
    return machine_line(cpu_model("unknown CPU"), context.get("num_cpus", "?"),
                        f"run of {date}{load}; {reps} repetition(s)", context.get("mhz_per_cpu"))


PREAMBLE = """# Benchmarks

Every figure on this page comes from one run of `vpc_bench` (Google Benchmark,
`tests/benchmark/bench_*.cpp`), built in Release and written here by

```sh
bash scripts/bench.sh                  # the whole run; rewrites this page and the figure
bash scripts/bench.sh 'Scaling'        # a filter: prints the tables, leaves this page alone
```

`bench.sh` runs `vpc_bench` pinned to core 0 (`taskset`) with `VPC_BENCH_REPETITIONS` (default 5)
repetitions, keeps the JSON in `results/bench.json` and calls `scripts/bench_table.py`, which
writes this page and `docs/figures/step_scaling.png`. Times are medians over the repetitions,
with the min – max of the repetitions; a controller figure is the time of one step, each
repetition replaying every recorded state once. On a shared machine, compare rows of the same run:
the ratios of one table are the meaningful figures.

## What is measured

- **Kernels**: the projection and interaction matrix (eq. 1-3), forward kinematics and Jacobians,
  the feature prediction over the horizon, the distances of eq. 16 with their gradients, and
  NLopt's SLSQP alone on a synthetic problem.
- **Collision shapes** (`BM_ShapePairDistance/<kind>`, `BM_ShapeCapsulePairDistance`): one pair of
  link-sized shapes 0.02-0.3 m apart (or overlapping by up to 3 cm), cycled over 64 poses:
  mesh-mesh (two closed meshes of 1280 triangles, FCL with the containment test), hull-hull (162
  vertices each; GJK apart, the separating-axis test overlapping), and the enclosing capsules of
  the same mesh (the closed-form segment distance). `BM_ShapeSceneMinimum/broad:<0|1>`: the
  smallest distance over the 56 link pairs of two 6-link mesh arms, every pair measured or
  `fcl_minimum_distance()` (bounding spheres, hulls, then the exact pairs).
- **Controller step per scenario** (`BM_ControllerStep/<scenario>`): `VpcController::step()` at
  16 states of the first 4 s of each paper loop (§5.2-5.5, `examples/scenarios`), warm-started
  with the plan the loop had: the replay is the loop's own step (`replay = loop`). `Cold`: the same
  states without a plan. `Unscreened`, `Coupled`, `WhileApart`, `Algorithm`: one lever of the
  strategy changed.
- **Scaling sweep** (`BM_ControllerStepScaling/arms:<a>/Np:<n>/Nc:<c>`): the step against the
  horizon Np, the free inputs Nc (move blocking) and the number of arms. Two arms: §5.2; one arm:
  its right arm alone; three arms: the two PR2 arms and the 3-joint arm of
  `models/third_arm.urdf` (the three-arm scene of the controller's tests). The step deadline is
  lifted to 1 s so that the time is the solver's work (the cap of 60 evaluations per solve stays).
  Each setting's own closed loop is recorded first (up to convergence, at most 15 s simulated and
  30 s of wall time); 8 of its steps in the first 4 s are replayed. From that loop: when it
  converges, its median step, the largest violation in the simulator's ground truth (distances
  below d_min, joints outside their limits, features outside the image) and the largest violation
  of an applied solution. Columns: `median step`, the median over every replayed step (median
  over the repetitions); `mean step, min – max`, the range over the repetitions of the mean step;
  `status`, the fraction of replayed steps per outcome (`budget hit`: the evaluation cap or the
  deadline stopped the solver); `loop converges at`, the simulated time at which every arm holds
  its target. Settings with more than 60 variables run 2 repetitions.
- **IPOPT peer** (`BM_ControllerStepIpopt/<scenario>`): IPOPT 3 on the same `VpcProblem` at the
  same states as `BM_ControllerStep`: every row as c(x) <= 0 (terminal rows included), the velocity
  bounds as box bounds, exact gradients, a limited-memory Hessian, tol 1e-6 (acceptable 1e-4),
  monotone barrier updates, at most 100 iterations, no deadline, started from the controller's
  warm start (the previous plan shifted by one input, made admissible). One pass over the states
  (a solve takes seconds): its time is the mean solve over the states; the ratio IPOPT / vpc
  divides it by the vpc step at the same states (the median over the repetitions of the mean
  step). `IPOPT solved`: the fraction of solves that met its tolerance (or its acceptable level)
  within the 100 iterations; the others stop at the iteration limit, at the point reached then
  (its cost and violation are in the table beside the controller's). `IPOPT reaches the vpc
  cost`: the fraction of solves whose iterate comes within a relative 1e-4 of the cost of the
  controller's step at that state, at a point feasible within 1e-6, with the mean iterations and
  time until then.
"""


def markdown(context, results, figure_rel, slope):
    reps = max((r.repetitions for r in results), default=1)
    parts = [PREAMBLE, "## Results\n", bench_machine_line(context, reps) + "\n"]
    sections = [
        ("Solver strategies", strategies(results)),
        ("Controller step per scenario (ratios of the medians)", controller_table(results)),
        ("IPOPT on the same problems", ipopt_table(results)),
        ("Scaling: Np, Nc and the number of arms", scaling_table(results)),
    ]
    for title, body in sections:
        if body:
            parts.append(f"### {title}\n\n{body}\n")
            if title.startswith("Scaling") and figure_rel:
                fit = (f"The fitted slope of log(step time) against log(variables) over the sweep "
                       f"is **{slope:.2f}**." if slope is not None else "")
                parts.append(f"![step time against free variables]({figure_rel})\n\n{fit}\n")
    parts.append("### NLopt algorithms on the same warm steps (preconditioned: the scenario's "
                 "setting; no: the problem's own variables and box bounds)\n\n" +
                 (algorithm_table(results) or "-") + "\n")
    rows = slsqp_rows_table(results)
    if rows:
        parts.append("### NLopt's SLSQP against its rows (synthetic problem)\n\n" + rows + "\n")
    parts.append("### Every benchmark\n\n" + all_table(results) + "\n")
    return "\n".join(parts)
