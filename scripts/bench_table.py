#!/usr/bin/env python3
"""Markdown tables of a vpc_bench run (Google Benchmark JSON, e.g. results/bench.json).

Usage: python3 scripts/bench_table.py results/bench.json [--markdown docs/benchmarks.md
                                                          --figure docs/figures/step_scaling.png]

Without --markdown, prints the tables; with it, writes the whole benchmarks page: the machine and
date of the run, the solver strategies and what each buys in the run, the controller step per
scenario (warm, cold, unscreened, coupled), IPOPT on the same problems with the ratio IPOPT / vpc,
the scaling sweep (Np, Nc, arms) with a log-log figure of the step against the free variables and
its fitted slope (--figure, matplotlib), the NLopt algorithm comparison and every benchmark.

The run is best made with --benchmark_repetitions=N --benchmark_report_aggregates_only=true
(scripts/bench.sh does): the median and the min/max aggregates of vpc_bench are then used. A run
without repetitions gives one value per benchmark and no spread.
"""

import json
import math
import re
import sys

UNIT_SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
OUTCOME_COUNTERS = ["solved", "terminal_infeasible", "budget_hit", "infeasible", "solver_failure"]


def clean_name(run_name):
    """BM_ControllerStep/5.2/iterations:16/manual_time -> BM_ControllerStep/5.2."""
    name = re.sub(r"/iterations:\d+", "", run_name)
    name = re.sub(r"/(manual_time|real_time|repeats:\d+|threads:\d+)", "", name)
    return name


class Result:
    """One benchmark of the run: its aggregates (or its single iteration run)."""

    def __init__(self, name):
        self.name = name
        self.unit = "ns"
        self.label = ""
        self.error = ""
        self.values = {}  # aggregate name -> entry ("value" for a run without repetitions)
        self.repetitions = 1

    def entry(self):
        """The entry that stands for the benchmark: the median, else the mean, else the run."""
        for key in ("median", "mean", "value"):
            if key in self.values:
                return self.values[key]
        return next(iter(self.values.values()), {})

    def time(self, aggregate="median"):
        e = self.values.get(aggregate)
        if e is None and aggregate == "median":
            e = self.entry()
        if e is None or "real_time" not in e:
            return None
        return e["real_time"]

    def seconds(self, aggregate="median"):
        t = self.time(aggregate)
        return None if t is None else t * UNIT_SCALE.get(self.unit, 1.0)

    def counter(self, key):
        v = self.entry().get(key)
        return v if isinstance(v, (int, float)) else None

    def cv(self):
        e = self.values.get("cv")
        if e is None or "real_time" not in e:
            return None
        return e["real_time"]  # a fraction (aggregate_unit "percentage")


def load(path):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    results = {}
    order = []
    for b in data.get("benchmarks", []):
        name = clean_name(b.get("run_name", b.get("name", "")))
        r = results.get(name)
        if r is None:
            r = results[name] = Result(name)
            order.append(name)
        r.unit = b.get("time_unit", r.unit)
        r.label = b.get("label", r.label) or r.label
        if b.get("error_occurred"):
            r.error = b.get("error_message", "error")
        r.repetitions = max(r.repetitions, int(b.get("repetitions", 1)))
        if b.get("run_type") == "aggregate":
            r.values[b.get("aggregate_name", "?")] = b
        else:
            # A run without aggregates: keep the first repetition's values (and count them).
            r.values.setdefault("value", b)
    return data.get("context", {}), [results[n] for n in order]


def fmt_time(value, unit):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    if value >= 100:
        return f"{value:.0f} {unit}"
    if value >= 10:
        return f"{value:.1f} {unit}"
    return f"{value:.2f} {unit}"


def fmt_num(value, digits=3):
    if value is None:
        return "-"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}g}"


def fmt_fraction(value):
    return "-" if value is None else f"{100 * value:.0f} %"


def fmt_ratio(a, b):
    if a is None or b is None or b == 0:
        return "-"
    return f"{a / b:.2f}"


def spread(r):
    lo, hi = r.time("min"), r.time("max")
    if lo is not None and hi is not None:
        return f"{fmt_time(lo, r.unit)} – {fmt_time(hi, r.unit)}"
    sd = r.time("stddev")
    if sd is not None:
        return f"± {fmt_time(sd, r.unit)} (stddev)"
    return "-"


