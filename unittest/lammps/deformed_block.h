/* The deformed periodic block of the compatibility tests against LAMMPS's peri/pmb and
   peri/lps: a 10^3 simple cubic block of 0.5 mm spacing whose bonds are built on the
   lattice (a first run 0), then a smooth displacement, a box stretch (remap) and a
   velocity field, and a run 0. */
#ifndef PDFRAC_TEST_DEFORMED_BLOCK_H
#define PDFRAC_TEST_DEFORMED_BLOCK_H

#include "lmp_fixture.h"

#include <string>

namespace pdtest {

inline std::string deformed_block(const std::string &pair_lines, double stretch)
{
  return std::string(R"(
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
)") + pair_lines +
         R"(
neighbor 0.0001 bin
thermo_style custom step pe press
run 0
variable ux atom 0.00001*sin(2*PI*x/lx)+0.000003*cos(2*PI*y/ly)*sin(4*PI*z/lz)
variable uy atom 0.000004*sin(2*PI*z/lz)
variable uz atom 0.000002*cos(2*PI*x/lx)
displace_atoms all move v_ux v_uy v_uz units box
change_box all x scale )" +
         pdtest::format("%.17g", 1.0 + stretch) +
         R"( y scale 1.0001 remap
variable vx atom 5.0*sin(2*PI*y/ly)
velocity all set v_vx 0 0 units box
run 0
)";
}

}    // namespace pdtest

#endif
