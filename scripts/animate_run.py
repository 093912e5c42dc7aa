#!/usr/bin/env python3
"""Animates one vpc_run run directory as arms.gif: the arms, the obstacles and the targets.

Usage: animate_run.py RUN_DIR [--out DIR]   (plot_run.py writes it too, with the other figures)

Reads RUN_DIR/log.csv and RUN_DIR/scenario.json through plot_run.py and writes DIR/arms.gif
(default RUN_DIR): at most MAX_FRAMES frames spread over the run, in the view of arms_3d.png with
axes fixed over the whole run (equal scale). Each frame: every arm's links as a polyline with
markers, its end-effector trail so far, the obstacles and the targets; with target sequences (pick
after pick: scenario.json's next_targets, log.csv's target<i>), each arm's current target in red,
the ones still to come in light red and the ones already picked in grey. The title gives the time
t and log.csv's feature_error. Needs Pillow (Debian: python3-pil); without it, one line on stderr
and no GIF.
"""

import math
import os
import sys

from plot_run import ARM_COLORS, RED, VIEW, draw_obstacle, plt, run_main, set_equal_axes

MAX_FRAMES = 60  # 10 s at FPS
FPS = 6
HOLD_S = 1.5  # the last frame stays this long before the GIF loops
FIGSIZE = (5.0, 4.5)  # inches; at DPI, a GIF of 0.5-1 MB for 60 frames
DPI = 80
TARGET_COLORS = {"current": RED, "next": "#f4a3a3", "picked": "#b0b0b0"}


def frame_rows(rows, max_frames=MAX_FRAMES):
    """Indices of the log rows drawn: all of them, or max_frames evenly spread, first and last
    included."""
    if rows <= max_frames:
        return list(range(rows))
    return sorted({round(k * (rows - 1) / (max_frames - 1)) for k in range(max_frames)})


def target_state(k, current):
    return "current" if k == current else "next" if k > current else "picked"


def pillow_writer():
    """matplotlib's PillowWriter class, or None when Pillow is not installed."""
    try:
        import PIL  # noqa: F401
        from matplotlib.animation import PillowWriter
    except ImportError:
        return None
    return PillowWriter


def animate(run, out_dir, written):
    """Writes out_dir/arms.gif, or says on stderr in one line why not."""
    writer_class = pillow_writer()
    if writer_class is None:
        print("animate_run.py: Pillow is not installed (Debian: apt-get install python3-pil); "
              "arms.gif skipped", file=sys.stderr)
        return
    if not run.links:
        print("animate_run.py: log.csv has no link-point columns (arm<i>_p<k>_x/y/z); "
              "arms.gif skipped", file=sys.stderr)
        return
    rows = frame_rows(len(run.t))
    arms = range(len(run.arms))
    index = [run.target_index(i) for i in arms]
    sequences = any(len(run.targets(i)) > 1 for i in arms)

    fig = plt.figure(figsize=FIGSIZE)
    ax = fig.add_axes([0.02, 0.0, 0.98, 0.92], projection="3d")
    pts = [p for i in arms for r in rows for p in run.chain(i, r)]
    pts += [p for i in arms for p in run.tip_path(i)]
    # The torso: the arms' first points, joined (fixed in the base frame).
    roots = [run.chain(i, 0)[0] for i in sorted(run.links) if run.chain(i, 0)]
    if len(roots) > 1:
        ax.plot(*zip(*roots), "-", color="gray", lw=4, alpha=0.6)
    for o in run.scenario.get("obstacles", []):
        draw_obstacle(ax, o)
        pts.append(tuple(o["center"]))
    targets = []  # per arm, per target: its points, drawn as one Line3D
    for i in arms:
        targets.append([])
        for k, t in enumerate(run.targets(i)):
            points = [tuple(p) for p in t.get("points", [])]
            pts += points
            color = TARGET_COLORS[target_state(k, index[i][0])]
            targets[i].append(ax.plot(*zip(*points), "o", ms=3, color=color)[0] if points
                              else None)
    if not pts:
        print("animate_run.py: no finite point to draw; arms.gif skipped", file=sys.stderr)
        plt.close(fig)
        return
    set_equal_axes(ax, pts)
    ax.set_box_aspect((1, 1, 1), zoom=1.05)  # less margin around the cube than the default
    ax.view_init(**VIEW)
    ax.tick_params(labelsize=6, pad=0)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.label.set_size(7)
        axis.labelpad = -4
    chains, trails = [], []
    for i, arm in enumerate(run.arms):
        color = ARM_COLORS[i % len(ARM_COLORS)]
        chains.append(ax.plot([], [], [], "-", color=color, lw=2, marker="o", ms=3,
                              label=arm["name"])[0])
        trails.append(ax.plot([], [], [], ":", color=color, lw=1)[0])
    handles = [plt.Line2D([], [], ls="none", marker="o", ms=3, color=c, label=f"{s} target")
               for s, c in TARGET_COLORS.items() if sequences or s == "current"]
    handles = ax.get_legend_handles_labels()[0] + handles
    ax.legend(handles=handles, loc="upper left", fontsize=6, framealpha=0.6)
    title = fig.text(0.5, 0.985, "", ha="center", va="top", fontsize=8)
    error = run.col.get("feature_error")
    name = run.scenario.get("name", "")

    def draw(row):
        for i in arms:
            chain, trail = run.chain(i, row), run.tip_path(i, row + 1)
            chains[i].set_data_3d(*(zip(*chain) if chain else ([], [], [])))
            trails[i].set_data_3d(*(zip(*trail) if trail else ([], [], [])))
            for k, line in enumerate(targets[i]):
                if line is not None:
                    line.set_color(TARGET_COLORS[target_state(k, index[i][row])])
        text = f"{name}\nt = {run.t[row]:.2f} s"
        if error is not None and math.isfinite(error[row]):
            text += f",  feature error {error[row]:.2e}"
        if sequences:
            text += ",  targets " + " ".join(f"{index[i][row] + 1}/{len(run.targets(i))}"
                                             for i in arms)
        title.set_text(text)

    path = os.path.join(out_dir, "arms.gif")
    writer = writer_class(fps=FPS)
    with writer.saving(fig, path, DPI):
        for row in rows:
            draw(row)
            writer.grab_frame()
        for _ in range(round(HOLD_S * FPS)):  # identical frames: Pillow merges them into one
            writer.grab_frame()
    plt.close(fig)
    written.append(path)


if __name__ == "__main__":
    sys.exit(run_main(__doc__, [animate]))
