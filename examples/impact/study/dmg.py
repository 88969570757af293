"""Damage figures of impact runs (imported by study.py; also a command line tool).
  python3 dmg.py final DUMP            the four figures of a final damage dump
  python3 dmg.py time DMGT             glass damage against time and place (dump every ddump us)"""
import sys

import numpy as np


def read_frames(path):
    """Yield (step, array) of a LAMMPS custom dump, every frame."""
    with open(path) as f:
        lines = f.readlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            j = next(k for k in range(i, len(lines)) if lines[k].startswith("ITEM: ATOMS")) + 1
            yield step, np.array([l.split() for l in lines[j:j + n]], dtype=float)
            i = j + n
        else:
            i += 1


def layer_image(a, b, v, dx):
    """One node layer as an image, one pixel per node of the grid of spacing dx: the values v
    at the coordinates (a, b); NaN where the layer has no node. Returns (image, extent)."""
    ia = np.round((a - a.min()) / dx).astype(int)
    ib = np.round((b - b.min()) / dx).astype(int)
    img = np.full((ib.max() + 1, ia.max() + 1), np.nan)
    img[ib, ia] = v
    return img, (a.min() - dx / 2, a.max() + dx / 2, b.min() - dx / 2, b.max() + dx / 2)


def save_maps(fig, axes, im, png, title="", shrink=0.8):
    """The damage colour bar of the maps in axes (im: one of their images), the figure's title
    if given; writes png."""
    fig.colorbar(im, ax=axes, shrink=shrink, label="damage")
    if title:
        fig.suptitle(title)
    fig.savefig(png, dpi=90)
    print("wrote", png)


def final_figures(path, rfar=10.0e-3):
    """glass mean damage, share of glass nodes > 0.5, share of PC nodes > 0.5, share of
    glass nodes > 0.5 farther than rfar from the impact axis (columns id type x0 y0 z0 ... damage)."""
    _, d = list(read_frames(path))[-1]
    typ, x0, y0, dmg = d[:, 1], d[:, 2], d[:, 3], d[:, -1]
    g, p = typ == 1, typ == 2
    r = np.hypot(x0, y0)
    far = g & (r > rfar) & (np.abs(x0) < 15.0e-3) & (np.abs(y0) < 15.0e-3)   # within the 30 mm plate
    return dict(glass_mean=dmg[g].mean(), glass_gt05=(dmg[g] > 0.5).mean(),
                pc_gt05=(dmg[p] > 0.5).mean() if p.any() else float("nan"),
                glass_far_gt05=(dmg[far] > 0.5).mean() if far.any() else float("nan"))


def time_table(path, dt, rbins=(0, 4e-3, 8e-3, 12e-3, 1.0)):
    """rows: time (us), glass mean damage, share > 0.5 of glass in radial rings, top and
    bottom glass layers."""
    rows = []
    for k, (step, d) in enumerate(read_frames(path)):
        typ, x0, y0, z0, dmg = d[:, 1], d[:, 2], d[:, 3], d[:, 4], d[:, 5]
        g = typ == 1
        r = np.hypot(x0, y0)
        zg = z0[g]
        top, bot = g & np.isclose(z0, zg.max()), g & np.isclose(z0, zg.min())
        row = [k * dt, dmg[g].mean()]
        for a, b in zip(rbins[:-1], rbins[1:]):
            s = g & (r >= a) & (r < b)
            row.append((dmg[s] > 0.5).mean())
        row += [(dmg[top] > 0.5).mean(), (dmg[bot] > 0.5).mean()]
        rows.append(row)
    return np.array(rows)


if __name__ == "__main__":
    if sys.argv[1] == "final":
        print(final_figures(sys.argv[2]))
    else:
        dt = float(sys.argv[3]) if len(sys.argv) > 3 else 2.0
        t = time_table(sys.argv[2], dt)
        print("t(us) mean  >0.5: r<4  4-8  8-12  >12mm  top  bottom")
        for row in t:
            print(" ".join(f"{v:6.2f}" for v in row))


def wave_amplitude(path, E, rbins_mm=(0, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30), tmax_frames=None):
    """Largest strain energy density over the frames of a dump (id type x0 y0 z0 damage W) per
    glass node, as the stretch of a uniaxial strain state of that energy,
    s_eq = sqrt(2 W / (1.2 E)) (bond-based 3D: lambda + 2 mu = 1.2 E), the maximum over the
    glass nodes in rings of radius r; returns rows (r_in, r_out, s_eq max, s_eq median)."""
    wmax = None
    for k, (step, d) in enumerate(read_frames(path)):
        if tmax_frames is not None and k > tmax_frames:
            break
        w = d[:, 6]
        wmax = w if wmax is None else np.maximum(wmax, w)
        keep = d
    typ, x0, y0 = keep[:, 1], keep[:, 2], keep[:, 3]
    r = np.hypot(x0, y0) * 1e3
    seq = np.sqrt(2 * np.maximum(wmax, 0) / (1.2 * E))
    rows = []
    for a, b in zip(rbins_mm[:-1], rbins_mm[1:]):
        s = (typ == 1) & (r >= a) & (r < b)
        if s.any():
            rows.append((a, b, seq[s].max(), np.median(seq[s])))
    return rows
