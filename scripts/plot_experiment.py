#!/usr/bin/env python3
"""Plots of `thicket experiment` from its results.json, written beside it (docs/cli.md).

The results figure of Dey, Shankar, Zeng et al. (sec. "Experiments"): (a) mean distance
between interventions per condition, (b) failure types per condition; also trees avoided with
their intervals, a sheet of every run's overhead map and a sheet of depth prediction examples.

Usage: plot_experiment.py DIR/results.json
Exit status 3 when matplotlib is missing (install python3-matplotlib).
"""
import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt
except ImportError as e:
    print(f"plot_experiment: matplotlib is missing ({e}); install python3-matplotlib",
          file=sys.stderr)
    sys.exit(3)

# The paper's colours for failure types (results figure (b)).
FAILURES = [("large_tree", "large tree", "tab:red"), ("thin_tree", "thin tree", "gold"),
            ("foliage", "foliage, branch", "tab:blue"), ("narrow_fov", "narrow FOV", "tab:green")]


def save(fig, path):
    """Writes under a temporary name and renames into place: never half a PNG."""
    tmp = path + ".tmp"
    fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return os.path.basename(path)


def whiskers(intervals):
    """Lower and upper error lengths; an unbounded upper end reaches the top (None marks)."""
    est = [i["estimate"] if i["estimate"] is not None else 0.0 for i in intervals]
    finite = [i["upper"] for i in intervals if i["upper"] is not None] + est
    top = max(finite + [1.0]) * 1.25
    lower = [e - (i["lower"] if i["lower"] is not None else e) for e, i in zip(est, intervals)]
    upper = [(i["upper"] if i["upper"] is not None else top) - e for e, i in zip(est, intervals)]
    return est, [lower, upper], top


def plot_distance(conditions, out_dir):
    iv = [c["mean_distance_between_interventions_m"] for c in conditions]
    labels = [f"{c['label']}\n{c['interventions']} interventions" +
              ("\n(no upper bound)" if i["upper"] is None else "") for c, i in zip(conditions, iv)]
    est, err, top = whiskers(iv)
    fig, ax = plt.subplots(figsize=(max(5, 1.5 * len(labels)), 4))
    x = range(len(labels))
    ax.bar(x, est, color="tab:blue", alpha=0.8)
    ax.errorbar(x, est, yerr=err, fmt="none", ecolor="black", capsize=5)
    ax.set_ylim(0, top)
    ax.set_xticks(list(x), labels, rotation=20, ha="right")
    ax.set_ylabel("mean distance between interventions (m)")
    ax.set_title("Distance flown before an intervention (95 % CI, Garwood)")
    return save(fig, os.path.join(out_dir, "plot_distance_between_interventions.png"))


def plot_trees(conditions, out_dir):
    labels = [c["label"] for c in conditions]
    fig, ax = plt.subplots(figsize=(max(5, 1.6 * len(labels)), 4))
    width = 0.27
    lowest = 100.0
    for k, (cls, name, colour) in enumerate([("large_trees", "large", "tab:red"),
                                             ("small_trees", "small", "tab:orange"),
                                             ("trees", "overall", "tab:gray")]):
        iv = [c[cls + "_avoided_pct"] for c in conditions]
        est = [i["estimate"] if i["estimate"] is not None else 0.0 for i in iv]
        lo = [i["lower"] if i["lower"] is not None else e for e, i in zip(est, iv)]
        hi = [i["upper"] if i["upper"] is not None else e for e, i in zip(est, iv)]
        lowest = min([lowest] + lo)
        x = [j + (k - 1) * width for j in range(len(labels))]
        ax.bar(x, est, width, color=colour, label=name)
        ax.errorbar(x, est, yerr=[[e - l for e, l in zip(est, lo)], [h - e for e, h in zip(est, hi)]],
                    fmt="none", ecolor="black", capsize=3)
    ax.set_ylim(max(0.0, lowest - 5), 100.5)
    ax.set_xticks(range(len(labels)), labels, rotation=20, ha="right")
    ax.set_ylabel("trees avoided (%)")
    ax.set_title("Trees avoided (95 % CI, Wilson, pooled over runs)")
    ax.legend(loc="lower right", fontsize=8)
    return save(fig, os.path.join(out_dir, "plot_trees_avoided.png"))


