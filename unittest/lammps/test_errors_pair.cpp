/* Malformed pair_style pd/bond and pair_coeff commands must stop with an ERROR that names
   the offending keyword or value (errors_input.h); the controls run correct input. */

#include "errors_input.h"

using namespace pdtest_errors;

/* ======================================================================
   controls: correct input runs and builds bonds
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

/* ======================================================================
   pair_style pd/bond
   ====================================================================== */

TEST(PairStyle, UnknownKeyword)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/bond bogus 1");
  EXPECT_NE(msg.find("unknown keyword 'bogus'"), std::string::npos) << msg;
  EXPECT_TRUE(has(
      msg, "model, thickness, volume, kernel, contact, surface, damage, storage, unstable, compat, "
           "horizons, patch or stencil"))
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
