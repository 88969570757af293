/* the lattice stencil of core/lattice_stencil.h against the row loop of core/bond_loop.h on
   one block of a simple cubic lattice: the stencil takes the bonds whose entry is their grid
   row's (or apart from it by round-off), leaves the others (another entry, a lattice
   mismatch) to the rows; stencil + rows give the forces, energy, virial and broken bonds
   of the rows alone, also after the nodes are renumbered (refresh) and after a node leaves
   the stencil (a migration) or a bond breaks in a step of the rows alone (forget) */

#include "core/bond_loop.h"
#include "core/lattice_stencil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

using pdfrac::BondCoef;
using pdfrac::LatticeStencil;

const int NX = 19, NY = 9, NZ = 7;
const double A = 0.5, V = A * A * A, DELTA = 2.2 * A, C = 3.0e4, S0 = 0.02;

// the block: nodes in cells (i, j, k), bonds within delta stored on the node from which the
// partner is in the lower half space; the table has one entry per bond length, a second per
// length for the bottom layer's bonds (another coefficient: a "surface"), copies apart by
// 1e-15 and by 1e-6 (relative), and no-fail twins (entry 2k + 1)
struct Block {
  int n = NX * NY * NZ;
  std::vector<double> x0, x, vol;
  std::vector<int> type;
  std::vector<std::int64_t> tag;
  std::vector<std::vector<std::int64_t>> partner;
  std::vector<std::vector<std::uint16_t>> entry;
  std::vector<BondCoef> coefs;
  long far_off = 0;    // bonds whose entry is 1e-6 off (must stay in the rows)

  int node(int i, int j, int k) const { return i + NX * (j + NY * k); }

  std::uint16_t add_entry(double r0, double coef)
  {
    const BondCoef e{1.0 / r0, coef, coef * V, S0, 0.0, r0, 1.0, false, 0, V};
    coefs.push_back(e);
    coefs.push_back(e);
    coefs.back().nofail = true;
    return (std::uint16_t)(coefs.size() - 2);
  }

  explicit Block(unsigned seed)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < NZ; k++)
      for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
          x0.insert(x0.end(), {0.3 + A * i, -1.0 + A * j, 2.0 + A * k});
          vol.push_back(V);
          type.push_back(1);
          tag.push_back((std::int64_t) tag.size() + 1);
        }
    partner.resize(n);
    entry.resize(n);
    std::vector<std::pair<double, std::uint16_t>> by_length, bottom, near, far;
    auto find = [&](std::vector<std::pair<double, std::uint16_t>> &list, double r0, double coef) {
      for (auto &p : list)
        if (p.first == r0) return p.second;
      list.emplace_back(r0, add_entry(r0, coef));
      return list.back().second;
    };
    const int m = 3;
    for (int k = 0; k < NZ; k++)
      for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
          const int a = node(i, j, k);
          for (int dk = -m; dk <= 0; dk++)
            for (int dj = -m; dj <= m; dj++)
              for (int di = -m; di <= m; di++) {
                const bool lower = dk < 0 || (dk == 0 && (dj < 0 || (dj == 0 && di < 0)));
                const int pi = i + di, pj = j + dj, pk = k + dk;
                if (!lower || pi < 0 || pi >= NX || pj < 0 || pj >= NY || pk < 0) continue;
                const double r0 = A * std::sqrt((double) (di * di + dj * dj + dk * dk));
                if (r0 > DELTA) continue;
                const double c = C * (1.0 + 0.1 * r0);
                std::uint16_t e;
                const double pick = u(rng);
                if (pk == 0)
                  e = find(bottom, r0, 1.3 * c);
                else if (pick < 0.05)
                  e = find(near, r0, c * (1.0 + 1e-15));
                else if (pick < 0.08) {
                  e = find(far, r0, c * (1.0 + 1e-6));
                  far_off++;
                } else
                  e = find(by_length, r0, c);
                if (pick > 0.97) e++;    // no-fail
                partner[a].push_back(node(pi, pj, pk));
                entry[a].push_back(e);
              }
        }
    // a smooth field and a shear band across the middle in which bonds break
    x = x0;
    for (int q = 0; q < n; q++) {
      const double X = x0[3 * q] - 0.3, Y = x0[3 * q + 1] + 1.0;
      x[3 * q] += 0.004 * Y;
      x[3 * q + 1] += 0.003 * X;
      x[3 * q + 2] += 0.12 * A * std::tanh((X - 0.5 * A * NX) / A) + 0.001 * u(rng);
    }
  }
};

