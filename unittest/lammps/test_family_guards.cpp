/* The bond-family builder (fix PD_FAMILY) refuses input that used to give a silently
   wrong result or a crash, with an ERROR (or a WARNING for legitimate but risky input) that
   names the cause and the offending value: 2D nodes off z = 0, a horizon changed between
   runs (rebuilt before any bond broke, an error after), a second family fix, nodes at one
   position, horizons below the node spacing and families without bonds, node volumes that
   do not fit the node distances, builds that would not fit the neighbor list or the memory,
   boxes LAMMPS's bins refuse, and pre-cracks that cut nothing. Each test asserts the message
   or the physics (bond counts, energies) of a correct build. */

#include "lmp_fixture.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;
using pdtest::format;

namespace {

// a glass plate of 20 x 20 nodes, dx = 1 mm, delta = 3 mm, thickness 1 m (6190 bonds)
const std::string kPlate = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0.0
region plate block 0 0.02 0 0.02 -0.0005 0.0005 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440.0
set group all volume 1.0e-6
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
timestep 5.0e-8
)";

// a glass block of 8 x 8 x 8 nodes, dx = 1 mm; the pair style comes from the test
const std::string kBlockGrid = R"(
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 0.001 origin 0.5 0.5 0.5
region block block 0 0.008 0 0.008 0 0.008 units box
create_box 1 block
create_atoms 1 region block
set group all density 2440.0
set group all volume 1.0e-9
neighbor 0.00075 bin
fix move all nve
timestep 5.0e-8
)";

std::string block(double delta)
{
  return kBlockGrid + "pair_style pd/bond\n" + format("pair_coeff 1 1 72.0e9 3.8 %.17g\n", delta);
}

// a uniaxial strain eps along x from the current positions (below the critical stretch)
std::string strain(double eps)
{
  return format("variable ux atom %.17g*x\ndisplace_atoms all move v_ux 0.0 0.0 units box\n", eps);
}

bool has(const std::string &text, const std::string &part)
{
  return text.find(part) != std::string::npos;
}

struct Lmp {
  LAMMPS *lmp;
  Lmp() : lmp(pdtest::open_lammps()) {}
  ~Lmp() { pdtest::close_lammps(lmp); }
  void ok(const std::string &commands)
  {
    const std::string msg = error_of(lmp, commands);
    ASSERT_EQ(msg, "") << "unexpected ERROR";
  }
  std::string err(const std::string &commands) { return error_of(lmp, commands); }
  double value(const std::string &expr) { return evaluate(lmp, expr); }
};

int rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

std::string temp_path(const std::string &tag, const std::string &ext)
{
  long pid = (long) getpid();
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  return "/tmp/pdfrac_test_family_" + tag + "_" + std::to_string(pid) + ext;
}

// the commands run with LAMMPS's log in a file; returns the log text and the ERROR ("" if
// none)
std::string logged(const std::string &commands, std::string *error = nullptr)
{
  const std::string log = temp_path("log", ".lammps");
  LAMMPS *lmp = pdtest::open_lammps_logged(log);
  const std::string msg = error_of(lmp, commands);
  pdtest::close_lammps(lmp);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) std::remove(log.c_str());
  if (error) *error = msg;
  return text;
}

// a 2D data file (atom_style peri: id type volume density x y z) of the 20 x 20 plate, with
// atom `off` at z = zoff
std::string plate_data(int off, double zoff)
{
  const std::string path = temp_path("plate", ".data");
  if (rank() == 0) {
    std::ofstream out(path);
    out.precision(17);
    out << "PDFRAC plate\n\n400 atoms\n1 atom types\n\n0 0.02 xlo xhi\n0 0.02 ylo yhi\n"
        << "-0.0005 0.0005 zlo zhi\n\nAtoms # peri\n\n";
    for (int k = 0; k < 400; k++)
      out << k + 1 << " 1 1.0e-6 2440.0 " << 0.001 * (k % 20 + 0.5) << " " << 0.001 * (k / 20 + 0.5)
          << " " << (k + 1 == off ? zoff : 0.0) << "\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return path;
}

const std::string kPlateFromData = R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
)";

