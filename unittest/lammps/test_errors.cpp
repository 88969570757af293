/* Malformed PDFRAC input through LAMMPS: every pair_style pd/bond, pair_coeff,
   compute pd/damage/atom, fix pd/precrack and fix pd/nofail command that the styles
   reject must stop with an ERROR that names the offending keyword or value and says
   what was expected. One TEST per malformed command; each group also runs a correct
   control input, so that a broken (or silently accepting) style fails here too. */

#include "lmp_fixture.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

using LAMMPS_NS::LAMMPS;
using pdtest::error_of;
using pdtest::evaluate;

namespace {

// 4x4x4 simple cubic nodes of spacing 1 and volume 1, no pair style yet
const std::string k3D = R"(
units lj
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box 1 box
create_atoms 1 box
set group all volume 1.0
set group all density 1.0
)";

// 5x5 square grid of spacing 1, thickness 1 (volume 1), no pair style yet
const std::string k2D = R"(
units lj
dimension 2
boundary s s p
atom_style peri
atom_modify map array
lattice sq 1.0
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 box
set group all volume 1.0
set group all density 1.0
)";

// the same lattices with two atom types (left half type 1, right half type 2)
const std::string k3DTwoTypes = R"(
units lj
dimension 3
boundary s s s
atom_style peri
atom_modify map array
lattice sc 1.0
region box block 0 3 0 3 0 3
create_box 2 box
create_atoms 1 box
region right block 1.5 INF INF INF INF INF
set region right type 2
set group all volume 1.0
set group all density 1.0
)";

const std::string kPair3D = "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\n";
const std::string kPair2D = "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\n";

// a LAMMPS instance per test
struct Lmp {
  LAMMPS *lmp;
  Lmp() : lmp(pdtest::open_lammps()) {}
  ~Lmp() { pdtest::close_lammps(lmp); }
  // commands that must run through
  void ok(const std::string &commands)
  {
    const std::string msg = error_of(lmp, commands);
    ASSERT_EQ(msg, "") << "unexpected ERROR in control input";
  }
  std::string err(const std::string &commands) { return error_of(lmp, commands); }
  double bonds() { return evaluate(lmp, "f_PD_FAMILY[1]"); }
  double broken() { return evaluate(lmp, "f_PD_FAMILY[2]"); }
};

bool has(const std::string &msg, const std::string &part)
{
  return msg.find(part) != std::string::npos;
}

// a data file with per-node volumes (peri: id type volume density x y z), written by
// rank 0, for volumes that `set` refuses
std::string write_peri_data(const std::string &tag, const double volumes[4])
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  long pid = (long) getpid();    // rank 0's, so that all ranks name the same file
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  const std::string path = "/tmp/pdfrac_test_errors_" + tag + "_" + std::to_string(pid) + ".data";
  if (rank == 0) {
    std::ofstream out(path);
    out << "PDFRAC test nodes\n\n4 atoms\n1 atom types\n\n"
        << "-1 5 xlo xhi\n-1 2 ylo yhi\n-1 2 zlo zhi\n\nAtoms # peri\n\n";
    for (int k = 0; k < 4; k++)
      out << k + 1 << " 1 " << volumes[k] << " 1.0 " << (double) k << " 0.0 0.0\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return path;
}

void remove_data(const std::string &path)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::remove(path.c_str());
}

const std::string kDataHead = R"(
units lj
dimension 3
boundary f f f
atom_style peri
atom_modify map array
)";

}    // namespace

/* ======================================================================
   controls: correct input runs and builds (and cuts) bonds
   ====================================================================== */

TEST(Control, Pair3DRunsAndBuildsBonds)
{
  Lmp l;
  l.ok(k3D + kPair3D + "run 0");
  EXPECT_GT(l.bonds(), 0.0);
  EXPECT_EQ(l.broken(), 0.0);
}

TEST(Control, Pair2DAllKeywordsRun)
{
  Lmp l;
  l.ok(k2D + "pair_style pd/bond model plane/strain thickness 1.0 volume full kernel conical "
             "compat none\npair_coeff 1 1 1.0 1.0 1.5\nrun 0");
  EXPECT_GT(l.bonds(), 0.0);
}

TEST(Control, CompatPmbWithVolumePmbAndRawAlphaRuns)
{
  Lmp l;
  l.ok(k3D + "pair_style pd/bond compat pmb volume pmb kernel constant\n"
             "pair_coeff 1 1 raw 1.0 1.5 0.01 0.25\nrun 0");
  EXPECT_GT(l.bonds(), 0.0);
}

