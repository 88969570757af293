/* PDFRAC: contact of target nodes with a rigid sphere (Silling & Askari 2005's impactor).
   A node inside the sphere is moved radially onto its surface; the velocity change that
   goes with the move over one step is the node's share of the exchanged momentum. */
#ifndef PDFRAC_CORE_RIGID_SPHERE_H
#define PDFRAC_CORE_RIGID_SPHERE_H

#include "core/contact_law.h"

namespace pdfrac {

// Move x onto the surface of the sphere (centre c, radius R) if it lies strictly inside.
// A node at the centre itself (no radial direction) is pushed along `fallback` (any
// non-zero vector, e.g. the sphere's velocity). Returns true and the displacement applied
// (dx) if x was moved; false (dx = 0) otherwise.
bool project_onto_sphere(const double c[3], double R, const double fallback[3], double x[3],
                         double dx[3]);

// Penalty contact in a shell of thickness h outside the sphere, with a contact law
// (core/contact_law.h): a node at distance d from the centre, d < R + h, is pushed outward
// with the force F(R + h - max(d, R)) of the law, continuous at the surface (F(h) there and
// inside); zero beyond the shell. The law sees the radius R + h of the shell's outer surface
// against a flat node (ContactBodies::r_eff) and unit volumes.
double shell_penalty_force(const ContactChoice &law, double d, double R, double h);

// the potential of that force, zero beyond the shell: U(R + h - d) in it, continued linearly
// (slope F(h)) inside the sphere, so that force = -dU/dd everywhere
double shell_penalty_energy(const ContactChoice &law, double d, double R, double h);

// the shell's law as it always was, F = K (R + h - max(d, R))^2 (the quadratic law), and its
// potential K (R + h - d)^3 / 3, continued linearly (slope K h^2) inside the sphere
double shell_penalty_force(double d, double R, double h, double K);
double shell_penalty_energy(double d, double R, double h, double K);

// trailing point of the sphere has passed the plane n.x = back (n unit): the projectile
// has left a target whose farthest node along n was at `back`
inline bool sphere_beyond_plane(const double c[3], double R, const double n[3], double back)
{
  return c[0] * n[0] + c[1] * n[1] + c[2] * n[2] - R > back;
}

}    // namespace pdfrac

#endif