const std::string kPlatePair = R"(
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
timestep 5.0e-8
)";

}    // namespace

/* ======================================================================
   1. 2D nodes off z = 0
   ====================================================================== */

TEST(FamilyGuards, TwoDNodesOffPlaneAreAnError)
{
  {
    // a data file (from 4 Feb 2025 read_data refuses a z beyond 1e-12 in 2D itself)
    const std::string data = plate_data(17, 1.0e-4);
    Lmp l;
    const std::string msg =
        l.err(kPlateFromData + "read_data " + data + "\n" + kPlatePair + "run 1");
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank() == 0) std::remove(data.c_str());
#if LAMMPS_VERSION_NUMBER >= 20250204
    EXPECT_TRUE(has(msg, "Read_data atom z coord is non-zero for 2d simulation")) << msg;
#else
    EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 17 is at z = 0.0001 in a 2D simulation; 2D "
                         "nodes must lie on z = 0 (set group all z 0, or fix the data file)"))
        << msg;
#endif
  }
  {
    Lmp l;
    const std::string msg = l.err(kPlate + "set atom 17 z 1e-4\nrun 1");
    EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 17 is at z = 0.0001 in a 2D simulation; 2D nodes "
                         "must lie on z = 0 (set group all z 0, or fix the data file)"))
        << msg;
  }
  {
    Lmp l;
    const std::string msg = l.err(kPlate + "set atom 17 z 1e-6\nrun 1");
    EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 17 is at z = 1e-06 in a 2D simulation")) << msg;
  }
  {
    // every node: the smallest ID is named
    Lmp l;
    const std::string msg = l.err(kPlate + "set group all z 1e-6\nrun 1");
    EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 1 is at z = 1e-06 in a 2D simulation")) << msg;
  }
  {
    // between runs too: the families exist, the 2D forces ignore z
    Lmp l;
    l.ok(kPlate + "run 0");
    const std::string msg = l.err("set atom 40 z -3e-5\nrun 1");
    EXPECT_TRUE(has(msg, "atom 40 is at z = -3e-05 in a 2D simulation")) << msg;
  }
}

// a z at round-off (1e-13 of the node spacing) is accepted and changes nothing at all: the
// same bonds stored the same way (before: up to 21 per node, the owner rule took z first),
// the same energy to the last bit under the same strain
TEST(FamilyGuards, TwoDRoundOffZChangesNothing)
{
  double pe[2], bonds[2];
  std::string log[2];
  for (int k = 0; k < 2; k++) {
    std::string error;
    log[k] = logged(kPlate + (k ? "set atom 17 z 1e-16\n" : "") + "run 0\n" + strain(1.0e-5) +
                        "run 0\nvariable b equal f_PD_FAMILY[1]\nprint \"RESULT ${b} $(pe:%.17g)\"",
                    &error);
    ASSERT_EQ(error, "");
    const size_t at = log[k].find("\nRESULT ");
    ASSERT_NE(at, std::string::npos);
    ASSERT_EQ(sscanf(log[k].c_str() + at, "\nRESULT %lf %lf", &bonds[k], &pe[k]), 2);
  }
  EXPECT_EQ(bonds[0], 6190.0);
  EXPECT_EQ(bonds[1], bonds[0]);
  EXPECT_TRUE(has(log[1], "6190 bonds built (each stored once), up to 18 per node stored"))
      << log[1];
  EXPECT_GT(pe[0], 0.0);
  EXPECT_EQ(pe[1], pe[0]);
}

// compat pmb keeps the x0 of the data file: a node moved onto the plane afterwards still
// has its reference off it
TEST(FamilyGuards, TwoDReferencePositionOffPlaneWithCompatPmb)
{
#if LAMMPS_VERSION_NUMBER >= 20250204
  GTEST_SKIP() << "read_data refuses a z off the plane in 2D itself; x0 is always on it";
#endif
  const std::string data = plate_data(17, 1.0e-4);
  Lmp l;
  const std::string msg = l.err(kPlateFromData + "read_data " + data +
                                "\nset atom 17 z 0.0\n"
                                "pair_style pd/bond compat pmb\n"
                                "pair_coeff 1 1 raw 1.0e20 0.003 0.0005\n"
                                "neighbor 0.00075 bin\nfix move all nve\nrun 1");
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) std::remove(data.c_str());
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 17 has its reference position x0 at z = 0.0001 in "
                       "a 2D simulation"))
      << msg;
}

