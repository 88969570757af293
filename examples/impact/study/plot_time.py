"""Damage over time: the strike face (top glass layer) of runs dumped every ddump us
(in.impact -var ddump), one row per run, one column per time.
Usage: python3 study/plot_time.py --ddump US --times 1,2,3,4,6 --png OUT.png [--title T] DMGT[:TITLE] ..."""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dmg import layer_image, read_frames, save_maps  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--ddump", type=float, required=True)
    ap.add_argument("--times", default="1,2,3,4,6")
    ap.add_argument("--png", required=True)
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    times = [float(t) for t in args.times.split(",")]
    fig, axes = plt.subplots(len(args.runs), len(times), figsize=(2.6 * len(times), 2.7 * len(args.runs)),
                             constrained_layout=True, squeeze=False)
    for row, spec in enumerate(args.runs):
        path, _, title = spec.partition(":")
        frames = {round(k * args.ddump, 6): d for k, (_, d) in enumerate(read_frames(path))}
        for col, t in enumerate(times):
            ax = axes[row][col]
            d = frames[min(frames, key=lambda f: abs(f - t))]
            typ, x0, y0, z0, dmg = d[:, 1], d[:, 2] * 1e3, d[:, 3] * 1e3, d[:, 4] * 1e3, d[:, 5]
            zs = np.unique(np.round(z0, 6))
            dx = float(np.min(np.diff(zs)))
            sel = (typ == 1) & np.isclose(z0, z0[typ == 1].max())
            img, ext = layer_image(x0[sel], y0[sel], dmg[sel], dx)
            im = ax.imshow(img, origin="lower", cmap="jet", vmin=0, vmax=1, interpolation="nearest", extent=ext)
            ax.set_title(f"{title} {t:g} us" if title else f"{t:g} us", fontsize=9)
            ax.tick_params(labelsize=7)
            if row == len(args.runs) - 1:
                ax.set_xlabel("x (mm)", fontsize=8)
            if col == 0:
                ax.set_ylabel("y (mm)", fontsize=8)
    save_maps(fig, axes, im, args.png, args.title)


if __name__ == "__main__":
    main()
