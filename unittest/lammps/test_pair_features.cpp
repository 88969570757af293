/* pair pd/bond features beyond the basic bond law: the Silling-Askari stable time step
   (against a lattice sum, the glass reference, and what Verlet does just below and above
   it), the energy-method surface correction, the bonds cut by 3D pre-crack rectangles
   (against a hand count), exact partial areas (volume paac), mixing of type pairs, the
   damage-raised critical stretch, compat pmb with alpha against peri/pmb, and the ERRORs
   of the new keywords. */

#include "lmp_fixture.h"

#include "core/cell_overlap.h"
#include "core/kernel.h"
#include "core/material.h"
#include "exceptions.h"
#include "force.h"
#include "lammps.h"
#include "pair.h"
#include "update.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;
using pdtest::format;
using pdtest::hhb_fraction;
using pdtest::kPi;
using pdtest::report;

using pdtest::run;

namespace {

// plane-stress micromodulus of the constant kernel, thickness 1, written out:
// W = (1/4) int c |xi| eps^2 dA = c pi delta^3 eps^2 / 6 = E/(1 - 1/3) eps^2
double c0_plane_stress(double E, double delta)
{
  return 9.0 * E / (kPi * delta * delta * delta);
}

double **pair_array(LAMMPS *lmp, const char *name)
{
  int dim = -1;
  auto p = static_cast<double **>(lmp->force->pair->extract(name, dim));
  EXPECT_EQ(dim, 2) << name;
  return p;
}

// a 2D square grid of nx x ny nodes of spacing dx, free (s s p) or periodic (p p p)
std::string grid2d(double dx, int nx, int ny, bool periodic, int ntypes = 1)
{
  std::string s = "units si\ndimension 2\n";
  s += periodic ? "boundary p p p\n" : "boundary s s p\n";
  s += "atom_style peri\natom_modify map array\n";
  s += format("lattice sq %.17g origin 0.5 0.5 0\n", dx);
  s += format("region box block 0 %g 0 %g -0.5 0.5\n", nx, ny);
  s += format("create_box %g box\ncreate_atoms 1 box\n", ntypes);
  s += format("set group all volume %.17g\n", dx * dx);
  return s;
}

}    // namespace

/* ----------------------------------------------------------------------
   4. stable time step (Silling & Askari 2005): dt = min_i sqrt(2 rho_i / sum_j V_j c w/|xi|)
------------------------------------------------------------------------- */

// interior node of a free 2D grid, HHB, constant kernel: the stiffness sum counts every
// bond of a full family, so the interior nodes have the largest sum and set the minimum
// (edge nodes miss bonds). The sum is the same arithmetic in another order: 1e-9.
TEST(StableTimestep, EqualsLatticeSumOfInteriorNode)
{
  const double dx = 1.0e-3, E = 72.0e9, rho = 2440.0;
  for (int m : {3, 4}) {
    const double delta = m * dx;
    LAMMPS *lmp = pdtest::open_lammps();
    run(lmp,
        grid2d(dx, 4 * m + 4, 4 * m + 4, false) + format("set group all density %.17g\n", rho) +
            format("pair_style pd/bond\npair_coeff * * %.17g 3.8 %.17g\n", E, delta) + "run 0\n");
    const double dt = evaluate(lmp, "f_PD_FAMILY[3]");
    int dim = -1;
    const double *extracted =
        static_cast<const double *>(lmp->force->pair->extract("dt_stable", dim));
    ASSERT_NE(extracted, nullptr);
    EXPECT_EQ(dim, 0);
    EXPECT_EQ(*extracted, dt);
    pdtest::close_lammps(lmp);

    const double c = c0_plane_stress(E, delta);
    double sum = 0.0;
    for (int i = -m - 1; i <= m + 1; i++)
      for (int j = -m - 1; j <= m + 1; j++) {
        if (!i && !j) continue;
        const double r = dx * std::sqrt(double(i * i + j * j));
        sum += dx * dx * c * hhb_fraction(r, delta, dx) / r;
      }
    const double expected = std::sqrt(2.0 * rho / sum);
    report(format("stable dt m=%g: %.10g s (lattice sum %.10g s)", m, dt, expected));
    EXPECT_NEAR(dt, expected, 1e-9 * expected) << "m=" << m;
  }
}

// the glass benchmark (E 72 GPa, rho 2440, delta 1 mm, m = 4, HHB, constant kernel):
// reference 6.7-6.9e-8 s, the lattice sum of this discretisation gives 6.68e-8 s
TEST(StableTimestep, GlassReferenceRange)
{
  const double dx = 0.25e-3;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, grid2d(dx, 20, 20, false) +
               "set group all density 2440\npair_style pd/bond volume hhb kernel constant\n"
               "pair_coeff * * 72.0e9 3.8 0.001\nrun 0\n");
  const double dt = evaluate(lmp, "f_PD_FAMILY[3]");
  pdtest::close_lammps(lmp);
  report(format("glass stable dt: %.6g s", dt));
  EXPECT_GT(dt, 6.6e-8);
  EXPECT_LT(dt, 6.9e-8);
}

namespace {
// a free elastic plate (bonds never break: fix pd/nofail) vibrating from a smooth velocity
// field plus a small node-to-node (checkerboard) displacement that seeds the highest mode
const char *kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0
region plate block 0 30 0 16 -0.5 0.5
create_box 1 plate
create_atoms 1 region plate
set group all volume 1.0e-6
set group all density 2440
pair_style pd/bond
pair_coeff * * 72.0e9 1.0e6 0.003
fix keep all pd/nofail
variable vx atom 0.5*sin(PI*x/0.03)*cos(PI*y/0.016)
variable vy atom 0.3*cos(PI*x/0.03)
velocity all set v_vx v_vy 0 units box
variable cb atom 1.0e-9*cos(PI*(x+y)/0.001)
displace_atoms all move v_cb v_cb 0 units box
fix nve all nve
thermo_style custom step pe ke etotal f_PD_FAMILY[2] f_PD_FAMILY[3]
thermo_modify norm no
run 0
)";
}    // namespace