TEST(Control, TwoTypesAllPairsSetRuns)
{
  Lmp l;
  l.ok(k3DTwoTypes + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\n"
                     "pair_coeff 2 2 2.0 1.0 1.5\npair_coeff 1 2 1.5 1.0 1.5\nrun 0");
  EXPECT_GT(l.bonds(), 0.0);
}

TEST(Control, Precrack2DSegmentCutsBonds)
{
  Lmp l;
  l.ok(k2D + kPair2D +
       "fix crack all pd/precrack segment 1.5 -1 1.5 10\n"
       "compute dmg all pd/damage/atom\nrun 0");
  EXPECT_GT(l.broken(), 0.0);
  double dmax = 0.0;
  for (const auto &kv : pdtest::per_atom_compute(l.lmp, "dmg"))
    dmax = kv.second > dmax ? kv.second : dmax;
  EXPECT_GT(dmax, 0.0);
}

TEST(Control, Precrack3DRectCutsBonds)
{
  Lmp l;
  l.ok(k3D + kPair3D + "fix crack all pd/precrack rect 1.5 -1 -1 0 10 0 0 0 10\nrun 0");
  EXPECT_GT(l.broken(), 0.0);
}

TEST(Control, NofailRuns)
{
  Lmp l;
  l.ok(k3D + kPair3D + "fix keep all pd/nofail\nrun 0");
  EXPECT_GT(l.bonds(), 0.0);
}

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
   pair_style pd/bond
   ====================================================================== */

TEST(PairStyle, UnknownKeyword)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond bogus 1");
  EXPECT_NE(msg.find("unknown keyword 'bogus'"), std::string::npos) << msg;
  EXPECT_TRUE(
      has(msg, "model, thickness, volume, kernel, contact, surface, damage, storage, unstable or compat"))
      << msg;
}

TEST(PairStyle, UnknownStorage)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond storage compact");
  EXPECT_TRUE(has(msg, "unknown storage 'compact'")) << msg;
  EXPECT_TRUE(has(msg, "auto, table or bond")) << msg;
}

// an unknown keyword as the last word must be reported as unknown, not as missing a value
TEST(PairStyle, UnknownKeywordAtEnd)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond bogus");
  EXPECT_NE(msg.find("'bogus'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown keyword"), std::string::npos) << msg;
}

TEST(PairStyle, ModelMissingValue)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond model");
  EXPECT_NE(msg.find("keyword 'model' needs a value"), std::string::npos) << msg;
}

TEST(PairStyle, ThicknessMissingValue)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style pd/bond thickness");
  EXPECT_NE(msg.find("keyword 'thickness' needs a value"), std::string::npos) << msg;
}

TEST(PairStyle, VolumeMissingValue)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond volume");
  EXPECT_NE(msg.find("keyword 'volume' needs a value"), std::string::npos) << msg;
}

TEST(PairStyle, KernelMissingValue)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond kernel");
  EXPECT_NE(msg.find("keyword 'kernel' needs a value"), std::string::npos) << msg;
}

TEST(PairStyle, CompatMissingValueAfterValidKeyword)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond volume full compat");
  EXPECT_NE(msg.find("keyword 'compat' needs a value"), std::string::npos) << msg;
}

TEST(PairStyle, UnknownModel)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style pd/bond model plane");
  EXPECT_NE(msg.find("unknown model 'plane'"), std::string::npos) << msg;
  EXPECT_TRUE(has(msg, "plane/stress") && has(msg, "plane/strain") && has(msg, "3d")) << msg;
}

TEST(PairStyle, Model3dIn2D)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style pd/bond model 3d");
  EXPECT_NE(msg.find("model 3d does not fit a 2D simulation"), std::string::npos) << msg;
}

TEST(PairStyle, ModelPlaneStressIn3D)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond model plane/stress");
  EXPECT_NE(msg.find("model plane/stress does not fit a 3D simulation"), std::string::npos) << msg;
}

TEST(PairStyle, ModelPlaneStrainIn3D)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond model plane/strain");
  EXPECT_NE(msg.find("model plane/strain does not fit a 3D simulation"), std::string::npos) << msg;
}

TEST(PairStyle, ThicknessIn3D)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond thickness 2.0");
  EXPECT_NE(msg.find("thickness is for 2D models only"), std::string::npos) << msg;
}

TEST(PairStyle, ThicknessZero)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style pd/bond thickness 0");
  EXPECT_NE(msg.find("thickness must be > 0, got 0"), std::string::npos) << msg;
}

