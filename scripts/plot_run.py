#!/usr/bin/env python3
"""Plots one vpc_run run directory as the figures of the paper's section 5.

Usage: plot_run.py RUN_DIR [--out DIR]

Reads RUN_DIR/log.csv and RUN_DIR/scenario.json (docs/scenarios.md) and writes these figures
into DIR (default RUN_DIR):

  features_arm<i>.png  feature trajectories in each camera's image: initial (green), final (red),
                       desired (blue x) points, image bounds (Figs. 4, 7, 13a, 15)
  joints.png           joint values with their limits and joint velocities with their bounds, per
                       arm and joint (Figs. 6, 10, 11)
  distances.png        smallest inter-arm and arm-obstacle distances with D_min (Figs. 9, 13b, 16)
  arms_3d.png          initial and final configurations in 3D with targets and obstacles, when
                       log.csv has link-point columns arm<i>_p<k>_{x,y,z} or p_<arm>_<k>_{x,y,z}
                       (Figs. 5, 8, 12, 14)
  picks.png            when some arm of scenario.json has next_targets (pick after pick): per arm,
                       its feature error, its target index (log.csv's target<i>) and the times
                       summary.json's reach_times_s gives (scripts/plot_picks.py)
  model_errors.png     if RUN_DIR/model_errors.csv exists (section 5.1): the prediction errors of the
                       six models over time, log scale (Fig. 2)
  model_errors_sum.png and their sums over the run (Fig. 3)
  arms.gif             an animation of the arms, their end-effector trails, the obstacles and the
                       targets over the run, in arms_3d.png's view (scripts/animate_run.py); needs
                       Pillow and the link-point columns, else skipped with one line on stderr

log.csv columns: t, q0..q{n-1}, dq0..dq{n-1}, s0..s{m-1}, cost, d_arms, d_obstacle, solve_ms,
status, source, evaluations, feature_error, then optional target0..target{arms-1} (each arm's
current target in its sequence) and link points; n = total dof and m = total features, arm after
arm, as in scenario.json. Needs only python3 and matplotlib (Agg backend), and Pillow for
arms.gif (Debian: python3-pil).
"""

import argparse
import csv
import json
import math
import os
import re
import sys

try:
    import matplotlib
