#!/usr/bin/python3
"""PDFRAC: bulk strain energy of pair_style pd/bond against the classical value.

For every kernel, volume rule and m = delta/dx, a periodic grid (every node is a bulk node)
gets the isotropic strain eps = 1e-4 (run 0; change_box ... remap; run 0). The strain
energy density per node, pe / N (pe is the sum of the nodes' energy densities), is
divided by the classical value the bond constants were matched to:

    2D plane stress: W = E / (1 - nu) eps^2, nu = 1/3
    3D:              W = 9/2 k eps^2, k = E / (3 (1 - 2 nu)), nu = 1/4

The ratio depends only on m, the kernel and the volume rule (not on delta, dx, E or G0),
so the grid spacing is 1 length unit, on which the reference bond lengths are exact
(sqrt of integers): bonds at exactly r0 = delta are then inside or outside the horizon
without round-off (this matters for volume pmb, whose cut r0^2 <= delta^2 has no slack).

Prints the table, compares it with the published 2D values (pd-reference.md section 1)
and writes it as RST (default doc/w_ratio_table.rst, included by doc/pd_bond_model.rst).
LAMMPS runs through its executable: the one named by $LMP, else the lmp that tools/find-lmp
prints.

usage: /usr/bin/python3 tools/w_ratio_table.py [--no-3d] [--spacing DX] [--rst FILE|none]
"""

import argparse
import os
import subprocess
import sys
import time

from find_lmp import find_lmp

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEFAULT_RST = os.path.join(REPO, "doc", "w_ratio_table.rst")

EPS = 1.0e-4          # isotropic strain
YOUNGS = 72.0e9       # Pa; cancels in the ratio
G0 = 1.0e6            # J/m^2, large so that s0 >> EPS and no bond breaks (checked)
DENSITY = 2440.0      # kg/m^3; plays no part in a run 0
SPREAD_TOL = 1.0e-9   # largest difference of node energies / W_classical on the uniform grid

KERNELS = ["constant", "conical"]
RULES_2D = ["full", "hhb", "pmb", "paac"]
RULES_3D = ["full", "hhb", "pmb"]
M_2D = [2, 3, 4, 5, 6, 8]
M_3D = [2, 3, 4, 5]

# published 2D plane-stress ratios (delta = 1 mm; pd-reference.md section 1), to 3 digits
REFERENCE_2D = {
    ("constant", "full", 3): 1.041, ("constant", "hhb", 3): 1.020,
    ("constant", "full", 4): 0.962, ("constant", "hhb", 4): 1.013,
    ("conical", "full", 3): 0.957, ("conical", "hhb", 3): 0.942,
    ("conical", "full", 4): 0.985, ("conical", "hhb", 4): 0.976,
}



def classical_energy(dim):
    """classical strain energy density under isotropic strain EPS, forced Poisson ratio"""
    if dim == 2:
        nu = 1.0 / 3.0
        return YOUNGS / (1.0 - nu) * EPS * EPS
    nu = 0.25
    bulk = YOUNGS / (3.0 * (1.0 - 2.0 * nu))
    return 4.5 * bulk * EPS * EPS


def lammps_input(dim, m, rule, kernel, dx):
    n = 2 * (m + 2) + 1    # periodic length (2m+5) dx > twice the longest bond
    delta = m * dx
    scale = 1.0 + EPS
    lines = ["units si", "boundary p p p", "atom_style peri", "atom_modify map array"]
    if dim == 2:
        lines += ["dimension 2",
                  f"lattice sq {dx!r} origin 0.5 0.5 0.0",
                  f"region box block 0 {n} 0 {n} -0.5 0.5",
                  f"variable vol equal {dx * dx!r}"]    # area x thickness 1
        strain = f"change_box all x scale {scale!r} y scale {scale!r} remap"
    else:
        lines += [f"lattice sc {dx!r} origin 0.5 0.5 0.5",
                  f"region box block 0 {n} 0 {n} 0 {n}",
                  f"variable vol equal {dx * dx * dx!r}"]
        strain = f"change_box all x scale {scale!r} y scale {scale!r} z scale {scale!r} remap"
    lines += ["create_box 1 box",
              "create_atoms 1 box",
              "set group all volume ${vol}",
              f"set group all density {DENSITY!r}",
              f"pair_style pd/bond volume {rule} kernel {kernel}",
              f"pair_coeff * * {YOUNGS!r} {G0!r} {delta!r}",
              "compute w all pe/atom",
              "compute wmin all reduce min c_w",
              "compute wmax all reduce max c_w",
              "thermo_style custom step pe c_wmin c_wmax f_PD_FAMILY[1] f_PD_FAMILY[2]",
              "thermo_modify norm no",
              "run 0",
              strain,
              "run 0",
              'print "RESULT $(count(all)) $(pe:%.17g) $(c_wmin:%.17g) $(c_wmax:%.17g) '
              '$(f_PD_FAMILY[1]) $(f_PD_FAMILY[2])"']
    return "\n".join(lines) + "\n"