/* ======================================================================
   2. a horizon changed between runs
   ====================================================================== */

// before any bond broke: the families are built again at the reference positions, as a
// fresh build with the new horizon would be (the nodes are strained when it happens)
TEST(FamilyGuards, HorizonChangedBeforeBreakingRebuildsTheFamilies)
{
  const double eps = 5.0e-5;
  std::string error;
  double changed[4], fresh[4];
  const std::string log = logged(block(0.003) + "run 0\n" + strain(eps) +
                                     "run 0\npair_coeff 1 1 72.0e9 3.8 0.004\nrun 0",
                                 &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(has(log, "Fix PD_FAMILY: horizon of types 1 1 changed from 0.003 to 0.004: "
                       "families rebuilt"))
      << log;
  {
    Lmp l;
    l.ok(block(0.003) + "run 0\n" + strain(eps) + "run 0\npair_coeff 1 1 72.0e9 3.8 0.004\nrun 0");
    changed[0] = l.value("f_PD_FAMILY[1]");
    changed[1] = l.value("pe");
    changed[2] = l.value("f_PD_FAMILY[3]");
    changed[3] = l.value("f_PD_FAMILY[2]");
  }
  {
    Lmp l;
    l.ok(block(0.004) + "run 0\n" + strain(eps) + "run 0");
    fresh[0] = l.value("f_PD_FAMILY[1]");
    fresh[1] = l.value("pe");
    fresh[2] = l.value("f_PD_FAMILY[3]");
    fresh[3] = l.value("f_PD_FAMILY[2]");
  }
  pdtest::report(format("horizon 3 -> 4 mm: %.0f bonds, pe %.10g (fresh build: %.0f, %.10g)",
                        changed[0], changed[1], fresh[0], fresh[1]));
  EXPECT_EQ(changed[0], fresh[0]);
  EXPECT_GT(fresh[0], 26656.0);    // more bonds than at 3 mm
  EXPECT_GT(fresh[1], 0.0);
  EXPECT_NEAR(changed[1], fresh[1], 1.0e-12 * fresh[1]);
  // the stable time step of the new families, not the old one
  EXPECT_NEAR(changed[2], fresh[2], 1.0e-12 * fresh[2]);
  EXPECT_EQ(changed[3], 0.0);
}

// a pre-crack's cut bonds do not count as broken: rebuilt, and cut again at the new horizon
TEST(FamilyGuards, HorizonChangedAfterPrecrackRebuildsAndCutsAgain)
{
  const std::string crack =
      "fix c all pd/precrack rect 0.0 0.004 0.0 0.004 0.0 0.0 0.0 0.0 0.008\n";
  double changed[3], fresh[3];
  {
    Lmp l;
    l.ok(block(0.003) + crack + "run 0\n" + strain(2.0e-5) +
         "run 0\npair_coeff 1 1 72.0e9 3.8 0.004\nrun 0");
    changed[0] = l.value("f_PD_FAMILY[1]");
    changed[1] = l.value("f_PD_FAMILY[2]");
    changed[2] = l.value("pe");
  }
  {
    Lmp l;
    l.ok(block(0.004) + crack + "run 0\n" + strain(2.0e-5) + "run 0");
    fresh[0] = l.value("f_PD_FAMILY[1]");
    fresh[1] = l.value("f_PD_FAMILY[2]");
    fresh[2] = l.value("pe");
  }
  EXPECT_EQ(changed[0], fresh[0]);
  EXPECT_GT(fresh[1], 0.0);
  EXPECT_EQ(changed[1], fresh[1]);
  EXPECT_NEAR(changed[2], fresh[2], 1.0e-12 * fresh[2]);
}

TEST(FamilyGuards, HorizonChangedAfterBreakingIsAnError)
{
  Lmp l;
  // a strain far beyond the critical stretch breaks bonds in the first step
  l.ok(block(0.003) + "run 0\n" + strain(0.01) + "run 1");
  ASSERT_GT(l.value("f_PD_FAMILY[2]"), 0.0);
  const double broken = l.value("f_PD_FAMILY[2]");
  const std::string msg = l.err("pair_coeff 1 1 72.0e9 3.8 0.004\nrun 1");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: horizon of types 1 1 changed from 0.003 to 0.004 after " +
                           format("%.0f", broken) +
                           " bonds broke: broken bonds cannot be carried to a new horizon"))
      << msg;
  EXPECT_TRUE(has(msg, "pair_style none")) << msg;
}