// 0.9 of the bound: Verlet is stable and its energy error stays bounded (no growth);
// tolerance: see the measured value in the report
TEST(StableTimestep, BelowBoundConservesEnergy)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kPlate);
  const double bound = evaluate(lmp, "f_PD_FAMILY[3]");
  ASSERT_GT(bound, 0.0);
  run(lmp, format("timestep %.17g\nrun 0", 0.9 * bound));
  const double e0 = evaluate(lmp, "etotal");
  double worst = 0.0;
  for (int k = 0; k < 20; k++) {
    run(lmp, "run 100 post no");
    worst = std::max(worst, std::fabs(evaluate(lmp, "etotal") - e0));
  }
  EXPECT_EQ(evaluate(lmp, "f_PD_FAMILY[2]"), 0.0);
  pdtest::close_lammps(lmp);
  report(format("0.9 x bound %.6g s: max |E - E0|/E0 over 2000 steps = %.3g", 0.9 * bound,
                worst / e0));
  EXPECT_LT(worst / e0, 2e-2);
}

// Above the bound. The Silling-Askari bound is conservative: with this plate Verlet is
// still stable at 1.5 x the bound (measured: |E - E0|/E0 ~ 1.4e-2 after 3000 steps) and
// unstable at 1.7 x. At 2 x the highest mode grows ~16x per step (its energy ~250x), so the
// run's energy soon exceeds what was put in: the energy ledger ends the run with its ERROR
// (measured: at step 10, its first check), which names the step, the timestep and the
// bound. Without it the nodes fly off and the run ends with an unrelated ERROR (LAMMPS's
// sort bins, PD_FAMILY's lost partners), which fails here; so does a run that goes on for
// 50 steps (the seeded mode would have grown by 16^40 more than at step 10). The pair's
// non-finite-force ERROR is the other end it may take.
TEST(StableTimestep, TwiceTheBoundStopsWithAnError)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kPlate);
  const double bound = evaluate(lmp, "f_PD_FAMILY[3]");
  run(lmp, format("timestep %.17g", 2.0 * bound));
  std::string message;
  int steps = 0;
  for (; steps < 50 && message.empty(); steps += 10) message = error_of(lmp, "run 10 post no");
  report("2 x bound, default neighbour lists: stopped after <= " + std::to_string(steps) +
         " steps: " + message);
  pdtest::close_lammps(lmp);
  ASSERT_FALSE(message.empty()) << "an unstable run went on for 50 steps";
  const std::string ledger = "ERROR: Pair style pd/bond: the run is unstable at step ";
  const std::string pair = "ERROR: Pair style pd/bond: non-finite force on atom ";
  const bool by_ledger = message.compare(0, ledger.size(), ledger) == 0;
  EXPECT_TRUE(by_ledger || message.compare(0, pair.size(), pair) == 0) << message;
  if (by_ledger) {
    // the step of the message lies within the steps run (the ERROR ends the run there)
    const long step = std::stol(message.substr(ledger.size()));
    EXPECT_GT(step, 0) << message;
    EXPECT_LE(step, steps) << message;
  }
  // both name the time step and the bound of this run
  EXPECT_NE(message.find(format("(timestep %.6g, stable bound %.6g)", 2.0 * bound, bound)),
            std::string::npos)
      << message;
}

// the same run without reneighbouring (nodes are never re-sorted, nothing but the bond loop
// sees the coordinates): the positions overflow and the bond loop's own check ends the run
// with pd/bond's ERROR on all ranks together (error->all, so LAMMPSException, not the
// abort of a single rank), naming the instability
TEST(StableTimestep, NonFiniteForceEndsTheRunWithPairError)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, kPlate);
  const double bound = evaluate(lmp, "f_PD_FAMILY[3]");
  // the energy ledger would stop the run first: its WARNING instead, so that the run goes
  // on to the non-finite forces
  run(lmp, format("pair_style pd/bond unstable warn\npair_coeff * * 72.0e9 1.0e6 0.003\n"
                  "timestep %.17g\nneigh_modify delay 0 every 100000 check no\n"
                  "atom_modify sort 0 0.0",
                  2.0 * bound));
  std::string message;
  bool collective = false;
  // one run: a setup would re-sort and re-wrap the nodes
  try {
    run(lmp, "run 1000 post no");
  } catch (LAMMPS_NS::LAMMPSAbortException &e) {
    message = e.what();
  } catch (LAMMPS_NS::LAMMPSException &e) {
    collective = true;
    message = e.what();
  }
  const int steps = (int) lmp->update->ntimestep;
  report("2 x bound, no reneighbouring: stopped at step " + std::to_string(steps) + ": " + message);
  EXPECT_TRUE(collective);
  EXPECT_NE(message.find("non-finite force"), std::string::npos) << message;
  EXPECT_NE(message.find("unstable"), std::string::npos) << message;
  pdtest::close_lammps(lmp);
}

/* ----------------------------------------------------------------------
   2. surface correction (energy method): free plate under isotropic strain
------------------------------------------------------------------------- */

