/* pair pd/bond at the edges of its use: the longitudinal wave speed of a bar and of a
   plane wave against the model's own elastic moduli, the fracture energy counted bond by
   bond across a line (a plane in 3D) against G0, and the bulk strain energy over a wide
   range of m = delta/dx at a micrometre horizon. */

#include "lmp_fixture.h"

#include "atom.h"
#include "fix.h"
#include "fix_pd_family.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "pair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using pdtest::evaluate;
using pdtest::format;
using pdtest::hhb_fraction;
using pdtest::kPi;
using pdtest::report;

using pdtest::run;

namespace {

double kernel_shape(const std::string &kernel, double r_over_delta)
{
  if (kernel == "conical") return r_over_delta < 1.0 ? 1.0 - r_over_delta : 0.0;
  return 1.0;
}

// pair pd/bond's constants of types 1 1
double pair_constant(LAMMPS *lmp, const char *name)
{
  int dim = -1;
  void *p = lmp->force->pair->extract(name, dim);
  if (!p || dim != 2) return NAN;
  return static_cast<double **>(p)[1][1];
}

LAMMPS_NS::FixPDFamily *family_of(LAMMPS *lmp)
{
  const int ifix = lmp->modify->find_fix("PD_FAMILY");
  if (ifix < 0) return nullptr;
  return dynamic_cast<LAMMPS_NS::FixPDFamily *>(lmp->modify->fix[ifix]);
}

}    // namespace

/* ----------------------------------------------------------------------
   1. longitudinal wave speed
   A piston at the left end ramps smoothly to v0; the wave front's half-height arrival
   at two stations gives the speed. The model's long-wave speed is sqrt(M/rho) with M
   its own static modulus for the deformation the wave carries, computed here by a
   lattice sum of the discrete model (independent of the pair's code):
   - periodic in y (plane wave, uniaxial strain): M = C11 = sum_j c w xi_x^4/xi^3 V / 2,
     which the continuum gives as E/(1 - nu^2) with the forced nu = 1/3 (plane stress);
   - free edges (a narrow strip, uniaxial stress): M = E_strip, the strip's stiffness
     with its lateral contraction relaxed row by row; the continuum value is E, but a
     strip a few horizons wide is softer (nodes near a free edge miss bonds: the PD
     surface effect), which the lattice sum includes.
------------------------------------------------------------------------- */