// the rows as the loop reads them (pointers into a Block's vectors)
struct Rows {
  std::vector<const std::int64_t *> p;
  std::vector<const std::uint16_t *> e;
  std::vector<int> nbond, zeros;
  explicit Rows(const Block &b)
  {
    for (int i = 0; i < b.n; i++) {
      p.push_back(b.partner[i].data());
      e.push_back(b.entry[i].data());
      nbond.push_back((int) b.partner[i].size());
    }
    zeros.assign(b.n, 0);
  }
};

struct Result {
  std::vector<double> f;
  double eng = 0.0, virial[6] = {0, 0, 0, 0, 0, 0};
  std::int64_t nbreak = 0;
  std::set<std::pair<std::int64_t, std::int64_t>> intact;    // (tag, partner tag) left
};

// the row loop over [0, end[i]) of every row (end: nullptr for all), energy and virial
void row_loop(Block &b, const int *end, Result &res)
{
  Rows rows(b);
  pdfrac::BondLoopInput<std::int64_t> in{};
  in.x = b.x.data();
  in.vfrac = b.vol.data();
  in.type = b.type.data();
  in.tag = b.tag.data();
  in.nall = b.n;
  in.nbond = rows.nbond.data();
  in.partner = rows.p.data();
  in.no_bonds_before = rows.zeros.data();
  in.maxbond = 64;
  in.uniform_volume = true;
  in.eflag_global = in.vflag_global = in.vflag_either = true;
  std::vector<double> partner_rows(4 * b.n + 8, 0.0);
  double *frows[1] = {res.f.data()};
  pdfrac::BondLoopOutput out;
  out.f = frows;
  out.partner = partner_rows.data();
  out.end_of = end;
  std::vector<int> split(end ? end : rows.nbond.data(), (end ? end : rows.nbond.data()) + b.n);
  const pdfrac::TableGeometry geometry{b.coefs.data(), rows.e.data()};
  // (bonds removed as FixPDFamily does with a split row: each part stays apart)
  auto remove = [&](int i, const int *gone, int ngone) {
    for (int q = ngone - 1; q >= 0; q--) {
      const int last = (int) b.partner[i].size() - 1, first_last = split[i] - 1;
      auto move = [&](int from, int to) {
        b.partner[i][to] = b.partner[i][from];
        b.entry[i][to] = b.entry[i][from];
      };
      if (gone[q] >= split[i])
        move(last, gone[q]);
      else {
        move(first_last, gone[q]);
        move(last, first_last);
        split[i]--;
      }
      b.partner[i].pop_back();
      b.entry[i].pop_back();
    }
  };
  pdfrac::run_bond_loop<3, pdfrac::CriticalStretch, pdfrac::LinearBondForce, pdfrac::TableGeometry,
                        1, 1>(in, 0, b.n, out, geometry, remove);
  res.eng += out.eng;
  for (int k = 0; k < 6; k++) res.virial[k] += out.virial[k];
  res.nbreak += out.nbreak;
  if (end) std::copy(split.begin(), split.end(), const_cast<int *>(end));
}

void record_intact(const Block &b, Result &res)
{
  for (int i = 0; i < b.n; i++)
    for (auto j : b.partner[i]) res.intact.emplace(b.tag[i], b.tag[j]);
}

Result rows_only(Block b)
{
  Result res;
  res.f.assign(3 * b.n, 0.0);
  row_loop(b, nullptr, res);
  record_intact(b, res);
  return res;
}

// moves the marked bonds of every row to its end (in their order); returns the splits
std::vector<int> partition(Block &b, const std::vector<std::vector<unsigned char>> &marks)
{
  std::vector<int> split(b.n);
  for (int i = 0; i < b.n; i++) {
    std::vector<std::int64_t> p;
    std::vector<std::uint16_t> e;
    for (int pass = 0; pass < 2; pass++)
      for (size_t q = 0; q < b.partner[i].size(); q++)
        if (marks[i][q] == pass) {
          p.push_back(b.partner[i][q]);
          e.push_back(b.entry[i][q]);
        }
    split[i] = (int) std::count(marks[i].begin(), marks[i].end(), 0);
    b.partner[i] = p;
    b.entry[i] = e;
  }
  return split;
}