namespace {
struct PlateEnergy {
  double bulk = 0.0;                // W_i / W_classical, mean over the deep interior
  double bulk_spread = 0.0;         // max |W_i / W_classical - bulk| over it
  double min = 1e300, max = 0.0;    // over all nodes
  double corner = 0.0, edge_mid = 0.0;
  std::map<std::pair<int, int>, double> ratio;    // by grid index (ix, iy)
};

// strain energy density per node (compute pe/atom) over the classical value, for a free
// n x n plate under isotropic strain eps about its centre; families built unstrained
PlateEnergy plate_energy(const char *surface, int m, int n)
{
  const double dx = 1.0e-3, E = 72.0e9, eps = 1.0e-4, delta = m * dx;
  LAMMPS *lmp = pdtest::open_lammps();
  const double centre = 0.5 * n * dx;
  run(lmp, grid2d(dx, n, n, false) + "set group all density 2440\n" +
               "pair_style pd/bond surface " + surface + "\n" +
               format("pair_coeff * * %.17g 3.8 %.17g\n", E, delta) +
               "compute w all pe/atom\nthermo_style custom step pe\nrun 0\n" +
               format("variable ux atom %.17g*(x-%.17g)\nvariable uy atom %.17g*(y-%.17g)\n", eps,
                      centre, eps, centre) +
               "displace_atoms all move v_ux v_uy 0 units box\nrun 0\n");
  const auto w = pdtest::per_atom_compute(lmp, "w");
  const auto x0 = pdtest::reference_positions(lmp);
  pdtest::close_lammps(lmp);
  const double wc = pdfrac::classical_isotropic_energy(pdfrac::Model::PlaneStress, E, eps);
  // deep interior: every node of the family (reach delta + dx/2) has a full family itself
  const double deep = 2.0 * (delta + 0.5 * dx) + 0.5 * dx;
  PlateEnergy out;
  double sum = 0.0;
  int count = 0;
  std::vector<double> deep_ratios;
  for (const auto &kv : x0) {
    const double ratio = w.at(kv.first) / wc;
    const double ex = std::min(kv.second[0], n * dx - kv.second[0]);    // dx/2 at the edge
    const double ey = std::min(kv.second[1], n * dx - kv.second[1]);
    out.min = std::min(out.min, ratio);
    out.max = std::max(out.max, ratio);
    if (ex < dx && ey < dx) out.corner = ratio;
    const int ix = (int) std::floor(kv.second[0] / dx), iy = (int) std::floor(kv.second[1] / dx);
    out.ratio[{ix, iy}] = ratio;
    if (iy == 0 && ix == n / 2) out.edge_mid = ratio;
    if (ex > deep && ey > deep) {
      sum += ratio;
      count++;
      deep_ratios.push_back(ratio);
    }
  }
  EXPECT_GT(count, 0) << "the plate has no deep interior";
  out.bulk = sum / count;
  for (double r : deep_ratios) out.bulk_spread = std::max(out.bulk_spread, std::fabs(r - out.bulk));
  return out;
}
}    // namespace

namespace {
// the corrected energies node by node, from the plate's lattice done here: HHB weights,
// m_i = sum_j c w |xi| V_j, continuum m_ref = 2 pi c delta^3 / 3, bond factor the mean of
// m_ref/m_i and m_ref/m_j, W_i = eps^2/4 sum_j c w f_ij |xi| V_j
std::map<std::pair<int, int>, double> corrected_plate_lattice(int m, int n)
{
  const double dx = 1.0, delta = m * dx, E = 1.0, c = c0_plane_stress(E, delta);
  const int reach = m + 1;
  auto stiffness = [&](int a, int b) {
    const double r = dx * std::sqrt(double(a * a + b * b));
    return c * hhb_fraction(r, delta, dx) * r * dx * dx;
  };
  std::vector<double> mi(n * n, 0.0);
  for (int ix = 0; ix < n; ix++)
    for (int iy = 0; iy < n; iy++)
      for (int jx = std::max(0, ix - reach); jx <= std::min(n - 1, ix + reach); jx++)
        for (int jy = std::max(0, iy - reach); jy <= std::min(n - 1, iy + reach); jy++)
          if (jx != ix || jy != iy) mi[ix * n + iy] += stiffness(jx - ix, jy - iy);
  const double mref = 2.0 * kPi * c * delta * delta * delta / 3.0;
  const double wc = pdfrac::classical_isotropic_energy(pdfrac::Model::PlaneStress, E, 1.0);
  std::map<std::pair<int, int>, double> out;
  for (int ix = 0; ix < n; ix++)
    for (int iy = 0; iy < n; iy++) {
      double w = 0.0;
      const double fi = mref / mi[ix * n + iy];
      for (int jx = std::max(0, ix - reach); jx <= std::min(n - 1, ix + reach); jx++)
        for (int jy = std::max(0, iy - reach); jy <= std::min(n - 1, iy + reach); jy++)
          if (jx != ix || jy != iy)
            w += 0.25 * stiffness(jx - ix, jy - iy) * 0.5 * (fi + mref / mi[jx * n + jy]);
      out[{ix, iy}] = w / wc;
    }
  return out;
}
}    // namespace