namespace {

struct StripModel {
  int rows;            // nodes across the width
  bool periodic;       // periodic in y (plane wave) or free edges (bar)
  double dx, delta;    // spacing and horizon
  double c0;           // constant kernel micromodulus
};

// the uniaxial modulus of the discrete model (per unit volume of nodes): the energy of an
// axial strain e per node, minimised over the lateral displacements v_r of the rows (free
// edges) or with v = 0 (periodic, then this is C11). Linearised bond stretch
// s = (xi_x^2 e + xi_y (v_r' - v_r)) / xi^2; the energy per column, sum over its bonds of
// (c w xi s^2 / 2) V^2, is a quadratic form in (e, v), minimised exactly over v.
double strip_modulus(const StripModel &sm)
{
  const int n = sm.rows;
  const double cut = sm.delta + 0.5 * sm.dx;
  const int kmax = (int) std::ceil(cut / sm.dx) + 1;
  // quadratic form in (e, v_0..v_{n-1}): Pi = 1/2 q^T Q q with q = (e, v)
  const int nq = n + 1;
  std::vector<double> Q(nq * nq, 0.0);
  for (int r = 0; r < n; r++)
    for (int k = -kmax; k <= kmax; k++)
      for (int d = -(sm.periodic ? kmax : n); d <= (sm.periodic ? kmax : n); d++) {
        const int rp = r + d;
        if (!sm.periodic && (rp < 0 || rp >= n)) continue;
        if (k == 0 && d == 0) continue;
        const double xx = k * sm.dx, yy = d * sm.dx, xi = std::sqrt(xx * xx + yy * yy);
        const double w = hhb_fraction(xi, sm.delta, sm.dx);
        if (w <= 0.0) continue;
        // each bond is met from both ends: half of c w xi / 2 per visit; V^2 divided out
        const double kappa = 0.5 * sm.c0 * w * xi / 2.0;
        // s = a e + b (v_rp - v_r)
        const double a = xx * xx / (xi * xi), b = yy / (xi * xi);
        std::vector<double> g(nq, 0.0);
        g[0] = a;
        if (!sm.periodic) {
          g[1 + rp] += b;
          g[1 + r] -= b;
        }
        for (int p = 0; p < nq; p++)
          for (int q = 0; q < nq; q++) Q[p * nq + q] += 2.0 * kappa * g[p] * g[q];
      }
  // minimise over v with v_0 = 0 (a rigid lateral shift costs nothing):
  // Pi_min / e^2 = 1/2 (Q_ee - Q_ev Q_vv^-1 Q_ve)
  double qee = Q[0];
  if (!sm.periodic && n > 1) {
    const int m = n - 1;    // unknowns v_1..v_{n-1}
    std::vector<double> K(m * m), rhs(m);
    for (int p = 0; p < m; p++) {
      rhs[p] = Q[(2 + p) * nq + 0];
      for (int q = 0; q < m; q++) K[p * m + q] = Q[(2 + p) * nq + (2 + q)];
    }
    // Gaussian elimination with partial pivoting
    std::vector<double> sol = rhs;
    for (int c = 0; c < m; c++) {
      int piv = c;
      for (int r = c + 1; r < m; r++)
        if (std::fabs(K[r * m + c]) > std::fabs(K[piv * m + c])) piv = r;
      for (int q = 0; q < m; q++) std::swap(K[c * m + q], K[piv * m + q]);
      std::swap(sol[c], sol[piv]);
      for (int r = c + 1; r < m; r++) {
        const double f = K[r * m + c] / K[c * m + c];
        for (int q = c; q < m; q++) K[r * m + q] -= f * K[c * m + q];
        sol[r] -= f * sol[c];
      }
    }
    for (int c = m - 1; c >= 0; c--) {
      for (int q = c + 1; q < m; q++) sol[c] -= K[c * m + q] * sol[q];
      sol[c] /= K[c * m + c];
    }
    for (int p = 0; p < m; p++) qee -= rhs[p] * sol[p];
  }
  // energy per column = 1/2 qee e^2 V^2 over the column's volume n V: M = qee V / n
  const double V = sm.dx * sm.dx;    // per unit thickness (h cancels against c0 ~ 1/h)
  return qee * V / n;
}

struct WaveRun {
  double speed;      // measured from the two stations
  double plateau;    // station 2 velocity / v0 after the front
};

// the front's half-height arrival time at a station, linearly interpolated between steps;
// -1 if it never arrives
double arrival(const std::vector<double> &v, double level, double dt)
{
  for (size_t k = 1; k < v.size(); k++)
    if (v[k] >= level && v[k - 1] < level)
      return dt * ((k - 1) + (level - v[k - 1]) / (v[k] - v[k - 1]));
  return -1.0;
}

WaveRun wave_run(LAMMPS *lmp, const StripModel &sm, int columns, int station1, int station2,
                 double E, double rho, double ramp_time, double dt, int steps)
{
  const double v0 = 0.1;    // m/s: strain v0/c ~ 2e-5, far below any s0 (G0 is huge anyway)
  std::string cmds = "units si\ndimension 2\natom_style peri\natom_modify map array\n";
  cmds += sm.periodic ? "boundary s p p\n" : "boundary s s p\n";
  cmds += format("lattice sq %.17g origin 0.5 0.5 0\n", sm.dx);
  cmds += format("region box block 0 %g 0 %g -0.5 0.5\n", columns, sm.rows);
  cmds += "create_box 1 box\ncreate_atoms 1 box\n";
  cmds += format("set group all volume %.17g\nset group all density %.17g\n", sm.dx * sm.dx, rho);
  cmds += "pair_style pd/bond kernel constant volume hhb\n";
  cmds += format("pair_coeff * * %.17g 1.0e12 %.17g\n", E, sm.delta);
  // piston: the first 4 columns (deeper than horizon + dx/2 = 3.5 dx) moved at the ramp velocity
  cmds += format("region piston block INF %.17g INF INF INF INF units box\n", 4.0 * sm.dx);
  cmds += format("region s1 block %.17g %.17g INF INF INF INF units box\n", station1 * sm.dx,
                 (station1 + 1) * sm.dx);
  cmds += format("region s2 block %.17g %.17g INF INF INF INF units box\n", station2 * sm.dx,
                 (station2 + 1) * sm.dx);
  cmds += "group piston region piston\ngroup rest subtract all piston\n";
  cmds += "group s1 region s1\ngroup s2 region s2\n";
  // smooth ramp 0 -> v0 over ramp_time (half cosine), then constant
  cmds +=
      format("variable vp equal %.17g*(0.5*(1-cos(PI*time/%.17g))*(time<%.17g)+(time>=%.17g))\n",
             v0, ramp_time, ramp_time, ramp_time);
  cmds += "fix drive piston move variable NULL NULL NULL v_vp NULL NULL\n";
  cmds += "fix nve rest nve\n";
  cmds += format("timestep %.17g\n", dt);
  cmds += "variable u1 equal vcm(s1,x)\nvariable u2 equal vcm(s2,x)\n";
  cmds += "fix rec all vector 1 v_u1 v_u2\n";
  cmds += "thermo_style custom step pe f_PD_FAMILY[2]\n";
  cmds += "run " + std::to_string(steps) + "\n";
  run(lmp, cmds);
  EXPECT_EQ(evaluate(lmp, "f_PD_FAMILY[2]"), 0.0);
  auto *rec = lmp->modify->fix[lmp->modify->find_fix("rec")];
  std::vector<double> u1, u2;
  // fix vector holds the values at steps 0 (setup), 1, ..., steps
  for (int k = 0; k < rec->size_array_rows; k++) {
    u1.push_back(rec->compute_array(k, 0));
    u2.push_back(rec->compute_array(k, 1));
  }
  const double t1 = arrival(u1, 0.5 * v0, dt), t2 = arrival(u2, 0.5 * v0, dt);
  WaveRun out;
  out.speed = (t1 > 0 && t2 > t1) ? (station2 - station1) * sm.dx / (t2 - t1) : -1.0;
  // plateau: the mean over the last tenth of the record at station 2
  double sum = 0.0;
  int cnt = 0;
  for (size_t k = u2.size() - u2.size() / 10; k < u2.size(); k++, cnt++) sum += u2[k];
  out.plateau = cnt ? sum / cnt / v0 : 0.0;
  return out;
}

}    // namespace

