#!/usr/bin/python3
"""The graded node set of in.crack-branching-graded with its final damage, from the final dump.

Reads out/damage.final.crack-branching-graded (write_dump custom id x y c_dmg d_pd_dx
i_pd_level, written by in.crack-branching-graded) and writes
out/images/crack-branching-graded.png: every node's cell as a square of side d_pd_dx, grey by
level (light = coarse) where the damage is below 0.05 and coloured by damage (the colour map
of the examples' damage images, blue 0.05 to red 0.5 and above) elsewhere, the cells of the
coarsest level outlined. With --uniform DUMP (the final dump of in.crack-branching, id x y
c_dmg) a second panel shows that run's damage on the same scale; --zoom X0 X1 Y0 Y1 (mm) adds
a panel of the graded set in that window with every cell outlined.
Usage: ./plot_graded.py [DUMP] [PNG] [--out DIR] [--images] [--uniform DUMP]
                        [--zoom X0 X1 Y0 Y1] [--colors N]
  --out DIR    the run's output folder (default $OUT, else out/; relative to this folder)
  --images     write ../../doc/images/crack-branching-graded.png (the committed picture)
  --colors N   reduce the PNG to N colours (needs PIL; default 64, 0 = keep)
"""
import argparse
import os

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402


def read_dump(path):
    """columns of the last snapshot of a dump custom file, as a dict of arrays"""
    with open(path) as fh:
        lines = fh.read().splitlines()
    start = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    data = np.loadtxt(lines[start + 1:], ndmin=2)
    return {n: data[:, k] for k, n in enumerate(names)}


# the damage colours of the examples' images: blue, cyan, green, yellow, red at 0 .. 0.5
DAMAGE = LinearSegmentedColormap.from_list(
    "damage", [(0.0, "blue"), (0.25, "cyan"), (0.5, "lime"), (0.75, "yellow"), (1.0, "red")])
DMIN, DMAX = 0.05, 0.5


def squares(x, y, h):
    """the cells (centre x, y, side h, in mm) as polygons"""
    r = 0.5 * h
    return np.stack([np.stack([x - r, y - r], 1), np.stack([x + r, y - r], 1),
                     np.stack([x + r, y + r], 1), np.stack([x - r, y + r], 1)], 1)


def cell_colours(dmg, level, nlev):
    grey = np.array([0.93, 0.80, 0.64])[:max(nlev, 1)]
    face = np.repeat(grey[np.clip(level, 0, len(grey) - 1)][:, None], 3, 1)
    face = np.concatenate([face, np.ones((len(face), 1))], 1)
    hit = dmg >= DMIN
    face[hit] = DAMAGE(np.clip((dmg[hit] - DMIN) / (DMAX - DMIN), 0.0, 1.0))
    return face


def draw_graded(ax, d, window=None, outline_all=False):
    x, y, h = d["x"] * 1e3, d["y"] * 1e3, d["d_pd_dx"] * 1e3
    lev = d["i_pd_level"].astype(int)
    dmg = d["c_dmg"]
    sel = np.ones(len(x), bool)
    if window is not None:
        x0, x1, y0, y1 = window
        sel = (x + 0.5 * h > x0) & (x - 0.5 * h < x1) & (y + 0.5 * h > y0) & (y - 0.5 * h < y1)
    nlev = lev.max() + 1
    face = cell_colours(dmg, lev, nlev)
    order = np.argsort(dmg[sel], kind="stable")       # damaged cells on top
    idx = np.nonzero(sel)[0][order]
    ax.add_collection(PolyCollection(squares(x[idx], y[idx], h[idx]), facecolors=face[idx],
                                     edgecolors="none", linewidths=0))
    coarse = idx[lev[idx] == 0] if not outline_all else idx
    ax.add_collection(PolyCollection(squares(x[coarse], y[coarse], h[coarse]),
                                     facecolors="none",
                                     edgecolors="0.45" if not outline_all else (0.35, 0.35, 0.35, 0.6),
                                     linewidths=0.15 if not outline_all else 0.1))
    ax.set_aspect("equal")
    if window is None:
        ax.set_xlim(x.min() - 0.5 * h.max(), x.max() + 0.5 * h.max())
        ax.set_ylim(y.min() - 0.5 * h.max(), y.max() + 0.5 * h.max())
    else:
        ax.set_xlim(window[0], window[1])
        ax.set_ylim(window[2], window[3])
    counts = [int((lev == k).sum()) for k in range(nlev)]
    return counts