def plot_failures(conditions, out_dir):
    labels = [c["label"] for c in conditions]
    fig, ax = plt.subplots(figsize=(max(5, 1.3 * len(labels)), 4))
    bottom = [0.0] * len(labels)
    for key, name, colour in FAILURES:
        share = [c["failures_pct"][key] or 0.0 for c in conditions]
        ax.bar(range(len(labels)), share, bottom=bottom, color=colour, label=name)
        for j, (s, c) in enumerate(zip(share, conditions)):
            if s > 0:
                ax.text(j, bottom[j] + s / 2, str(c["failures"][key]), ha="center", va="center",
                        fontsize=8)
        bottom = [b + s for b, s in zip(bottom, share)]
    for j, c in enumerate(conditions):
        if c["interventions"] == 0:
            ax.text(j, 50, "no failures", ha="center", va="center", fontsize=8, rotation=90)
    ax.set_ylim(0, 100)
    ax.set_xticks(range(len(labels)), labels, rotation=20, ha="right")
    ax.set_ylabel("share of failures (%)")
    ax.set_title("Failure types (counts in the bars)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    return save(fig, os.path.join(out_dir, "plot_failures.png"))


def load_image(path, max_side=1600):
    img = mpimg.imread(path)
    step = max(1, int(max(img.shape[0], img.shape[1]) / max_side))
    return img[::step, ::step]


def sheet(cells, columns, out_path, cell_width_in=5.0):
    """cells: (title, image path) in rows of `columns`; None leaves a cell empty."""
    rows = (len(cells) + columns - 1) // columns
    images = [(t, load_image(p)) if p else None for t, p in (c or (None, None) for c in cells)]
    aspects = [im.shape[0] / im.shape[1] for _, im in (x for x in images if x)]
    aspect = min(1.5, max(0.2, sorted(aspects)[len(aspects) // 2])) if aspects else 1.0
    fig, axes = plt.subplots(rows, columns, squeeze=False,
                             figsize=(cell_width_in * columns, cell_width_in * aspect * rows + 0.4 * rows))
    for k, ax in enumerate(axes.flat):
        ax.axis("off")
        if k < len(images) and images[k]:
            title, im = images[k]
            ax.imshow(im)
            ax.set_title(title, fontsize=9)
    return save(fig, out_path)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    results_path = sys.argv[1]
    out_dir = os.path.dirname(os.path.abspath(results_path))
    with open(results_path) as f:
        results = json.load(f)
    conditions = results["conditions"]
    runs = results["runs"]
    label = {c["name"]: c["label"] for c in conditions}
    written = [plot_distance(conditions, out_dir), plot_trees(conditions, out_dir),
               plot_failures(conditions, out_dir)]

    # Every run's overhead map: a row per condition, a column per seed.
    seeds = results["plan"]["seeds"]
    cells = []
    for c in conditions:
        for s in seeds:
            run = next((r for r in runs if r["condition"] == c["name"] and r["seed"] == s), None)
            path = run and os.path.join(out_dir, run["dir"], "overhead.png")
            cells.append((f"{c['label']}, seed {s}", path) if path and os.path.exists(path) else None)
    if any(cells):
        written.append(sheet(cells, len(seeds), os.path.join(out_dir, "sheet_overheads.png")))

    # Depth prediction examples: the first run of each condition that has them.
    cells = []
    for c in conditions:
        for r in runs:
            path = os.path.join(out_dir, r["dir"], "depth_examples.png")
            if r["condition"] == c["name"] and os.path.exists(path):
                cells.append((f"{label[c['name']]}, seed {r['seed']}", path))
                break
    if cells:
        written.append(sheet(cells, 1, os.path.join(out_dir, "sheet_depth_examples.png"), 10.0))
    print("plots: " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
