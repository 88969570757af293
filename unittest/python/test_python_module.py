#!/usr/bin/env python3
"""LAMMPS's Python module of the same build drives PDFRAC: `from lammps import lammps`.

1. Two nodes, one bond of pd/bond (volume full, raw c = 5e4, delta = 0.01): stretched by
   s = 0.004, the force on each node is c s V = 5e4 * 0.004 * 0.002 = 0.4, along the bond.
2. A stretched periodic block through the module: pd/bond compat pmb gives peri/pmb's
   forces and energy to 1e-10 (both run through the module in one process).

Environment: PYTHONPATH with the LAMMPS tree's python/ folder, LD_LIBRARY_PATH with the
build's liblammps.so (ctest sets both).
"""
import sys

from lammps import lammps

ARGS = ["-log", "none", "-screen", "none", "-nocite"]
failures = []


def check(name, ok, detail):
    print(("ok   " if ok else "FAIL ") + name + ": " + detail)
    if not ok:
        failures.append(name)


TWO_NODES = """
units si
boundary f f f
atom_style peri
atom_modify map array
region box block -1 2 -1 1 -1 1 units box
create_box 1 box
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 0.8 0.0 0.0 units box
set group all volume 0.002
set group all density 1000.0
pair_style pd/bond volume full
pair_coeff * * raw 5.0e4 1.0 0.01
run 0
group two id 2
displace_atoms two move 0.0032 0 0 units box
run 0
variable f1 equal fx[1]
variable f2 equal fx[2]
variable fy2 equal fy[2]
"""

lmp = lammps(cmdargs=list(ARGS))
lmp.commands_string(TWO_NODES)
f1, f2, fy2 = (lmp.extract_variable(v) for v in ("f1", "f2", "fy2"))
expected = 5.0e4 * 0.004 * 0.002
check("two-node force", abs(f2 + expected) < 1e-12 and abs(f1 - expected) < 1e-12 and fy2 == 0.0,
      "f = (%.15g, %.15g), analytic +-%.15g" % (f1, f2, expected))
check("LAMMPS version", lmp.version() > 20200000, "lammps_version() = %d" % lmp.version())
lmp.close()


def block(pair_lines):
    return """
units si
boundary p p p
atom_style peri
atom_modify map array
lattice sc 0.0005
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 box
set group all volume 1.25e-10
set group all density 2200
%s
neighbor 0.0001 bin
run 0
variable ux atom 0.00001*sin(2*PI*x/lx)+0.000003*cos(2*PI*y/ly)*sin(4*PI*z/lz)
displace_atoms all move v_ux 0 0 units box
change_box all x scale 1.0002 remap
run 0
""" % pair_lines


def forces_and_energy(pair_lines):
    lmp = lammps(cmdargs=list(ARGS))
    lmp.commands_string(block(pair_lines))
    n = int(lmp.get_natoms())
    tags = lmp.extract_atom("id")
    f = lmp.extract_atom("f")
    nlocal = lmp.extract_global("nlocal")
    forces = {int(tags[i]): (f[i][0], f[i][1], f[i][2]) for i in range(nlocal)}
    pe = lmp.get_thermo("pe")
    lmp.close()
    return n, forces, pe


n_a, fa, pe_a = forces_and_energy("pair_style peri/pmb\npair_coeff * * 1.6863e22 0.0015001 0.0005 0.0")
n_b, fb, pe_b = forces_and_energy(
    "pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.0005")
fmax = max(abs(c) for v in fa.values() for c in v)
dmax = max(abs(fa[t][d] - fb[t][d]) for t in fa for d in range(3))
check("compat pmb forces through the module", n_a == n_b == 1000 and fmax > 0 and dmax < 1e-10 * fmax,
      "%d nodes, max |df| / max |f| = %.3g" % (n_a, dmax / fmax if fmax else float("nan")))
check("compat pmb energy through the module", pe_a > 0 and abs(pe_a - pe_b) < 1e-10 * pe_a,
      "pe %.15g (peri/pmb) vs %.15g (pd/bond)" % (pe_a, pe_b))

print("%d passed, %d failed" % (4 - len(failures), len(failures)))
sys.exit(1 if failures else 0)
