#!/usr/bin/env python3
"""Prints the result tables of `bash scripts/main.sh` from results/*/summary.json (Markdown).

Usage: results_table.py [RESULTS_DIR]   (default results)

Three tables, each from the runs present:
  - the paper's section 5 scenarios (VPC): convergence, distances, violations, step times;
  - the harvest: the same fruit picked by two arms and by one arm, fruit per minute;
  - VPC against classical IBVS (runs whose summary.json says "controller": "ibvs") on the same
    scenarios: convergence, smallest distances, joint-limit and image-bound excess.
"""
import datetime
import json
import math
import os
import platform
import sys
from pathlib import Path

from machine import cpu_model, machine_line


def fmt(v, spec):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return format(v, spec)


def worst_error(s):
    return max((x for x in s["final_feature_error"] if x is not None), default=None)


def excess(v):
    """A margin (negative beyond the limit) as the excess beyond it, 0 when inside."""
    return None if v is None else max(0.0, -v)


def paper_table(runs):
    rows = [s for s in runs if s.get("controller", "vpc") == "vpc" and s["scenario"][:2] == "5."]
    if not rows:
        return []
    out = ["| scenario | converged | time (s) | final feature error | min d arms (m) "
           "| min d obstacle (m) | max abs dq (rad/s) | violations | step median (ms) "
           "| step p95 (ms) | step max (ms) | steps > deadline + 1 ms |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in rows:
        out.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            s["scenario"], "yes" if s["converged"] else "**no**",
            fmt(s["time_to_converge_s"], ".2f"), fmt(worst_error(s), ".1e"),
            fmt(s["min_d_arms"], ".3f"), fmt(s["min_d_obstacle"], ".3f"),
            fmt(s["max_abs_dq"], ".3f"), s["ground_truth_violations"],
            fmt(s["solve_ms"]["median"], ".1f"), fmt(s["solve_ms"]["p95"], ".1f"),
            fmt(s["solve_ms"]["max"], ".1f"), s.get("deadline_overruns_beyond_1ms", "–")))
    return out


def harvest_table(runs):
    rows = [s for s in runs if s.get("controller", "vpc") == "vpc" and "harvest" in s["scenario"]]
    if not rows:
        return []
    out = ["| harvest | arms | fruit picked | time to pick them (s) | fruit per minute "
           "| min d arms (m) | min d branch (m) | violations | step median (ms) | step max (ms) |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for s in rows:
        times = [t for arm in s.get("reach_times_s", []) for t in arm if t is not None]
        out.append("| {} | {} | {} of {} | {} | {} | {} | {} | {} | {} | {} |".format(
            s["scenario"], len(s.get("reach_times_s", [])), s.get("targets_reached", "–"),
            s.get("targets", "–"), fmt(max(times) if times else None, ".2f"),
            fmt(s.get("targets_per_minute"), ".1f"), fmt(s["min_d_arms"], ".3f"),
            fmt(s["min_d_obstacle"], ".3f"), s["ground_truth_violations"],
            fmt(s["solve_ms"]["median"], ".1f"), fmt(s["solve_ms"]["max"], ".1f")))
    return out


def ibvs_table(runs):
    ibvs = {s["scenario"]: s for s in runs if s.get("controller") == "ibvs"}
    vpc = {s["scenario"]: s for s in runs if s.get("controller", "vpc") == "vpc"}
    names = [n for n in vpc if n in ibvs]
    if not names:
        return []
    out = ["| scenario | controller | converged | time (s) | final feature error "
           "| min d arms (m) | min d obstacle (m) | joint-limit excess (rad) "
           "| image-bound excess | violations |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for n in names:
        for kind, s in (("VPC", vpc[n]), ("IBVS", ibvs[n])):
            out.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                n, kind, "yes" if s["converged"] else "**no**",
                fmt(s["time_to_converge_s"], ".2f"), fmt(worst_error(s), ".1e"),
                fmt(s["min_d_arms"], ".3f"), fmt(s["min_d_obstacle"], ".3f"),
                fmt(excess(s["min_joint_limit_margin"]), ".3f"),
                fmt(s.get("max_image_excess"), ".3f"), s["ground_truth_violations"]))
    return out


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "results")
    runs = [json.loads(p.read_text()) for p in sorted(root.glob("*/summary.json"))]
    if not runs:
        print(f"results_table: no */summary.json under {root}", file=sys.stderr)
        return 2
    tables = [t for t in (paper_table(runs), harvest_table(runs), ibvs_table(runs)) if t]
    cpu = cpu_model(platform.processor() or platform.machine())
    when = f"date: {datetime.date.today().isoformat()} (`bash scripts/main.sh`)"
    print(machine_line(cpu, os.cpu_count(), when) + "\n")
    print("\n\n".join("\n".join(t) for t in tables))
    return 0


if __name__ == "__main__":
    sys.exit(main())