namespace {
const double kE = 72.0e9, kRho = 2440.0, kDx = 1.0e-3, kDelta = 3.0e-3;    // glass, m = 3
// c0 of the constant kernel, plane stress, per unit thickness (pd-reference.md table)
const double kC0 = 9.0 * kE / (kPi * kDelta * kDelta * kDelta);

// a 400-column strip, stations at 100 and 250 columns; the run lasts until the front has
// passed station 2 by 80 spacings (the last tenth of the record is then behind the front)
// and ends long before the reflection from the right end (400) is back at station 2.
// dt = 1e-7 s is half the Silling-Askari bound of this grid (about 2e-7 s).
WaveRun wave(const StripModel &sm, double ramp_spacings, double c_nominal)
{
  const double ramp = ramp_spacings * kDx / c_nominal, dt = 1.0e-7;
  const int steps = (int) (((250.0 + 80.0) * kDx / c_nominal + ramp) / dt);
  LAMMPS *lmp = pdtest::open_lammps();
  const WaveRun w = wave_run(lmp, sm, 400, 100, 250, kE, kRho, ramp, dt, steps);
  pdtest::close_lammps(lmp);
  return w;
}
}    // namespace

// Tolerances: the speed from the two arrival times is resolved to well under 0.1 % (150
// spacings = about 270 steps, interpolated); what separates the measured front from the
// long-wave limit is the dispersion of the front (PD and lattice dispersion, and the
// lateral inertia of a bar), a few tenths of a percent with a ramp of 40-80 spacings. So
// the speed must match the model's own modulus within 1 %: the candidate errors are much
// larger (a lattice C11 against the continuum, 3 %; the free-edge softening of a narrow
// bar, 7 % in speed; a wrong mass or volume convention, orders of magnitude).
TEST(WaveSpeed, PlaneWaveTravelsAtTheModelsC11)
{
  const StripModel sm{12, true, kDx, kDelta, kC0};
  const double c11 = strip_modulus(sm);
  const double nu = 1.0 / 3.0, c11_continuum = kE / (1.0 - nu * nu);
  const double expected = std::sqrt(c11 / kRho), cp = std::sqrt(c11_continuum / kRho);
  const WaveRun w = wave(sm, 40.0, cp);
  report(format("plane wave (periodic y, 12 rows): c/sqrt(C11_lattice/rho) = %.5f, "
                "C11_lattice/(E/(1-nu^2)) = %.5f, c/sqrt(E/((1-nu^2)rho)) = %.5f, plateau %.4f",
                w.speed / expected, c11 / c11_continuum, w.speed / cp, w.plateau));
  EXPECT_NEAR(w.speed / expected, 1.0, 0.01);
  // the square lattice at m = 3 is stiffer along its axes than the isotropic continuum it
  // is matched to (the isotropic W ratio is 1.020 for this case): within 5 %
  EXPECT_NEAR(c11 / c11_continuum, 1.0, 0.05);
  EXPECT_NEAR(w.speed / cp, 1.0, 0.03);
  // behind the front the nodes move with the piston (trailing dispersion ripples: 5 %)
  EXPECT_NEAR(w.plateau, 1.0, 0.05);
}