// W_i / W_classical under isotropic strain of a free 24 x 24 plate, m = 3, HHB
// (measured: uncorrected corner 0.335, mid-edge 0.590, bulk 1.0201; corrected min 0.772 at
// the corner, mid-edge 0.881, max 1.154 one horizon in, where a full family meets stiffened
// edge bonds; the mean-of-factors rule does not make boundary nodes exact)
TEST(SurfaceCorrection, EnergyMethodEvensOutTheSkinEffect)
{
  const int m = 3, n = 24;
  const PlateEnergy plain = plate_energy("none", m, n);
  const PlateEnergy fixed = plate_energy("energy", m, n);
  report(format("surface none  : bulk %.6f corner %.4f edge %.4f min %.4f max %.4f", plain.bulk,
                plain.corner, plain.edge_mid, plain.min, plain.max));
  report(format("surface energy: bulk %.12f corner %.4f edge %.4f min %.4f max %.4f", fixed.bulk,
                fixed.corner, fixed.edge_mid, fixed.min, fixed.max));
  // uncorrected: the bulk has the discretisation error of HHB at m = 3 (1.020, pd-reference
  // section 1) and the free edges are soft
  EXPECT_NEAR(plain.bulk, 1.020, 0.005);
  EXPECT_LT(plain.bulk_spread, 1e-9);
  EXPECT_GT(plain.edge_mid, 0.5);
  EXPECT_LT(plain.edge_mid, 0.7);
  EXPECT_LT(plain.corner, 0.4);
  // corrected: m_ref is the continuum value, so a node whose whole family is bulk gets
  // W = W_classical up to round-off (1e-9), also removing the bulk discretisation error
  EXPECT_NEAR(fixed.bulk, 1.0, 1e-9);
  EXPECT_LT(fixed.bulk_spread, 1e-9);
  // boundary nodes: much closer to 1 than without, within the measured band + 0.02
  EXPECT_GT(fixed.min, 0.75);
  EXPECT_LT(fixed.max, 1.175);
  EXPECT_GT(fixed.edge_mid, 0.85);
  EXPECT_LT(std::max(1.0 - fixed.min, fixed.max - 1.0), 0.5 * (1.0 - plain.min));
  // and node by node as the lattice done here (same sums in another order: 1e-9)
  const auto lattice = corrected_plate_lattice(m, n);
  ASSERT_EQ(fixed.ratio.size(), lattice.size());
  double worst = 0.0;
  for (const auto &kv : lattice)
    worst = std::max(worst, std::fabs(fixed.ratio.at(kv.first) - kv.second));
  report(format("surface energy vs lattice: max |difference| %.3g", worst));
  EXPECT_LT(worst, 1e-9);
}

/* ----------------------------------------------------------------------
   3D pre-crack rectangles (fix pd/precrack rect): exactly the bonds whose segment crosses
   the rectangle are broken, counted by hand from the lattice
------------------------------------------------------------------------- */

namespace {
struct Rect3 {
  double o[3], a[3], b[3];    // origin and two perpendicular edges (distance units)
};

// bonds of a free n^3 simple cubic block (spacing dx, HHB: |xi| < delta + dx/2) whose
// segment crosses one of the rectangles (all bonds if none): the nodes on strictly
// opposite sides of its plane, and the crossing point within both edges (perpendicular
// edges: u = w.a/|a|^2, v = w.b/|b|^2)
long hand_count_cut_bonds(int n, double dx, double delta, const std::vector<Rect3> &rects)
{
  auto dot = [](const double *u, const double *v) {
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  };
  const int reach = (int) std::ceil(delta / dx + 0.5);
  long count = 0;
  for (int i = 0; i < n * n * n; i++) {
    const double p[3] = {(i / (n * n) + 0.5) * dx, (i / n % n + 0.5) * dx, (i % n + 0.5) * dx};
    for (int di = -reach; di <= reach; di++)
      for (int dj = -reach; dj <= reach; dj++)
        for (int dk = -reach; dk <= reach; dk++) {
          const double q[3] = {p[0] + di * dx, p[1] + dj * dx, p[2] + dk * dx};
          // each pair once, inside the block, within the horizon
          if (std::make_tuple(di, dj, dk) <= std::make_tuple(0, 0, 0)) continue;
          bool in = true;
          for (double c : q) in = in && c > 0.0 && c < n * dx;
          if (!in || std::sqrt(double(di * di + dj * dj + dk * dk)) * dx >= delta + 0.5 * dx)
            continue;
          bool cut = rects.empty();    // no rectangle: count every bond
          for (const auto &r : rects) {
            const double nrm[3] = {r.a[1] * r.b[2] - r.a[2] * r.b[1],
                                   r.a[2] * r.b[0] - r.a[0] * r.b[2],
                                   r.a[0] * r.b[1] - r.a[1] * r.b[0]};
            const double po[3] = {p[0] - r.o[0], p[1] - r.o[1], p[2] - r.o[2]};
            const double qo[3] = {q[0] - r.o[0], q[1] - r.o[1], q[2] - r.o[2]};
            const double sp = dot(nrm, po), sq = dot(nrm, qo);
            if (!(sp * sq < 0.0)) continue;
            const double t = sp / (sp - sq);
            const double w[3] = {po[0] + t * (qo[0] - po[0]), po[1] + t * (qo[1] - po[1]),
                                 po[2] + t * (qo[2] - po[2])};
            const double u = dot(w, r.a) / dot(r.a, r.a), v = dot(w, r.b) / dot(r.b, r.b);
            if (u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0) cut = true;
          }
          if (cut) count++;
        }
  }
  return count;
}

std::string rect_args(const Rect3 &r)
{
  return format(" rect %.17g %.17g %.17g", r.o[0], r.o[1], r.o[2]) +
         format(" %.17g %.17g %.17g", r.a[0], r.a[1], r.a[2]) +
         format(" %.17g %.17g %.17g", r.b[0], r.b[1], r.b[2]);
}
}    // namespace

