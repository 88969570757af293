/* The internal fix PD_FAMILY, if a user names its style, and bonds kept by atom ID between
   runs: an ERROR that names the cause (errors_input.h). */

#include "errors_input.h"

using namespace pdtest_errors;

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

// the sharp stable time step linearises bond-based forces: pd/lps asks for the other bound
TEST(FixFamily, SharpTimestepOfAStateBasedSolidIsAnError)
{
  Lmp l;
  const std::string msg = l.err(k3D + "pair_style pd/lps\npair_coeff 1 1 1.0 0.25 1.0 1.5\n"
                                      "run 0\nprint \"$(f_PD_FAMILY[4])\"");
  EXPECT_NE(msg.find("f_PD_FAMILY[4], the sharp stable time step, is computed for the "
                     "bond-based pair style pd/bond, not for pd/lps"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("use f_PD_FAMILY[3]"), std::string::npos) << msg;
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