// the horizons of the build are kept in restart files
TEST(FamilyGuards, HorizonChangedAfterReadRestartRebuilds)
{
  const std::string restart = temp_path("horizon", ".restart");
  {
    Lmp l;
    l.ok(block(0.003) + "run 0\nwrite_restart " + restart);
  }
  double changed[2], fresh[2];
  {
    Lmp l;
    l.ok("read_restart " + restart + "\npair_coeff 1 1 72.0e9 3.8 0.004\nfix move all nve\n" +
         "run 0\n" + strain(5.0e-5) + "run 0");
    changed[0] = l.value("f_PD_FAMILY[1]");
    changed[1] = l.value("pe");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) std::remove(restart.c_str());
  {
    Lmp l;
    l.ok(block(0.004) + "run 0\n" + strain(5.0e-5) + "run 0");
    fresh[0] = l.value("f_PD_FAMILY[1]");
    fresh[1] = l.value("pe");
  }
  EXPECT_EQ(changed[0], fresh[0]);
  EXPECT_NEAR(changed[1], fresh[1], 1.0e-12 * fresh[1]);
}

/* ======================================================================
   3. a second family fix
   ====================================================================== */

TEST(FamilyGuards, SecondFamilyFixIsAnError)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "fix x all PD_FAMILY");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: fix x would build the bond families a second time: fix "
                       "PD_FAMILY (style PD_FAMILY) holds them already"))
      << msg;
  EXPECT_TRUE(has(msg, "do not define it yourself")) << msg;
}

// a user's fix of the style, given before the pair style creates its own, is named then
TEST(FamilyGuards, UserFamilyFixBeforeThePairIsNamed)
{
  Lmp l;
  const std::string msg = l.err(R"(
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 0.001 origin 0.5 0.5 0.5
region block block 0 0.004 0 0.004 0 0.004 units box
create_box 1 block
create_atoms 1 region block
set group all density 2440.0 volume 1.0e-9
fix mine all PD_FAMILY
pair_style pd/bond
)");
  EXPECT_TRUE(has(msg, "fix PD_FAMILY would build the bond families a second time: fix mine"))
      << msg;
}

/* ======================================================================
   4. two nodes at one position
   ====================================================================== */

TEST(FamilyGuards, DuplicateNodesAreAnError)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "create_atoms 1 single 0.0055 0.0055 0.0 units box\n"
                                         "set atom 401 volume 1.0e-6 density 2440.0\nrun 1");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atoms 106 and 401 are at the same position (0.0055, "
                       "0.0055, 0)"))
      << msg;
}

/* ======================================================================
   5. horizons below the node spacing, families without bonds
   ====================================================================== */

TEST(FamilyGuards, HorizonBelowTheNodeSpacingIsAnError)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "pair_coeff 1 1 72.0e9 3.8 0.0004\nrun 0\n"
                                         "timestep $(0.8*f_PD_FAMILY[3])");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: the horizon 0.0004 of atom 1 (type 1) is below its node "
                       "spacing 0.001 (from its volume 1e-06; its nearest node is 0.001 away"))
      << msg;
  EXPECT_TRUE(has(msg, "the horizon must exceed the node spacing (typically delta = 3 dx)")) << msg;
}

