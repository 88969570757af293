#!/usr/bin/python3
"""PDFRAC: the full effective stiffness Qbar of a pd/bond lamina, measured, against the
classical rotated orthotropic Qbar of the model's own forced constants (issue 27).

For each grid orientation, m = delta/dx and fiber angle phi (counter-clockwise from +x), a
fully periodic 2D plane-stress node set is built (every node a bulk node, no surfaces):

    aligned   square grid along x and y, box n x n spacings
    a-b       square grid rotated by atan(a/b) (3-4: 36.87 deg, 1-2: 26.57 deg); the lattice
              vectors (b, a) and (-a, b) are along x and y, so a box of sqrt(a^2+b^2) k
              spacings is commensurate (5k for 3-4, sqrt(5) k for 1-2)

The node set is checked before the run: exactly L^2/dx^2 nodes and every node's nearest
neighbour, across the periodic seams included, at dx (no gap, no overlap). LAMMPS (one run per
case) applies twelve homogeneous strains by change_box ... remap (strain 1e-5: +/- each of
eps_xx, eps_yy, gamma_xy, eps_xx+eps_yy, eps_xx+gamma_xy, eps_yy+gamma_xy; triclinic box),
checks no bond broke, and the strain energy density W = sum_i W_i V_i / (A h) (compute
pd/energy/atom). Qbar (Q11, Q22, Q12, Q66, Q16, Q26) is fitted by least squares to
W = 1/2 e^T Qbar e, e = (E_xx, E_yy, 2 E_xy) the Green strain of the box deformation.

The reference is the classical Qbar rotated by phi from the constants the pair logs for the
type (Q11, Q22, G12 = Q22/3; Q12 = nu12 Q22 with the forced nu12 = 1/3, Q66 = G12). Printed
per case: each component's error in % of the (unrotated) Q11, the worst of them, and the
relative errors W_PD/W_CLT - 1 (%) of the pure states eps_xx, eps_yy, gamma_xy (the numbers
of issue 27), i.e. of Qbar11, Qbar22, Qbar66, and the fitted stiffness turned back to the
material axes (1 along the fibers): G12_1 = its Q66 / G12 - 1 (%), Q16_1 and Q26_1 in % of
Q11 (0 for an orthotropic lamina). "spread" is the largest difference of the
per-node energies over their mean (a uniform bulk has ~1e-9).

usage: /usr/bin/python3 tools/lamina_qbar.py [--angles 0:90:5 | 30,60] [--grids aligned,3-4,1-2]
       [--m 4,6,8] [--band 0.25] [--kernel conical] [--volume hhb] [--size N] [--jobs 2]
       [--rst FILE]
  --angles   fiber angles in degrees from +x: a list, or start:stop:step (default 0:90:5)
  --grids    aligned, or a-b for the grid rotated by atan(a/b) (default aligned,3-4,1-2)
  --size N   smallest box edge in node spacings (default 2m+5: longer than twice a bond)
  --rst FILE also write the table as RST (doc/lamina_qbar_table.rst)
LAMMPS runs through the executable named by $LMP, else the lmp that tools/find-lmp prints.
"""

import argparse
import concurrent.futures
import math
import os
import platform
import re
import subprocess
import sys
import tempfile

import numpy as np

from find_lmp import find_lmp

# glass/epoxy (potentials/glass_epoxy.lamina), as issue 27
E11, E22, GM, GF = 38.6e9, 8.27e9, 200.0, 40.0e3
DX = 1.0e-3          # node spacing (m); thickness 1 m, node volume DX^2
DENSITY = 1800.0
EPS = 1.0e-5
BASE_STATES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, 0, 1), (0, 1, 1)]
STATES = [tuple(s * v for v in st) for st in BASE_STATES for s in (1, -1)]
COMPONENTS = ["Q11", "Q22", "Q12", "Q66", "Q16", "Q26"]


# ---------------------------------------------------------------- node sets
PERTURB = 0.2        # the perturbed node set: each node moved by up to this many spacings


def parse_grid(name):
    """'aligned' or 'perturbed' -> (0, 1); 'a-b' -> (a, b): the grid rotated by atan(a/b)"""
    if name in ("aligned", "perturbed"):
        return 0, 1
    m = re.fullmatch(r"(\d+)-(\d+)", name)
    if not m or int(m.group(2)) == 0:
        sys.exit(f"ERROR: grid '{name}': use 'aligned' or 'a-b' (rotated by atan(a/b))")
    return int(m.group(1)), int(m.group(2))