TEST(PairStyle, ThicknessNegative)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style pd/bond thickness -0.5");
  EXPECT_NE(msg.find("thickness must be > 0, got -0.5"), std::string::npos) << msg;
}

TEST(PairStyle, ThicknessNotANumber)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style pd/bond thickness thin");
  EXPECT_NE(msg.find("'thin'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("floating point"), std::string::npos) << msg;
}

TEST(PairStyle, UnknownVolumeRule)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond volume half");
  EXPECT_NE(msg.find("unknown volume rule 'half'"), std::string::npos) << msg;
  EXPECT_TRUE(has(msg, "full, hhb, paac or pmb")) << msg;
}

TEST(PairStyle, UnknownKernel)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond kernel gauss");
  EXPECT_NE(msg.find("unknown kernel 'gauss'"), std::string::npos) << msg;
  EXPECT_TRUE(has(msg, "constant") && has(msg, "conical")) << msg;
}

TEST(PairStyle, UnknownCompatMode)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond compat peri");
  EXPECT_NE(msg.find("unknown compat mode 'peri'"), std::string::npos) << msg;
  EXPECT_TRUE(has(msg, "pmb or none")) << msg;
}

TEST(PairStyle, CompatPmbWithVolumeFull)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond compat pmb volume full");
  EXPECT_NE(msg.find("compat pmb uses volume pmb, not full"), std::string::npos) << msg;
}

TEST(PairStyle, CompatPmbWithVolumeHhbGivenFirst)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond volume hhb compat pmb");
  EXPECT_NE(msg.find("compat pmb uses volume pmb, not hhb"), std::string::npos) << msg;
}

TEST(PairStyle, CompatPmbWithConicalKernel)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond compat pmb kernel conical");
  EXPECT_NE(msg.find("compat pmb uses the constant kernel, not conical"), std::string::npos) << msg;
}

// re-issuing pair_style pd/bond (LAMMPS then calls settings() again on the same style)
// must start from the defaults: keywords of the earlier command do not carry over
TEST(PairStyle, ReissuedPairStyleForgetsEarlierVolume)
{
  Lmp l;
  const std::string msg =
      l.err(k3D + "pair_style pd/bond volume full\npair_style pd/bond compat pmb\n"
                  "pair_coeff 1 1 raw 1.0 1.5 0.01 0.25\nrun 0");
  EXPECT_EQ(msg, "") << msg;
}

TEST(PairStyle, ReissuedPairStyleForgetsEarlierKernel)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond kernel conical\n"
                                      "pair_style pd/bond compat pmb\n"
                                      "pair_coeff 1 1 raw 1.0 1.5 0.01\nrun 0");
  EXPECT_EQ(msg, "") << msg;
}

TEST(PairStyle, ReissuedPairStyleForgetsEarlierCompat)
{
  Lmp l;
  // compat pmb then plain pd/bond: compat none again, so alpha must be refused
  const std::string msg = l.err(k3D + "pair_style pd/bond compat pmb\npair_style pd/bond\n"
                                      "pair_coeff 1 1 raw 1.0 1.5 0.01 0.25");
  EXPECT_NE(msg.find("needs pair_style pd/bond compat pmb"), std::string::npos) << msg;
}

// pair_style given before `dimension 2` (allowed by LAMMPS): without an explicit model
// the default must follow the simulation's dimension, not fail at the run
TEST(PairStyle, DefaultModelFollowsDimensionSetAfterPairStyle)
{
  Lmp l;
  const std::string msg = l.err(R"(
units lj
atom_style peri
atom_modify map array
pair_style pd/bond
dimension 2
boundary s s p
lattice sq 1.0
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 box
set group all volume 1.0
pair_coeff 1 1 1.0 1.0 1.5
run 0)");
  EXPECT_EQ(msg, "") << msg;
}

// pair_style before read_data is ordinary LAMMPS usage (Input::pair_style does not need
// a box); pd/bond must accept it
TEST(PairStyle, PairStyleBeforeReadData)
{
  Lmp l;
  const double v[4] = {1.0, 1.0, 1.0, 1.0};
  const std::string path = write_peri_data("early", v);
  const std::string msg = l.err(kDataHead + "pair_style pd/bond\nread_data " + path +
                                "\npair_coeff 1 1 1.0 1.0 1.5\nrun 0");
  remove_data(path);
  ASSERT_EQ(msg, "") << msg;
  EXPECT_EQ(l.bonds(), 3.0);
}