// a wide bar (16 rows, 5 horizons): uniaxial stress, nu = 1/3 forced, the bar speed of the
// continuum sqrt(E/rho). The strip modulus of the model is checked first (1 %), then the
// continuum speed within 3 %. Two model effects shift it, each about 2 % in speed: the
// square lattice is stiffer along its axes (the strip modulus tends to 1.045 E as the strip
// widens: 1.023 E at 32 rows, 1.034 E at 64, 1.039 E at 128), and the free edges soften it
// (0.868 E at 4 rows, 0.956 E at 8); at 16 rows they happen to cancel (1.0006 E).
TEST(WaveSpeed, WideBarTravelsAtTheBarSpeed)
{
  const StripModel sm{16, false, kDx, kDelta, kC0};
  const double estrip = strip_modulus(sm);
  const double expected = std::sqrt(estrip / kRho), cbar = std::sqrt(kE / kRho);
  const WaveRun w = wave(sm, 80.0, cbar);
  report(format("bar 16 rows: c/sqrt(E_strip/rho) = %.5f, E_strip/E = %.5f, c/sqrt(E/rho) = %.5f, "
                "plateau %.4f",
                w.speed / expected, estrip / kE, w.speed / cbar, w.plateau));
  EXPECT_NEAR(w.speed / expected, 1.0, 0.01);
  EXPECT_NEAR(w.speed / cbar, 1.0, 0.03);
  EXPECT_NEAR(w.plateau, 1.0, 0.05);
}

// a narrow bar (4 rows, 200 x 4 would do too but the stations need room): every node lies
// within a horizon of a free edge and misses bonds there, so the bar is markedly softer
// than the continuum. The model's strip modulus (lattice sum) predicts the speed within
// 1 %; the continuum bar speed is missed by more than 5 %, which is the PD surface effect.
TEST(WaveSpeed, NarrowBarIsSlowedByTheSurfaceEffectAsTheModelPredicts)
{
  const StripModel sm{4, false, kDx, kDelta, kC0};
  const double estrip = strip_modulus(sm);
  const double expected = std::sqrt(estrip / kRho), cbar = std::sqrt(kE / kRho);
  const WaveRun w = wave(sm, 40.0, expected);
  report(format("bar 4 rows: c/sqrt(E_strip/rho) = %.5f, E_strip/E = %.5f, c/sqrt(E/rho) = %.5f, "
                "plateau %.4f",
                w.speed / expected, estrip / kE, w.speed / cbar, w.plateau));
  EXPECT_NEAR(w.speed / expected, 1.0, 0.01);
  EXPECT_LT(w.speed / cbar, 0.95);
  EXPECT_NEAR(w.plateau, 1.0, 0.05);
}

/* ----------------------------------------------------------------------
   2. fracture energy counted bond by bond
   Every bond crossing a straight line (2D) or a plane (3D) through the bulk, stored in
   the package's family fix, carries at the critical stretch the energy
   omega0 V_i V_j with omega0 = c0 w s0^2 r0 / 2 (w: partial volume x kernel shape, as
   stored); their sum over the crack area is the discrete model's fracture energy. The
   constants c0, s0 are matched to G0 with the continuum integral, so the sum differs from
   G0 only by the quadrature error of the grid, which shrinks with m.
------------------------------------------------------------------------- */

