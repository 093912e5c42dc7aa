#!/usr/bin/env python3
"""Markdown tables of a vpc_bench run (Google Benchmark JSON, e.g. results/bench.json).

Usage: python3 scripts/bench_table.py results/bench.json [--markdown docs/benchmarks.md
                                                          --figure docs/figures/step_scaling.png]

Without --markdown, prints the tables; with it, writes the whole benchmarks page (the page itself,
the strategies list and the figure are scripts/bench_page.py): the machine and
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


def fmt_int(value):
    return "-" if value is None else f"{value:.0f}"


def fmt_fraction(value):
    return "-" if value is None else f"{100 * value:.0f} %"


def fmt_ratio(a, b):
    if a is None or b is None or b == 0:
        return "-"
    r = a / b
    return f"{r:.0f}" if r >= 100 else f"{r:.1f}" if r >= 10 else f"{r:.2f}"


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
    ("Collision shapes: one pair, and a scene's ground truth",
     {"BM_ShapePairDistance", "BM_ShapeCapsulePairDistance", "BM_ShapeSceneMinimum"}),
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
            arms, np_, "Np" if nc == np_ else nc, fmt_int(r.counter("variables")),
            fmt_int(r.counter("rows")), fmt_time(step_ms(r), "ms"), spread(r),
            fmt_num(r.counter("evals")), outcome(r), fmt_fraction(r.counter("from_solution")),
            conv_cell, fmt_time(r.counter("loop_median_ms"), "ms"), fmt_violation(truth),
            fmt_violation(r.counter("loop_violation")),
        ])
    return table(["arms", "Np", "Nc", "variables", "rows", "median step", "mean step, min – max",
                  "evaluations", "status", "command from solution", "loop converges at",
                  "loop median step", "truth violation", "loop violation"], rows)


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
            fmt_time(i.time(), i.unit) if not i.error else f"**error: {i.error}**",
            fmt_ratio(i.seconds(), v and v.seconds()), fmt_num(i.counter("iterations")),
            fmt_num(i.counter("evals")), " / ".join([fmt_num(v and v.counter("evals")),
                                                     fmt_num(i.counter("evals"))]),
            fmt_fraction(i.counter("solved")), fmt_violation(i.counter("max_violation")),
            fmt_violation(v and v.counter("max_violation")),
            fmt_num(i.counter("cost")), fmt_num(v and v.counter("cost")),
            fmt_fraction(i.counter("reached")), reached_cell(i, "reached_iterations", None),
            reached_cell(i, "reached_ms", "ms"), reached_ratio(i, v),
        ])
    return table(["scenario", "vpc step (median)", "IPOPT solve (mean of one pass)",
                  "IPOPT / vpc", "IPOPT iterations", "IPOPT evaluations",
                  "evaluations vpc / IPOPT", "IPOPT solved (or acceptable)", "IPOPT max violation",
                  "vpc max violation", "IPOPT cost", "vpc cost", "IPOPT reaches the vpc cost",
                  "its iterations to it", "its time to it", "that time / vpc step"], rows)


def reached_cell(r, key, unit):
    v = r.counter(key)
    if v is None or v < 0:
        return "-"
    return fmt_time(v, unit) if unit else fmt_num(v)


def reached_ratio(i, v):
    t = i.counter("reached_ms")
    if t is None or t < 0 or v is None or not v.seconds():
        return "-"
    return fmt_ratio(t * 1e-3, v.seconds())


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description="Markdown tables of a vpc_bench JSON run.")
    ap.add_argument("json")
    ap.add_argument("--markdown", help="write the whole benchmarks page here (docs/benchmarks.md)")
    ap.add_argument("--figure", help="write the scaling figure here (docs/figures/step_scaling.png)")
    args = ap.parse_args(argv[1:])
    from bench_page import bench_machine_line, markdown, scaling_plot, strategies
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
    print(bench_machine_line(context, reps) + "\n")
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
