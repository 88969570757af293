/* PDFRAC: rigid-sphere contact (see rigid_sphere.h) */

#include "core/rigid_sphere.h"

#include <cmath>

namespace pdfrac {

bool project_onto_sphere(const double c[3], double R, const double fallback[3], double x[3],
                         double dx[3])
{
  double r[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
  const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  dx[0] = dx[1] = dx[2] = 0.0;
  if (!(d2 < R * R)) return false;
  double d = std::sqrt(d2);
  if (d == 0.0) {
    for (int k = 0; k < 3; k++) r[k] = fallback[k];
    d = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (d == 0.0) {
      r[0] = 1.0;
      r[1] = r[2] = 0.0;
      d = 1.0;
    }
  }
  const double scale = R / d;
  for (int k = 0; k < 3; k++) {
    const double target = c[k] + scale * r[k];
    dx[k] = target - x[k];
    x[k] = target;
  }
  return true;
}

namespace {
  ContactBodies shell_bodies(double R, double h)
  {
    return ContactBodies{1.0, 1.0, 0.0, 0.0, R + h};
  }
  ContactChoice quadratic(double K)
  {
    return ContactChoice{find_contact_law(QuadraticContact::name()), {K, 0.0}};
  }
}    // namespace

double shell_penalty_force(const ContactChoice &law, double d, double R, double h)
{
  if (d >= R + h) return 0.0;
  // capped at the surface: a node just put on the sphere must not lose its force when
  // round-off places it a hair inside (that would make the law depend on the rank count)
  const double gap = d > R ? R + h - d : h;
  return law.law->force(law.coeff, shell_bodies(R, h), gap);
}

double shell_penalty_energy(const ContactChoice &law, double d, double R, double h)
{
  if (d >= R + h) return 0.0;
  const ContactBodies b = shell_bodies(R, h);
  if (d > R) return law.law->energy(law.coeff, b, R + h - d);
  return law.law->energy_continued(law.coeff, b, h, R - d);
}

double shell_penalty_force(double d, double R, double h, double K)
{
  return shell_penalty_force(quadratic(K), d, R, h);
}

double shell_penalty_energy(double d, double R, double h, double K)
{
  return shell_penalty_energy(quadratic(K), d, R, h);
}

}    // namespace pdfrac
