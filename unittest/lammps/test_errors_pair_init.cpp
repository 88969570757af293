/* pair pd/bond at the run (init_style, families): input the pair accepts but cannot run
   must stop with an ERROR that names the cause (errors_input.h); the controls run correct
   input. */

#include "errors_input.h"

using namespace pdtest_errors;

/* ======================================================================
   controls: correct input runs and builds bonds
   ====================================================================== */

TEST(Control, DataFileNodesRun)
{
  Lmp l;
  // four nodes in a row, spacing 1 = cbrt(volume), delta 1.5 (hhb): only the three
  // nearest-neighbour pairs are bonds (at r0 = 2 the partial volume is 0)
  const double v[4] = {1.0, 1.0, 1.0, 1.0};
  const std::string path = write_peri_data("ok", v);
  l.ok(kDataHead + "read_data " + path + "\n" + kPair3D + "run 0");
  remove_data(path);
  EXPECT_EQ(l.bonds(), 3.0);
}

TEST(Control, PeriodicBoxLongEnoughRuns)
{
  Lmp l;
  // box length 6 along x, largest bond (hhb) 1.5 + 0.5 = 2: 6 > 4
  l.ok(R"(
units lj
dimension 3
boundary p s s
atom_style peri
atom_modify map array
lattice sc 1.0
region box block 0 6 0 2 0 2
create_box 1 box
create_atoms 1 box
set group all volume 1.0
set group all density 1.0
)" + kPair3D +
       "run 0");
  EXPECT_GT(l.bonds(), 0.0);
}

/* ======================================================================
   pair pd/bond at the run (init_style, families)
   ====================================================================== */

TEST(PairInit, AtomStyleNotPeri)
{
  Lmp l;
  const std::string msg = l.err(R"(
units lj
atom_style atomic
atom_modify map array
lattice sc 1.0
region box block 0 2 0 2 0 2
create_box 1 box
create_atoms 1 box
mass 1 1.0
pair_style pd/bond
pair_coeff 1 1 1.0 1.0 1.5
run 0)");
  EXPECT_NE(msg.find("Pair style pd/bond requires atom_style peri"), std::string::npos) << msg;
}

TEST(PairInit, NoAtomMap)
{
  Lmp l;
  const std::string msg = l.err(R"(
units lj
atom_style peri
lattice sc 1.0
region box block 0 2 0 2 0 2
create_box 1 box
create_atoms 1 box
pair_style pd/bond
pair_coeff 1 1 1.0 1.0 1.5
run 0)");
  EXPECT_NE(msg.find("requires an atom map"), std::string::npos) << msg;
  EXPECT_NE(msg.find("atom_modify map"), std::string::npos) << msg;
}

TEST(PairInit, NewtonPairOff)
{
  Lmp l;
  const std::string msg = l.err("newton off\n" + k3D + kPair3D + "run 0");
  EXPECT_NE(msg.find("requires newton pair on"), std::string::npos) << msg;
}

TEST(PairInit, AllNodeVolumesZero)
{
  Lmp l;
  const double v[4] = {0.0, 0.0, 0.0, 0.0};
  const std::string path = write_peri_data("zero", v);
  const std::string msg = l.err(kDataHead + "read_data " + path + "\n" + kPair3D + "run 0");
  remove_data(path);
  EXPECT_NE(msg.find("node volumes must be > 0"), std::string::npos) << msg;
}

// one non-positive node volume among valid ones must be refused too (node spacing
// sqrt/cbrt of it is meaningless, and the force density would be scaled by it)
TEST(PairInit, OneNodeVolumeNegative)
{
  Lmp l;
  const double v[4] = {1.0, 1.0, -1.0, 1.0};
  const std::string path = write_peri_data("neg", v);
  const std::string msg = l.err(kDataHead + "read_data " + path + "\n" +
                                "pair_style pd/bond volume full\n"
                                "pair_coeff 1 1 1.0 1.0 1.5\nrun 0");
  remove_data(path);
  EXPECT_NE(msg.find("node volumes must be > 0"), std::string::npos) << msg;
}

TEST(PairInit, OneNodeVolumeZero)
{
  Lmp l;
  const double v[4] = {1.0, 0.0, 1.0, 1.0};
  const std::string path = write_peri_data("one0", v);
  const std::string msg = l.err(kDataHead + "read_data " + path + "\n" + kPair3D + "run 0");
  remove_data(path);
  EXPECT_NE(msg.find("node volumes must be > 0"), std::string::npos) << msg;
}

TEST(PairInit, PeriodicBoxShorterThanTwiceHorizonX)
{
  Lmp l;
  // box length 3 along x (periodic), delta 1.6: 3 < 2 delta
  const std::string msg = l.err(R"(
units lj
dimension 3
boundary p s s
atom_style peri
atom_modify map array
lattice sc 1.0
region box block 0 3 0 2 0 2
create_box 1 box
create_atoms 1 box
set group all volume 1.0
set group all density 1.0
pair_style pd/bond
pair_coeff 1 1 1.0 1.0 1.6
run 0)");
  EXPECT_NE(msg.find("periodic box length 3 along x must exceed twice the largest bond"),
            std::string::npos)
      << msg;
}

TEST(PairInit, PeriodicBoxShorterThanTwiceHorizonY2D)
{
  Lmp l;
  const std::string msg = l.err(R"(
units lj
dimension 2
boundary s p p
atom_style peri
atom_modify map array
lattice sq 1.0
region box block 0 8 0 3 -0.5 0.5
create_box 1 box
create_atoms 1 box
set group all volume 1.0
pair_style pd/bond volume full
pair_coeff 1 1 1.0 1.0 1.6
run 0)");
  EXPECT_NE(msg.find("periodic box length 3 along y"), std::string::npos) << msg;
}
