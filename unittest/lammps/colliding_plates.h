/* Two 2D glass plates of 10 x 10 nodes 1 mm apart, 5 mm apart (more than the horizon: no
   bonds between them), groups left and right, flying at each other at 20 m/s (fix nve,
   time step 1e-7 s): the contact tests of pair_style pd/bond strike them together. */
#ifndef PDFRAC_TEST_COLLIDING_PLATES_H
#define PDFRAC_TEST_COLLIDING_PLATES_H

#include <string>

namespace pdtest {

// the deck up to the time step, with "pair_style pd/bond<contact>" (contact: e.g.
// " contact pmb")
inline std::string colliding_plates(const std::string &contact)
{
  return "units si\ndimension 2\nboundary s s p\natom_style peri\natom_modify map array\n"
         "lattice sq 0.001 origin 0.5 0.5 0\nregion box block -1 25 -1 11 -0.5 0.5\n"
         "create_box 1 box\nregion left block 0 10 0 10 -0.5 0.5\n"
         "region right block 14 24 0 10 -0.5 0.5\ncreate_atoms 1 region left\n"
         "create_atoms 1 region right\ngroup left region left\ngroup right region right\n"
         "set group all volume 1.0e-6\nset group all density 2440\n"
         "pair_style pd/bond" +
         contact +
         "\npair_coeff * * 72.0e9 1.0e12 0.003\n"
         "velocity left set 20 0 0 units box\nvelocity right set -20 0 0 units box\n"
         "fix nve all nve\ntimestep 1.0e-7\nneighbor 0.0005 bin\n";
}

}    // namespace pdtest

#endif