def grid_label(name):
    if name == "perturbed":
        return "perturbed"
    a, b = parse_grid(name)
    return "aligned" if a == 0 else f"atan({a}/{b})"


def node_set(name, min_edge):
    """nodes (N x 2, in units of DX) of the periodic rotated square grid, and the box edge L
    (in DX); checked: N = L^2 and nearest neighbours at 1 across the seams"""
    a, b = parse_grid(name)
    c = math.hypot(a, b)
    k = max(1, math.ceil(min_edge / c - 1e-9))
    edge = c * k
    cos_t, sin_t = b / c, a / c
    n_lat = int(math.ceil(2 * edge)) + 2
    i, j = np.meshgrid(np.arange(-n_lat, n_lat + 1), np.arange(-n_lat, n_lat + 1))
    i, j = i.ravel().astype(float), j.ravel().astype(float)
    # an origin off every seam (irrational offsets) so that no node sits on a box face
    x = i * cos_t - j * sin_t + 1.0 / math.pi
    y = i * sin_t + j * cos_t + math.e / 10.0
    keep = (x >= 0) & (x < edge) & (y >= 0) & (y < edge)
    pts = np.column_stack([x[keep], y[keep]])
    expect = a * a + b * b
    if len(pts) != expect * k * k:
        sys.exit(f"ERROR: grid {name}: {len(pts)} nodes in the {edge:g} box, expected "
                 f"{expect * k * k}")
    # nearest neighbour of every node over the periodic images (of the grid, before a
    # perturbation)
    d = pts[:, None, :] - pts[None, :, :]
    d -= edge * np.round(d / edge)
    r = np.hypot(d[..., 0], d[..., 1])
    np.fill_diagonal(r, np.inf)
    rmin = r.min(axis=1)
    if np.max(np.abs(rmin - 1.0)) > 1e-9:
        sys.exit(f"ERROR: grid {name}: nearest-neighbour distances {rmin.min():.12g} .. "
                 f"{rmin.max():.12g} (gap or overlap at the periodic seams)")
    # 4 neighbours at distance 1 for each node (a square lattice, seams included)
    if not np.all(np.sum(np.abs(r - 1.0) < 1e-9, axis=1) == 4):
        sys.exit(f"ERROR: grid {name}: not every node has 4 nearest neighbours")
    if name == "perturbed":
        # every node moved by a random vector of length up to PERTURB (uniform in the disc),
        # the same set on every run
        rng = np.random.default_rng(20121)
        rad = PERTURB * np.sqrt(rng.uniform(0.0, 1.0, len(pts)))
        ang = rng.uniform(0.0, 2.0 * math.pi, len(pts))
        pts = pts + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
        pts = np.mod(pts, edge)
    return pts, edge


def write_data(path, pts, edge):
    L = edge * DX
    with open(path, "w") as f:
        f.write("PDFRAC lamina_qbar periodic node set\n\n")
        f.write(f"{len(pts)} atoms\n1 atom types\n\n")
        f.write(f"0 {L!r} xlo xhi\n0 {L!r} ylo yhi\n{-0.5 * DX!r} {0.5 * DX!r} zlo zhi\n")
        f.write("0 0 0 xy xz yz\n\nAtoms # peri\n\n")
        for n, (x, y) in enumerate(pts, 1):
            f.write(f"{n} 1 {DX * DX!r} {DENSITY!r} {x * DX!r} {y * DX!r} 0\n")


# ---------------------------------------------------------------- LAMMPS
def lammps_input(data, edge, m, phi, band, kernel, volume, scaling):
    L = edge * DX
    lines = ["units si", "dimension 2", "boundary p p p", "atom_style peri",
             "atom_modify map array", f"read_data {data}",
             f"pair_style pd/bond model plane/stress volume {volume}",
             f"pair_coeff 1 1 lamina {E11!r} {E22!r} {GM!r} {GF!r} {m * DX!r} angle {phi!r} "
             f"scaling {scaling} " + (f"band {band!r} " if scaling == "seed" else "")
             + f"kernel {kernel}",
             "compute W all pd/energy/atom",
             "compute Wsum all reduce sum c_W",
             "compute Wmin all reduce min c_W",
             "compute Wmax all reduce max c_W",
             "thermo_style custom step pe c_Wsum c_Wmin c_Wmax f_PD_FAMILY[1] f_PD_FAMILY[2]",
             "thermo_modify norm no",
             "run 0"]
    for n, (exx, eyy, gxy) in enumerate(STATES):
        lx, ly, xy = L * (1 + EPS * exx), L * (1 + EPS * eyy), L * EPS * gxy
        lines += [f"change_box all x final 0 {lx!r} y final 0 {ly!r} xy final {xy!r} remap",
                  "run 0",
                  f'print "STATE {n} $(count(all)) $(c_Wsum:%.17g) $(c_Wmin:%.17g) '
                  f'$(c_Wmax:%.17g) $(f_PD_FAMILY[1]) $(f_PD_FAMILY[2])"',
                  f"change_box all x final 0 {L!r} y final 0 {L!r} xy final 0 remap"]
    return "\n".join(lines) + "\n"


