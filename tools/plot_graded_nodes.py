#!/usr/bin/env python3
"""Draw a 2D node set of pd/graded from a dump: each node's cell as a square of side d_pd_dx,
coloured by i_pd_level.

    write_dump all custom plate.dump id x y d_pd_dx i_pd_level modify sort id
    /usr/bin/python3 tools/plot_graded_nodes.py plate.dump plate.png [--scale 1000 --unit mm]

(The figure of doc/pd_graded.rst is this script on the plate of its first example.)
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402


def read_dump(path):
    """the last snapshot's columns x, y, d_pd_dx, i_pd_level of a dump custom file"""
    with open(path) as f:
        lines = f.read().splitlines()
    start = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    col = {n: names.index(n) for n in ("x", "y", "d_pd_dx", "i_pd_level")}
    rows = [line.split() for line in lines[start + 1:] if line.strip()]
    return [(float(r[col["x"]]), float(r[col["y"]]), float(r[col["d_pd_dx"]]),
             int(r[col["i_pd_level"]])) for r in rows]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dump")
    p.add_argument("png")
    p.add_argument("--scale", type=float, default=1000.0, help="length factor for the axes")
    p.add_argument("--unit", default="mm", help="axis unit after --scale")
    a = p.parse_args()
    nodes = read_dump(a.dump)
    levels = sorted({n[3] for n in nodes})
    cmap = plt.get_cmap("viridis", max(len(levels), 2))
    fig, ax = plt.subplots(figsize=(7.0, 2.5), dpi=110)
    for k in levels:
        cells = [Rectangle(((x - 0.5 * h) * a.scale, (y - 0.5 * h) * a.scale), h * a.scale,
                           h * a.scale) for x, y, h, lev in nodes if lev == k]
        ax.add_collection(PatchCollection(cells, facecolor=cmap(k), edgecolor="white",
                                          linewidth=0.4))
        ax.plot([], [], "s", color=cmap(k), label=f"level {k}: {len(cells)} nodes")
    xs = [n[0] * a.scale for n in nodes]
    ys = [n[1] * a.scale for n in nodes]
    ax.scatter(xs, ys, s=0.2, color="0.35", linewidths=0)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel(f"x ({a.unit})")
    ax.set_ylabel(f"y ({a.unit})")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(a.png)


if __name__ == "__main__":
    main()
