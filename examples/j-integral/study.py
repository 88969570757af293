#!/usr/bin/env python3
"""Tables and plots of the J-integral convergence study (examples/j-integral).

  study.py [--study DIR] [--dump out/sent.dump] [--out DIR] [--images]

reads the sweep CSVs the trade tool wrote (copied into DIR, default ./study:
sent-delta.csv, sent-m.csv, dent-delta.csv, dent-m.csv, optionally sent-deltam.csv), writes
out/images/j-delta.png, out/images/j-m.png, the reStructuredText tables
out/j_integral_study.rst and, with --dump (a final state written by in.sent with -var dump 1),
out/images/w-field.png: the strain energy density around the tip with the three contours.
--out DIR: the output folder (default $OUT, else out/; relative to this folder).
--images: write the committed files instead: images/*.png, doc/j_integral_study.rst and the
copies of the PNGs in doc/images/."""
import argparse
import csv
import os
import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DOC = os.path.join(HERE, "..", "..", "doc")


def rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [r for r in csv.DictReader(f) if r["status"] == "ok"]


def table(title, rs, key):
    head = ["delta (mm)", "m", "nodes", "bonds", "iterations", "wall (s)", "J1", "J2", "J3",
            "J / J_LEFM", "error"]
    out = [title, "^" * len(title), "", ".. list-table::", "   :header-rows: 1", ""]
    out.append("   * - " + "\n     - ".join(head))
    for r in sorted(rs, key=lambda r: float(r[key]) if key == "m" else -float(r[key])):
        ratio = float(r["J_ratio"])
        cells = [f"{1e3 * float(r['delta']):g}", f"{float(r['m']):g}", r["nodes"], r["bonds"],
                 r["steps"], f"{float(r['wall_s']):.3g}", f"{float(r['J1']):.5g}",
                 f"{float(r['J2']):.5g}", f"{float(r['J3']):.5g}", f"{ratio:.4f}",
                 f"{100 * (ratio - 1):+.2f} %"]
        out.append("   * - " + "\n     - ".join(cells))
    return "\n".join(out) + "\n\n"


def plot(series, xkey, fname, xlabel, title, imgdir):
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for label, rs in series:
        if not rs:
            continue
        rs = sorted(rs, key=lambda r: float(r[xkey]))
        x = [float(r[xkey]) * (1e3 if xkey == "delta" else 1) for r in rs]
        ax.plot(x, [float(r["J_ratio"]) for r in rs], "o-", label=label)
    ax.axhline(1.0, color="k", lw=1)
    ax.axhspan(0.95, 1.05, color="0.9", zorder=0, label="LEFM +-5 %")
    if xkey == "delta":
        ax.invert_xaxis()
    ax.set_xlabel(xlabel)
    ax.set_ylabel("J / (K^2/E)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(imgdir, fname), dpi=100)
    plt.close(fig)


def w_field(dump, imgdir):
    with open(dump) as f:
        lines = f.readlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    d = np.loadtxt(lines[start:])
    x, y, w = d[:, 1] * 1e3, d[:, 2] * 1e3, d[:, 3]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    near = (abs(x - 24) < 24) & (abs(y) < 22)
    sc = ax.tripcolor(x[near], y[near], np.log10(np.maximum(w[near], 1e-3)), cmap="viridis",
                      shading="gouraud")
    fig.colorbar(sc, ax=ax, label="log10 W (J/m^3)")
    for r in (10, 14, 18):
        ax.add_patch(plt.Rectangle((24 - r, -r), 2 * r, 2 * r, fill=False, ec="w", lw=1.2,
                                   zorder=3))
    ax.plot([0, 24], [0, 0], "r-", lw=1.5, label="pre-crack", zorder=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("SENT: strain energy density and the three contours", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(imgdir, "w-field.png"), dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--study", default=os.path.join(HERE, "study"))
    ap.add_argument("--dump")
    ap.add_argument("--out", default=os.environ.get("OUT", "out"))
    ap.add_argument("--images", action="store_true",
                    help="write images/, doc/j_integral_study.rst and doc/images/")
    a = ap.parse_args()
    top = HERE if a.images else os.path.join(HERE, a.out)
    imgdir = os.path.join(top, "images")
    rst = (os.path.join(DOC, "j_integral_study.rst") if a.images
           else os.path.join(top, "j_integral_study.rst"))
    os.makedirs(imgdir, exist_ok=True)
    s = {k: rows(os.path.join(a.study, k + ".csv"))
         for k in ("sent-delta", "sent-m", "dent-delta", "dent-m", "sent-deltam")}
    plot([("SENT", s["sent-delta"]), ("DENT", s["dent-delta"])], "delta", "j-delta.png",
         "delta (mm)", "delta-convergence, m = 3 (finer to the right)", imgdir)
    plot([("SENT", s["sent-m"]), ("DENT", s["dent-m"])], "m", "j-m.png", "m = delta / dx",
         "m-convergence, delta = 3 mm", imgdir)
    text = ("..\n   generated by examples/j-integral/study.py from the trade tool's sweeps\n\n")
    text += table("SENT, delta-convergence (m = 3)", s["sent-delta"], "delta")
    text += table("SENT, m-convergence (delta = 3 mm)", s["sent-m"], "m")
    text += table("DENT, delta-convergence (m = 3)", s["dent-delta"], "delta")
    text += table("DENT, m-convergence (delta = 3 mm)", s["dent-m"], "m")
    if s["sent-deltam"]:
        text += table("SENT, delta-m-convergence", s["sent-deltam"], "delta")
    text += (".. image:: images/j-delta.png\n   :width: 48%\n"
             ".. image:: images/j-m.png\n   :width: 48%\n\n")
    if a.dump:
        w_field(a.dump, imgdir)
    if os.path.exists(os.path.join(imgdir, "w-field.png")):
        text += ".. image:: images/w-field.png\n   :width: 60%\n"
    with open(rst, "w") as f:
        f.write(text)
    print(f"wrote {rst} and the plots in {imgdir}")
    if not a.images:
        return
    # the doc shows the example's figures
    for name in ("j-delta.png", "j-m.png", "w-field.png"):
        src = os.path.join(imgdir, name)
        if os.path.exists(src):
            shutil.copy(src, os.path.join(DOC, "images", name))


if __name__ == "__main__":
    main()