namespace {

struct CrackCount {
  double g_ratio;    // discrete G / G0
  long crossing;     // bonds crossing the crack area (all ranks)
};

// 2D: grid of nx x nz nodes at (i + 1/2) dx, line y = nz/2 dx (between two rows), counted
// over x in [x_a, x_a + L) with L a whole number of spacings (the crossing points of the
// bonds of one lattice vector repeat with period dx along the line, so the count is exact).
// 3D: the same with a plane z = nz/2 dx over a square patch.
CrackCount crack_energy(int dim, double m, const char *kernel, double thickness)
{
  const double dx = 1.0e-3, E = 72.0e9, G0 = 3.8;
  const double delta = m * dx;
  const int pad = (int) std::ceil(m) + 2;    // nodes beyond the counted patch (> delta + dx/2)
  const int span = 10;                       // counted crack length in spacings
  const int nx = span + 2 * pad, nz = 2 * pad;
  LAMMPS *lmp = pdtest::open_lammps();
  std::string cmds = "units si\natom_style peri\natom_modify map array\n";
  double volume;
  if (dim == 2) {
    cmds += "dimension 2\nboundary s s p\n" + format("lattice sq %.17g origin 0.5 0.5 0\n", dx);
    cmds += format("region box block 0 %g 0 %g -0.5 0.5\n", nx, nz);
    volume = dx * dx * thickness;
  } else {
    cmds += "boundary s s s\n" + format("lattice sc %.17g origin 0.5 0.5 0.5\n", dx);
    cmds += format("region box block 0 %g 0 %g 0 %g\n", nx, nx, nz);
    volume = dx * dx * dx;
  }
  cmds += "create_box 1 box\ncreate_atoms 1 box\n";
  cmds += format("set group all volume %.17g\nset group all density 2440\n", volume);
  cmds += std::string("pair_style pd/bond volume hhb kernel ") + kernel;
  if (dim == 2) cmds += format(" thickness %.17g", thickness);
  cmds += "\n" + format("pair_coeff * * %.17g %.17g %.17g\n", E, G0, delta);
  cmds += "run 0\n";
  run(lmp, cmds);

  const double c0 = pair_constant(lmp, "c0"), s0 = pair_constant(lmp, "s0");
  // the constants themselves against pd-reference.md's closed forms (2D plane stress;
  // 3D with k = E / (3 (1 - 2 nu)), nu = 1/4)
  const bool conical = std::string(kernel) == "conical";
  double c0_ref, s0_ref;
  if (dim == 2) {
    c0_ref = (conical ? 36.0 : 9.0) * E / (kPi * thickness * delta * delta * delta);
    s0_ref = std::sqrt((conical ? 5.0 : 4.0) * kPi * G0 / (9.0 * E * delta));
  } else {
    const double k = E / (3.0 * (1.0 - 2.0 * 0.25));
    c0_ref = (conical ? 90.0 : 18.0) * k / (kPi * std::pow(delta, 4));
    s0_ref =
        conical ? std::sqrt(2.0 * G0 / (3.0 * k * delta)) : std::sqrt(5.0 * G0 / (9.0 * k * delta));
  }
  EXPECT_NEAR(c0 / c0_ref, 1.0, 1e-12) << kernel << " dim " << dim;
  EXPECT_NEAR(s0 / s0_ref, 1.0, 1e-12) << kernel << " dim " << dim;

  auto *fam = family_of(lmp);
  EXPECT_NE(fam, nullptr);
  const auto x0 = pdtest::reference_positions(lmp);
  const double cut = nz / 2 * dx;                        // crack line / plane height
  const double lo = pad * dx, hi = (pad + span) * dx;    // counted patch
  double energy = 0.0;
  long crossing = 0;
  if (fam) {
    auto *atom = lmp->atom;
    for (int i = 0; i < atom->nlocal; i++) {
      const auto &xi = x0.at((long) atom->tag[i]);
      for (int b = 0; b < fam->nbond[i]; b++) {
        const auto &xj = x0.at((long) fam->partner_tag(i, b));
        const int up = dim == 2 ? 1 : 2;
        if ((xi[up] - cut) * (xj[up] - cut) >= 0.0) continue;
        const double t = (cut - xi[up]) / (xj[up] - xi[up]);
        const double px = xi[0] + t * (xj[0] - xi[0]);
        if (px < lo - 1e-9 * dx || px >= hi - 1e-9 * dx) continue;
        if (dim == 3) {
          const double py = xi[1] + t * (xj[1] - xi[1]);
          if (py < lo - 1e-9 * dx || py >= hi - 1e-9 * dx) continue;
        }
        // the stored bond length is the reference distance
        const double r =
            std::sqrt((xj[0] - xi[0]) * (xj[0] - xi[0]) + (xj[1] - xi[1]) * (xj[1] - xi[1]) +
                      (xj[2] - xi[2]) * (xj[2] - xi[2]));
        EXPECT_NEAR(fam->r0(i, b), r, 1e-12 * r);
        const double omega0 = 0.5 * c0 * fam->weight(i, b) * s0 * s0 * fam->r0(i, b);
        energy += omega0 * atom->vfrac[i] * volume;
        crossing++;
      }
    }
  }
  double total = 0.0;
  long count = 0;
  MPI_Allreduce(&energy, &total, 1, MPI_DOUBLE, MPI_SUM, lmp->world);
  MPI_Allreduce(&crossing, &count, 1, MPI_LONG, MPI_SUM, lmp->world);
  pdtest::close_lammps(lmp);
  const double area = dim == 2 ? span * dx * thickness : (span * dx) * (span * dx);
  return {total / area / G0, count};
}

// independent count of the crossing bonds and their weights from the grid alone
double lattice_crack_ratio(int dim, double m, const char *kernel)
{
  const double dx = 1.0, delta = m * dx;
  const int kmax = (int) std::ceil(m + 0.5) + 1;
  // bonds crossing the line y = 0 between rows at +-1/2: per unit length, a lattice
  // vector (a, b) with b > 0 crosses it b times per spacing dx along the line
  double sum = 0.0;
  const double c0 = 1.0, s0 = 1.0;
  for (int a = -kmax; a <= kmax; a++)
    for (int b = 1; b <= kmax; b++)
      for (int c = (dim == 3 ? -kmax : 0); c <= (dim == 3 ? kmax : 0); c++) {
        const double r = std::sqrt(double(a * a + b * b + c * c));
        const double w = hhb_fraction(r, delta, dx) * kernel_shape(kernel, r / delta);
        if (w <= 0.0) continue;
        sum += b * 0.5 * c0 * w * s0 * s0 * r;    // times V^2 / (dx^(d-1)) = dx^(d+1)
      }
  // continuum G for the same c0, s0: 2D  c0 s0^2 delta^4 M3 (h = 1), 3D pi/2 c0 s0^2 delta^5 M4
  const bool conical = std::string(kernel) == "conical";
  const double m3 = conical ? 1.0 / 20.0 : 1.0 / 4.0, m4 = conical ? 1.0 / 30.0 : 1.0 / 5.0;
  const double g = dim == 2 ? c0 * s0 * s0 * std::pow(delta, 4) * m3
                            : 0.5 * kPi * c0 * s0 * s0 * std::pow(delta, 5) * m4;
  return sum / g;
}

}    // namespace