except ImportError:  # a python3 without matplotlib (e.g. pyenv) ahead of Debian's in PATH
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath(
            "/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("plot_run.py: matplotlib is not installed (Debian: apt-get install python3-matplotlib)")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GREEN, RED, BLUE, BLACK = "tab:green", "tab:red", "tab:blue", "black"
ARM_COLORS = [BLUE, "tab:orange", "tab:purple", "tab:brown"]
VIEW = {"elev": 22, "azim": -150}  # arms_3d.png's and arms.gif's point of view


class RunError(Exception):
    """A run directory that cannot be plotted; the message is one line."""


def to_float(text):
    """Float of a CSV cell; NaN for empty, non-numeric or non-finite-looking text."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path):
    """Returns (header, {column: list of floats}, {column: list of raw strings})."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise RunError(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    raw = {h: [] for h in header}
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise RunError(f"{path}:{line}: {len(row)} cells, the header has {len(header)}")
        for h, cell in zip(header, row):
            raw[h].append(cell.strip())
    values = {h: [to_float(c) for c in cells] for h, cells in raw.items()}
    return header, values, raw


def require(columns, names, path):
    missing = [n for n in names if n not in columns]
    if missing:
        raise RunError(f"{path}: missing column(s) {', '.join(missing[:5])}"
                       f"{' ...' if len(missing) > 5 else ''}")


def finite(values):
    return [v for v in values if v is not None and math.isfinite(v)]


def limit(v):
    """JSON limits: null (no limit) or a number."""
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None


class Run:
    """A loaded run directory."""

    def __init__(self, run_dir):
        self.dir = run_dir
        log = os.path.join(run_dir, "log.csv")
        scen = os.path.join(run_dir, "scenario.json")
        for p in (log, scen):
            if not os.path.isfile(p):
                raise RunError(f"{p}: no such file")
        try:
            with open(scen) as f:
                self.scenario = json.load(f)
        except json.JSONDecodeError as e:
            raise RunError(f"{scen}:{e.lineno}:{e.colno}: invalid JSON: {e.msg}") from None
        self.arms = self.scenario.get("arms", [])
        if not self.arms:
            raise RunError(f"{scen}: no arms")
        self.header, self.col, self.raw = read_csv(log)
        self.dofs = [int(a["dof"]) for a in self.arms]
        self.nfeat = [len(a["target"]["s_star"]) for a in self.arms]
        n, m = sum(self.dofs), sum(self.nfeat)
        require(self.col, ["t"] + [f"q{k}" for k in range(n)] + [f"dq{k}" for k in range(n)]
                + [f"s{k}" for k in range(m)], log)
        self.t = self.col["t"]
        if not self.t:
            raise RunError(f"{log}: no data rows")
        self.q_off = [sum(self.dofs[:i]) for i in range(len(self.arms))]
        self.s_off = [sum(self.nfeat[:i]) for i in range(len(self.arms))]
        self.links = self._link_columns()
        self.summary = {}  # summary.json, optional: only picks.png's reach times use it
        try:
            with open(os.path.join(run_dir, "summary.json")) as f:
                self.summary = json.load(f)
        except (OSError, ValueError):
            pass

    def q(self, arm, j):
        return self.col[f"q{self.q_off[arm] + j}"]

    def dq(self, arm, j):
        return self.col[f"dq{self.q_off[arm] + j}"]

    def s(self, arm, k):
        return self.col[f"s{self.s_off[arm] + k}"]

    def targets(self, arm):
        """The arm's target sequence: scenario.json's target, then its next_targets (if any)."""
        return [self.arms[arm]["target"]] + list(self.arms[arm].get("next_targets") or [])

    def target_index(self, arm):
        """Per row, the index of the arm's current target in targets(arm): log.csv's column
        target<arm>, clamped to the sequence; 0 on every row of a log without it."""
        cells, last, out = self.col.get(f"target{arm}"), len(self.targets(arm)) - 1, []
        for v in cells if cells is not None else [0] * len(self.t):
            out.append(min(max(int(v), 0), last) if math.isfinite(v) else (out[-1] if out else 0))
        return out

    def arm_error(self, arm):
        """Per row, max |s - s*| over the arm's features with the s* of its current target (the
        largest of these over the arms is log.csv's feature_error); NaN if one is not finite."""
        stars = [t["s_star"] for t in self.targets(arm)]
        cols = [self.s(arm, k) for k in range(self.nfeat[arm])]
        out = []
        for row, k in enumerate(self.target_index(arm)):
            errs = [abs(c[row] - v) for c, v in zip(cols, stars[k])]
            out.append(max(errs) if errs and all(map(math.isfinite, errs)) else math.nan)
        return out

    def chain(self, arm, row):
        """The arm's link points [(x, y, z)] at a log row, without the non-finite ones."""
        pts = [(self.col[x][row], self.col[y][row], self.col[z][row])
               for x, y, z in self.links.get(arm, [])]
        return [p for p in pts if all(math.isfinite(v) for v in p)]

    def tip_path(self, arm, end=None):
        """The arm's end-effector points (its last link point) of rows [0, end)."""
        if arm not in self.links:
            return []
        x, y, z = (self.col[c][:end] for c in self.links[arm][-1])
        return [p for p in zip(x, y, z) if all(math.isfinite(v) for v in p)]

    def _link_columns(self):
        """{arm index: [(x col, y col, z col) for each point k in order]} from the header."""
        names = {a["name"]: i for i, a in enumerate(self.arms)}
        found = {}
        for h in self.header:
            m = re.fullmatch(r"arm(\d+)_p(\d+)_([xyz])", h) or re.fullmatch(
                r"p_(.+)_(\d+)_([xyz])", h)
            if not m:
                continue
            key, k, axis = m.group(1), int(m.group(2)), m.group(3)
            arm = int(key) if key.isdigit() else names.get(key)
            if arm is None or arm >= len(self.arms):
                continue
            found.setdefault(arm, {}).setdefault(k, {})[axis] = h
        links = {}
        for arm, points in found.items():
            cols = [(p["x"], p["y"], p["z"]) for k, p in sorted(points.items())
                    if all(a in p for a in "xyz")]
            if cols:
                links[arm] = cols
        return links


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


def plot_features(run, out_dir, written):
    c = run.scenario.get("controller", {})
    lo, hi = c.get("image_min", [-4, -4]), c.get("image_max", [4, 4])
    for i, arm in enumerate(run.arms):
        npts = run.nfeat[i] // 2
        s_star = arm["target"]["s_star"]
        fig, ax = plt.subplots(figsize=(6.4, 6.0))
        xs_all, ys_all = list(s_star[0::2]), list(s_star[1::2])
        for p in range(npts):
            x, y = run.s(i, 2 * p), run.s(i, 2 * p + 1)
            pts = [(a, b) for a, b in zip(x, y) if math.isfinite(a) and math.isfinite(b)]
            if not pts:
                continue
            xs, ys = [a for a, _ in pts], [b for _, b in pts]
            xs_all += xs
            ys_all += ys
            ax.plot(xs, ys, ":", color=BLUE, lw=1.4, label="trajectory" if p == 0 else None)
            ax.plot(xs[0], ys[0], "o", mfc="none", mec=GREEN, ms=9, mew=2,
                    label="initial" if p == 0 else None)
            ax.plot(xs[-1], ys[-1], "o", mfc="none", mec=RED, ms=9, mew=2,
                    label="final" if p == 0 else None)
        ax.plot(s_star[0::2], s_star[1::2], "x", color=BLUE, ms=10, mew=2, label="desired")
        # The image bounds, drawn when they are near the data (else the plot is all margin).
        span = max(max(xs_all) - min(xs_all), max(ys_all) - min(ys_all), 0.1)
        pad = 0.1 * span
        x0, x1 = min(xs_all) - pad, max(xs_all) + pad
        y0, y1 = min(ys_all) - pad, max(ys_all) + pad
        ax.add_patch(plt.Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], fill=False,
                                   ls="--", ec=RED, lw=1, label="image bounds"))
        ax.set_xlim(max(x0, lo[0] - pad), min(x1, hi[0] + pad))
        ax.set_ylim(max(y0, lo[1] - pad), min(y1, hi[1] + pad))
        ax.invert_yaxis()  # image convention: Y down
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("X (normalised)")
        ax.set_ylabel("Y (normalised)")
        ax.set_title(f"{run.scenario.get('name', '')}: features in the {arm['name']} camera")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        save(fig, out_dir, f"features_arm{i}.png", written)


