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

  // the lengths every step compares against, in one place
  struct Scales {
    double h;             // node spacing, the column width
    double tie;           // distances closer than this are equal
    double gap;           // runs further apart than this are separate
    double min_branch;    // shorter side branches are stubs
    int kmax_gap;         // how many columns back a run may still connect
  };

  Scales make_scales(const CrackTipOptions &opt)
  {
    const double h = opt.spacing;
    return {h, kTieFraction * h, opt.gap, opt.min_branch,
            std::max(1, (int) std::ceil(opt.gap / h))};
  }

  // the propagation frame: u along the direction from the seed, v across it
  struct Frame {
    double seed_u, seed_v;
    int axis, sign;

    double along(double x, double y) const { return sign * ((axis == 0 ? x : y) - seed_u); }
    double across(double x, double y) const { return (axis == 0 ? y : x) - seed_v; }
    void to_xy(double u, double v, double &x, double &y) const
    {
      const double a = seed_u + sign * u, b = seed_v + v;
      x = axis == 0 ? a : b;
      y = axis == 0 ? b : a;
    }
  };

  Frame make_frame(const CrackTipOptions &opt)
  {
    return {opt.axis == 0 ? opt.seed_x : opt.seed_y, opt.axis == 0 ? opt.seed_y : opt.seed_x,
            opt.axis, opt.sign};
  }

  using Column = std::vector<std::pair<double, double>>;    // (v, u) of its nodes
  using Columns = std::map<int, Column>;

  // the runs, which of them are in each column, and the tree they form
  struct Tree {
    std::vector<Run> runs;
    std::map<int, std::vector<int>> runs_of;    // run indices per column, in v order
    int root = -1;
    std::vector<int> in_tree;    // runs connected to the root, in the order they joined

    int live_children(int r) const
    {
      int n = 0;
      for (int c : runs[r].children)
        if (runs[c].alive) n++;
      return n;
    }
    bool is_leaf(int r) const
    {
      for (int c : runs[r].children)
        if (runs[c].alive) return false;
      return true;
    }
  };

  // columns of transverse coordinates, ahead of the seed (from half a spacing behind it)
  Columns sort_into_columns(const std::vector<Point2> &cracked, const Frame &f, double h)
  {
    Columns columns;
    for (const auto &p : cracked) {
      const double u = f.along(p.x, p.y);
      const double v = f.across(p.x, p.y);
      // a node on the border of two columns (a grid whose nodes lie half a spacing from the
      // seed's) goes to the one ahead, whatever its round-off
      const int column = (int) std::floor(u / h + 0.5 + kTieFraction);
      if (column < 0) continue;
      columns[column].push_back({v, u});
    }
    return columns;
  }

  // the run of the nodes [a, k) of a column sorted across
  Run make_run(int column, const Column &v, size_t a, size_t k, double tie)
  {
    Run r;
    r.column = column;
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
    return r;
  }

  // split each column, sorted across, where two neighbours are further apart than the gap
  void split_into_runs(Columns &columns, const Scales &s, Tree &t)
  {
    for (auto &col : columns) {
      auto &v = col.second;
      std::sort(v.begin(), v.end());
      size_t a = 0;
      for (size_t k = 1; k <= v.size(); k++)
        if (k == v.size() || v[k].first - v[k - 1].first > s.gap) {
          t.runs_of[col.first].push_back((int) t.runs.size());
          t.runs.push_back(make_run(col.first, v, a, k, s.tie));
          a = k;
        }
    }
  }

  // the root: the run nearest the seed in the first columns that touches it (-1 if none)
  int find_root(const Tree &t, const Scales &s)
  {
    int root = -1;
    for (auto &col : t.runs_of) {
      if (col.first > s.kmax_gap) break;
      for (int r : col.second)
        if (t.runs[r].vmin - s.gap <= 0.0 && t.runs[r].vmax + s.gap >= 0.0 &&
            (root < 0 || std::fabs(t.runs[r].vc) < std::fabs(t.runs[root].vc) - s.tie))
          root = r;
      if (root >= 0) break;
    }
    return root;
  }

  // the closest run of the tree that run r (in `column`) overlaps within the gap, in one of
  // the previous columns within the gap; -1 if none, else its distance in best_d
  int closest_parent(const Tree &t, int r, int column, const Scales &s, double &best_d)
  {
    int best = -1;
    best_d = 0.0;
    for (int i : t.in_tree) {
      const Run &p = t.runs[i];
      if (p.column >= column || column - p.column > s.kmax_gap) continue;
      if (t.runs[r].vmin - s.gap > p.vmax || t.runs[r].vmax + s.gap < p.vmin) continue;
      const double d = dist(column * s.h, t.runs[r].vc, p.column * s.h, p.vc);
      if (best < 0 || d < best_d - s.tie) {
        best = i;
        best_d = d;
      }
    }
    return best;
  }

  // grow the tree from the root column by column, each run joining its closest parent
  void grow_tree(Tree &t, const Scales &s)
  {
    Run &root = t.runs[t.root];
    root.path = dist(root.column * s.h, root.vc, 0.0, 0.0);
    t.in_tree = {t.root};
    const int root_column = root.column;
    for (auto &col : t.runs_of) {
      if (col.first <= root_column) continue;
      for (int r : col.second) {
        double best_d;
        const int best = closest_parent(t, r, col.first, s, best_d);
        if (best < 0) continue;
        t.runs[r].parent = best;
        t.runs[r].path = t.runs[best].path + best_d;
        t.runs[best].children.push_back(r);
        t.in_tree.push_back(r);
      }
    }
  }

  // the nearest ancestor of r with two live branches, -1 if none (r is on the main crack)
  int branching_ancestor(const Tree &t, int r)
  {
    int a = t.runs[r].parent;
    while (a >= 0 && t.live_children(a) < 2) a = t.runs[a].parent;
    return a;
  }

  // the shortest stub, a leaf within min_branch of its branching ancestor (returned in
  // fork); of two as long the later across, so that the first across stays, as it leads of
  // two as far. -1 if there is none
  int shortest_stub(const Tree &t, const Scales &s, int &fork)
  {
    int stub = -1;
    fork = -1;
    double shortest = 0.0;
    for (int r : t.in_tree) {
      if (!t.runs[r].alive || !t.is_leaf(r) || r == t.root) continue;
      const int a = branching_ancestor(t, r);
      if (a < 0) continue;
      const double length = t.runs[r].path - t.runs[a].path;
      if (length < s.min_branch && (stub < 0 || length <= shortest + s.tie)) {
        shortest = stub < 0 ? length : std::min(shortest, length);
        stub = r;
        fork = a;
      }
    }
    return stub;
  }

  // prune stubs one at a time, each up to its branching ancestor: removing one can turn
  // the fork into a plain run and lengthen the branches left
  void prune_stubs(Tree &t, const Scales &s)
  {
    for (;;) {
      int fork;
      const int stub = shortest_stub(t, s, fork);
      if (stub < 0) break;
      for (int r = stub; r != fork; r = t.runs[r].parent) t.runs[r].alive = false;
    }
  }

  // the tips (the fronts of the live leaves) and the total length of the live tree
  void collect_tips(const Tree &t, const Frame &f, CrackTipResult &res)
  {
    for (int r : t.in_tree) {
      if (!t.runs[r].alive) continue;
      const int p = t.runs[r].parent;
      res.length += p >= 0 ? t.runs[r].path - t.runs[p].path : t.runs[r].path;
      if (t.is_leaf(r)) {
        // the tip: the furthest cracked node of the last run of the branch
        CrackTip tip;
        f.to_xy(t.runs[r].ufar, t.runs[r].vfar, tip.x, tip.y);
        tip.path = t.runs[r].path;
        res.tips.push_back(tip);
      }
    }
    std::sort(res.tips.begin(), res.tips.end(), [&](const CrackTip &a, const CrackTip &b) {
      return f.axis == 0 ? a.y < b.y : a.x < b.x;
    });
  }

  // the leading tip: the furthest, the first across of equally far ones (mirror branches)
  int leading_tip(const std::vector<CrackTip> &tips, const Frame &f, double tie)
  {
    double best_u = -1e300;
    for (const auto &t : tips) best_u = std::max(best_u, f.along(t.x, t.y));
    for (size_t k = 0; k < tips.size(); k++)
      if (f.along(tips[k].x, tips[k].y) >= best_u - tie) return (int) k;
    return -1;
  }

  // the branching point: the live run closest to the root with two live branches, or -1
  int branching_run(const Tree &t)
  {
    int bp = -1;
    for (int r : t.in_tree)
      if (t.runs[r].alive && t.live_children(r) >= 2 &&
          (bp < 0 || t.runs[r].path < t.runs[bp].path))
        bp = r;
    return bp;
  }

  // the runs of the branch from bp's child c to its outermost leaf: at each run the child
  // furthest from bp's centre line
  std::vector<int> outermost_chain(const Tree &t, int c, int bp, double tie)
  {
    std::vector<int> chain;
    const double vbp = t.runs[bp].vc;
    for (int r = c; r >= 0;) {
      chain.push_back(r);
      int next = -1;
      for (int k : t.runs[r].children)
        if (t.runs[k].alive &&
            (next < 0 || std::fabs(t.runs[k].vc - vbp) > std::fabs(t.runs[next].vc - vbp) + tie))
          next = k;
      r = next;
    }
    return chain;
  }

  // the branches out of bp, sorted across by their last run
  std::vector<std::vector<int>> branches_out_of(const Tree &t, int bp, double tie)
  {
    std::vector<std::vector<int>> branches;
    for (int c : t.runs[bp].children)
      if (t.runs[c].alive) branches.push_back(outermost_chain(t, c, bp, tie));
    std::sort(branches.begin(), branches.end(),
              [&](const std::vector<int> &a, const std::vector<int> &b) {
                return t.runs[a.back()].vc < t.runs[b.back()].vc;
              });
    return branches;
  }

  // least squares v = a + b u through the centres of the runs pts
  void fit_line(const Tree &t, const std::vector<int> &pts, double h, double &a, double &b)
  {
    double su = 0.0, sv = 0.0, suu = 0.0, suv = 0.0;
    for (int r : pts) {
      const double u = t.runs[r].column * h, v = t.runs[r].vc;
      su += u;
      sv += v;
      suu += u * u;
      suv += u * v;
    }
    const double n = (double) pts.size();
    const double den = n * suu - su * su;
    b = den > 0.0 ? (n * suv - su * sv) / den : 0.0;
    a = (sv - b * su) / n;
  }

  // the branching point, angle and shared length, from the two outermost branches out of
  // bp. Close to the fork the two branches are one run (they overlap within the gap), so
  // the fork is where the lines fitted through them meet (bp itself lies between them)
  void measure_branching(const Tree &t, int bp, const Scales &s, const Frame &f,
                         CrackTipResult &res)
  {
    const std::vector<std::vector<int>> branches = branches_out_of(t, bp, s.tie);
    double a1, b1, a2, b2;
    fit_line(t, branches.front(), s.h, a1, b1);
    fit_line(t, branches.back(), s.h, a2, b2);
    double uf = t.runs[bp].column * s.h, vf = t.runs[bp].vc;
    if (b1 != b2) {
      const double u = (a2 - a1) / (b1 - b2);
      // a fork behind the root or ahead of the split is a poor fit: keep the split
      if (u >= t.runs[t.root].column * s.h && u <= uf) {
        uf = u;
        vf = a1 + b1 * u;
      }
    }
    res.branched = true;
    f.to_xy(uf, vf, res.branch_x, res.branch_y);
    double d = std::fabs(std::atan(b1) - std::atan(b2)) * 180.0 / 3.14159265358979323846;
    res.branch_angle = d > 180.0 ? 360.0 - d : d;
    // the stretch from the fork to the split belongs to every branch, not once to the stem
    const double shared = dist(uf, vf, t.runs[bp].column * s.h, t.runs[bp].vc);
    res.length += (t.live_children(bp) - 1) * shared;
  }
}    // namespace

CrackTipResult find_crack_tips(const std::vector<Point2> &cracked, const CrackTipOptions &opt)
{
  CrackTipResult res;
  const Scales s = make_scales(opt);
  const Frame f = make_frame(opt);

  Tree t;
  Columns columns = sort_into_columns(cracked, f, s.h);
  split_into_runs(columns, s, t);
  if (t.runs.empty()) return res;
  t.root = find_root(t, s);
  if (t.root < 0) return res;
  grow_tree(t, s);
  prune_stubs(t, s);

  collect_tips(t, f, res);
  res.leading = leading_tip(res.tips, f, s.tie);
  const int bp = branching_run(t);
  if (bp >= 0 && res.tips.size() >= 2) measure_branching(t, bp, s, f, res);
  return res;
}

}    // namespace pdfrac