def fmt_cv(r):
    cv = r.cv()
    return "-" if cv is None else f"{100 * cv:.1f} %"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for row in rows:
        lines.append("| " + " | ".join(str(c) for c in row) + " |")
    return "\n".join(lines)


CONTROLLER_GROUP = "Controller: one full step (per step)"
SCALING_GROUP = "Controller: the scaling sweep (per step)"
GROUPS = [
    ("Camera: projection, interaction matrix, feature and depth velocities",
     {"BM_Project", "BM_InteractionMatrix", "BM_StackedInteractionMatrix",
      "BM_FeatureDepthVelocity"}),
    ("Kinematics: FK and Jacobians (PR2 right arm, 7 joints)",
     {"BM_ForwardKinematics", "BM_CameraJacobian", "BM_ForwardKinematicsCameraJacobian",
      "BM_PointJacobian"}),
    ("Prediction: FeaturePredictor::predict() (4 points, Np = 5)", {"BM_Predict"}),
    ("Distances with gradients", {"BM_SegmentSegmentDistance", "BM_LinkObstacleDistance",
                                  "BM_DistanceSetHorizon", "BM_DistanceSet"}),
    ("NLopt's SLSQP alone (synthetic problem, per solve)", {"BM_SlsqpRows"}),
]


def group_of(name):
    f = name.split("/", 1)[0]
    if f == "BM_ControllerStepScaling":
        return SCALING_GROUP
    if f.startswith("BM_ControllerStep"):
        return CONTROLLER_GROUP
    for title, families in GROUPS:
        if f in families:
            return title
    return "Other"


def all_table(results):
    out = []
    titles = [t for t, _ in GROUPS] + [CONTROLLER_GROUP, SCALING_GROUP, "Other"]
    for title in titles:
        rows = []
        for r in results:
            if group_of(r.name) != title:
                continue
            note = r.error and f"**error: {r.error}**" or r.label
            rows.append([f"`{r.name}`", fmt_time(r.time(), r.unit), spread(r), fmt_cv(r), note])
        if rows:
            out.append(f"#### {title}\n\n" + table(["benchmark", "median", "min – max", "cv", "note"],
                                                    rows))
    return "\n\n".join(out)


def scenario_of(name, prefix):
    m = re.match(re.escape(prefix) + r"/([^/]+)$", name)
    return m.group(1) if m else None


def by_scenario(results, prefix):
    found = {}
    for r in results:
        s = scenario_of(r.name, prefix)
        if s is not None:
            found[s] = r
    return found


def controller_table(results):
    warm = by_scenario(results, "BM_ControllerStep")
    cold = by_scenario(results, "BM_ControllerStepCold")
    scr = by_scenario(results, "BM_ControllerStepUnscreened")
    cpl = by_scenario(results, "BM_ControllerStepCoupled")
    scenarios = sorted(set(warm) | set(cold))
    if not scenarios:
        return ""
    rows = []
    for s in scenarios:
        w, c, sc, cp = warm.get(s), cold.get(s), scr.get(s), cpl.get(s)

        def cell(r):
            return "-" if r is None else f"{fmt_time(r.time(), r.unit)} ({spread(r)})"

        def evals(r):
            return "-" if r is None else fmt_num(r.counter("evals"))

        rows.append([
            s, cell(w), cell(c), fmt_ratio(c and c.seconds(), w and w.seconds()),
            cell(sc), fmt_ratio(sc and sc.seconds(), w and w.seconds()),
            cell(cp), fmt_ratio(cp and cp.seconds(), w and w.seconds()),
            " / ".join(evals(r) for r in (w, c)),
            fmt_fraction(w and w.counter("from_solution")),
            fmt_num(w and w.counter("max_violation")),
            fmt_fraction(w and w.counter("replay_match")),
        ])
    return table(["scenario", "warm", "cold", "cold / warm", "warm, unscreened",
                  "unscreened / warm", "warm, arms coupled", "coupled / warm",
                  "evaluations warm / cold", "command from solution (warm)", "max violation (warm)",
                  "replay = loop"], rows)