def plot_joints(run, out_dir, written):
    c = run.scenario.get("controller", {})
    vb = c.get("velocity_bound_first")
    ncols = max(run.dofs)
    nrows = 2 * len(run.arms)
    fig, axes = plt.subplots(nrows, ncols, figsize=(2.6 * ncols, 2.0 * nrows), squeeze=False,
                             sharex=True)
    for i, arm in enumerate(run.arms):
        names = arm.get("joint_names", [])
        for j in range(ncols):
            axq, axv = axes[2 * i][j], axes[2 * i + 1][j]
            if j >= run.dofs[i]:
                axq.axis("off")
                axv.axis("off")
                continue
            name = names[j] if j < len(names) else f"joint {j}"
            short = re.sub(r"^[rl]_|_joint$", "", name)
            axq.plot(run.t, run.q(i, j), "-", color=BLUE, lw=1.4)
            q_star = arm.get("q_star")
            if q_star is not None and limit(q_star[j]) is not None:
                axq.axhline(q_star[j], ls=":", color="gray", lw=1)
            for lim in (limit(arm["lower_limits"][j]), limit(arm["upper_limits"][j])):
                if lim is not None:
                    axq.axhline(lim, ls="--", color=RED, lw=1)
            axq.set_title(f"{arm['name']}: {short}", fontsize=9)
            axv.plot(run.t, run.dq(i, j), "-", color=BLUE, lw=1.4)
            if vb is not None:
                for b in (-vb, vb):
                    axv.axhline(b, ls="--", color=RED, lw=1)
            if j == 0:
                axq.set_ylabel("q (rad)")
                axv.set_ylabel("dq (rad/s)")
            for ax in (axq, axv):
                ax.grid(True, alpha=0.3)
                ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{run.scenario.get('name', '')}: joints (blue), limits and velocity bounds "
                 "(red dashed), q* (gray dotted); URDF convention")
    fig.tight_layout()
    save(fig, out_dir, "joints.png", written)


def plot_distances(run, out_dir, written):
    d_min = run.scenario.get("controller", {}).get("d_min")
    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    drawn = False
    for col, label, color in (("d_arms", "between the arms", BLUE),
                              ("d_obstacle", "arms to obstacles", BLACK)):
        if col in run.col and finite(run.col[col]):
            ax.plot(run.t, run.col[col], "-", color=color, lw=1.6, label=label)
            drawn = True
    if d_min is not None:
        ax.axhline(d_min, ls=":", color=RED, lw=1.6, label=f"D_min = {d_min:g} m")
    if not drawn:
        ax.text(0.5, 0.5, "no distance (one arm, no obstacle)", ha="center",
                transform=ax.transAxes)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("smallest distance (m)")
    ax.set_title(f"{run.scenario.get('name', '')}: collision distances")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    save(fig, out_dir, "distances.png", written)