// The bond-by-bond sum must equal the lattice sum done here from the grid alone (1e-9:
// round-off), which checks the families the package stored: which bonds exist, their
// lengths and weights (HHB x kernel), and the pair's c0 and s0. Against G0, the grid's
// quadrature error of the fracture-energy integral is what remains; it shrinks with m.
// Measured (2D, line between two rows): constant 1.034 / 1.021 / 1.009 and conical
// 0.907 / 0.958 / 0.980 for m = 3 / 4 / 6; 3D m = 3: constant 1.071, conical 0.896.
// Tolerances on |G/G0 - 1|: 10 % at m = 3 (the conical kernel, which weights the
// short bonds, is off by 9 %), 5 % at m = 4, 2.5 % at m = 6; 3D m = 3: 12 %. These still
// catch real mistakes (lattice sums of the same crack): an s0 from the other kernel's
// closed form (G off by 20-25 %), peri/pmb's truncated partial volumes for the constant
// kernel (0.823 / 0.837 / 0.910 in 2D, 0.873 in 3D), full volumes (2D m = 4: 0.929; 3D
// m = 3: 1.148). The error must also decrease from m = 3 to 4 to 6 for each kernel
// (convergence of the quadrature).
TEST(FractureEnergy, BondCountMatchesG0)
{
  struct Case {
    int dim;
    double m;
    const char *kernel;
    double tol;
  };
  const Case cases[] = {{2, 3, "constant", 0.10},  {2, 4, "constant", 0.05},
                        {2, 6, "constant", 0.025}, {2, 3, "conical", 0.10},
                        {2, 4, "conical", 0.05},   {2, 6, "conical", 0.025},
                        {3, 3, "constant", 0.12},  {3, 3, "conical", 0.12}};
  double previous_error[2] = {1e30, 1e30};    // constant, conical (2D)
  for (const auto &cs : cases) {
    // thickness 2 mm: node volume dx^2 h, crack area L h; h must cancel
    const CrackCount cc = crack_energy(cs.dim, cs.m, cs.kernel, 0.002);
    const double lattice = lattice_crack_ratio(cs.dim, cs.m, cs.kernel);
    report(format("G: dim %g m %g ", cs.dim, cs.m) + cs.kernel +
           format(": G_bonds/G0 = %.5f (lattice sum %.5f), %g crossing bonds", cc.g_ratio, lattice,
                  (double) cc.crossing));
    EXPECT_GT(cc.crossing, 0);
    EXPECT_NEAR(cc.g_ratio, lattice, 1e-9) << cs.kernel << " m " << cs.m << " dim " << cs.dim;
    EXPECT_NEAR(cc.g_ratio, 1.0, cs.tol) << cs.kernel << " m " << cs.m << " dim " << cs.dim;
    if (cs.dim == 2) {
      const int k = std::string(cs.kernel) == "conical";
      const double err = std::fabs(cc.g_ratio - 1.0);
      EXPECT_LT(err, previous_error[k]) << cs.kernel << " m " << cs.m;
      previous_error[k] = err;
    }
  }
}

/* ----------------------------------------------------------------------
   3. m from 1.5 to 12 at a micrometre horizon
   delta = 5 um, E = 72 GPa: c0 = 9E/(pi h delta^3) ~ 1.6e27, s0 ~ 4e-3; a periodic grid under
   isotropic strain eps, every node a bulk node. W_PD / W_classical against the lattice sum
   of the same discrete model done here (HHB written out above, constant kernel) and
   against 1 within a tolerance per m (below).
------------------------------------------------------------------------- */

