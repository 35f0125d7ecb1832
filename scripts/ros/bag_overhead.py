#!/usr/bin/python3
"""A flight read back from its bag (thicket fly --bag), seen from above: the true path
(ground_truth/odom), the stack's estimate (odom) and where the vehicle was put back after an
intervention (reset). Debian's rosbag module is the system Python's, hence /usr/bin/python3.

usage: scripts/ros/bag_overhead.py FLIGHT.bag OUT.png
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rosbag  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    truth, estimate, resets = [], [], []
    try:
        bag = rosbag.Bag(sys.argv[1])
    except Exception as e:  # rosbag raises its own types for a bad file
        print(f"bag_overhead.py: {sys.argv[1]}: cannot read ({e})", file=sys.stderr)
        sys.exit(2)
    with bag:
        for topic, msg, _ in bag.read_messages(topics=["/ground_truth/odom", "/odom", "/reset"]):
            if topic == "/reset":
                resets.append((msg.pose.position.x, msg.pose.position.y))
            else:
                p = msg.pose.pose.position
                (truth if topic == "/ground_truth/odom" else estimate).append((p.x, p.y))
    if not truth:
        print(f"bag_overhead.py: {sys.argv[1]}: no ground_truth/odom (not a thicket fly bag?)",
              file=sys.stderr)
        sys.exit(2)
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(*zip(*truth), lw=1.2, label="true path (ground_truth/odom)")
    if estimate:
        ax.plot(*zip(*estimate), lw=0.8, ls="--", label="estimate (odom)")
    if len(resets) > 1:
        ax.scatter(*zip(*resets[1:]), marker="x", color="red", zorder=3,
                   label=f"put back after an intervention ({len(resets) - 1})")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(sys.argv[1].split("/")[-1])
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)
    print(f"wrote {sys.argv[2]}: {len(truth)} true poses, {len(estimate)} estimates")


if __name__ == "__main__":
    main()
