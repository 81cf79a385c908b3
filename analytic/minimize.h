// Private to analytic/: the one-dimensional minimisation of a piecewise smooth cost (a kink where
// the optimal gait changes), as the pendular family's angle, the least weighted cost over slopes
// and the free step length use it. Thread safety: a pure function of its arguments.
#ifndef GAITOPT_ANALYTIC_MINIMIZE_H_
#define GAITOPT_ANALYTIC_MINIMIZE_H_

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cstdint>
#include <utility>

namespace gaitopt {

// MinimizeOnGrid's second half, for a caller that sampled the grid itself (several functions of one
// expensive evaluation): Brent's method to `bits` bits between sample `best`'s neighbours, and
// (x, f(x)) where it is lower than best_value, else that sample.
template <class F>
std::pair<double, double> RefineGridMinimum(const F& f, double lo, double hi, int samples, int best,
                                            double best_value, int bits) {
  const auto at = [&](int i) { return lo + (hi - lo) * i / samples; };
  std::uintmax_t iterations = 200;
  const auto refined = boost::math::tools::brent_find_minima(
      f, at(std::max(best - 1, 0)), at(std::min(best + 1, samples)), bits, iterations);
  if (refined.second < best_value) return refined;
  return {at(best), best_value};
}

// The least of f over [lo, hi]: f at lo + (hi - lo) i / samples for i = 0..samples, then Brent's
// method to `bits` bits between the least sample's neighbours (the grid finds the right smooth
// piece, Brent's method its minimum). Returns (x, f(x)): Brent's point where it is lower than the
// least sample, else that sample. f may return +infinity where it is not defined.
template <class F>
std::pair<double, double> MinimizeOnGrid(const F& f, double lo, double hi, int samples, int bits) {
  const auto at = [&](int i) { return lo + (hi - lo) * i / samples; };
  int best = 0;
  double best_value = f(lo);
  for (int i = 1; i <= samples; ++i) {
    const double value = f(at(i));
    if (value < best_value) best = i, best_value = value;
  }
  return RefineGridMinimum(f, lo, hi, samples, best, best_value, bits);
}

}  // namespace gaitopt

#endif  // GAITOPT_ANALYTIC_MINIMIZE_H_