def draw_obstacle(ax, o):
    c = o["center"]
    shape = o.get("shape", "sphere")
    r = o.get("radius", 0.0) or 0.0
    R = o.get("rotation", [[1, 0, 0], [0, 1, 0], [0, 0, 1]])

    def world(p):
        return [c[k] + sum(R[k][m] * p[m] for m in range(3)) for k in range(3)]

    if shape == "sphere" and r <= 0:
        ax.scatter([c[0]], [c[1]], [c[2]], marker="*", s=120, color=BLACK, label=o["name"])
        return
    if shape == "sphere":
        for a in range(0, 180, 30):
            ring = [world([r * math.cos(math.radians(b)) * math.sin(math.radians(a)),
                           r * math.sin(math.radians(b)) * math.sin(math.radians(a)),
                           r * math.cos(math.radians(a))]) for b in range(0, 361, 15)]
            ax.plot(*zip(*ring), color=BLACK, lw=0.6)
        ax.scatter([c[0]], [c[1]], [c[2]], marker=".", color=BLACK, label=o["name"])
        return
    if shape == "box":
        h = o["half_extents"]
        corners = [[sx * h[0], sy * h[1], sz * h[2]] for sx in (-1, 1) for sy in (-1, 1)
                   for sz in (-1, 1)]
        for a in range(8):
            for b in range(a + 1, 8):
                if sum(corners[a][k] != corners[b][k] for k in range(3)) == 1:
                    ax.plot(*zip(world(corners[a]), world(corners[b])), color=BLACK, lw=0.8)
        ax.scatter([c[0]], [c[1]], [c[2]], marker=".", color=BLACK, label=o["name"])
        return
    # cylinder or capsule: circles at both ends of the axis segment (local z) and four lines.
    half = o.get("length", 0.0) / 2
    for z in (-half, half):
        ring = [world([r * math.cos(math.radians(b)), r * math.sin(math.radians(b)), z])
                for b in range(0, 361, 15)]
        ax.plot(*zip(*ring), color=BLACK, lw=0.6)
    for b in range(0, 360, 90):
        ax.plot(*zip(world([r * math.cos(math.radians(b)), r * math.sin(math.radians(b)), -half]),
                     world([r * math.cos(math.radians(b)), r * math.sin(math.radians(b)), half])),
                color=BLACK, lw=0.6)
    ax.scatter([c[0]], [c[1]], [c[2]], marker=".", color=BLACK, label=o["name"])


def set_equal_axes(ax, pts):
    """Limits of a 3D axes around the points [(x, y, z)], with an equal scale on the three axes."""
    lo = [min(p[k] for p in pts) for k in range(3)]
    hi = [max(p[k] for p in pts) for k in range(3)]
    half = max(h - l for l, h in zip(lo, hi)) / 2 + 0.05
    mid = [(l + h) / 2 for l, h in zip(lo, hi)]
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")


def plot_arms_3d(run, out_dir, written):
    if not run.links:
        print("plot_run.py: log.csv has no link-point columns (arm<i>_p<k>_x/y/z); "
              "arms_3d.png skipped", file=sys.stderr)
        return
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    pts = []
    for i, arm in enumerate(run.arms):
        color = ARM_COLORS[i % len(ARM_COLORS)]
        if i in run.links:
            for row, style, tag in ((0, "--", "initial"), (len(run.t) - 1, "-", "final")):
                chain = run.chain(i, row)
                if not chain:
                    continue
                pts += chain
                ax.plot(*zip(*chain), style, color=color, lw=2.4 if tag == "final" else 1.4,
                        marker="o", ms=3, label=f"{arm['name']} {tag}")
                if tag == "initial":
                    ax.scatter(*[[v] for v in chain[-1]], marker="x", s=80, color=GREEN)
            path = run.tip_path(i)
            if path:
                ax.plot(*zip(*path), ":", color=color, lw=1)
        target = arm["target"]["points"]
        pts += [tuple(p) for p in target]
        ax.scatter(*zip(*target), color=RED, s=14, label="targets" if i == 0 else None)
    # The shoulders of the first points of every arm, joined: the torso.
    roots = [(run.col[run.links[i][0][0]][0], run.col[run.links[i][0][1]][0],
              run.col[run.links[i][0][2]][0]) for i in sorted(run.links)]
    if len(roots) > 1:
        ax.plot(*zip(*roots), "-", color="gray", lw=4, alpha=0.6)
    for o in run.scenario.get("obstacles", []):
        draw_obstacle(ax, o)
        pts.append(tuple(o["center"]))
    set_equal_axes(ax, pts)
    base = run.arms[0].get("base_link", "F_b")
    ax.set_title(f"{run.scenario.get('name', '')}: arms in {base}\n"
                 "dashed: initial, solid: final, green x: initial end effectors, red: targets")
    ax.view_init(**VIEW)
    ax.legend(loc="upper left", fontsize=7)
    save(fig, out_dir, "arms_3d.png", written)


