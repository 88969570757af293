/* The target the fix pd/projectile tests strike (serial and 1-vs-2-rank tests): a glass
   plate 20 x 20 x 3 mm, node centres at z = 0.5, 1.5, 2.5 mm, fracture energy G0 (huge =
   unbreakable), fix nve; and a plate of any size for the perforation tests. */
#ifndef PDFRAC_TEST_PROJECTILE_SCENE_H
#define PDFRAC_TEST_PROJECTILE_SCENE_H

#include "lmp_fixture.h"

#include <string>

namespace pdtest {

// a glass plate of nodes 1 mm apart, x in [-hx, hx], y in [-hy, hy], z in [0, layers] mm
// (node centres 0.5 mm inside), fracture energy G0; integrator: the time integration line
// ("fix nve all nve" unless given)
inline std::string projectile_plate(double G0, double hx, double hy, int layers,
                                    const std::string &integrator = "fix nve all nve")
{
  return format(R"(
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 0.001 origin 0.5 0.5 0.5
region plate block %g %g %g %g 0 %g
create_box 1 plate
create_atoms 1 region plate
set group all density 2440
set group all volume 1.0e-9
pair_style pd/bond
)",
                -hx, hx, -hy, hy, static_cast<double>(layers)) +
         format("pair_coeff * * 72.0e9 %.9g 0.003\n", G0) +
         "neighbor 0.001 bin\nneigh_modify every 1 delay 0 check yes\n" + integrator + "\n";
}

inline std::string projectile_plate(double G0)
{
  return projectile_plate(G0, 10, 10, 3);
}

}    // namespace pdtest

#endif