long build(LatticeStencil &s, Block &b, std::vector<int> &split)
{
  Rows rows(b);
  std::vector<unsigned char> candidate(b.n, 1);
  std::vector<std::vector<unsigned char>> marks(b.n);
  for (int i = 0; i < b.n; i++) marks[i].assign(b.partner[i].size(), 0);
  const long taken =
      s.build(b.n, b.n, b.x0.data(), candidate.data(), rows.nbond.data(), rows.p.data(),
              rows.e.data(), b.coefs.data(), [&](int i, int q) { marks[i][q] = 1; });
  split = partition(b, marks);
  return taken;
}

// one step of stencil + rows: the stencil's broken bonds leave the rows' second parts
Result stencil_step(LatticeStencil &s, Block &b, std::vector<int> &split)
{
  Result res;
  res.f.assign(3 * b.n, 0.0);
  pdfrac::StencilStep step;
  s.run(b.x.data(), res.f.data(), b.coefs.data(), V, step, true);
  for (const auto &p : step.broken) {
    const int i = p.first;
    for (size_t q = split[i]; q < b.partner[i].size(); q++)
      if (b.partner[i][q] == p.second) {
        b.partner[i][q] = b.partner[i].back();
        b.entry[i][q] = b.entry[i].back();
        b.partner[i].pop_back();
        b.entry[i].pop_back();
        break;
      }
  }
  // the stencil's energy is per pair of nodes as the rows' (eflag_global: W_i + W_j)
  res.eng = step.energy;
  for (int k = 0; k < 6; k++) res.virial[k] = step.virial[k];
  res.nbreak = step.nbreak;
  row_loop(b, split.data(), res);
  record_intact(b, res);
  return res;
}

double max_abs(const std::vector<double> &v)
{
  double m = 0.0;
  for (double a : v) m = std::max(m, std::fabs(a));
  return m;
}

void expect_same(const Result &a, const Result &ref)
{
  double df = 0.0;
  for (size_t q = 0; q < ref.f.size(); q++) df = std::max(df, std::fabs(a.f[q] - ref.f[q]));
  EXPECT_LT(df, 1e-12 * max_abs(ref.f));
  EXPECT_EQ(a.nbreak, ref.nbreak);
  EXPECT_TRUE(a.intact == ref.intact);
  EXPECT_NEAR(a.eng, ref.eng, 1e-12 * std::fabs(ref.eng));
  for (int k = 0; k < 6; k++)
    EXPECT_NEAR(a.virial[k], ref.virial[k], 1e-11 * std::fabs(ref.virial[0]));
}

}    // namespace

TEST(LatticeStencil, TakesTheRowsBondsAndGivesTheRowLoopsForcesAndBreaks)
{
  for (bool plain : {true, false}) {
    SCOPED_TRACE(plain ? "plain kernel" : "the CPU's kernel");
    Block b(11);
    const Result ref = rows_only(b);
    ASSERT_GT(ref.nbreak, 100) << "the shear band must break bonds";

    LatticeStencil s;
    s.use_plain_kernel(plain);
    std::vector<int> split;
    const long taken = build(s, b, split);
    long all = 0;
    for (int i = 0; i < b.n; i++) all += (long) b.partner[i].size();
    EXPECT_DOUBLE_EQ(s.spacing(), A);
    // everything but the entries 1e-6 off their row's (and the rows' minority entries)
    EXPECT_GT(taken, all - b.far_off - all / 10);
    EXPECT_LE(taken, all - b.far_off);
    expect_same(stencil_step(s, b, split), ref);
  }
}

