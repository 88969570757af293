/* PDFRAC: crack tips from the set of cracked nodes (damage above a threshold) of a 2D body
   (or a plane of one). The cracked nodes are sorted into columns across the propagation
   direction; in each column they form runs (gaps wider than `gap` split them); runs of
   neighbouring columns that overlap connect into a tree rooted at the seed (the pre-crack
   tip). Its leaves are the tips, after stubs shorter than `min_branch` are pruned; the
   first node with two long branches is the branching point. Distances equal to 1e-7
   spacings are ties, broken alike whatever the round-off (mirror-image nodes). */
#ifndef PDFRAC_CORE_CRACK_TIPS_H
#define PDFRAC_CORE_CRACK_TIPS_H

#include <vector>

namespace pdfrac {

struct Point2 {
  double x, y;
};

struct CrackTipOptions {
  double seed_x = 0.0, seed_y = 0.0;    // where the crack starts (pre-crack tip)
  int axis = 0;                         // propagation along x (0) or y (1)
  int sign = 1;                         // towards + (1) or - (-1) along the axis
  double spacing = 1.0;                 // node spacing: the column width
  double gap = 2.0;                     // runs further apart than this are separate
  double min_branch = 4.0;              // shorter side branches are stubs
};

struct CrackTip {
  double x, y;
  double path;    // length of the crack path from the seed to the tip
};

struct CrackTipResult {
  std::vector<CrackTip> tips;    // sorted by their transverse coordinate
  double length = 0.0;           // total path length of the crack (all branches)
  bool branched = false;
  double branch_x = 0.0, branch_y = 0.0;
  double branch_angle = 0.0;    // degrees, between the two outermost branches
  int leading = -1;             // index of the tip furthest along the direction
};

CrackTipResult find_crack_tips(const std::vector<Point2> &cracked, const CrackTipOptions &opt);

}    // namespace pdfrac

#endif
