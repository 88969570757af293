/* Malformed fix pd/precrack and fix pd/nofail commands must stop with an ERROR that names
   the offending keyword or value (errors_input.h); the controls run correct input. */

#include "errors_input.h"

using namespace pdtest_errors;

/* ======================================================================
   controls: correct input runs and cuts (or protects) bonds
   ====================================================================== */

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
