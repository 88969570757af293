/* PDFRAC: crack tips from cracked nodes (see crack_tips.h) */

#include "core/crack_tips.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace pdfrac {

namespace {
  // a run of cracked nodes in one column: transverse extent and centre
  struct Run {
    int column;
    double vmin, vmax, vc;
    double ufar, vfar;    // the run's front: its furthest node, or the middle of equal ones
    int parent = -1;
    std::vector<int> children;
    double path = 0.0;    // path length from the seed
    bool alive = true;
  };

  double dist(double u1, double v1, double u2, double v2)
  {
    return std::sqrt((u1 - u2) * (u1 - u2) + (v1 - v2) * (v1 - v2));
  }

  // distances equal to this fraction of the spacing are ties: mirror images in a symmetric
  // body differ by round-off only, which would otherwise pick the tip (and its side)
  constexpr double kTieFraction = 1.0e-7;
}    // namespace

CrackTipResult find_crack_tips(const std::vector<Point2> &cracked, const CrackTipOptions &opt)
{
  CrackTipResult res;
  const double h = opt.spacing;
  const double tie = kTieFraction * h;
  const double seed_u = opt.axis == 0 ? opt.seed_x : opt.seed_y;
  const double seed_v = opt.axis == 0 ? opt.seed_y : opt.seed_x;

  // columns of transverse coordinates, ahead of the seed (from half a spacing behind it)
  std::map<int, std::vector<std::pair<double, double>>> columns;    // (v, u) per column
  for (const auto &p : cracked) {
    const double u = opt.sign * ((opt.axis == 0 ? p.x : p.y) - seed_u);
    const double v = (opt.axis == 0 ? p.y : p.x) - seed_v;
    // a node on the border of two columns (a grid whose nodes lie half a spacing from the
    // seed's) goes to the one ahead, whatever its round-off
    const int column = (int) std::floor(u / h + 0.5 + kTieFraction);
    if (column < 0) continue;
    columns[column].push_back({v, u});
  }

  // runs per column
  std::vector<Run> runs;
  std::map<int, std::vector<int>> runs_of;
  for (auto &col : columns) {
    auto &v = col.second;
    std::sort(v.begin(), v.end());
    size_t a = 0;
    for (size_t k = 1; k <= v.size(); k++)
      if (k == v.size() || v[k].first - v[k - 1].first > opt.gap) {
        Run r;
        r.column = col.first;
        r.vmin = v[a].first;
        r.vmax = v[k - 1].first;
        r.vc = 0.5 * (r.vmin + r.vmax);
        r.ufar = v[a].second;
        for (size_t q = a; q < k; q++) r.ufar = std::max(r.ufar, v[q].second);
        // the nodes as far as the furthest share the front: their middle across
        double vsum = 0.0;
        int nfront = 0;
        for (size_t q = a; q < k; q++)
          if (v[q].second >= r.ufar - tie) {
            vsum += v[q].first;
            nfront++;
          }
        r.vfar = vsum / nfront;
        runs_of[col.first].push_back((int) runs.size());
        runs.push_back(r);
        a = k;
      }
  }
  if (runs.empty()) return res;

  // the root: the run nearest the seed in the first columns that touches it
  int root = -1;
  const int kmax_gap = std::max(1, (int) std::ceil(opt.gap / h));
  for (auto &col : runs_of) {
    if (col.first > kmax_gap) break;
    for (int r : col.second)
      if (runs[r].vmin - opt.gap <= 0.0 && runs[r].vmax + opt.gap >= 0.0 &&
          (root < 0 || std::fabs(runs[r].vc) < std::fabs(runs[root].vc) - tie))
        root = r;
    if (root >= 0) break;
  }
  if (root < 0) return res;

  // grow the tree column by column; a run joins the closest overlapping run of the tree
  // in one of the previous columns within the gap
  runs[root].path = dist(runs[root].column * h, runs[root].vc, 0.0, 0.0);
  std::vector<int> in_tree = {root};
  for (auto &col : runs_of) {
    if (col.first <= runs[root].column) continue;
    for (int r : col.second) {
      int best = -1;
      double best_d = 0.0;
      for (int t : in_tree) {
        const Run &p = runs[t];
        if (p.column >= col.first || col.first - p.column > kmax_gap) continue;
        if (runs[r].vmin - opt.gap > p.vmax || runs[r].vmax + opt.gap < p.vmin) continue;
        const double d = dist(col.first * h, runs[r].vc, p.column * h, p.vc);
        if (best < 0 || d < best_d - tie) {
          best = t;
          best_d = d;
        }
      }
      if (best < 0) continue;
      runs[r].parent = best;
      runs[r].path = runs[best].path + best_d;
      runs[best].children.push_back(r);
      in_tree.push_back(r);
    }
  }

  // leaves, and how far each is from its branching ancestor
  auto is_leaf = [&](int r) {
    for (int c : runs[r].children)
      if (runs[c].alive) return false;
    return true;
  };
  auto live_children = [&](int r) {
    int n = 0;
    for (int c : runs[r].children)
      if (runs[c].alive) n++;
    return n;
  };
  // prune stubs, leaves within min_branch of the nearest ancestor that branches: one at a
  // time, the shortest first (of two as long, the later across, so that the first across
  // stays, as it leads of two as far)
  for (;;) {
    int stub = -1, fork = -1;
    double shortest = 0.0;
    for (int r : in_tree) {
      if (!runs[r].alive || !is_leaf(r) || r == root) continue;
      int a = runs[r].parent;
      while (a >= 0 && live_children(a) < 2) a = runs[a].parent;
      if (a < 0) continue;    // no branching above: the main crack
      const double length = runs[r].path - runs[a].path;
      if (length < opt.min_branch && (stub < 0 || length <= shortest + tie)) {
        shortest = stub < 0 ? length : std::min(shortest, length);
        stub = r;
        fork = a;
      }
    }
    if (stub < 0) break;
    // remove the whole stub up to the branching ancestor
    for (int s = stub; s != fork; s = runs[s].parent) runs[s].alive = false;
  }

  // tips, length, leading tip
  auto to_xy = [&](double u, double v, double &x, double &y) {
    const double a = seed_u + opt.sign * u, b = seed_v + v;
    x = opt.axis == 0 ? a : b;
    y = opt.axis == 0 ? b : a;
  };
  for (int r : in_tree) {
    if (!runs[r].alive) continue;
    const int p = runs[r].parent;
    res.length += p >= 0 ? runs[r].path - runs[p].path : runs[r].path;
    if (is_leaf(r)) {
      // the tip: the furthest cracked node of the last run of the branch
      CrackTip t;
      to_xy(runs[r].ufar, runs[r].vfar, t.x, t.y);
      t.path = runs[r].path;
      res.tips.push_back(t);
    }
  }
  std::sort(res.tips.begin(), res.tips.end(), [&](const CrackTip &a, const CrackTip &b) {
    return opt.axis == 0 ? a.y < b.y : a.x < b.x;
  });
  // the leading tip: the furthest, the first across of equally far ones (mirror branches)
  auto along = [&](const CrackTip &t) { return opt.sign * ((opt.axis == 0 ? t.x : t.y) - seed_u); };
  double best_u = -1e300;
  for (const auto &t : res.tips) best_u = std::max(best_u, along(t));
  for (size_t k = 0; k < res.tips.size() && res.leading < 0; k++)
    if (along(res.tips[k]) >= best_u - tie) res.leading = (int) k;

  // branching point: the first run (in path order from the root) with two live branches.
  // Close to the fork the two branches are one run (they overlap within the gap), so the
  // fork is where the lines fitted through the two outermost branches meet.
  int bp = -1;
  for (int r : in_tree)
    if (runs[r].alive && live_children(r) >= 2 && (bp < 0 || runs[r].path < runs[bp].path)) bp = r;
  if (bp >= 0 && res.tips.size() >= 2) {
    // the runs of each branch out of bp, from bp's child to its outermost leaf
    std::vector<std::vector<int>> branches;
    for (int c : runs[bp].children) {
      if (!runs[c].alive) continue;
      std::vector<int> chain;
      for (int r = c; r >= 0;) {
        chain.push_back(r);
        int next = -1;
        for (int k : runs[r].children)    // follow the child furthest from the centre line
          if (runs[k].alive && (next < 0 || std::fabs(runs[k].vc - runs[bp].vc) >
                                                std::fabs(runs[next].vc - runs[bp].vc) + tie))
            next = k;
        r = next;
      }
      branches.push_back(chain);
    }
    std::sort(branches.begin(), branches.end(),
              [&](const std::vector<int> &a, const std::vector<int> &b) {
                return runs[a.back()].vc < runs[b.back()].vc;
              });
    // v = a + b u through each outermost branch (bp itself lies between the branches)
    auto fit = [&](const std::vector<int> &pts, double &a, double &b) {
      double su = 0.0, sv = 0.0, suu = 0.0, suv = 0.0;
      for (int r : pts) {
        const double u = runs[r].column * h, v = runs[r].vc;
        su += u;
        sv += v;
        suu += u * u;
        suv += u * v;
      }
      const double n = (double) pts.size();
      const double den = n * suu - su * su;
      b = den > 0.0 ? (n * suv - su * sv) / den : 0.0;
      a = (sv - b * su) / n;
    };
    double a1, b1, a2, b2;
    fit(branches.front(), a1, b1);
    fit(branches.back(), a2, b2);
    double uf = runs[bp].column * h, vf = runs[bp].vc;
    if (b1 != b2) {
      const double u = (a2 - a1) / (b1 - b2);
      // a fork behind the root or ahead of the split is a poor fit: keep the split
      if (u >= runs[root].column * h && u <= uf) {
        uf = u;
        vf = a1 + b1 * u;
      }
    }
    res.branched = true;
    to_xy(uf, vf, res.branch_x, res.branch_y);
    double d = std::fabs(std::atan(b1) - std::atan(b2)) * 180.0 / 3.14159265358979323846;
    res.branch_angle = d > 180.0 ? 360.0 - d : d;
    // the stretch from the fork to the split belongs to every branch, not once to the stem
    const double shared = dist(uf, vf, runs[bp].column * h, runs[bp].vc);
    res.length += (live_children(bp) - 1) * shared;
  }
  return res;
}

}    // namespace pdfrac
