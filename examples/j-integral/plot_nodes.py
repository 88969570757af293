#!/usr/bin/env python3
"""Draw the graded node set of in.cct-graded: each node's cell coloured by its level, the
crack, and the three contours around each tip; the whole plate and the right tip.

    lmp -in in.cct-graded -var dump 1          # writes out/cct-graded-nodes.dump
    /usr/bin/python3 plot_nodes.py out/cct-graded-nodes.dump ../../doc/images/j-graded-nodes.png
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import plot_graded_nodes as graded_nodes  # noqa: E402

A = 12.0                      # half crack length (mm)
HALF_SIZES = (3.0, 3.5, 4.0)  # contours around each tip (mm)


def read_dump(path):
    """x, y, d_pd_dx (mm) and i_pd_level of the last snapshot of a dump custom file"""
    return [(1e3 * x, 1e3 * y, 1e3 * dx, level) for x, y, dx, level in graded_nodes.read_dump(path)]


def draw(ax, nodes, cmap, legend):
    for k in sorted({n[3] for n in nodes}):
        cells = [Rectangle((x - 0.5 * h, y - 0.5 * h), h, h) for x, y, h, lev in nodes if lev == k]
        ax.add_collection(PatchCollection(cells, facecolor=cmap(k), edgecolor="white",
                                          linewidth=0.15))
        if legend:
            h = next(n[2] for n in nodes if n[3] == k)
            ax.plot([], [], "s", color=cmap(k),
                    label=f"level {k}: dx {h:.3g} mm, delta {3 * h:.3g} mm, {len(cells)} nodes")
    ax.plot([-A, A], [0, 0], color="red", linewidth=1.2)
    for tip in (-A, A):
        for r in HALF_SIZES:
            ax.add_patch(Rectangle((tip - r, -r), 2 * r, 2 * r, fill=False, edgecolor="black",
                                   linewidth=0.6))
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dump")
    p.add_argument("png")
    a = p.parse_args()
    nodes = read_dump(a.dump)
    cmap = plt.get_cmap("viridis", 3)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8.0, 6.4), dpi=100,
                                   gridspec_kw={"width_ratios": [1.0, 1.25]})
    draw(ax1, nodes, cmap, True)
    ax1.set_xlim(-30, 30)
    ax1.set_ylim(-60, 60)
    ax1.set_title(f"{len(nodes)} nodes", fontsize=9)
    zoom = [n for n in nodes if 1 <= n[0] <= 23 and abs(n[1]) <= 11]
    draw(ax2, zoom, cmap, False)
    ax2.set_xlim(2, 22)
    ax2.set_ylim(-10, 10)
    ax2.set_title("right tip: the fine zone and its three contours", fontsize=9)
    fig.legend(loc="lower center", ncol=1, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(a.png)


if __name__ == "__main__":
    main()
