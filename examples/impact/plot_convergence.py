"""Convergence of the residual speed (examples/impact at 200 m/s) from the pdtrade sweep
convergence/sweep.csv, beside the seed dissertation's values (its own geometry) ->
out/convergence/residual-speed.png.
Usage: python3 plot_convergence.py [--out DIR] [--images] [sweep.csv]
  --out DIR  output folder (default $OUT, else out/; relative to this folder)
  --images   write convergence/residual-speed.png (the committed picture) instead"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))

# Hu 2012 / Hu et al. 2013 (pd-reference §3): residual speed (m/s) by (delta mm, m)
SEED = {(2.0, 4): 168.6, (1.0, 4): 179.9, (0.5, 4): 183.0, (1.0, 3): 180.3, (1.0, 5): 179.0,
        (0.5, 3): 183.2, (0.5, 5): 182.3}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep", nargs="?", default=os.path.join(HERE, "convergence", "sweep.csv"))
    ap.add_argument("--out", default=os.environ.get("OUT", "out"))
    ap.add_argument("--images", action="store_true")
    args = ap.parse_args()
    rows = [r for r in csv.DictReader(open(args.sweep)) if r["status"] == "ok"]
    ours = {(round(float(r["delta"]) * 1e3, 4), int(float(r["m"]))): float(r["residual_speed"])
            for r in rows}
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for m, mk in ((3, "s"), (4, "o")):
        pts = sorted((d, v) for (d, mm), v in ours.items() if mm == m)
        a1.plot([p[0] for p in pts], [p[1] for p in pts], mk + "-", label=f"PDFRAC, m = {m}")
    pts = sorted((d, v) for (d, m), v in SEED.items() if m == 4)
    a1.plot([p[0] for p in pts], [p[1] for p in pts], "k^--", label="seed, m = 4 (its geometry)")
    a1.set_xlabel("horizon delta (mm)")
    a1.set_ylabel("residual speed (m/s), impact 200 m/s")
    a1.set_title("delta-convergence (m fixed)")
    a1.invert_xaxis()
    for d, mk in ((1.5, "o"), ):
        pts = sorted((m, v) for (dd, m), v in ours.items() if dd == d)
        a2.plot([p[0] for p in pts], [p[1] for p in pts], mk + "-", label=f"PDFRAC, delta = {d} mm")
    for d, mk in ((1.0, "k^--"), (0.5, "kv--")):
        pts = sorted((m, v) for (dd, m), v in SEED.items() if dd == d)
        a2.plot([p[0] for p in pts], [p[1] for p in pts], mk, label=f"seed, delta = {d} mm")
    a2.set_xlabel("m = delta / dx")
    a2.set_ylabel("residual speed (m/s)")
    a2.set_title("m-convergence (delta fixed)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    pngdir = os.path.join(HERE if args.images else os.path.join(HERE, args.out), "convergence")
    os.makedirs(pngdir, exist_ok=True)
    png = os.path.join(pngdir, "residual-speed.png")
    fig.savefig(png, dpi=120)
    print("wrote", png)


if __name__ == "__main__":
    main()