TEST(LatticeStencil, RefreshAfterRenumberingAndNodesThatLeaveGiveTheSameStep)
{
  for (bool plain : {true, false}) {
    SCOPED_TRACE(plain ? "plain kernel" : "the CPU's kernel");
    Block b(5);
    LatticeStencil s;
    s.use_plain_kernel(plain);
    std::vector<int> split;
    build(s, b, split);
    const long taken = s.bonds();

    // renumber the nodes (as sorting does), the rows keep their order; one node's row is not
    // split any more (a migration): its cell's bonds leave the stencil, all of its row is
    // the row loop's
    const int gone = b.node(9, 4, 3);
    std::vector<int> order(b.n);
    std::iota(order.begin(), order.end(), 0);
    std::mt19937 rng(3);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> where(b.n);
    for (int q = 0; q < b.n; q++) where[order[q]] = q;
    Block r = b;
    std::vector<int> rsplit(b.n);
    for (int q = 0; q < b.n; q++) {
      const int old = order[q];
      for (int d = 0; d < 3; d++) {
        r.x0[3 * q + d] = b.x0[3 * old + d];
        r.x[3 * q + d] = b.x[3 * old + d];
      }
      r.tag[q] = b.tag[old];
      r.partner[q] = b.partner[old];
      for (auto &j : r.partner[q]) j = where[j];
      r.entry[q] = b.entry[old];
      rsplit[q] = old == gone ? (int) r.partner[q].size() : split[old];
    }
    const int gone_now = where[gone];
    const long gone_bonds = (long) b.partner[gone].size() - split[gone];
    std::vector<unsigned char> candidate(r.n, 1);
    s.refresh(r.n, r.n, r.x0.data(), candidate.data(), [&](int i) { return i != gone_now; });
    EXPECT_EQ(s.bonds(), taken - gone_bonds);

    // a bond breaks in a step of the rows alone: forget takes it from the stencil
    const int i = where[b.node(3, 3, 3)];
    ASSERT_GT((int) r.partner[i].size(), rsplit[i]);
    const int j = (int) r.partner[i].back();
    EXPECT_TRUE(s.forget(i, j));
    EXPECT_FALSE(s.forget(i, j));
    r.partner[i].pop_back();
    r.entry[i].pop_back();
    EXPECT_EQ(s.bonds(), taken - gone_bonds - 1);

    // stencil + rows = rows alone, on the renumbered set
    Block rows = r;
    const Result ref = rows_only(rows);
    expect_same(stencil_step(s, r, rsplit), ref);
  }
}

// a node that vanishes (deleted, or beyond the ghosts) leaves its partners' stencil bonds
// without a node: refresh counts them, for the caller to find out from the rows
TEST(LatticeStencil, RefreshCountsTheBondsToAVanishedNode)
{
  Block b(5);
  LatticeStencil s;
  std::vector<int> split;
  build(s, b, split);
  const int gone = b.node(4, 2, 2);
  long into_gone = 0;
  for (int i = 0; i < b.n; i++)
    for (int k = split[i]; k < (int) b.partner[i].size(); k++)
      if (i != gone && (int) b.partner[i][k] == gone) into_gone++;
  ASSERT_GT(into_gone, 0);
  std::vector<unsigned char> candidate(b.n, 1);
  EXPECT_EQ(s.refresh(b.n, b.n, b.x0.data(), candidate.data(), [](int) { return true; }), 0);
  candidate[gone] = 0;
  EXPECT_EQ(s.refresh(b.n, b.n, b.x0.data(), candidate.data(), [](int) { return true; }),
            into_gone);
}

TEST(LatticeStencil, NodesOffTheLatticeAndOtherVolumesStayInTheRows)
{
  Block b(2);
  // one node moved off its lattice point in the reference: none of its bonds is the
  // stencil's; a node that is not a candidate (another volume) neither
  const int off = b.node(7, 4, 3), other = b.node(12, 2, 5);
  b.x0[3 * off] += 0.01 * A;
  LatticeStencil s;
  Rows rows(b);
  std::vector<unsigned char> candidate(b.n, 1);
  candidate[other] = 0;
  std::set<std::pair<int, int>> marked;
  s.build(b.n, b.n, b.x0.data(), candidate.data(), rows.nbond.data(), rows.p.data(), rows.e.data(),
          b.coefs.data(), [&](int i, int q) { marked.emplace(i, q); });
  EXPECT_GT(marked.size(), 1000u);
  for (const auto &m : marked) {
    const int j = (int) b.partner[m.first][m.second];
    EXPECT_TRUE(m.first != off && j != off && m.first != other && j != other);
  }
}