// volumes of a 1 mm grid on a 5 mm grid: the horizon (3 mm) exceeds the node spacing the
// volumes give, yet no node has a partner
TEST(FamilyGuards, NoBondAtAllIsAnError)
{
  std::string error;
  const std::string log = logged(R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.005 origin 0.5 0.5 0.0
region plate block 0 0.05 0 0.05 -0.0005 0.0005 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440.0 volume 1.0e-6
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
run 0
)",
                                 &error);
  EXPECT_TRUE(has(error, "Fix PD_FAMILY: no node has a bond partner within its horizon (largest "
                         "horizon 0.003, node spacing from the node volumes 0.001, nearest node "
                         "distance none within the neighbor cutoff): the horizon must exceed "
                         "the node spacing (typically delta = 3 dx)"))
      << error;
}

// a node alone in a corner cut out of the plate: the others keep their bonds
TEST(FamilyGuards, SomeNodesWithoutBondsAreAWarning)
{
  const std::string corner = "region corner block 0.0125 INF 0.0125 INF INF INF units box\n"
                             "delete_atoms region corner compress no\n";
  double reference = 0.0;
  {
    Lmp l;
    l.ok(kPlate + corner + "run 0");
    reference = l.value("f_PD_FAMILY[1]");
  }
  std::string error;
  const std::string log = logged(kPlate + corner +
                                     "create_atoms 1 single 0.0195 0.0195 0.0 units box\n"
                                     "region spot sphere 0.0195 0.0195 0.0 0.0001 units box\n"
                                     "set region spot volume 1.0e-6 density 2440.0\n"
                                     "run 2\nvariable b equal f_PD_FAMILY[1]\nprint \"bonds ${b}\"",
                                 &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(has(log, "WARNING: Fix PD_FAMILY: 1 nodes have no bond partner within their "
                       "horizon and move freely (first: atom "))
      << log;
  EXPECT_TRUE(has(log, ", horizon 0.003, nearest node none within the neighbor cutoff)")) << log;
  EXPECT_GT(reference, 0.0);
  EXPECT_TRUE(has(log, format("bonds %.0f", reference))) << log;
}

/* ======================================================================
   6. node volumes against node distances
   ====================================================================== */

TEST(FamilyGuards, NodeVolumeFarTooLargeIsAnError)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "set atom 17 volume 1.0e-3\nrun 1");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: atom 17 has volume 0.001, which implies a node spacing of "
                       "0.0316228, more than its horizon 0.003, while its nearest node is 0.001 "
                       "away"))
      << msg;
  EXPECT_TRUE(has(msg, "create_atoms leaves volume 1")) << msg;
}

// one node's volume 5x too large is said; legitimate node sets trip nothing: an fcc lattice
// (spacing 0.63 a, nearest node 0.71 a) and a grid with every node moved at random by up to
// 20 % of the spacing
TEST(FamilyGuards, NodeVolumeOffByMoreThanTwoIsAWarning)
{
  std::string error;
  const std::string log = logged(kPlate + "set atom 17 volume 5.0e-6\nrun 1", &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(has(log, "WARNING: Fix PD_FAMILY: 1 nodes have a node spacing from their volume "
                       "that differs from the distance to their nearest node by more than a "
                       "factor 2 (first: atom 17, volume 5e-06, spacing 0.00223607, nearest "
                       "node 0.001 away)"))
      << log;

  const std::string fcc = logged(R"(
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice fcc 0.002
region block block 0 4 0 4 0 4
create_box 1 block
create_atoms 1 region block
set group all density 2440.0 volume 2.0e-9
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.004
neighbor 0.0005 bin
fix move all nve
timestep 5.0e-8
run 1
)",
                                 &error);
  EXPECT_EQ(error, "");
  EXPECT_FALSE(has(fcc, "WARNING")) << fcc;
  const std::string jittered =
      logged(kPlate + "displace_atoms all random 0.0002 0.0002 0.0 4711 units box\nrun 1", &error);
  EXPECT_EQ(error, "");
  EXPECT_FALSE(has(jittered, "WARNING")) << jittered;
}

/* ======================================================================
   7. the neighbor list and the memory of the build
   ====================================================================== */