namespace {

struct BulkRun {
  double ratio;       // W_PD / W_classical from the package
  double lattice;     // the same from the lattice sum here
  double c0, s0;      // the pair's constants
  double dt_bound;    // Silling-Askari stable step of the grid
};

BulkRun bulk_micro(LAMMPS *lmp, double m, double delta)
{
  const double E = 72.0e9, G0 = 3.8, eps = 1.0e-4, rho = 2440.0;
  const double dx = delta / m;
  const int n = 2 * ((int) std::ceil(m) + 2) + 1;    // periodic length > 2 (delta + dx/2)
  std::string cmds = "units si\nboundary p p p\natom_style peri\natom_modify map array\n";
  cmds += "dimension 2\n" + format("lattice sq %.17g origin 0.5 0.5 0\n", dx);
  cmds += format("region box block 0 %g 0 %g -0.5 0.5\n", n, n);
  cmds += "create_box 1 box\ncreate_atoms 1 box\n";
  cmds += format("set group all volume %.17g\nset group all density %.17g\n", dx * dx, rho);
  cmds += "pair_style pd/bond volume hhb kernel constant\n";
  cmds += format("pair_coeff * * %.17g %.17g %.17g\n", E, G0, delta);
  // the default SI skin (1 mm) is 200 horizons here: scale it to the grid
  cmds += format("neighbor %.17g bin\n", 0.3 * dx);
  cmds += "thermo_style custom step pe f_PD_FAMILY[1] f_PD_FAMILY[2]\nrun 0\n";
  cmds += format("change_box all x scale %.17g y scale %.17g remap\n", 1.0 + eps, 1.0 + eps);
  cmds += "run 0\n";
  run(lmp, cmds);
  BulkRun out;
  const double w_classical = 1.5 * E * eps * eps;    // E/(1 - nu) eps^2, nu = 1/3
  out.ratio = evaluate(lmp, "pe") / evaluate(lmp, "count(all)") / w_classical;
  out.c0 = pair_constant(lmp, "c0");
  out.s0 = pair_constant(lmp, "s0");
  // lattice sum: W = 1/4 c eps^2 sum_j w xi V; stable step sqrt(2 rho / sum_j c w V / xi)
  const double c = 9.0 * E / (kPi * delta * delta * delta);
  const int kmax = (int) std::ceil(m + 0.5) + 1;
  double w = 0.0, stiff = 0.0;
  for (int i = -kmax; i <= kmax; i++)
    for (int j = -kmax; j <= kmax; j++) {
      if (!i && !j) continue;
      const double r = dx * std::sqrt(double(i * i + j * j));
      const double f = hhb_fraction(r, delta, dx);
      w += 0.25 * c * eps * eps * r * f * dx * dx;
      stiff += c * f * dx * dx / r;
    }
  out.lattice = w / w_classical;
  out.dt_bound = std::sqrt(2.0 * rho / stiff);
  return out;
}

}    // namespace

// Tolerances. The package's W must equal the lattice sum of the same discrete model
// (1e-9: round-off). Against the classical W: m = 3 and 4 must reproduce the published
// HHB ratios (pd-reference.md, quoted at delta = 1 mm: 1.020 and 1.013; W/W_classical does
// not depend on delta at fixed m, so a scale-dependent error would show) within 0.005, the
// quoting precision. m = 6, 8, 12: within 1 % of classical (measured 1.006, 0.999, 1.002).
// m = 1.5 and 2 are below the usual m >= 3: the grid quadrature of the horizon integral is
// coarse (measured 1.035 and 1.097); expected within 12 % of classical only, and exactly the
// lattice sum.
TEST(MicroHorizon, BulkEnergyOverWideMRange)
{
  const double delta = 5.0e-6, E = 72.0e9, G0 = 3.8;
  struct Case {
    double m, reference, tol;
  };
  const Case cases[] = {{1.5, 1.0, 0.12}, {2, 1.0, 0.12}, {3, 1.020, 0.005}, {4, 1.013, 0.005},
                        {6, 1.0, 0.01},   {8, 1.0, 0.01}, {12, 1.0, 0.01}};
  for (const auto &cs : cases) {
    LAMMPS *lmp = pdtest::open_lammps();
    const BulkRun b = bulk_micro(lmp, cs.m, delta);
    pdtest::close_lammps(lmp);
    report(format("W: m %g delta %g: W_PD/W_cl = %.5f (lattice sum %.5f), c0 = %.6g, s0 = %.6g",
                  cs.m, delta, b.ratio, b.lattice, b.c0, b.s0));
    ASSERT_TRUE(std::isfinite(b.ratio)) << "m " << cs.m;
    EXPECT_NEAR(b.ratio, b.lattice, 1e-9 * b.lattice) << "m " << cs.m;
    EXPECT_NEAR(b.ratio, cs.reference, cs.tol) << "m " << cs.m;
    // closed forms (pd-reference.md, 2D plane stress, constant, h = 1): c0 ~ 1.65e27 here
    EXPECT_NEAR(b.c0 / (9.0 * E / (kPi * delta * delta * delta)), 1.0, 1e-12);
    EXPECT_NEAR(b.s0 / std::sqrt(4.0 * kPi * G0 / (9.0 * E * delta)), 1.0, 1e-12);
  }
}

