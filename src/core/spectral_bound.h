/* PDFRAC: the sharp stable time step of explicit central differences (velocity Verlet):
   dt_crit = 2 / omega_max, with omega_max^2 the largest eigenvalue of the linearised
   equations of motion M u'' = -K u. The Silling-Askari bound takes every bond at its
   worst phase at once and is sufficient, not sharp (about 1.7 times too small on square
   grids in 2D and 2.0 times on cubic grids in 3D at m = 3-4). Here omega_max^2 comes from
   Lanczos iterations on M^-1/2 K M^-1/2, whose largest Ritz value approaches it from below:
   the step it gives is the sharp bound from above, by the relative change of the last
   iterations (the caller takes a fraction of it, as of any bound). */
#ifndef PDFRAC_CORE_SPECTRAL_BOUND_H
#define PDFRAC_CORE_SPECTRAL_BOUND_H

#include <cstdint>
#include <functional>
#include <vector>

namespace pdfrac {

// the largest eigenvalue of the symmetric tridiagonal matrix with diagonal a (n) and
// off-diagonal b (n - 1), by bisection on Sturm counts (to round-off)
double tridiagonal_largest_eigenvalue(const std::vector<double> &a, const std::vector<double> &b);

struct LanczosSettings {
  int max_iterations = 400;
  int min_iterations = 20;
  // stop once the largest Ritz value grew by less than tolerance (relative) over the
  // last `window` iterations
  double tolerance = 1.0e-5;
  int window = 10;
};

struct LanczosResult {
  double lambda_max = 0.0;     // largest Ritz value: at most the largest eigenvalue
  double last_change = 0.0;    // its relative growth over the last window
  int iterations = 0;
  bool converged = false;    // tolerance met, or an invariant subspace found (exact)
};

// what the iteration needs of the operator: y -> A y on this rank's n entries (A symmetric
// positive semi-definite over all ranks' entries), and the sum of a value over all ranks;
// both are called on every rank at every iteration, also on a rank with n = 0
struct SpectralOperator {
  std::function<void(const double *y, double *ay)> apply;
  std::function<double(double)> sum_all;
};

// the largest eigenvalue of A from the start vector start (n entries on this rank; not
// zero on all ranks); every rank calls it with the same settings
LanczosResult largest_eigenvalue(const SpectralOperator &op, std::vector<double> start,
                                 const LanczosSettings &settings = LanczosSettings());

// a start vector entry from a node's ID and component, the same on any number of ranks
// (a hash to [-1, 1]): no eigenvector of a lattice is orthogonal to it by symmetry
double start_entry(std::uint64_t id, int component);

// central differences are stable for omega dt < 2: the time step of omega_max^2
double critical_timestep(double lambda_max);

}    // namespace pdfrac

#endif