// a 10^3 block, m = 3: a rectangle in the plane x = 4 dx (between node planes) covering
// part of the cross-section, with edges off the node lines; a tilted one (normal at 30
// degrees to x, edges not along the axes); both together (a bond cut by both counts once).
// The counts are exact integers: every bond crossing a rectangle is broken, no other
TEST(Precrack3D, RectanglesBreakExactlyTheBondsThatCrossThem)
{
  const int n = 10;
  const double dx = 1.0e-3, delta = 3.0e-3;
  const double th = 30.0 * kPi / 180.0;
  const Rect3 straight = {{4.0e-3, -1.0e-3, 2.3e-3}, {0.0, 6.3e-3, 0.0}, {0.0, 0.0, 5.4e-3}};
  const Rect3 tilted = {{6.2e-3, 1.1e-3, 3.7e-3},
                        {-std::sin(th) * 7.0e-3, std::cos(th) * 7.0e-3, 0.0},
                        {0.0, 0.0, 4.6e-3}};
  const std::vector<std::vector<Rect3>> cases = {{straight}, {tilted}, {straight, tilted}};
  for (const auto &rects : cases) {
    LAMMPS *lmp = pdtest::open_lammps();
    std::string fix = "fix crack all pd/precrack";
    for (const auto &r : rects) fix += rect_args(r);
    run(lmp, "units si\nboundary s s s\natom_style peri\natom_modify map array\n" +
                 format("lattice sc %.17g origin 0.5 0.5 0.5\n", dx) +
                 format("region box block 0 %g 0 %g 0 %g\n", n, n, n) +
                 "create_box 1 box\ncreate_atoms 1 box\n" +
                 format("set group all volume %.17g\nset group all density 2440\n", dx * dx * dx) +
                 "pair_style pd/bond volume hhb\n" +
                 format("pair_coeff * * 72.0e9 3.8 %.17g\n", delta) + fix + "\nrun 0\n");
    const double bonds = evaluate(lmp, "f_PD_FAMILY[1]"), broken = evaluate(lmp, "f_PD_FAMILY[2]");
    pdtest::close_lammps(lmp);
    const long expected = hand_count_cut_bonds(n, dx, delta, rects);
    const long all = hand_count_cut_bonds(n, dx, delta, {});
    report(format("3D pre-crack, %g rectangle(s): %g of %g bonds broken, hand count %g of %g",
                  rects.size(), broken, bonds, expected, all));
    EXPECT_EQ(bonds, (double) all) << "the hand count must see the same bonds";
    EXPECT_GT(expected, 100);
    EXPECT_EQ(broken, (double) expected);
  }
}

/* ----------------------------------------------------------------------
   1. volume paac: exact disc/cell overlap (Seleson 2014), 2D only
------------------------------------------------------------------------- */

namespace {
// W / W_classical per node of a periodic 2D grid under isotropic strain
double periodic_bulk_ratio(const char *rule, int m)
{
  const double dx = 1.0e-3, E = 72.0e9, eps = 1.0e-4, delta = m * dx;
  const int n = 2 * (m + 2) + 1;    // periodic length > 2 (delta + dx/sqrt 2)
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, grid2d(dx, n, n, true) + "set group all density 2440\n" + "pair_style pd/bond volume " +
               rule + "\n" + format("pair_coeff * * %.17g 3.8 %.17g\n", E, delta) +
               "thermo_style custom step pe\nrun 0\n" +
               format("change_box all x scale %.17g y scale %.17g remap\nrun 0\n", 1.0 + eps,
                      1.0 + eps));
  const double w = evaluate(lmp, "pe") / evaluate(lmp, "count(all)");
  pdtest::close_lammps(lmp);
  return w / pdfrac::classical_isotropic_energy(pdfrac::Model::PlaneStress, E, eps);
}
}    // namespace

// the package against a lattice sum with paac_fraction done here (1e-9: same terms, other
// order; thermo pe sums the nodes' energy densities W_i, so pe/N = W);
// PA-AC is closer to classical than full volumes (1.041 at m = 3, 0.962 at m = 4)
TEST(VolumePAAC, BulkEnergyMatchesLatticeSumAndIsCloserToClassicalThanFull)
{
  for (int m : {3, 4}) {
    const double ratio = periodic_bulk_ratio("paac", m);
    const double full = periodic_bulk_ratio("full", m);
    const double dx = 1.0, delta = m * dx, c = c0_plane_stress(1.0, delta);
    double w = 0.0;
    for (int i = -m - 2; i <= m + 2; i++)
      for (int j = -m - 2; j <= m + 2; j++) {
        if (!i && !j) continue;
        const double r = dx * std::sqrt(double(i * i + j * j));
        w += 0.25 * c * r * pdfrac::paac_fraction(i * dx, j * dx, dx, delta) * dx * dx;
      }
    const double lattice =
        w / pdfrac::classical_isotropic_energy(pdfrac::Model::PlaneStress, 1.0, 1.0);
    report(
        format("paac m=%g: W/W_classical %.6f (lattice %.6f), full %.6f", m, ratio, lattice, full));
    EXPECT_NEAR(ratio, lattice, 1e-9) << "m=" << m;
    EXPECT_LT(std::fabs(ratio - 1.0), std::fabs(full - 1.0)) << "m=" << m;
    EXPECT_NEAR(ratio, 1.0, 0.02) << "m=" << m;
  }
}

TEST(VolumePAAC, RejectedIn3D)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg = error_of(lmp, "units si\ndimension 3\nboundary p p p\natom_style peri\n"
                                        "pair_style pd/bond volume paac\n");
  pdtest::close_lammps(lmp);
  EXPECT_NE(msg.find("volume paac is for 2D"), std::string::npos) << msg;
}

/* ----------------------------------------------------------------------
   3. mixing of type pairs without their own pair_coeff
------------------------------------------------------------------------- */

namespace {
// two types on a small free grid (left half type 1, right half type 2)
std::string two_types(const std::string &coeffs)
{
  return grid2d(1.0e-3, 12, 6, false, 2) +
         "region right block 6 INF INF INF INF INF\ngroup right region right\n"
         "set group right type 2\nset group all density 2440\npair_style pd/bond\n" +
         coeffs + "run 0\n";
}
}    // namespace

