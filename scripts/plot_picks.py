#!/usr/bin/env python3
"""Plots picks.png of a vpc_run run with target sequences (pick after pick).

Usage: plot_picks.py RUN_DIR [--out DIR]   (plot_run.py writes it too, with the other figures)

Written only when some arm of RUN_DIR/scenario.json has a non-empty next_targets. Per arm: its
feature error max |s - s*| against the s* of its current target (log scale), dashed red lines where
its target index (log.csv's column target<arm>) changes, green circles where summary.json's
reach_times_s says a target was first held, and the index itself as a step curve on a second axis.
"""

import bisect
import math
import sys

from plot_run import BLUE, GREEN, RED, limit, plt, save, run_main

INDEX_COLOR = "tab:orange"


def plot_picks(run, out_dir, written):
    """Writes picks.png into out_dir if some arm has a target sequence; else nothing."""
    if not any(a.get("next_targets") for a in run.arms):
        return
    tol = limit(run.scenario.get("simulation", {}).get("convergence_tolerance"))
    reach = run.summary.get("reach_times_s")
    reach = reach if isinstance(reach, list) else []
    fig, axes = plt.subplots(len(run.arms), 1, figsize=(7.5, 2.8 * len(run.arms)), sharex=True,
                             squeeze=False)
    for i, arm in enumerate(run.arms):
        ax, n, error = axes[i][0], len(run.targets(i)), run.arm_error(i)
        pairs = [(t, e) for t, e in zip(run.t, error) if math.isfinite(e) and e > 0]
        if pairs:
            ax.semilogy(*zip(*pairs), "-", color=BLUE, lw=1.4, label="feature error")
        if tol is not None and tol > 0:
            ax.axhline(tol, ls=":", color="gray", lw=1, label=f"tolerance {tol:g}")
        index = run.target_index(i)
        changes = [run.t[r] for r in range(1, len(index)) if index[r] != index[r - 1]]
        for k, t in enumerate(changes):
            ax.axvline(t, ls="--", color=RED, lw=0.9, label="new target" if k == 0 else None)
        # reach_times_s[arm][target]: seconds, or null when never held. Marked on the error curve
        # at the first row at or after it (the summary's times have ten digits, the log's more).
        times = reach[i] if i < len(reach) and isinstance(reach[i], list) else []
        times = [limit(t) for t in times]
        rows = [min(bisect.bisect_left(run.t, t - 1e-9), len(run.t) - 1) for t in times
                if t is not None]
        held = [(run.t[r], error[r]) for r in rows if math.isfinite(error[r]) and error[r] > 0]
        if held:
            ax.plot(*zip(*held), "o", mfc="none", mec=GREEN, ms=7, mew=1.6, label="first held")
        ax2 = ax.twinx()
        ax2.step(run.t, index, where="post", color=INDEX_COLOR, lw=1.2, label="target index")
        ax2.set_ylim(-0.3, n - 0.7)
        ax2.set_yticks(range(n))
        ax2.set_ylabel("target index", color=INDEX_COLOR)
        title = f"{arm['name']}: {n} target(s)"
        if times:
            title += f", {sum(t is not None for t in times)} held"
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("max |s - s*|")
        ax.grid(True, which="both", alpha=0.3)
        handles = [h for a in (ax, ax2) for h in a.get_legend_handles_labels()[0]]
        ax.legend(handles=handles, loc="upper right", fontsize=7)
    axes[-1][0].set_xlabel("t (s)")
    fig.suptitle(f"{run.scenario.get('name', '')}: pick after pick")
    fig.tight_layout()
    save(fig, out_dir, "picks.png", written)


if __name__ == "__main__":
    sys.exit(run_main(__doc__, [plot_picks]))
