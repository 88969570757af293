"""Damage maps of the impact example from the final dumps damage.v<speed> (write_dump of
id type x0 y0 z0 x y z damage, x0 = reference position): the strike face (top glass
layer), the back face (bottom PC layer) and the cross section y0 = 0 (the layer nearest to
it), in reference coordinates, from out/ -> out/images/damage-v<speed>.png.
Usage: python3 plot_damage.py [--out DIR] [--images] [dumps...]
  --out DIR  the runs' output folder (default $OUT, else out/; relative to this folder)
  --images   write the PNGs into images/ (the committed pictures) instead of DIR/images/"""
import argparse
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return np.loadtxt(lines[start:], ndmin=2)    # id type x0 y0 z0 x y z damage


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dumps", nargs="*", help="default DIR/damage.v*")
    ap.add_argument("--out", default=os.environ.get("OUT", "out"))
    ap.add_argument("--images", action="store_true")
    args = ap.parse_args()
    out = os.path.join(HERE, args.out)
    dumps = args.dumps or sorted(glob.glob(os.path.join(out, "damage.v*")),
                                 key=lambda f: float(os.path.basename(f).split("v")[-1]))
    if not dumps:
        sys.exit(f"no damage.v* dumps in {out}: run ./run.sh first")
    imgdir = os.path.join(HERE if args.images else out, "images")
    os.makedirs(imgdir, exist_ok=True)
    for path in dumps:
        d = read_dump(path)
        x0, y0, z0, dmg = d[:, 2] * 1e3, d[:, 3] * 1e3, d[:, 4] * 1e3, d[:, 8]
        zs = np.unique(np.round(z0, 6))
        dx = float(np.min(np.diff(zs))) if len(zs) > 1 else 1.0
        ys = np.unique(np.round(y0, 6))
        ymid = ys[np.argmin(np.abs(ys))]
        views = [("strike face (glass, top layer)", np.isclose(z0, zs[-1]), x0, y0, "x (mm)", "y (mm)"),
                 ("back face (polycarbonate, bottom layer)", np.isclose(z0, zs[0]), x0, y0, "x (mm)", "y (mm)"),
                 (f"cross section y = {ymid:.2f} mm", np.isclose(y0, ymid), x0, z0, "x (mm)", "z (mm)")]
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True,
                                 gridspec_kw={"width_ratios": [1, 1, 1.4]})
        for ax, (title, sel, a, b, la, lb) in zip(axes, views):
            # a square marker about one node spacing wide (points per mm of each panel)
            size = ((9.0 if "section" not in title else 13.0) * dx) ** 2
            sc = ax.scatter(a[sel], b[sel], c=dmg[sel], s=size, marker="s", cmap="jet",
                            vmin=0.0, vmax=1.0, linewidths=0)
            ax.set_title(title)
            ax.set_xlabel(la)
            ax.set_ylabel(lb)
            ax.set_aspect("equal")
        fig.colorbar(sc, ax=axes, shrink=0.8, label="damage")
        name = os.path.basename(path).split(".")[-1]
        speed = re.search(r"v(\d+)", name)
        fig.suptitle(f"impact at {speed.group(1) if speed else '?'} m/s ({name}, {len(d)} nodes): "
                     f"damage at the end, reference positions")
        png = os.path.join(imgdir, f"damage-{name}.png")
        fig.savefig(png, dpi=110)
        plt.close(fig)
        print("wrote", png)


if __name__ == "__main__":
    main()
