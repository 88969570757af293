"""Radial cracks on the glass's back face (the bottom glass node layer) of final damage dumps
(damage.<label>: id type x0 y0 z0 x y z damage, write_dump of in.impact).
Usage (from examples/impact): python3 study/backface.py [--thr 0.5] [--min 2.0] DUMP...
For each dump: the broken disk under the impact point (the largest radius out to which every
ring of width dx has more than half its nodes above damage 0.5), then the cracks outside it:
the 8-connected clusters of nodes with damage >= thr (default 0.5, broken) that lie outside the disk
and reach at least `min` mm (default 2) farther out than the disk; printed are their number,
the largest radius a crack reaches, the largest radius of a node with damage >= 0.3 (the
reach of the crack starts), and the crack count on the circles r = disk + 2, 4, 6 mm
(runs of neighbouring nodes with damage >= thr around the circle). Also the shares of the
glass and PC nodes above damage 0.5 (the whole plate)."""
import argparse
import os
import sys

import numpy as np
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dmg import layer_image, read_frames  # noqa: E402


def backface(path, thr=0.5, rmin=2.0):
    _, d = list(read_frames(path))[-1]
    typ, x0, y0, z0, dmg = d[:, 1], d[:, 2] * 1e3, d[:, 3] * 1e3, d[:, 4] * 1e3, d[:, 8]
    g = typ == 1
    zs = np.unique(np.round(z0[g], 6))
    dx = float(np.min(np.diff(zs))) if len(zs) > 1 else float(np.min(np.diff(np.unique(np.round(x0, 6)))))
    sel = g & np.isclose(z0, zs.min())
    x, y, w = x0[sel], y0[sel], dmg[sel]
    r = np.hypot(x, y)
    # the broken disk
    rdisk = 0.0
    for k in range(int(r.max() / dx)):
        ring = (r >= k * dx) & (r < (k + 1) * dx)
        if ring.any() and (w[ring] > 0.5).mean() > 0.5:
            rdisk = (k + 1) * dx
        else:
            break
    img, _ = layer_image(x, y, w, dx)
    rimg, _ = layer_image(x, y, r, dx)
    with np.errstate(invalid="ignore"):
        mask = (img >= thr) & (rimg > rdisk)
    lab, n = ndimage.label(mask, structure=np.ones((3, 3)))
    cracks, rmax = 0, rdisk
    for c in range(1, n + 1):
        rc = rimg[lab == c]
        if rc.max() - rdisk >= rmin and rc.min() <= rdisk + 2 * dx:
            cracks += 1
            rmax = max(rmax, rc.max())
    circ = []
    for dr in (2.0, 4.0, 6.0):
        rr = rdisk + dr
        th = np.linspace(0, 2 * np.pi, int(2 * np.pi * rr / (0.5 * dx)), endpoint=False)
        jx = np.round((rr * np.cos(th) - x.min()) / dx).astype(int)
        jy = np.round((rr * np.sin(th) - y.min()) / dx).astype(int)
        ok = (jx >= 0) & (jy >= 0) & (jx < img.shape[1]) & (jy < img.shape[0])
        on = np.nan_to_num(img[jy[ok], jx[ok]]) >= thr
        runs = int(np.sum(on & ~np.roll(on, 1))) if not on.all() else 1
        circ.append(runs)
    p = typ == 2
    return dict(rdisk=rdisk, cracks=cracks, rmax=rmax, circ=circ, reach=r[w >= 0.3].max() if (w >= 0.3).any() else 0.0,
                glass=(dmg[g] > 0.5).mean(), pc=(dmg[p] > 0.5).mean() if p.any() else float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dumps", nargs="+")
    ap.add_argument("--thr", type=float, default=0.5)
    ap.add_argument("--min", type=float, default=2.0)
    a = ap.parse_args()
    print(f"# glass back face: broken disk radius (mm), radial cracks (damage >= {a.thr}, "
          f">= {a.min} mm beyond the disk), farthest crack (mm), cracks crossing r = disk + 2, 4, 6 mm, "
          "glass and PC nodes > 0.5")
    for path in a.dumps:
        b = backface(path, a.thr, a.min)
        print(f"{os.path.basename(path)}: disk {b['rdisk']:.2f} mm, {b['cracks']} cracks out to "
              f"{b['rmax']:.1f} mm, damage >= 0.3 out to {b['reach']:.1f} mm, at +2/+4/+6 mm {b['circ'][0]}/{b['circ'][1]}/{b['circ'][2]}, "
              f"glass {100 * b['glass']:.1f} %, PC {100 * b['pc']:.1f} %")


if __name__ == "__main__":
    main()