def green_strain(exx, eyy, gxy):
    """e = (E_xx, E_yy, 2 E_xy) of F = [[1 + exx, gxy], [0, 1 + eyy]] (box deformation)"""
    F = np.array([[1 + exx, gxy], [0.0, 1 + eyy]])
    E = 0.5 * (F.T @ F - np.eye(2))
    return np.array([E[0, 0], E[1, 1], 2 * E[0, 1]])


def qbar(q11, q22, q12, q66, phi_deg):
    """classical rotated Qbar (engineering shear), fibers at phi from x"""
    c, s = math.cos(math.radians(phi_deg)), math.sin(math.radians(phi_deg))
    c2, s2 = c * c, s * s
    return {
        "Q11": q11 * c2 * c2 + 2 * (q12 + 2 * q66) * c2 * s2 + q22 * s2 * s2,
        "Q22": q11 * s2 * s2 + 2 * (q12 + 2 * q66) * c2 * s2 + q22 * c2 * c2,
        "Q12": (q11 + q22 - 4 * q66) * c2 * s2 + q12 * (c2 * c2 + s2 * s2),
        "Q66": (q11 + q22 - 2 * q12 - 2 * q66) * c2 * s2 + q66 * (c2 * c2 + s2 * s2),
        "Q16": (q11 - q12 - 2 * q66) * c2 * c * s + (q12 - q22 + 2 * q66) * c * s * s2,
        "Q26": (q11 - q12 - 2 * q66) * c * s * s2 + (q12 - q22 + 2 * q66) * c2 * c * s,
    }


def to_matrix(q):
    return np.array([[q["Q11"], q["Q12"], q["Q16"]], [q["Q12"], q["Q22"], q["Q26"]],
                     [q["Q16"], q["Q26"], q["Q66"]]])


def material_axes(q, phi_deg):
    """the stiffness in the material axes (1 along the fibers): R^T Qbar R, R mapping
    material strains (e1, e2, g12) to global ones (engineering shear)"""
    c, s = math.cos(math.radians(phi_deg)), math.sin(math.radians(phi_deg))
    R = np.array([[c * c, s * s, -c * s], [s * s, c * c, c * s],
                  [2 * c * s, -2 * c * s, c * c - s * s]])
    M = R.T @ to_matrix(q) @ R
    return {"Q11": M[0, 0], "Q22": M[1, 1], "Q12": M[0, 1], "Q66": M[2, 2],
            "Q16": M[0, 2], "Q26": M[1, 2]}


def energy(q, e):
    return 0.5 * e @ to_matrix(q) @ e


