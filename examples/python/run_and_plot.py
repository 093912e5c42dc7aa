#!/usr/bin/env python3
"""Runs a scenario file (docs/scenarios.md) with vpc.run_scenario and plots its log with
matplotlib: the feature error and the smallest distances against time.

Usage: run_and_plot.py SCENARIO.yaml [--out DIR] [--png FILE] [--set key.path=value ...]
Writes the run's files (log.csv, scenario.json, summary.json) into DIR (default:
results/<scenario name>-python) and the figure into FILE (default: DIR/python_plot.png); prints
the summary's main figures. Exit code: the run's (0 converged with every constraint held).
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vpc  # noqa: E402


def read_log(path):
    """log.csv as a dict of numpy columns (numbers only; the last row, 'end', has no step)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    columns = {}
    for key in ("t", "feature_error", "d_arms", "d_obstacle"):
        columns[key] = np.array([float(r[key]) if r[key] not in ("", "inf") else np.inf
                                 for r in rows])
    return columns


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--out")
    parser.add_argument("--png")
    parser.add_argument("--set", action="append", default=[], dest="sets")
    args = parser.parse_args(argv)

    summary = vpc.run_scenario(args.scenario, out=args.out, sets=args.sets)
    out = summary["output_dir"]
    log = read_log(os.path.join(out, "log.csv"))

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    top.semilogy(log["t"], log["feature_error"])
    top.axhline(1e-4, color="grey", linestyle=":", label="convergence, 1e-4")
    top.set_ylabel("max |s - s*|")
    top.legend()
    for key, label in (("d_arms", "between the arms"), ("d_obstacle", "to the obstacles")):
        finite = np.isfinite(log[key])
        if finite.any():
            bottom.plot(log["t"][finite], log[key][finite], label=label)
    bottom.axhline(0.1, color="red", linestyle=":", label="d_min")
    bottom.set_ylabel("smallest distance, m")
    bottom.set_xlabel("t, s")
    bottom.legend()
    fig.suptitle(summary["scenario"])
    fig.tight_layout()
    png = args.png or os.path.join(out, "python_plot.png")
    fig.savefig(png, dpi=100)

    print(f"{summary['scenario']}: converged {'yes' if summary['converged'] else 'no'} "
          f"(t = {summary['time_to_converge_s']} s), smallest distances arms "
          f"{summary['min_d_arms']} m, obstacle {summary['min_d_obstacle']} m, solve median "
          f"{summary['solve_ms']['median']:.2f} ms, {summary['ground_truth_violations']} "
          f"violations -> {png}")
    for failure in summary["failures"]:
        print(failure, file=sys.stderr)
    return summary["exit_code"]


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