def draw_uniform(ax, d):
    """a uniform set: cells of the spacing its extent and node count give"""
    x, y, dmg = d["x"] * 1e3, d["y"] * 1e3, d["c_dmg"]
    n = len(x)
    # extent of the centres plus one spacing: (X + h)(Y + h) = n h^2
    X, Y = np.ptp(x), np.ptp(y)
    h = ((X + Y) + np.sqrt((X + Y) ** 2 + 4.0 * (n - 1) * X * Y)) / (2.0 * (n - 1))
    h = float(f"{h:.3g}")
    face = cell_colours(dmg, np.full(n, 2), 3)
    order = np.argsort(dmg, kind="stable")
    ax.add_collection(PolyCollection(squares(x[order], y[order], np.full(n, h)),
                                     facecolors=face[order], edgecolors="none", linewidths=0))
    ax.set_aspect("equal")
    ax.set_xlim(x.min() - 0.5 * h, x.max() + 0.5 * h)
    ax.set_ylim(y.min() - 0.5 * h, y.max() + 0.5 * h)
    return n, h


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("dump", nargs="?", help="default DIR/damage.final.crack-branching-graded")
    ap.add_argument("png", nargs="?", help="default DIR/images/crack-branching-graded.png")
    ap.add_argument("--out", default=os.environ.get("OUT", "out"))
    ap.add_argument("--images", action="store_true")
    ap.add_argument("--uniform", help="final dump of the uniform run (id x y c_dmg)")
    ap.add_argument("--zoom", type=float, nargs=4, metavar=("X0", "X1", "Y0", "Y1"))
    ap.add_argument("--colors", type=int, default=64)
    ap.add_argument("--dpi", type=int, default=110)
    a = ap.parse_args()
    out = os.path.join(here, a.out)
    dump = a.dump or os.path.join(out, "damage.final.crack-branching-graded")
    png = a.png or (os.path.join(here, "..", "..", "doc", "images", "crack-branching-graded.png")
                    if a.images else os.path.join(out, "images", "crack-branching-graded.png"))
    d = read_dump(dump)
    panels = 1 + (a.uniform is not None) + (a.zoom is not None)
    fig, axes = plt.subplots(panels, 1, figsize=(7.0, 2.75 * panels + 0.5), dpi=a.dpi,
                             squeeze=False, layout="constrained")
    axes = axes[:, 0]
    counts = draw_graded(axes[0], d)
    hs = sorted({round(v * 1e3, 6) for v in d["d_pd_dx"]}, reverse=True)
    axes[0].set_title(f"graded: {len(d['x'])} nodes ("
                      + ", ".join(f"{c} of {s:g} mm" for c, s in zip(counts, hs)) + ")",
                      fontsize=9)
    k = 1
    if a.uniform:
        n, h = draw_uniform(axes[k], read_dump(a.uniform))
        axes[k].set_title(f"uniform: {n} nodes of {h:g} mm", fontsize=9)
        k += 1
    if a.zoom:
        draw_graded(axes[k], d, window=a.zoom, outline_all=True)
        axes[k].set_title("graded, detail (every cell outlined)", fontsize=9)
    for ax in axes:
        ax.set_xlabel("x (mm)", fontsize=8)
        ax.set_ylabel("y (mm)", fontsize=8)
        ax.tick_params(labelsize=7)
    sm = plt.cm.ScalarMappable(cmap=DAMAGE, norm=plt.Normalize(DMIN, DMAX))
    cb = fig.colorbar(sm, ax=list(axes), orientation="horizontal", shrink=0.5, aspect=40)
    cb.set_label("damage (grey: below 0.05, by level)", fontsize=8)
    cb.ax.tick_params(labelsize=7)
    os.makedirs(os.path.dirname(os.path.abspath(png)), exist_ok=True)
    fig.savefig(png)
    if a.colors > 0:
        try:
            from PIL import Image
            Image.open(png).convert("RGB").quantize(colors=a.colors).save(png, optimize=True)
        except ImportError:
            pass
    print(f"wrote {png} ({os.path.getsize(png) // 1024} kB)")


if __name__ == "__main__":
    main()