namespace {
struct Vibration {
  std::vector<double> pe_share;    // pe / E0 at 20 checkpoints
  double worst;                    // max |E - E0| / E0
  double broken, fmax;
  bool finite;
};

// a free periodic grid (m = 3, 24 x 24 nodes) vibrating from a smooth velocity field whose
// wavelengths are the box: everything scales with delta (dx = delta/3, the stable step is
// proportional to delta, the strains ~ v/c do not change), so the run in units of the
// stable step is the same at every delta
Vibration vibration(double delta)
{
  const double E = 72.0e9, G0 = 3.8, rho = 2440.0, m = 3.0, dx = delta / m;
  const int n = 24;
  LAMMPS *lmp = pdtest::open_lammps();
  std::string cmds = "units si\nboundary p p p\natom_style peri\natom_modify map array\n";
  cmds += "dimension 2\n" + format("lattice sq %.17g origin 0.5 0.5 0\n", dx);
  cmds += format("region box block 0 %g 0 %g -0.5 0.5\n", n, n);
  cmds += "create_box 1 box\ncreate_atoms 1 box\n";
  cmds += format("set group all volume %.17g\nset group all density %.17g\n", dx * dx, rho);
  cmds += "pair_style pd/bond volume hhb kernel constant\n";
  cmds += format("pair_coeff * * %.17g %.17g %.17g\n", E, G0, delta);
  cmds += format("neighbor %.17g bin\n", 0.3 * dx);
  // Silling-Askari bound of the grid, by the lattice sum of sum_j c w V / xi
  const double c = 9.0 * E / (kPi * delta * delta * delta);
  double stiff = 0.0;
  for (int i = -5; i <= 5; i++)
    for (int j = -5; j <= 5; j++) {
      if (!i && !j) continue;
      const double r = dx * std::sqrt(double(i * i + j * j));
      stiff += c * hhb_fraction(r, delta, dx) * dx * dx / r;
    }
  cmds += format("timestep %.17g\n", 0.3 * std::sqrt(2.0 * rho / stiff));
  cmds += R"(variable vx atom 0.4*sin(2*PI*y/ly)+0.3*sin(2*PI*x/lx)
variable vy atom 0.2*cos(2*PI*x/lx)+0.1*sin(2*PI*(x/lx+y/ly))
velocity all set v_vx v_vy 0 units box
fix nve all nve
thermo_style custom step pe ke etotal f_PD_FAMILY[2]
thermo_modify norm no
run 0
)";
  run(lmp, cmds);
  Vibration out;
  out.finite = true;
  const double e0 = evaluate(lmp, "etotal");
  out.worst = 0.0;
  for (int k = 0; k < 20; k++) {
    run(lmp, "run 20 post no");
    const double e = evaluate(lmp, "etotal");
    out.finite = out.finite && std::isfinite(e);
    out.worst = std::max(out.worst, std::fabs(e - e0) / e0);
    out.pe_share.push_back(evaluate(lmp, "pe") / e0);
  }
  out.broken = evaluate(lmp, "f_PD_FAMILY[2]");
  out.fmax = 0.0;
  for (const auto &kv : pdtest::forces(lmp))
    for (double f : kv.second) {
      out.finite = out.finite && std::isfinite(f);
      out.fmax = std::max(out.fmax, std::fabs(f));
    }
  pdtest::close_lammps(lmp);
  return out;
}
}    // namespace

// a free vibration at the micrometre scale: c0 ~ 1.6e27, force densities ~ 1e12, steps of
// ~1e-10 s. It must run finite, break nothing (strains ~1e-4 against s0 = 3.8e-3), keep the
// energy within what velocity Verlet allows (its energy oscillates by up to (omega dt)^2/4
// of a mode's energy: with dt = 0.3 of the stable step and the box-size waves here,
// omega dt = c k dt is 0.05 for the shear waves, 0.09 for the longitudinal one and 0.13 for
// the weak diagonal one, i.e. 0.7e-3, 2.2e-3, 4.4e-3 of each mode's energy; bound 3e-3 on
// the total, measured 1.1e-3), and, as
// the whole run scales with delta, repeat the same run at delta = 1 mm in units of its
// stable step: pe/E0 along the run within 1e-9 (measured 3e-12: round-off; a
// scale-dependent constant or a lost digit would show far above that).
TEST(MicroHorizon, FreeVibrationRunsFiniteAndScalesWithDelta)
{
  const Vibration micro = vibration(5.0e-6), milli = vibration(1.0e-3);
  double diff = 0.0, pe_max = 0.0;
  for (size_t k = 0; k < micro.pe_share.size(); k++) {
    diff = std::max(diff, std::fabs(micro.pe_share[k] - milli.pe_share[k]));
    pe_max = std::max(pe_max, micro.pe_share[k]);
  }
  report(format("micro NVE: max |dE|/E0 = %.3g (1 mm: %.3g), pe_max/E0 = %.3f, "
                "max |pe/E0(5 um) - pe/E0(1 mm)| = %.3g, max |f| = %.3g",
                micro.worst, milli.worst, pe_max, diff, micro.fmax));
  ASSERT_TRUE(micro.finite);
  EXPECT_EQ(micro.broken, 0.0);
  EXPECT_GT(pe_max, 0.05) << "kinetic and strain energy must exchange";
  EXPECT_LT(micro.worst, 3e-3);
  EXPECT_LT(diff, 1e-9);
  EXPECT_NEAR(micro.worst, milli.worst, 1e-9);
}