// pd/bond inside pair_style hybrid is not supported; the ERROR should say so
TEST(PairStyle, InsideHybrid)
{
  Lmp l;
  const std::string msg =
      l.err(k3D + "pair_style hybrid pd/bond\npair_coeff 1 1 pd/bond 1.0 1.0 1.5\nrun 0");
  EXPECT_NE(msg.find("hybrid"), std::string::npos) << msg;
}

/* ======================================================================
   pair_coeff
   ====================================================================== */

TEST(PairCoeff, TooFewArguments)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0");
  EXPECT_NE(msg.find("expected 'I J E G0 delta' or 'I J raw c delta s0 [alpha]', got 4 "
                     "arguments"),
            std::string::npos)
      << msg;
}

TEST(PairCoeff, EngineeringTooManyArguments)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5 0.3");
  EXPECT_NE(msg.find("expected 'I J E G0 delta', got 6 arguments"), std::string::npos) << msg;
}

TEST(PairCoeff, RawTooFewArguments)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 raw 1.0 1.5");
  EXPECT_NE(msg.find("raw: expected 'I J raw c delta s0 [alpha]', got 5 arguments"),
            std::string::npos)
      << msg;
}

TEST(PairCoeff, RawTooManyArguments)
{
  Lmp l;
  const std::string msg =
      l.err(k3D + "pair_style pd/bond compat pmb\npair_coeff 1 1 raw 1.0 1.5 0.01 0.25 9");
  EXPECT_NE(msg.find("raw: expected 'I J raw c delta s0 [alpha]', got 8 arguments"),
            std::string::npos)
      << msg;
}

TEST(PairCoeff, YoungsModulusZero)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 0 1.0 1.5");
  EXPECT_NE(msg.find("Young's modulus E must be > 0, got 0"), std::string::npos) << msg;
}

TEST(PairCoeff, YoungsModulusNegative)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 -2e9 1.0 1.5");
  EXPECT_NE(msg.find("Young's modulus E must be > 0, got -2e9"), std::string::npos) << msg;
}

TEST(PairCoeff, YoungsModulusNotANumber)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 steel 1.0 1.5");
  EXPECT_NE(msg.find("'steel'"), std::string::npos) << msg;
}

TEST(PairCoeff, FractureEnergyZero)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 1.0 0.0 1.5");
  EXPECT_NE(msg.find("fracture energy G0 must be > 0, got 0.0"), std::string::npos) << msg;
}

TEST(PairCoeff, HorizonZero)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 0");
  EXPECT_NE(msg.find("horizon delta must be > 0, got 0"), std::string::npos) << msg;
}

TEST(PairCoeff, HorizonNegative)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 -1.5");
  EXPECT_NE(msg.find("horizon delta must be > 0, got -1.5"), std::string::npos) << msg;
}

TEST(PairCoeff, RawMicromodulusZero)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 raw 0 1.5 0.01");
  EXPECT_NE(msg.find("raw: c must be > 0, got 0"), std::string::npos) << msg;
}

TEST(PairCoeff, RawCriticalStretchZero)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 raw 1.0 1.5 0");
  EXPECT_NE(msg.find("raw: s0 must be > 0, got 0"), std::string::npos) << msg;
}

TEST(PairCoeff, RawCriticalStretchNegative)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 raw 1.0 1.5 -0.01");
  EXPECT_NE(msg.find("raw: s0 must be > 0, got -0.01"), std::string::npos) << msg;
}

TEST(PairCoeff, RawHorizonZero)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 raw 1.0 0 0.01");
  EXPECT_NE(msg.find("horizon delta must be > 0"), std::string::npos) << msg;
}

TEST(PairCoeff, RawAlphaWithoutCompatPmb)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 1 raw 1.0 1.5 0.01 0.25");
  EXPECT_NE(msg.find("alpha = 0.25 needs pair_style pd/bond compat pmb"), std::string::npos) << msg;
}

TEST(PairCoeff, TypeOutOfRange)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\npair_coeff 1 2 1.0 1.0 1.5");
  EXPECT_NE(msg.find("2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of bounds"), std::string::npos) << msg;
}

TEST(PairCoeff, EmptyTypeRange)
{
  Lmp l;
  // J range below I: no (I <= J) pair is set, the command would do nothing
  const std::string msg = l.err(k3DTwoTypes + "pair_style pd/bond\npair_coeff 2 *1 1.0 1.0 1.5");
  EXPECT_NE(msg.find("no type pair in 2 *1"), std::string::npos) << msg;
}