def outcome(r):
    parts = []
    for key in OUTCOME_COUNTERS:
        v = r.counter(key)
        if v:
            parts.append(f"{key.replace('_', ' ')} {100 * v:.0f} %")
    return ", ".join(parts) or "-"


def algorithm_table(results):
    entries = []
    slsqp = {}
    for r in results:
        m = re.match(r"BM_ControllerStepAlgorithm/([^/]+)/([^/]+)(/precondition:0)?$", r.name)
        if m:
            pre = m.group(3) is None
            entries.append((m.group(1), m.group(2), pre, r))
            if m.group(2) == "SLSQP" and pre:
                slsqp[m.group(1)] = r
    if not entries:
        return ""
    order = {"SLSQP": 0, "MMA": 1, "CCSAQ": 2}
    rows = []
    for s, alg, pre, r in sorted(entries, key=lambda e: (e[0], not e[2], order.get(e[1], 9), e[1])):
        b = slsqp.get(s)
        rows.append([
            s, f"LD_{alg}", "yes" if pre else "no", fmt_time(r.time(), r.unit), spread(r),
            fmt_ratio(r.seconds(), b and b.seconds()), fmt_num(r.counter("evals")),
            fmt_num(r.counter("cost")), fmt_num(r.counter("max_violation")), outcome(r),
            fmt_fraction(r.counter("time_limit")), fmt_fraction(r.counter("from_solution")),
        ])
    return table(["scenario", "algorithm", "preconditioned", "median", "min – max",
                  "/ SLSQP (preconditioned)", "evaluations",
                  "cost", "max violation", "status", "stopped by time", "command from solution"],
                 rows)


def slsqp_rows_table(results):
    """SLSQP's time per evaluation against its rows, the slope per row between the two largest
    row counts of each size, and what the 2n zero rows of the infinite bounds cost at that slope."""
    entries = {}
    for r in results:
        m = re.match(r"BM_SlsqpRows/vars:(\d+)/rows:(\d+)$", r.name)
        if m and not r.error:
            entries.setdefault(int(m.group(1)), []).append((int(m.group(2)), r))
    rows = []
    for n, runs in sorted(entries.items()):
        runs.sort(key=lambda e: e[0])
        per_eval = {m: r.seconds() / r.counter("evals") for m, r in runs if r.counter("evals")}
        slope = None
        if len(per_eval) >= 2:
            (m0, t0), (m1, t1) = sorted(per_eval.items())[-2:]
            slope = (t1 - t0) / (m1 - m0)
        for m, r in runs:
            t = per_eval.get(m)
            bound = slope is not None and t and 2 * n * slope / t
            rows.append([n, m, m + 2 * n, fmt_time(t * 1e6, "us") if t else "-", spread(r),
                         fmt_time(slope * 1e6, "us") if slope is not None else "-",
                         f"{100 * bound:.0f} %" if bound else "-"])
    if not rows:
        return ""
    return table(["variables", "constraint rows", "subproblem rows (+ 2n)", "per evaluation",
                  "per solve, min – max", "per row and evaluation (slope)",
                  "the 2n bound rows' share at that slope"], rows)


def scaling_entries(results):
    """(arms, Np, Nc, result) of the scaling sweep, in order of arms, Np, Nc."""
    out = []
    for r in results:
        m = re.match(r"BM_ControllerStepScaling/arms:(\d+)/Np:(\d+)/Nc:(\d+)$", r.name)
        if m and not r.error:
            out.append((int(m.group(1)), int(m.group(2)), int(m.group(3)), r))
    return sorted(out, key=lambda e: (e[0], e[1], e[2]))


def step_ms(r):
    """The median step of a sweep entry: its median_ms counter (the median over every replayed
    step of a repetition, median over the repetitions), else the benchmark's median time."""
    v = r.counter("median_ms")
    if v is not None and v > 0:
        return v
    t = r.seconds()
    return None if t is None else 1e3 * t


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


def fmt_violation(v):
    if v is None:
        return "-"
    return "0" if v <= 0 else fmt_num(v, 2)


