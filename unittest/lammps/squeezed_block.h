/* The block the contact tests squeeze (serial test against peri/pmb, 1-vs-2-rank test): a
   simple cubic block of 0.5 mm spacing, 9 x 9 x 9 nodes (8 in y if y is periodic), given a
   velocity -400 (x - 2 mm) / 2 mm m/s along x, so that neighbours come inside the contact
   distance 0.9 a within the 400 steps; reneighbouring only when a node moved half the skin. */
#ifndef PDFRAC_TEST_SQUEEZED_BLOCK_H
#define PDFRAC_TEST_SQUEEZED_BLOCK_H

#include <string>

namespace pdtest {

// the box and nodes; boundary e.g. "s s s", extra commands before create_box
inline std::string squeezed_block_nodes(const std::string &boundary, const std::string &extra = "")
{
  return "units si\nboundary " + boundary + "\natom_style peri\natom_modify map array\n" + extra +
         R"(
lattice sc 0.0005
region box block 0 8 0 8 0 8
create_box 1 box
create_atoms 1 box
set group all volume 1.25e-10
set group all density 2200
)";
}

// after the pair style: the squeeze, 400 steps
inline std::string squeezed_block_run()
{
  return R"(
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
run 0
variable vx atom -400.0*(x-0.002)/0.002
velocity all set v_vx 0 0 units box
fix nve all nve
timestep 2.0e-8
thermo_style custom step pe
run 400
)";
}

}    // namespace pdtest

#endif
