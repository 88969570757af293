/* Malformed compute pd/damage/atom commands must stop with an ERROR that names the cause
   (errors_input.h). */

#include "errors_input.h"

using namespace pdtest_errors;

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