// every node within the horizon of every other: 399 neighbors, more than neigh_modify one
TEST(FamilyGuards, FamilyLargerThanNeighModifyOneIsAnError)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "pair_coeff 1 1 72.0e9 3.8 0.05\n"
                                         "neigh_modify one 100 page 1000\nrun 0");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: a node has 399 nodes within the neighbor cutoff 0.05125"))
      << msg;
  EXPECT_TRUE(has(msg, "more than the 100 a node may have in a neighbor list (neigh_modify "
                       "one): raise it"))
      << msg;
}

// 10,000 nodes each bonded to all others need about 1.6 GB: refused under an address-space
// limit of 256 MB more than the process uses (before: a crash in the neighbor build)
TEST(FamilyGuards, BuildLargerThanTheMemoryLimitIsAnError)
{
  Lmp l;
  l.ok(R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0.0
region plate block 0 0.1 0 0.1 -0.0005 0.0005 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440.0 volume 1.0e-6
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.2
neighbor 0.00075 nsq
neigh_modify one 20000 page 200000
fix move all nve
)");
  struct rlimit old;
  ASSERT_EQ(getrlimit(RLIMIT_AS, &old), 0);
  long pages = 0;
  if (FILE *fp = fopen("/proc/self/statm", "r")) {
    if (fscanf(fp, "%ld", &pages) != 1) pages = 0;
    fclose(fp);
  }
  ASSERT_GT(pages, 0);
  struct rlimit low = old;
  low.rlim_cur = (rlim_t) pages * sysconf(_SC_PAGESIZE) + (rlim_t) 256 * 1024 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_AS, &low), 0);
  const std::string msg = l.err("run 0");
  setrlimit(RLIMIT_AS, &old);
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: building the bond families needs about")) << msg;
  EXPECT_TRUE(has(msg, "up to 9999 nodes within the neighbor cutoff 0.20125 of a node, 9999 "
                       "bonds stored on one), more than the 0.2"))
      << msg;
  EXPECT_TRUE(has(msg, "GB left under its address-space limit (ulimit -v)")) << msg;
}

/* ======================================================================
   8. boxes LAMMPS's neighbor bins refuse ("box size << cutoff"), each with its cause
   ====================================================================== */

TEST(FamilyGuards, BinsRefusedForAHugeHorizon)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "pair_coeff 1 1 72.0e9 3.8 0.5\nrun 0");
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: the neighbor cutoff 0.50125 (family cutoff 0.5005: "
                       "horizon up to 0.5, node spacing 0.001 from the largest node volume "
                       "1e-06; plus the skin 0.00075) is too large for the box extent 0.001 "
                       "along z, so LAMMPS would stop with 'Cannot use neighbor bins - box size "
                       "<< cutoff'"))
      << msg;
  EXPECT_TRUE(has(msg, "The horizon 0.5 is 500 times the box extent along z: check pair_coeff's "
                       "delta"))
      << msg;
}

TEST(FamilyGuards, BinsRefusedForTheDefaultVolume)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "set group all volume 1.0\nrun 0");
  EXPECT_TRUE(has(msg, "node spacing 1 from the largest node volume 1")) << msg;
  EXPECT_TRUE(has(msg, "The node spacing 1 implied by the largest node volume 1 is larger than "
                       "the horizon"))
      << msg;
  EXPECT_TRUE(has(msg, "create_atoms leaves volume 1")) << msg;
}

TEST(FamilyGuards, BinsRefusedForAMetalUnitsSkin)
{
  Lmp l;
  const std::string msg = l.err(kPlate + "neighbor 2.0 bin\nrun 0");
  EXPECT_TRUE(has(msg, "plus the skin 2) is too large for the box extent 0.001 along z")) << msg;
  EXPECT_TRUE(has(msg, "The skin 2 is most of it (the default skin of units metal and real is 2 "
                       "distance units): give a skin of a fraction of the horizon, e.g. "
                       "'neighbor 0.00075 bin'"))
      << msg;
}

