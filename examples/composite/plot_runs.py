#!/usr/bin/python3
"""PDFRAC composite example: figures from the runs of run.sh (their output folder, out/).

  out/images/montage-all.png, out/images/montage-fiber.png: final damage maps of the main
      runs (all bonds; fiber bonds only), each run with both lamina scalings side by side:
      NAME ('scaling moments', the default) left, NAME-seed ('scaling seed') right
  out/images/splitting-phi0.png: splitting-crack extent |x| against time for the phi = 0
      m- and delta-convergence runs, and the table of splitting speeds (printed)
The splitting crack is followed from the upper notch tip (0, a) towards +x by compute
pd/cracktip (cracked nodes connected to the notch tip, damage >= 0.3); the table gives the
times it reaches x = 5 and 15 mm and the mean speed between them (the tip jumps where it
joins matrix damage ahead of it, so instantaneous speeds mean little).
usage: /usr/bin/python3 plot_runs.py [--out DIR] [--images]   (after ./run.sh)
  --out DIR  the runs' output folder (default $OUT, else out/; relative to this folder)
  --images   write the PNGs into images/ (the committed pictures) instead of DIR/images/
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np
from PIL import Image    # matplotlib's own dependency

HERE = os.path.dirname(os.path.abspath(__file__))
MAPS = [("phi0-A-30MPa", 40), ("phi0-B-30MPa", 40), ("phi90-A-4MPa", 40),
        ("phi90-B-12MPa", 40), ("phi45-A-500us", 500), ("phi45-B-33MPa", 40),
        ("phi25-A-m5", 40), ("phi25-A-m7", 40), ("phi0-A-d4m6", 50)]
CONV = ["phi0-A-d4m3", "phi0-A-d4m6", "phi0-A-d4m12", "phi0-A-d2m3", "phi0-A-d2m4",
        "phi0-A-d2m8", "phi0-A-d4m5", "phi0-A-d3m5", "phi0-A-d2m5", "phi0-A-d1m5"]
# the two runs of each map: run.sh's NAME (default scaling) and NAME-seed
SCALINGS = [("", "scaling moments (default)", "black"), ("-seed", "scaling seed", "darkred")]


def save_png(fig, path):
    """fig as a PNG with a 256-colour palette (the maps have few colours; a smaller file)"""
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    Image.fromarray(rgba[:, :, :3]).quantize(256).save(path, optimize=True)
    plt.close(fig)


def montage(kind, out, imgdir):
    """3 rows of 3 runs, each run two panels: moments left, seed right"""
    fig = plt.figure(figsize=(13.5, 7.9), dpi=90, layout="constrained")
    scale = "0 blue ... 0.5 red" if kind == "all" else "0 blue ... 1 red"
    fig.suptitle(f"damage of {'all bonds' if kind == 'all' else 'fiber bonds only'} ({scale}); "
                 "each run: scaling moments (default) left, scaling seed right", fontsize=11)
    for sub, (run, t) in zip(fig.subfigures(3, 3, wspace=0.02, hspace=0.02).flat, MAPS):
        sub.suptitle(f"{run}, {t} us", fontsize=9, fontweight="bold")
        for ax, (suffix, label, colour) in zip(sub.subplots(1, 2), SCALINGS):
            ax.set_xticks([])
            ax.set_yticks([])
            for side in ax.spines.values():
                side.set_color(colour)
            path = os.path.join(out, "images", f"{run}{suffix}-{kind}-{t}us.png")
            if os.path.exists(path):
                ax.imshow(mpimg.imread(path)[40:-40, 40:-40])
            ax.set_title(label, fontsize=8, color=colour)
    save_png(fig, os.path.join(imgdir, f"montage-{kind}.png"))


def splitting(out, imgdir):
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    print(f"{'run':>14} {'t(5 mm) us':>11} {'t(15 mm) us':>12} {'mean speed m/s':>15}")
    for run in CONV:
        path = os.path.join(out, f"extent.{run}")
        if not os.path.exists(path):
            continue
        d = np.loadtxt(path, comments="#")
        t, x = d[:, 1], d[:, 5]    # pd/cracktip: tip of the splitting crack
        ax.plot(t, 1e3 * x, label=run.replace("phi0-A-", ""))

        def first(level):
            k = np.argmax(x >= level)
            return t[k] if x[k] >= level else float("nan")

        t5, t15 = first(0.005), first(0.015)
        speed = 0.010 / ((t15 - t5) * 1e-6) if t15 > t5 else float("nan")
        print(f"{run:>14} {t5:11.1f} {t15:12.1f} {speed:15.0f}")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("splitting crack tip x (mm)")
    ax.set_title("phi = 0, case A, 30 MPa: splitting from the notch tips")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(imgdir, "splitting-phi0.png"), dpi=80)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.environ.get("OUT", "out"))
    ap.add_argument("--images", action="store_true")
    args = ap.parse_args()
    out = os.path.join(HERE, args.out)
    imgdir = os.path.join(HERE if args.images else out, "images")
    os.makedirs(imgdir, exist_ok=True)
    montage("all", out, imgdir)
    montage("fiber", out, imgdir)
    splitting(out, imgdir)
    print(f"wrote {imgdir}/montage-all.png, montage-fiber.png, splitting-phi0.png")