// an unset cross pair is mixed from the two diagonal ones (checked in test_pair_pd_bond)
TEST(PairCoeff, CrossPairNotSetIsMixed)
{
  Lmp l;
  const std::string msg = l.err(k3DTwoTypes + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\n"
                                              "pair_coeff 2 2 2.0 1.0 1.5\nrun 0");
  EXPECT_EQ(msg, "");
}

TEST(PairCoeff, DiagonalPairNotSetAtRun)
{
  Lmp l;
  // named by the pair style (LAMMPS's own check says only "All pair coeffs are not set")
  const std::string msg =
      l.err(k3DTwoTypes + "pair_style pd/bond\npair_coeff 1 1 1.0 1.0 1.5\nrun 0");
  EXPECT_NE(msg.find("no pair_coeff for types 2 2"), std::string::npos) << msg;
}

TEST(PairCoeff, NoPairCoeffAtRun)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond\nrun 0");
  EXPECT_NE(msg.find("All pair coeffs are not set"), std::string::npos) << msg;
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

/* ======================================================================
   compute pd/damage/atom
   ====================================================================== */

TEST(ComputeDamage, ExtraArgument)
{
  Lmp l;
  const std::string msg = l.err(k3D + kPair3D + "compute dmg all pd/damage/atom 1");
  EXPECT_NE(msg.find("compute pd/damage/atom"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 1 extra arguments"), std::string::npos) << msg;
}

TEST(ComputeDamage, WithoutPdPair)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style zero 1.0\npair_coeff * *\n"
                                      "compute dmg all pd/damage/atom\nrun 0");
  EXPECT_NE(msg.find("Compute pd/damage/atom requires a PDFRAC pair style"), std::string::npos)
      << msg;
}

/* ======================================================================
   fix pd/precrack
   ====================================================================== */

TEST(FixPrecrack, NoArguments)
{
  Lmp l;
  const std::string msg = l.err(k2D + kPair2D + "fix crack all pd/precrack");
  EXPECT_NE(msg.find("expected 'segment x1 y1 x2 y2' (2D) or 'rect ox oy oz ax ay az bx by bz'"),
            std::string::npos)
      << msg;
}

TEST(FixPrecrack, UnknownKeyword)
{
  Lmp l;
  const std::string msg = l.err(k2D + kPair2D + "fix crack all pd/precrack line 0 0 1 1");
  EXPECT_NE(msg.find("unknown keyword 'line', expected 'segment' or 'rect'"), std::string::npos)
      << msg;
}

TEST(FixPrecrack, SegmentIn3D)
{
  Lmp l;
  const std::string msg = l.err(k3D + kPair3D + "fix crack all pd/precrack segment 0 0 1 1");
  EXPECT_NE(msg.find("'segment' is for 2D; use 'rect' in 3D"), std::string::npos) << msg;
}

TEST(FixPrecrack, RectIn2D)
{
  Lmp l;
  const std::string msg =
      l.err(k2D + kPair2D + "fix crack all pd/precrack rect 1.5 -1 -1 0 10 0 0 0 10");
  EXPECT_NE(msg.find("'rect' is for 3D; use 'segment' in 2D"), std::string::npos) << msg;
}

TEST(FixPrecrack, SegmentTooFewValues)
{
  Lmp l;
  const std::string msg = l.err(k2D + kPair2D + "fix crack all pd/precrack segment 0 0 1");
  EXPECT_NE(msg.find("'segment' needs 4 values x1 y1 x2 y2"), std::string::npos) << msg;
}

TEST(FixPrecrack, SegmentTooManyValues)
{
  Lmp l;
  // the fifth number is read as the next keyword
  const std::string msg = l.err(k2D + kPair2D + "fix crack all pd/precrack segment 0 0 1 1 2");
  EXPECT_NE(msg.find("unknown keyword '2'"), std::string::npos) << msg;
}

TEST(FixPrecrack, SecondSegmentTooFewValues)
{
  Lmp l;
  const std::string msg =
      l.err(k2D + kPair2D + "fix crack all pd/precrack segment 0 0 1 1 segment 2 2");
  EXPECT_NE(msg.find("'segment' needs 4 values"), std::string::npos) << msg;
}

TEST(FixPrecrack, SegmentValueNotANumber)
{
  Lmp l;
  const std::string msg = l.err(k2D + kPair2D + "fix crack all pd/precrack segment 0 0 one 1");
  EXPECT_NE(msg.find("'one'"), std::string::npos) << msg;
}