// engineering inputs: springs in series (harmonic means of E and G0), mean horizon, then
// the bond constants of those; exact up to the last bits of pow/sqrt (1e-13)
TEST(Mixing, EngineeringInputsMixAsHarmonicMeans)
{
  const double E1 = 72.0e9, G1 = 3.8, d1 = 3.0e-3, E2 = 200.0e9, G2 = 20.0, d2 = 4.0e-3;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, two_types(format("pair_coeff 1 1 %.17g %.17g %.17g\npair_coeff 2 2 %.17g %.17g %.17g\n",
                            E1, G1, d1, E2, G2, d2)));
  double **c0 = pair_array(lmp, "c0");
  double **s0 = pair_array(lmp, "s0");
  double **delta = pair_array(lmp, "delta");
  const auto &k = *pdfrac::find_kernel("constant");
  const auto b1 = pdfrac::bond_constants(pdfrac::Model::PlaneStress, k, E1, G1, d1, 1.0);
  const auto b12 = pdfrac::bond_constants(pdfrac::Model::PlaneStress, k, 2 * E1 * E2 / (E1 + E2),
                                          2 * G1 * G2 / (G1 + G2), 0.5 * (d1 + d2), 1.0);
  EXPECT_NEAR(c0[1][1], b1.c0, 1e-13 * b1.c0);
  EXPECT_NEAR(c0[1][2], b12.c0, 1e-13 * b12.c0);
  EXPECT_NEAR(s0[1][2], b12.s0, 1e-13 * b12.s0);
  EXPECT_EQ(c0[2][1], c0[1][2]);
  EXPECT_EQ(s0[2][1], s0[1][2]);
  EXPECT_DOUBLE_EQ(delta[1][2], 0.5 * (d1 + d2));
  pdtest::close_lammps(lmp);
}

// raw inputs: harmonic mean of c, geometric mean of s0, mean delta
TEST(Mixing, RawInputsMixAsHarmonicCAndGeometricS0)
{
  const double c1 = 1.0e18, s1 = 1.0e-3, d1 = 3.0e-3, c2 = 4.0e18, s2 = 4.0e-3, d2 = 2.0e-3;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, two_types(format("pair_coeff 1 1 raw %.17g %.17g %.17g\n"
                            "pair_coeff 2 2 raw %.17g %.17g %.17g\n",
                            c1, d1, s1, c2, d2, s2)));
  double **c0 = pair_array(lmp, "c0");
  double **s0 = pair_array(lmp, "s0");
  double **delta = pair_array(lmp, "delta");
  EXPECT_DOUBLE_EQ(c0[1][2], 2.0 * c1 * c2 / (c1 + c2));    // 1.6e18
  EXPECT_DOUBLE_EQ(s0[1][2], 2.0e-3);
  EXPECT_DOUBLE_EQ(delta[1][2], 2.5e-3);
  EXPECT_EQ(c0[2][1], c0[1][2]);
  pdtest::close_lammps(lmp);
}

// an explicit 1 2 pair_coeff is kept, not mixed
TEST(Mixing, ExplicitCrossCoefficientWins)
{
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, two_types("pair_coeff 1 1 raw 1.0e18 3.0e-3 1.0e-3\npair_coeff 2 2 raw 4.0e18 3.0e-3 "
                     "4.0e-3\npair_coeff 1 2 raw 7.0e18 3.0e-3 5.0e-3\n"));
  EXPECT_EQ(pair_array(lmp, "c0")[1][2], 7.0e18);
  EXPECT_EQ(pair_array(lmp, "s0")[2][1], 5.0e-3);
  pdtest::close_lammps(lmp);
}

// without pair_coeff 2 2 nothing can be mixed: an ERROR (LAMMPS's own check of the
// diagonal in Pair::init comes before pd/bond's mixing message)
TEST(Mixing, MissingDiagonalCoefficientIsAnError)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg = error_of(lmp, two_types("pair_coeff 1 1 72.0e9 3.8 3.0e-3\n"));
  pdtest::close_lammps(lmp);
  report("missing pair_coeff 2 2: " + msg);
  EXPECT_NE(msg.find("no pair_coeff for types 2 2"), std::string::npos) << msg;
}

/* ----------------------------------------------------------------------
   6. damage-raised critical stretch: s0_eff = s0 (1 + beta max(0, phi - phi_c))
------------------------------------------------------------------------- */

namespace {
// A (id 1) at the origin, B (id 2) at +1, C (id 3) at -1 on the x axis, delta 1.5, full
// volumes, equal volumes: bonds A-B and A-C (B-C is 2 > delta apart). The pre-crack cuts
// A-C, so phi_A = 1/2, phi_B = 0, phi_C = 1; the A-B bond sees max(phi_A, phi_B) = 1/2.
// s0 = 0.01, r0 = 1: a displacement u of B is a stretch u.
const char *kThreeNodes = R"(
units si
dimension 2
boundary f f p
atom_style peri
atom_modify map array
region box block -3 3 -3 3 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 1.0 0.0 0.0 units box
create_atoms 1 single -1.0 0.0 0.0 units box
set group all volume 0.1
set group all density 1000
group b id 2
)";
const char *kThreeNodesTail = R"(
pair_coeff * * raw 1.0e4 1.5 0.01
fix crack all pd/precrack segment -0.5 -1.0 -0.5 1.0
compute bonds all pd/bonds
compute dmg all pd/damage/atom
thermo_style custom step pe c_bonds[2]
run 0
)";

// broken bonds after B is moved to a total stretch s of A-B (one run 0 per position)
std::vector<double> broken_after(const std::string &style, const std::vector<double> &stretches,
                                 double *phi_a = nullptr)
{
  LAMMPS *lmp = pdtest::open_lammps();
  // the first run 0 builds the families, the pre-crack breaks A-C, and the force computation
  // ends by storing every node's damage (phi_A = 1/2); each later force computation uses
  // the damage stored by the previous one, so one run 0 per position is enough here (the
  // A-B bond's own breaking would only show in the thresholds of the step after)
  run(lmp, std::string(kThreeNodes) + style + "\n" + kThreeNodesTail);
  if (phi_a) *phi_a = pdtest::per_atom_compute(lmp, "dmg").at(1);
  std::vector<double> out;
  double done = 0.0;
  for (double s : stretches) {
    run(lmp, format("displace_atoms b move %.17g 0 0 units box\nrun 0", s - done));
    done = s;
    out.push_back(pdtest::compute_vector(lmp, "bonds", 2));
  }
  pdtest::close_lammps(lmp);
  return out;
}
}    // namespace

