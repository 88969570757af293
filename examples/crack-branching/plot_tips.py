#!/usr/bin/python3
"""Tip speed and crack path of the crack-branching example, from its tip file.

Reads out/tips.crack-branching (fix ave/time of compute pd/cracktip, written by
in.crack-branching) and writes out/images/tip-speed.png: the leading tip's speed (per output
interval, and averaged over 2 microseconds) against time, with the Rayleigh speed of the glass
and the branching time, and the leading tip's position. A tip file tips.NAME other than
tips.crack-branching gives NAME-tip-speed.png.
Usage: ./plot_tips.py [TIPFILE] [PNG] [--out DIR] [--images] [--E E --rho RHO --nu NU]
  --out DIR  the run's output folder (default $OUT, else out/; relative to this folder)
  --images   write the PNG into images/ (the committed picture) instead of DIR/images/
  --nu NU    Poisson's ratio for the Rayleigh speed (default 1/3, bond-based; 0.22 for
             in.crack-branching-lps)
It prints the branching time and the leading tip's speeds: the largest window mean, the
window mean just before branching, and the mean from 10 us to branching.
"""
import argparse
import math
import os
import sys

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_tips(path):
    rows = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    if not rows:
        sys.exit(f"ERROR: {path} has no data rows")
    # columns: step, time (us), then c_tips[1..10]
    return np.array(rows)


def rayleigh_speed(E, rho, nu=1.0 / 3.0):
    """Rayleigh wave speed (Viktorov's approximation) of a plane-stress solid."""
    cs = math.sqrt(E / (2.0 * (1.0 + nu) * rho))
    return cs * (0.862 + 1.14 * nu) / (1.0 + nu)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("tipfile", nargs="?", help="default DIR/tips.crack-branching")
    ap.add_argument("png", nargs="?", help="default DIR/images/tip-speed.png")
    ap.add_argument("--out", default=os.environ.get("OUT", "out"),
                    help="the run's output folder (default $OUT, else out/)")
    ap.add_argument("--images", action="store_true",
                    help="write the PNG into images/ (the committed picture)")
    ap.add_argument("--E", type=float, default=72.0e9)
    ap.add_argument("--rho", type=float, default=2440.0)
    ap.add_argument("--nu", type=float, default=1.0 / 3.0)
    ap.add_argument("--window", type=float, default=2.0, help="averaging window (us)")
    args = ap.parse_args()
    out = os.path.join(here, args.out)
    if args.tipfile is None:
        args.tipfile = os.path.join(out, "tips.crack-branching")
    if args.png is None:
        name = os.path.basename(args.tipfile)
        name = name[len("tips."):] if name.startswith("tips.") else name
        name = "tip-speed.png" if name == "crack-branching" else f"{name}-tip-speed.png"
        args.png = os.path.join(here if args.images else out, "images", name)

    d = read_tips(args.tipfile)
    t, ntips, x, y, speed = d[:, 1], d[:, 2], d[:, 4], d[:, 5], d[:, 6]
    tbranch = d[-1, 8] * 1.0e6
    # mean speed over the window: growth of the leading tip's x (the crack runs along x)
    tw, vw = [], []
    for k in range(len(t)):
        j = np.searchsorted(t, t[k] - args.window)
        if t[k] - t[j] > 0.5 * args.window and ntips[j] > 0:
            tw.append(0.5 * (t[k] + t[j]))
            vw.append((x[k] - x[j]) / ((t[k] - t[j]) * 1.0e-6))
    cr = rayleigh_speed(args.E, args.rho, args.nu)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    a1.plot(t, speed, lw=0.6, color="0.6", label="leading tip, per output interval")
    a1.plot(tw, vw, lw=1.8, color="C0", label=f"leading tip, over {args.window:g} us")
    a1.axhline(cr, color="C3", ls="--", label=f"Rayleigh speed {cr:.0f} m/s")
    if tbranch > 0:
        a1.axvline(tbranch, color="C2", ls=":", label=f"branching {tbranch:.1f} us")
        a2.axvline(tbranch, color="C2", ls=":")
    a1.set_ylabel("tip speed (m/s)")
    a1.set_ylim(0, 1.3 * cr)
    a1.legend(fontsize=8, loc="upper left")
    a2.plot(t, x * 1e3, color="C0", label="leading tip x")
    a2.plot(t, ntips, color="C1", drawstyle="steps-post", label="number of tips")
    a2.set_xlabel("time (us)")
    a2.set_ylabel("x (mm) / tips")
    a2.legend(fontsize=8, loc="upper left")
    name = os.path.basename(args.tipfile)
    name = name[len("tips."):] if name.startswith("tips.") else name
    fig.suptitle(f"{name}: leading crack tip (compute pd/cracktip)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.png)), exist_ok=True)
    fig.savefig(args.png, dpi=120)
    vmax = max(vw) if vw else 0.0
    kmax = int(np.argmax(vw)) if vw else 0
    print(f"{args.png}: {len(t)} rows to {t[-1]:.3g} us; largest {args.window:g}-us mean "
          f"speed {vmax:.0f} m/s = {vmax / cr:.2f} c_R (centred at "
          f"{tw[kmax] if vw else 0.0:.1f} us); branching at {tbranch:.2f} us")
    if tbranch > 0:
        # along a branch: the leading tip's distance in x and |y| (it may pass from one
        # branch to its mirror image) from 2 us after branching to the end
        j, k = np.argmin(abs(t - tbranch - 2.0)), len(t) - 1
        vbranch = math.hypot(x[k] - x[j], abs(y[k]) - abs(y[j])) / ((t[k] - t[j]) * 1.0e-6)
        print(f"before branching: {args.window:g}-us mean speed "
              f"{mean_speed(t, x, tbranch - args.window, tbranch):.0f} m/s, mean from 10 us "
              f"{mean_speed(t, x, 10.0, tbranch):.0f} m/s; along the branch from "
              f"{t[j]:.1f} us {vbranch:.0f} m/s (c_R = {cr:.0f} m/s)")


def mean_speed(t, x, t0, t1):
    """Mean speed of the leading tip's x between the rows nearest to t0 and t1 (us)."""
    j, k = np.argmin(abs(t - t0)), np.argmin(abs(t - t1))
    return (x[k] - x[j]) / ((t[k] - t[j]) * 1.0e-6)


if __name__ == "__main__":
    main()