MODELS = (("global", "Global", "-"), ("euler", "Local Euler", "--"), ("rk4", "Local RK4", ":"))
DEPTHS = (("z", "z", BLACK), ("zstar", "z*", BLUE))


def plot_model_errors(run, out_dir, written):
    path = os.path.join(run.dir, "model_errors.csv")
    if not os.path.isfile(path):
        return
    _, col, _ = read_csv(path)
    names = [f"{m}_{d}" for m, _, _ in MODELS for d, _, _ in DEPTHS]
    require(col, ["t"] + names, path)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for m, mlabel, style in MODELS:
        for d, dlabel, color in DEPTHS:
            pairs = [(t, e) for t, e in zip(col["t"], col[f"{m}_{d}"])
                     if math.isfinite(e) and e > 0]
            if pairs:
                ax.semilogy(*zip(*pairs), style, color=color, lw=1.6, label=f"{mlabel}, {dlabel}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("quadratic prediction error")
    ax.set_title(f"{run.scenario.get('name', '')}: prediction errors at the end of the horizon")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    save(fig, out_dir, "model_errors.png", written)

    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    width = 0.38
    for k, (d, dlabel, color) in enumerate(DEPTHS):
        sums = [sum(finite(col[f"{m}_{d}"])) for m, _, _ in MODELS]
        xs = [i + (k - 0.5) * width for i in range(len(MODELS))]
        bars = ax.bar(xs, sums, width, color=color, label=dlabel)
        for b, v in zip(bars, sums):
            ax.annotate(f"{v:.3g}", (b.get_x() + b.get_width() / 2, b.get_height()),
                        ha="center", va="bottom", fontsize=7)
    ax.set_xticks(range(len(MODELS)))
    ax.set_xticklabels([label for _, label, _ in MODELS])
    ax.set_yscale("log")
    ax.set_ylabel("sum of the quadratic errors")
    ax.set_title(f"{run.scenario.get('name', '')}: summed prediction errors")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "model_errors_sum.png", written)


def run_main(doc, plotters, argv=None):
    """The command line of plot_run.py and of its sibling scripts: RUN_DIR [--out DIR], then each
    plotter(run, out_dir, written) in turn; 2 and one line on stderr if the run cannot be read."""
    prog = os.path.basename(sys.argv[0])
    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    parser.add_argument("run_dir", help="directory with log.csv and scenario.json")
    parser.add_argument("--out", help="output directory (default: run_dir)")
    args = parser.parse_args(argv)
    out_dir = args.out or args.run_dir
    try:
        run = Run(args.run_dir)
        os.makedirs(out_dir, exist_ok=True)
        written = []
        for plot in plotters:
            plot(run, out_dir, written)
    except RunError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    except (KeyError, IndexError, TypeError, ValueError) as e:
        print(f"{prog}: {args.run_dir}: unexpected content in scenario.json or log.csv: "
              f"{type(e).__name__}: {e}", file=sys.stderr)
        return 2
    for p in written:
        print(p)
    return 0


def main(argv=None):
    import animate_run  # here, not at the top: they import this module
    import plot_picks

    return run_main(__doc__, [plot_features, plot_joints, plot_distances, plot_arms_3d,
                              plot_picks.plot_picks, plot_model_errors, animate_run.animate], argv)


if __name__ == "__main__":
    sys.modules.setdefault("plot_run", sys.modules[__name__])  # the sibling scripts import it
    sys.exit(main())