def scaling_table(results):
    entries = scaling_entries(results)
    if not entries:
        return ""
    rows = []
    for arms, np_, nc, r in entries:
        conv = r.counter("convergence_s")
        conv_cell = (f"{conv:.2f} s" if conv is not None and conv >= 0 else
                     f"not in {fmt_num(r.counter('recorded_s'))} s")
        truth = max((r.counter(k) or 0.0) for k in
                    ("truth_d_violation", "truth_joint_violation", "truth_image_violation"))
        rows.append([
            arms, np_, "Np" if nc == np_ else nc, fmt_num(r.counter("variables")),
            fmt_num(r.counter("rows")), fmt_time(step_ms(r), "ms"), spread(r),
            fmt_num(r.counter("evals")), outcome(r), fmt_fraction(r.counter("from_solution")),
            conv_cell, fmt_time(r.counter("loop_median_ms"), "ms"), fmt_violation(truth),
            fmt_violation(r.counter("loop_violation")),
        ])
    return table(["arms", "Np", "Nc", "variables", "rows", "median step", "mean step, min – max",
                  "evaluations", "status", "command from solution", "loop converges at",
                  "loop median step", "truth violation", "loop violation"], rows)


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


def ipopt_table(results):
    vpc = by_scenario(results, "BM_ControllerStep")
    ip = by_scenario(results, "BM_ControllerStepIpopt")
    if not ip:
        return ""
    rows = []
    for s in sorted(ip):
        i, v = ip[s], vpc.get(s)
        rows.append([
            s, "-" if v is None else fmt_time(v.time(), v.unit),
            fmt_time(i.time(), i.unit) if not i.error else f"**error: {i.error}**", spread(i),
            fmt_ratio(i.seconds(), v and v.seconds()), fmt_num(i.counter("iterations")),
            fmt_num(i.counter("evals")), " / ".join([fmt_num(v and v.counter("evals")),
                                                     fmt_num(i.counter("evals"))]),
            fmt_fraction(i.counter("solved")), fmt_violation(i.counter("max_violation")),
            fmt_violation(v and v.counter("max_violation")),
            fmt_num(i.counter("cost")), fmt_num(v and v.counter("cost")),
        ])
    return table(["scenario", "vpc step (median)", "IPOPT solve (median)", "IPOPT min – max",
                  "IPOPT / vpc", "IPOPT iterations", "IPOPT evaluations",
                  "evaluations vpc / IPOPT", "IPOPT solved (or acceptable)", "IPOPT max violation",
                  "vpc max violation", "IPOPT cost", "vpc cost"], rows)


def ratio_range(pairs):
    """'a–b×' over the scenarios of (numerator, denominator) results, with the scenarios."""
    vals = []
    for s, num, den in pairs:
        if num is not None and den is not None and den.seconds() and num.seconds():
            vals.append((s, num.seconds() / den.seconds()))
    if not vals:
        return None
    lo, hi = min(v for _, v in vals), max(v for _, v in vals)
    each = ", ".join(f"§{s} {v:.2f}×" for s, v in vals)
    return f"{lo:.2f}–{hi:.2f}× ({each})" if len(vals) > 1 else f"{lo:.2f}× ({each})"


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
        out.append("**Arms solved apart** (`ArmSplit::WhileApart`): every solve on the whole "
                   f"problem takes {r} the split step.")
    sweep = {(a, n, c): x for a, n, c, x in scaling_entries(results)}
    mb = []
    for arms in (1, 2, 3):
        full, blocked = sweep.get((arms, 20, 20)), sweep.get((arms, 20, 3))
        if full and blocked and step_ms(full) and step_ms(blocked):
            mb.append(f"{arms} arm(s) {step_ms(full) / step_ms(blocked):.1f}×")
    if mb:
        out.append("**Move blocking** (`VpcOptions::control_horizon`): at Np = 20, every input "
                   "free (Nc = Np) takes " + ", ".join(mb) + " the time of Nc = 3 (scaling table).")
    for alg in ("MMA", "CCSAQ"):
        r = ratio_range([(s, algo.get((s, alg, True)), algo.get((s, "SLSQP", True)))
                         for s in sorted({k[0] for k in algo})])
        if r:
            out.append(f"**Algorithm** LD_{alg} instead of LD_SLSQP (same strategy): {r} the "
                       "SLSQP step (the algorithm table has their cost and violations).")
    return "\n".join(f"- {line}" for line in out)