TEST(FamilyGuards, BinsRefusedForASingleNodeInAShrinkWrappedBox)
{
  Lmp l;
  const std::string msg = l.err(R"(
units si
dimension 3
boundary s s s
atom_style peri
atom_modify map array
region box block 0 0.01 0 0.01 0 0.01 units box
create_box 1 box
create_atoms 1 single 0.005 0.005 0.005 units box
set group all volume 1.0e-9 density 2440.0
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
run 0
)");
  EXPECT_TRUE(has(msg, "is too large for the box extent 2e-06 along x")) << msg;
  EXPECT_TRUE(has(msg, "The nodes span only 0 along x in a shrink-wrapped box (a single node, or "
                       "all nodes on one line or plane)"))
      << msg;
}

TEST(FamilyGuards, BinsRefusedForAThin2DBox)
{
  Lmp l;
  const std::string msg = l.err(R"(
units si
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 0.001 origin 0.5 0.5 0.0
region plate block 0 0.02 0 0.02 -0.000005 0.000005 units box
create_box 1 plate
create_atoms 1 region plate
set group all density 2440.0 volume 1.0e-6
pair_style pd/bond
pair_coeff 1 1 72.0e9 3.8 0.003
neighbor 0.00075 bin
fix move all nve
run 0
)");
  EXPECT_TRUE(has(msg, "is too large for the box extent 1e-05 along z")) << msg;
  EXPECT_TRUE(has(msg, "A 2D box needs a z extent of at least 2.13e-05")) << msg;
}

// the same test as LAMMPS's: a cutoff of 190 z extents runs, one of 210 is refused
TEST(FamilyGuards, BinsCheckMatchesLammps)
{
  {
    Lmp l;
    l.ok(kPlate + format("pair_coeff 1 1 72.0e9 3.8 %.10g\nrun 0", 0.19 - 0.0005 - 0.00075));
    EXPECT_EQ(l.value("f_PD_FAMILY[1]"), 400.0 * 399.0 / 2.0);
  }
  Lmp l;
  const std::string msg =
      l.err(kPlate + format("pair_coeff 1 1 72.0e9 3.8 %.10g\nrun 0", 0.21 - 0.0005 - 0.00075));
  EXPECT_TRUE(has(msg, "Fix PD_FAMILY: the neighbor cutoff 0.21 ")) << msg;
}

/* ======================================================================
   9. pre-cracks that cut nothing
   ====================================================================== */

// a pre-crack off the body cuts nothing and says so; one across it cuts and says only
// that, at its first setup and after; its numbers are finite (LAMMPS 4 Jul 2026's
// utils::numeric refuses 1e400 itself, older versions parse it to infinity)
TEST(FamilyGuards, PrecrackOutsideTheBodyIsAWarning)
{
  std::string error;
  const std::string log = logged(kPlate + "fix c all pd/precrack segment 1 1 2 2\nrun 1\n"
                                          "variable b equal f_PD_FAMILY[2]\nprint \"broken ${b}\"",
                                 &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(has(log, "WARNING: Fix pd/precrack: segment 1 (1 1 2 2) of fix c cuts no bond; "
                       "it lies outside the body (no node within 0.0035, the largest bond "
                       "length, of it)"))
      << log;
  EXPECT_TRUE(has(log, "broken 0")) << log;

  const std::string inside =
      logged(kPlate + "fix c all pd/precrack segment 0 0.01 0.01 0.01\nrun 1\nrun 1", &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(has(inside, "PD_FAMILY: 250 bonds cut by pre-cracks")) << inside;
  EXPECT_FALSE(has(inside, "WARNING")) << inside;

  Lmp l;
  const std::string msg = l.err(kPlate + "fix c all pd/precrack segment 0 0.01 1e400 0.01");
  EXPECT_TRUE(has(msg, "1e400")) << msg;
}

TEST(FamilyGuards, PrecrackRectOutsideTheBlockIsAWarning)
{
  std::string error;
  const std::string log =
      logged(block(0.003) + "fix c all pd/precrack rect 0 0.004 0 0.004 0 0 0 0 0.008 "
                            "rect 0.1 0.1 0.1 0.01 0 0 0 0.01 0\nrun 1",
             &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(has(log, "WARNING: Fix pd/precrack: rect 2 (0.1 0.1 0.1  0.01 0 0  0 0.01 0) of "
                       "fix c cuts no bond; it lies outside the body"))
      << log;
  EXPECT_FALSE(has(log, "rect 1 (")) << log;
}
