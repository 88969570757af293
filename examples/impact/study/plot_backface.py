"""The glass's back face (bottom glass node layer) of several final damage dumps side by side,
the central square of side --span mm, one pixel per node, reference positions.
Usage (from examples/impact): python3 study/plot_backface.py --png PNG [--span 40] [--cols N]
        DUMP[=TITLE] ...
A title may be given after '=' (default: the dump's label); under each map the radial crack
count of study/backface.py."""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from backface import backface  # noqa: E402
from dmg import layer_image, read_frames, save_maps  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dumps", nargs="+")
    ap.add_argument("--png", required=True)
    ap.add_argument("--span", type=float, default=40.0)
    ap.add_argument("--cols", type=int, default=0)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    n = len(a.dumps)
    cols = a.cols or n
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.9 * rows), constrained_layout=True,
                             squeeze=False)
    for ax in axes.flat[n:]:
        ax.axis("off")
    for ax, spec in zip(axes.flat, a.dumps):
        path, _, title = spec.partition("=")
        _, d = list(read_frames(path))[-1]
        typ, x0, y0, z0, dmg = d[:, 1], d[:, 2] * 1e3, d[:, 3] * 1e3, d[:, 4] * 1e3, d[:, 8]
        g = typ == 1
        zs = np.unique(np.round(z0[g], 6))
        dx = float(np.min(np.diff(zs)))
        sel = g & np.isclose(z0, zs.min()) & (np.abs(x0) <= a.span / 2) & (np.abs(y0) <= a.span / 2)
        img, ext = layer_image(x0[sel], y0[sel], dmg[sel], dx)
        sc = ax.imshow(img, origin="lower", extent=ext, cmap="jet", vmin=0, vmax=1, interpolation="nearest")
        b = backface(path)
        ax.set_title(title or os.path.basename(path).split(".", 1)[1], fontsize=9)
        ax.set_xlabel(f"x (mm); disk {b['rdisk']:.1f} mm, {b['cracks']} broken >= 2 mm beyond",
                      fontsize=8)
        ax.tick_params(labelsize=7)
    save_maps(fig, axes, sc, a.png, a.title, shrink=0.7)


if __name__ == "__main__":
    main()