TEST(DamageRaisedStretch, ThresholdRisesWithNeighbourDamage)
{
  const double s0 = 0.01;
  // beta = 2, phi_c = 0.2: s0_eff = s0 (1 + 2 (0.5 - 0.2)) = 1.6 s0 for A-B
  double phi_a = 0.0;
  const auto raised = broken_after("pair_style pd/bond volume full damage 2.0 0.2",
                                   {1.3 * s0, 1.55 * s0, 1.65 * s0}, &phi_a);
  EXPECT_DOUBLE_EQ(phi_a, 0.5);
  EXPECT_EQ(raised[0], 1.0) << "A-B must survive 1.3 s0 (only A-C is broken)";
  EXPECT_EQ(raised[1], 1.0) << "A-B must survive 1.55 s0 < 1.6 s0";
  EXPECT_EQ(raised[2], 2.0) << "A-B must break at 1.65 s0 > 1.6 s0";
  // the plain law breaks A-B at 1.3 s0
  const auto plain = broken_after("pair_style pd/bond volume full", {0.99 * s0, 1.3 * s0});
  EXPECT_EQ(plain[0], 1.0);
  EXPECT_EQ(plain[1], 2.0);
  // below phi_c nothing changes: phi_c = 0.6 > 1/2 breaks A-B at 1.3 s0 like the plain law
  const auto high_phic =
      broken_after("pair_style pd/bond volume full damage 2.0 0.6", {0.99 * s0, 1.3 * s0});
  EXPECT_EQ(high_phic[0], 1.0);
  EXPECT_EQ(high_phic[1], 2.0);
}

// the stored damage belongs to the node, not to a local index: moving the (already
// disconnected) node C from -1 to +2.9 makes the setup of the next run re-sort the local
// atoms; A-B must still see phi = 1/2 (threshold 1.6 s0) and break at 1.65 s0
TEST(DamageRaisedStretch, DamageFollowsTheNodesWhenAtomsAreSorted)
{
  const double s0 = 0.01;
  LAMMPS *lmp = pdtest::open_lammps();
  run(lmp, std::string(kThreeNodes) + "pair_style pd/bond volume full damage 2.0 0.2\n" +
               kThreeNodesTail);
  run(lmp, "group c id 3\ndisplace_atoms c move 3.9 0 0 units box\n" +
               format("displace_atoms b move %.17g 0 0 units box\nrun 0", 1.65 * s0));
  EXPECT_EQ(pdtest::compute_vector(lmp, "bonds", 2), 2.0);
  pdtest::close_lammps(lmp);
}

/* ----------------------------------------------------------------------
   5. compat pmb with alpha != 0 against peri/pmb, with bonds breaking
------------------------------------------------------------------------- */

namespace {
std::string stretched_block(const std::string &pair_lines)
{
  return R"(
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
)" + pair_lines +
         R"(
neighbor 0.0001 bin
thermo_style custom step pe press
run 0
variable ux atom 0.00001*sin(2*PI*x/lx)+0.000003*cos(2*PI*y/ly)*sin(4*PI*z/lz)
variable uy atom 0.000004*sin(2*PI*z/lz)
displace_atoms all move v_ux v_uy 0 units box
change_box all x scale 1.0005 y scale 1.0001 remap
variable vx atom 5.0*sin(2*PI*y/ly)
velocity all set v_vx 0 0 units box
fix nve all nve
timestep 1.0e-8
run 60
)";
}
// largest position and force differences of two runs of the same nodes
struct TrajectoryDifference {
  size_t nodes;
  double dx, df, fscale;
};
TrajectoryDifference trajectory_difference(LAMMPS *a, LAMMPS *b)
{
  const auto xa = pdtest::positions(a), xb = pdtest::positions(b);
  const auto fa = pdtest::forces(a), fb = pdtest::forces(b);
  TrajectoryDifference out{xa.size(), 0.0, 0.0, 0.0};
  for (const auto &kv : xa)
    for (int d = 0; d < 3; d++) {
      out.dx = std::max(out.dx, std::fabs(kv.second[d] - xb.at(kv.first)[d]));
      out.df = std::max(out.df, std::fabs(fa.at(kv.first)[d] - fb.at(kv.first)[d]));
      out.fscale = std::max(out.fscale, std::fabs(fa.at(kv.first)[d]));
    }
  return out;
}
}    // namespace

// alpha = 0.25 makes each node's critical stretch depend on its most compressed bond of the
// previous step: the same numbers through peri/pmb and pd/bond compat pmb must give the
// same trajectory (positions 1e-12 m with a spacing of 5e-4 m, forces 1e-9 relative: the
// arithmetic is the same, only the order of sums may differ)
TEST(CompatPMB, AlphaTrajectoryWithBreakingMatchesPeriPmb)
{
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  run(pmb, stretched_block("pair_style peri/pmb\npair_coeff * * 1.6863e22 0.0015001 0.0004 0.25"));
  run(pd, stretched_block(
              "pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.0004 0.25"));
  const double broken = evaluate(pd, "f_PD_FAMILY[2]");
  report(format("compat pmb alpha 0.25: %g of %g bonds broken", broken,
                evaluate(pd, "f_PD_FAMILY[1]")));
  EXPECT_GT(broken, 0.0) << "the test needs broken bonds";
  const TrajectoryDifference diff = trajectory_difference(pmb, pd);
  ASSERT_EQ(diff.nodes, 1000u);
  const double dx = diff.dx, df = diff.df, fscale = diff.fscale;
  report(format("compat pmb alpha 0.25 vs peri/pmb: max |dx| %.3g m, max |df|/max|f| %.3g", dx,
                df / fscale));
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(df / fscale, 1e-9);
  // alpha matters: the same run with alpha = 0 breaks a different number of bonds
  LAMMPS *zero = pdtest::open_lammps();
  run(zero,
      stretched_block(
          "pair_style pd/bond compat pmb\npair_coeff * * raw 1.6863e22 0.0015001 0.0004 0.0"));
  EXPECT_NE(evaluate(zero, "f_PD_FAMILY[2]"), broken);
  pdtest::close_lammps(zero);
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
}