def run_case(lmp, dim, m, rule, kernel, dx):
    text = lammps_input(dim, m, rule, kernel, dx)
    p = subprocess.run([lmp, "-nocite", "-log", "none", "-echo", "none"], input=text,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    result = [ln for ln in p.stdout.splitlines() if ln.startswith("RESULT ")]
    if p.returncode != 0 or not result:
        tail = "\n".join(p.stdout.splitlines()[-15:])
        raise RuntimeError(f"LAMMPS failed for {dim}D m={m} {rule} {kernel}:\n{tail}")
    fields = result[-1].split()[1:]
    natoms, pe, wmin, wmax = (float(v) for v in fields[:4])
    nbonds, nbroken = int(float(fields[4])), int(float(fields[5]))
    if nbroken != 0:
        raise RuntimeError(f"{nbroken} bonds broke in {dim}D m={m} {rule} {kernel}")
    w_classical = classical_energy(dim)
    ratio = pe / natoms / w_classical
    # on a periodic grid every node is a bulk node: all must have the same energy
    spread = (wmax - wmin) / w_classical
    return {"ratio": ratio, "spread": spread, "bonds_per_node": 2.0 * nbonds / natoms,
            "natoms": int(natoms)}


def measure(lmp, dim, rules, ms, dx):
    table = {}
    for kernel in KERNELS:
        for m in ms:
            for rule in rules:
                r = run_case(lmp, dim, m, rule, kernel, dx)
                # on a periodic grid all nodes are alike; with volume pmb, bonds of length
                # exactly delta may fall on either side of its cut by round-off
                if r["spread"] > SPREAD_TOL:
                    print(f"WARNING: {dim}D m={m} {rule} {kernel}: node energies differ by "
                          f"{r['spread']:.3g} of W_classical (not a uniform bulk)")
                table[(kernel, rule, m)] = r
    return table


def print_table(title, table, rules, ms):
    print(title)
    print(f"{'kernel':<9} {'m':>2} " + " ".join(f"{r:>8}" for r in rules)
          + "   family size (partners per node)")
    for kernel in KERNELS:
        for m in ms:
            ratios = " ".join(f"{table[(kernel, r, m)]['ratio']:8.4f}" for r in rules)
            sizes = " ".join(f"{table[(kernel, r, m)]['bonds_per_node']:.0f}" for r in rules)
            print(f"{kernel:<9} {m:>2} {ratios}   {sizes}")
    print()


def rst_table(caption, table, rules, ms):
    out = [f".. list-table:: {caption}", "   :header-rows: 1", ""]
    out.append("   * - kernel")
    out.append("     - :math:`m`")
    for r in rules:
        out.append(f"     - *{r}*")
    for kernel in KERNELS:
        for m in ms:
            out.append(f"   * - {kernel}")
            out.append(f"     - {m}")
            for r in rules:
                out.append(f"     - {table[(kernel, r, m)]['ratio']:.4f}")
    out.append("")
    return out


def write_rst(path, t2, t3):
    lines = [
        ".. This file is generated by tools/w_ratio_table.py; do not edit it by hand.",
        "",
        "Ratio :math:`W_\\text{PD}/W_\\text{classical}` of a bulk node's strain energy",
        "density under an isotropic strain :math:`\\varepsilon = 10^{-4}` to the",
        "classical value the bond constants are matched to, measured with pd/bond on a",
        "periodic grid (``run 0``, ``change_box ... remap``, ``run 0``; *pe* per node),",
        "for :math:`m = \\delta/\\Delta x` (grid spacing 1, so that bonds of length",
        "exactly :math:`\\delta` are free of round-off; see *pmb* above).  The ratio",
        "does not depend on :math:`\\delta`, :math:`E` or :math:`G_0`; the",
        "bonds are built with *surface none*.",
        "",
    ]
    lines += rst_table("2D, plane stress (:math:`W_\\text{classical} = E\\varepsilon^2/(1-\\nu)`, "
                       ":math:`\\nu = 1/3`)", t2, RULES_2D, M_2D)
    if t3:
        lines += rst_table("3D (:math:`W_\\text{classical} = \\tfrac92 k \\varepsilon^2`, "
                           ":math:`k = E/(3(1-2\\nu))`, :math:`\\nu = 1/4`)", t3, RULES_3D, M_3D)
    with open(path, "w") as f:
        f.write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-3d", action="store_true", help="2D table only")
    ap.add_argument("--spacing", type=float, default=1.0,
                    help="grid spacing dx (default 1; delta = m dx)")
    ap.add_argument("--rst", default=DEFAULT_RST,
                    help=f"RST output file, or 'none' (default {DEFAULT_RST})")
    args = ap.parse_args()

    lmp = find_lmp()
    if not (os.path.isfile(lmp) and os.access(lmp, os.X_OK)):
        sys.exit(f"ERROR: LAMMPS executable {lmp} not found (set LMP=/path/to/lmp)")

    t_start = time.time()
    t2 = measure(lmp, 2, RULES_2D, M_2D, args.spacing)
    print_table("W_PD / W_classical, 2D plane stress, isotropic strain 1e-4", t2, RULES_2D, M_2D)
    t3 = None
    if not args.no_3d:
        t3 = measure(lmp, 3, RULES_3D, M_3D, args.spacing)
        print_table("W_PD / W_classical, 3D, isotropic strain 1e-4", t3, RULES_3D, M_3D)

    print("published 2D values (3 digits) vs measured:")
    worst = 0.0
    for (kernel, rule, m), ref in REFERENCE_2D.items():
        got = t2[(kernel, rule, m)]["ratio"]
        worst = max(worst, abs(got - ref))
        print(f"  {kernel:<9} {rule:<5} m={m}: published {ref:.3f}, measured {got:.4f}")
    print(f"  largest difference {worst:.4f}")
    spread = max(r["spread"] for t in (t2, t3 or {}) for r in t.values())
    print(f"largest difference between node energies: {spread:.3g} of W_classical")

    if args.rst != "none":
        write_rst(args.rst, t2, t3)
        print(f"wrote {args.rst}")
    print(f"elapsed {time.time() - t_start:.1f} s")
    # the published values are rounded to 3 digits
    return 0 if worst <= 0.0005 + 1e-12 and spread <= SPREAD_TOL else 1


if __name__ == "__main__":
    sys.exit(main())