def cpu_model():
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def machine_line(context, reps):
    model = cpu_model() or "unknown CPU"
    cores = context.get("num_cpus", "?")
    mhz = context.get("mhz_per_cpu")
    date = str(context.get("date", "?"))
    load_avg = context.get("load_avg")
    load = f", load average {', '.join(f'{x:.2f}' for x in load_avg)}" if load_avg else ""
    build = context.get("library_build_type", "?")
    return (f"Machine: {model}, {cores} cores" + (f" at {mhz} MHz" if mhz else "") +
            f"; run of {date}{load}; {reps} repetition(s); benchmark library built {build}.")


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
- **Controller step per scenario** (`BM_ControllerStep/<scenario>`): `VpcController::step()` at
  16 states of the first 4 s of each paper loop (§5.2-5.5, `examples/scenarios`), warm-started
  with the plan the loop had: the replay is the loop's own step (`replay = loop`). `Cold`: the same
  states without a plan. `Unscreened`, `Coupled`, `Algorithm`: one lever of the strategy changed.
- **Scaling sweep** (`BM_ControllerStepScaling/arms:<a>/Np:<n>/Nc:<c>`): the step against the
  horizon Np, the free inputs Nc (move blocking) and the number of arms. Two arms: §5.2; one arm:
  its right arm alone; three arms: the two PR2 arms and the 3-joint arm of
  `models/third_arm.urdf` (the three-arm scene of the controller's tests). The step deadline is
  lifted to 1 s so that the time is the solver's work (the cap of 60 evaluations per solve stays).
  Each setting's own closed loop is recorded first (up to convergence, at most 15 s simulated and
  30 s of wall time); 8 of its steps in the first 4 s are replayed. From that loop: when it
  converges, its median step, the largest violation in the simulator's ground truth (distances
  below d_min, joints outside their limits, features outside the image) and the largest violation
  of an applied solution.
- **IPOPT peer** (`BM_ControllerStepIpopt/<scenario>`): IPOPT 3 on the same `VpcProblem` at the
  same states as `BM_ControllerStep`: every row as c(x) <= 0 (terminal rows included), the velocity
  bounds as box bounds, exact gradients, a limited-memory Hessian, tol 1e-6 (acceptable 1e-4),
  at most 100 iterations, no deadline, started from the controller's warm start (the previous plan
  shifted by one input, made admissible). The ratio IPOPT / vpc is that of the medians.
"""


def markdown(context, results, figure_rel, slope):
    reps = max((r.repetitions for r in results), default=1)
    parts = [PREAMBLE, "## Results\n", machine_line(context, reps) + "\n"]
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


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description="Markdown tables of a vpc_bench JSON run.")
    ap.add_argument("json")
    ap.add_argument("--markdown", help="write the whole benchmarks page here (docs/benchmarks.md)")
    ap.add_argument("--figure", help="write the scaling figure here (docs/figures/step_scaling.png)")
    args = ap.parse_args(argv[1:])
    try:
        context, results = load(args.json)
    except (OSError, ValueError) as e:
        print(f"bench_table.py: {args.json}: {e}", file=sys.stderr)
        return 1
    slope, written = scaling_plot(results, args.figure)
    if args.markdown:
        import os
        rel = None
        if written:
            rel = os.path.relpath(args.figure, os.path.dirname(os.path.abspath(args.markdown)))
        with open(args.markdown, "w", encoding="utf-8") as f:
            f.write(markdown(context, results, rel, slope))
        print(f"bench_table.py: wrote {args.markdown}" + (f" and {args.figure}" if written else ""),
              file=sys.stderr)
        return 0
    reps = max((r.repetitions for r in results), default=1)
    print(machine_line(context, reps) + "\n")
    sections = [
        ("Solver strategies", strategies(results)),
        ("Controller step per scenario", controller_table(results)),
        ("IPOPT on the same problems", ipopt_table(results)),
        ("Scaling" + (f" (fitted slope {slope:.2f})" if slope is not None else ""),
         scaling_table(results)),
        ("NLopt algorithms on the same warm steps", algorithm_table(results)),
        ("NLopt's SLSQP against its rows", slsqp_rows_table(results)),
        ("Every benchmark", all_table(results)),
    ]
    for title, body in sections:
        if body:
            print(f"### {title}\n\n{body}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
