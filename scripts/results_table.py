#!/usr/bin/env python3
"""Prints the results table of the paper's scenarios from results/*/summary.json (Markdown)."""
import json
import sys
from pathlib import Path


def fmt(v, spec):
    return "–" if v is None else format(v, spec)


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "results")
    rows = []
    for summary in sorted(root.glob("*/summary.json")):
        s = json.loads(summary.read_text())
        err = max(x for x in s["final_feature_error"] if x is not None)
        rows.append(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                s["scenario"], "yes" if s["converged"] else "**no**",
                fmt(s["time_to_converge_s"], ".2f"), fmt(err, ".1e"),
                fmt(s["min_d_arms"], ".3f"), fmt(s["min_d_obstacle"], ".3f"),
                fmt(s["max_abs_dq"], ".3f"), s["ground_truth_violations"],
                fmt(s["solve_ms"]["median"], ".1f"), fmt(s["solve_ms"]["p95"], ".1f"),
                fmt(s["solve_ms"]["max"], ".1f")))
    if not rows:
        print(f"results_table: no */summary.json under {root}", file=sys.stderr)
        return 2
    print("| scenario | converged | time (s) | final feature error | min d arms (m) "
          "| min d obstacle (m) | max abs dq (rad/s) | violations | step median (ms) "
          "| step p95 (ms) | step max (ms) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