def run_case(lmp, grid, m, phi, band, kernel, volume, size, scaling):
    min_edge = size if size else 2 * m + 5
    pts, edge = node_set(grid, min_edge)
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "nodes.data")
        write_data(data, pts, edge)
        p = subprocess.run([lmp, "-nocite", "-log", "none", "-echo", "none"], cwd=tmp,
                           input=lammps_input(data, edge, m, phi, band, kernel, volume, scaling),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = p.stdout
    states = [ln.split()[1:] for ln in out.splitlines() if ln.startswith("STATE ")]
    if p.returncode != 0 or len(states) != len(STATES):
        tail = "\n".join(out.splitlines()[-20:])
        raise RuntimeError(f"LAMMPS failed for {grid} m={m} phi={phi}:\n{tail}")
    mq = re.search(r"lamina E11 = \S+, E22 = \S+ \(Q11 = (\S+), Q22 = (\S+)\);.*"
                   r"G12 = Q22/3 = (\S+)", out)
    if not mq:
        raise RuntimeError(f"no lamina constants in the log for {grid} m={m} phi={phi}")
    q11, q22, g12 = (float(v) for v in mq.groups())
    ref = qbar(q11, q22, q22 / 3.0, g12, phi)    # forced nu12 = 1/3: Q12 = Q22/3
    rows, w, spread = [], [], 0.0
    for st, f in zip(STATES, states):
        natoms, wsum, wmin, wmax = (float(v) for v in f[1:5])
        if int(float(f[6])) != 0:
            raise RuntimeError(f"{int(float(f[6]))} bonds broke for {grid} m={m} phi={phi}")
        wmean = wsum / natoms          # equal node volumes: sum W_i V_i / (A h)
        spread = max(spread, (wmax - wmin) / wmean)
        e = green_strain(*(EPS * v for v in st))
        rows.append([0.5 * e[0] ** 2, 0.5 * e[1] ** 2, e[0] * e[1], 0.5 * e[2] ** 2,
                     e[0] * e[2], e[1] * e[2]])
        w.append(wmean)
    A, w = np.array(rows), np.array(w)
    sol, *_ = np.linalg.lstsq(A / EPS ** 2, w / EPS ** 2, rcond=None)
    fit = dict(zip(COMPONENTS, sol))
    resid = float(np.max(np.abs(A @ sol - w)) / np.max(np.abs(w)))
    if resid > 1e-4:
        print(f"WARNING: {grid} m={m} phi={phi}: the quadratic fit leaves {resid:.2g} of W",
              file=sys.stderr)
    err = {k: 100.0 * (fit[k] - ref[k]) / q11 for k in COMPONENTS}
    # pure states, as issue 27: W_PD / W_CLT - 1, mean over +/- strain
    pure = []
    for b in range(3):
        r = [w[2 * b + s] / energy(ref, green_strain(*(EPS * v for v in STATES[2 * b + s])))
             for s in (0, 1)]
        pure.append(100.0 * (0.5 * (r[0] + r[1]) - 1.0))
    mat = material_axes(fit, phi)
    chk = material_axes(ref, phi)
    assert abs(chk["Q16"]) + abs(chk["Q26"]) < 1e-9 * q11 and abs(chk["Q11"] / q11 - 1) < 1e-9
    lam = {"G12": 100.0 * (mat["Q66"] / g12 - 1.0), "Q16": 100.0 * mat["Q16"] / q11,
           "Q26": 100.0 * mat["Q26"] / q11}
    scale = re.search(r"bulk scaling factors matrix ([0-9.eE+-]+), fiber ([0-9.eE+-]+)", out)
    return {"grid": grid, "m": m, "phi": phi, "err": err, "worst": max(abs(v) for v in
            err.values()), "pure": pure, "worst_pure": max(abs(v) for v in pure),
            "spread": spread, "resid": resid, "lam": lam, "nodes": len(pts), "q11": q11, "q22": q22, "g12": g12,
            "fit": fit, "ref": ref,
            "factors": (float(scale.group(1)), float(scale.group(2))) if scale else None,
            "fiber_bonds": float(states[0][5]) if states else 0.0}


# ---------------------------------------------------------------- output
HEAD = (f"{'grid':<10} {'m':>2} {'phi':>5} " + " ".join(f"{'d' + c:>7}" for c in COMPONENTS)
        + f" {'worst':>6} | {'W_xx':>7} {'W_yy':>7} {'W_xy':>7} {'worst':>6} | "
        + f"{'G12_1':>6} {'Q16_1':>7} {'Q26_1':>7} | {'spread':>7}")


def line(r):
    return (f"{grid_label(r['grid']):<10} {r['m']:>2} {r['phi']:>5g} "
            + " ".join(f"{r['err'][c]:+7.3f}" for c in COMPONENTS)
            + f" {r['worst']:6.3f} | " + " ".join(f"{v:+7.2f}" for v in r["pure"])
            + f" {r['worst_pure']:6.2f} | {r['lam']['G12']:+6.2f} {r['lam']['Q16']:+7.3f} "
            + f"{r['lam']['Q26']:+7.3f} | {r['spread']:7.1e}")


def write_rst(path, results, args):
    cmd = ("/usr/bin/python3 tools/lamina_qbar.py --angles " + args.angles + " --grids "
           + args.grids + " --m " + args.m + f" --scaling {args.scaling}"
           + (f" --band {args.band}" if args.scaling == "seed" else "") + f" --kernel {args.kernel}"
           + (f" --size {args.size}" if args.size else "") + f" --rst {args.rst}")
    with open(path, "w") as f:
        f.write(".. Measured effective stiffness Qbar of the pd/bond lamina (glass/epoxy, "
                f"{args.kernel} kernel, {args.volume} volumes, scaling {args.scaling}, periodic "
                "node sets, strain 1e-5) against the rotated classical Qbar of the model's "
                "forced constants; errors in % of Q11, W_xx, W_yy, W_xy = W_PD/W_CLT - 1 in %.\n")
        f.write(f".. Made by: {cmd}  (on {platform.node()}, {platform.machine()})\n\n")
        cols = (["grid", "m", "phi (deg)"] + [f"d{c} (% Q11)" for c in COMPONENTS]
                + ["worst (% Q11)", "W_xx %", "W_yy %", "W_xy %", "worst W %",
                   "G12 (1-2 axes) %", "Q16 (1-2) % Q11", "Q26 (1-2) % Q11"])
        cells = [[grid_label(r["grid"]), str(r["m"]), f"{r['phi']:g}"]
                 + [f"{r['err'][c]:+.3f}" for c in COMPONENTS] + [f"{r['worst']:.3f}"]
                 + [f"{v:+.2f}" for v in r["pure"]] + [f"{r['worst_pure']:.2f}"]
                 + [f"{r['lam']['G12']:+.2f}", f"{r['lam']['Q16']:+.3f}",
                    f"{r['lam']['Q26']:+.3f}"]
                 for r in results]
        widths = [max(len(c[i]) for c in cells + [cols]) for i in range(len(cols))]
        rule = " ".join("=" * wd for wd in widths)
        f.write(rule + "\n" + " ".join(h.ljust(wd) for h, wd in zip(cols, widths)).rstrip()
                + "\n" + rule + "\n")
        for c in cells:
            f.write(" ".join(v.ljust(wd) for v, wd in zip(c, widths)).rstrip() + "\n")
        f.write(rule + "\n")


def parse_angles(text):
    """'0,5,30' or 'start:stop:step' (stop included)"""
    if ":" in text:
        a, b, step = (float(v) for v in text.split(":"))
        n = int(math.floor((b - a) / step + 1e-9))
        return [a + k * step for k in range(n + 1)]
    return [float(v) for v in text.split(",")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--angles", default="0:90:5")
    ap.add_argument("--grids", default="aligned,3-4,1-2")
    ap.add_argument("--m", default="4,6,8")
    ap.add_argument("--band", type=float, default=0.25)
    ap.add_argument("--scaling", default="moments", choices=["moments", "seed"])
    ap.add_argument("--kernel", default="conical")
    ap.add_argument("--volume", default="hhb")
    ap.add_argument("--size", type=float, default=0.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rst", default="")
    args = ap.parse_args()
    lmp = os.path.abspath(find_lmp())
    grids = args.grids.split(",")
    for g in grids:
        parse_grid(g)
    ms = [int(v) for v in args.m.split(",")]
    phis = parse_angles(args.angles)
    cases = [(g, m, phi) for g in grids for m in ms for phi in phis]
    print(f"lamina Qbar: E11 {E11:g}, E22 {E22:g}, Gm {GM:g}, Gf {GF:g}, dx {DX:g}, kernel "
          f"{args.kernel}, volume {args.volume}, scaling {args.scaling}"
          + (f", band {args.band}" if args.scaling == "seed" else "") + f", strain {EPS:g}")
    print("errors dQij = (Qbar_PD - Qbar_CLT) / Q11 in %; W_xx, W_yy, W_xy = W_PD/W_CLT - 1 "
          "in %")
    print(HEAD, flush=True)
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        futs = {ex.submit(run_case, lmp, g, m, phi, args.band, args.kernel, args.volume,
                          args.size, args.scaling): (g, m, phi) for g, m, phi in cases}
        order = iter(cases)
        pending = next(order, None)
        for fut in concurrent.futures.as_completed(futs):
            results[futs[fut]] = fut.result()
            while pending is not None and pending in results:    # print in case order
                print(line(results[pending]), flush=True)
                pending = next(order, None)
    ordered = [results[c] for c in cases]
    print()
    print("worst per grid and m (% of Q11 | pure-state W %):")
    for g in grids:
        for m in ms:
            rs = [r for r in ordered if r["grid"] == g and r["m"] == m]
            w = max(rs, key=lambda r: r["worst"])
            wp = max(rs, key=lambda r: r["worst_pure"])
            comp = max(COMPONENTS, key=lambda c: abs(w["err"][c]))
            print(f"  {grid_label(g):<10} m={m}: {w['worst']:9.2e} ({comp} at {w['phi']:g} deg)"
                  f" | {wp['worst_pure']:6.2f} (at {wp['phi']:g} deg)")
    if args.rst:
        write_rst(args.rst, ordered, args)
        print(f"wrote {args.rst}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