// two types with a weak interface (the 1-2 bonds have half the s00 of the bulk): peri/pmb's
// rule changed in LAMMPS 4 Jul 2026 from min(s0_i, s0_j) of per-node values to a per-bond
// s00_ij - alpha_ij max(smin_i, smin_j), under which the weak bonds break first; compat pmb
// follows the peri/pmb of the LAMMPS it is built in (src/pdfrac_compat.h)
TEST(CompatPMB, TypeDependentCriticalStretchMatchesPeriPmb)
{
  const auto scene = [](const std::string &style, const std::string &raw, double s00_12) {
    std::string in = stretched_block(style + "\n");
    const std::string one_type = "create_box 1 box\ncreate_atoms 1 box\n";
    in.replace(in.find(one_type), one_type.size(),
               "create_box 2 box\ncreate_atoms 1 box\nregion slab block INF INF INF INF 4 5.5\n"
               "set region slab type 2\n");
    const std::string lines = "pair_coeff 1 1 " + raw + "1.6863e22 0.0015001 0.0004 0.25\n" +
                              "pair_coeff 2 2 " + raw + "1.6863e22 0.0015001 0.0004 0.25\n" +
                              "pair_coeff 1 2 " + raw + "1.6863e22 0.0015001 " +
                              format("%.17g", s00_12) + " 0.25\n";
    const std::string at = style + "\n";
    in.insert(in.find(at) + at.size(), lines);
    return in;
  };
  LAMMPS *pmb = pdtest::open_lammps();
  LAMMPS *pd = pdtest::open_lammps();
  LAMMPS *strong = pdtest::open_lammps();
  run(pmb, scene("pair_style peri/pmb", "", 0.0002));
  run(pd, scene("pair_style pd/bond compat pmb", "raw ", 0.0002));
  run(strong, scene("pair_style pd/bond compat pmb", "raw ", 0.0004));
  const double broken = evaluate(pd, "f_PD_FAMILY[2]"),
               uniform = evaluate(strong, "f_PD_FAMILY[2]");
  report(format("compat pmb, s00 of the 1-2 bonds halved: %g bonds broken (%g with one s00)",
                broken, uniform) +
         ", LAMMPS " + std::to_string(LAMMPS_VERSION_NUMBER));
  // the weak interface must matter, or the two rules could not be told apart
  EXPECT_GT(broken, uniform);
  const TrajectoryDifference diff = trajectory_difference(pmb, pd);
  ASSERT_EQ(diff.nodes, 1000u);
  const double dx = diff.dx, df = diff.df, fscale = diff.fscale;
  report(format("against peri/pmb: max |dx| %.3g m, max |df|/max|f| %.3g", dx, df / fscale));
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(df / fscale, 1e-9);
  pdtest::close_lammps(pmb);
  pdtest::close_lammps(pd);
  pdtest::close_lammps(strong);
}

/* ----------------------------------------------------------------------
   7. bad input for the new keywords: an ERROR naming the problem
------------------------------------------------------------------------- */

namespace {
std::string style_error(const std::string &style, int dim = 2)
{
  LAMMPS *lmp = pdtest::open_lammps();
  const std::string msg = error_of(lmp, "units si\ndimension " + std::to_string(dim) +
                                            "\nboundary p p p\natom_style peri\n" + style + "\n");
  pdtest::close_lammps(lmp);
  return msg;
}
}    // namespace

TEST(FeatureErrors, BadValuesOfNewKeywordsAreNamed)
{
  struct Case {
    const char *style;
    const char *expect;
    int dim;
  };
  const Case cases[] = {
      {"pair_style pd/bond contact glue", "unknown contact law 'glue'", 2},
      {"pair_style pd/bond contact", "keyword 'contact' needs a value", 2},
      {"pair_style pd/bond surface volume", "unknown surface correction 'volume'", 2},
      {"pair_style pd/bond damage", "keyword 'damage' needs", 2},
      {"pair_style pd/bond damage 2.0", "'damage' needs 2 values", 2},
      {"pair_style pd/bond damage -1.0 0.2", "damage beta must be >= 0, got -1.0", 2},
      {"pair_style pd/bond damage 2.0 1.0", "damage phi_c must be in [0,1), got 1.0", 2},
      {"pair_style pd/bond damage 2.0 -0.1", "damage phi_c must be in [0,1), got -0.1", 2},
      {"pair_style pd/bond compat pmb damage 2.0 0.2", "compat pmb has its own damage law", 3},
      {"pair_style pd/bond damage 2.0 0.2 compat pmb", "compat pmb has its own damage law", 3},
      {"pair_style pd/bond volume paac", "volume paac is for 2D grids only", 3},
  };
  for (const auto &c : cases) {
    const std::string msg = style_error(c.style, c.dim);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.style << " -> '" << msg << "'";
  }
  // the valid forms are accepted
  EXPECT_EQ(style_error("pair_style pd/bond contact none surface energy damage 2.0 0.2"), "");
  EXPECT_EQ(style_error("pair_style pd/bond damage 0.0 0.0 volume paac"), "");
}