TEST(FixPrecrack, RectTooFewValues)
{
  Lmp l;
  const std::string msg =
      l.err(k3D + kPair3D + "fix crack all pd/precrack rect 1.5 -1 -1 0 10 0 0 0");
  EXPECT_NE(msg.find("'rect' needs 9 values"), std::string::npos) << msg;
}

TEST(FixPrecrack, SegmentZeroLength)
{
  Lmp l;
  const std::string msg =
      l.err(k2D + kPair2D + "fix crack all pd/precrack segment 1.5 1.5 1.5 1.5");
  EXPECT_NE(msg.find("segment 1 has zero length"), std::string::npos) << msg;
}

TEST(FixPrecrack, SecondSegmentZeroLength)
{
  Lmp l;
  const std::string msg =
      l.err(k2D + kPair2D + "fix crack all pd/precrack segment 1.5 -1 1.5 2 segment 3 3 3 3");
  EXPECT_NE(msg.find("segment 2 has zero length"), std::string::npos) << msg;
}

TEST(FixPrecrack, RectParallelEdges)
{
  Lmp l;
  const std::string msg =
      l.err(k3D + kPair3D + "fix crack all pd/precrack rect 1.5 -1 -1 0 1 0 0 3 0");
  EXPECT_NE(msg.find("rect 1 has parallel or zero edge vectors"), std::string::npos) << msg;
}

TEST(FixPrecrack, RectZeroEdge)
{
  Lmp l;
  const std::string msg = l.err(k3D + kPair3D +
                                "fix crack all pd/precrack rect 1.5 -1 -1 0 10 0 0 0 10 "
                                "rect 0 0 0 0 0 0 1 0 0");
  EXPECT_NE(msg.find("rect 2 has parallel or zero edge vectors"), std::string::npos) << msg;
}

TEST(FixPrecrack, WithoutPdPair)
{
  Lmp l;
  const std::string msg = l.err(k2D + "pair_style zero 1.0\npair_coeff * *\n"
                                      "fix crack all pd/precrack segment 1.5 -1 1.5 10\nrun 0");
  EXPECT_NE(msg.find("Fix pd/precrack requires a PDFRAC pair style"), std::string::npos) << msg;
}

/* ======================================================================
   fix pd/nofail
   ====================================================================== */

TEST(FixNofail, ExtraArgument)
{
  Lmp l;
  const std::string msg = l.err(k3D + kPair3D + "fix keep all pd/nofail yes");
  EXPECT_NE(msg.find("fix pd/nofail"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 1 extra arguments"), std::string::npos) << msg;
}

TEST(FixNofail, WithoutPdPair)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style zero 1.0\npair_coeff * *\n"
                                      "fix keep all pd/nofail\nrun 0");
  EXPECT_NE(msg.find("Fix pd/nofail requires a PDFRAC pair style"), std::string::npos) << msg;
}

/* ======================================================================
   the internal fix, if a user names its style
   ====================================================================== */

TEST(FixFamily, UserFixWithArgument)
{
  Lmp l;
  const std::string msg = l.err(k3D + kPair3D + "fix fam all PD_FAMILY 1");
  EXPECT_NE(msg.find("PD_FAMILY"), std::string::npos) << msg;
  EXPECT_NE(msg.find("takes no arguments"), std::string::npos) << msg;
}

TEST(FixFamily, UserFixWithoutPdPair)
{
  Lmp l;
  const std::string msg =
      l.err(k3D + "pair_style zero 1.0\npair_coeff * *\nfix fam all PD_FAMILY\nrun 0");
  EXPECT_NE(msg.find("Fix PD_FAMILY requires a PDFRAC pair style"), std::string::npos) << msg;
}

// bonds are kept by atom ID between runs: new IDs would bond nodes to strangers
TEST(FixFamily, NewAtomIDsBetweenRunsAreAnError)
{
  for (const char *renumber : {"delete_atoms region corner", "reset_atom_ids"}) {
    Lmp l;
    l.ok(k3D + kPair3D + "run 0\nregion corner block INF 0.5 INF 0.5 INF 0.5\n" +
         (std::string(renumber) == "reset_atom_ids"
              ? "delete_atoms region corner compress no\nreset_atom_ids"
              : renumber));
    const std::string msg = l.err("run 0");
    EXPECT_TRUE(has(msg, "Fix PD_FAMILY:") && has(msg, "nodes have other atom IDs than when") &&
                has(msg, "compress no"))
        << renumber << ": " << msg;
  }
}
