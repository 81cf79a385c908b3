// Richardson extrapolation of C(n) to 1/n -> 0 and the observed order of convergence
// (docs/transcription.md, "Starts, grids and extrapolation").
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "optimize/internal.h"
#include "optimize/optimize.h"

namespace gaitopt {

double ExtrapolateCost(const std::vector<double>& grid_sizes, const std::vector<double>& costs, int order) {
  const int points = order + 1;
  if (order < 1 || grid_sizes.size() != costs.size() || static_cast<int>(costs.size()) < points) {
    throw std::invalid_argument("extrapolation needs order + 1 grid sizes with a cost each");
  }
  // Solve C(n_i) = C_inf + sum_k a_k n_i^-k through the last `points` grids.
  Eigen::MatrixXd a(points, points);
  Eigen::VectorXd b(points);
  const int first = static_cast<int>(costs.size()) - points;
  for (int i = 0; i < points; ++i) {
    const double inv = 1.0 / grid_sizes[first + i];
    for (int k = 0; k < points; ++k) a(i, k) = std::pow(inv, k);
    b[i] = costs[first + i];
  }
  return a.fullPivLu().solve(b)[0];
}

// The last three costs differ by less than 1e-9 (relative): a series that no longer changes
// (impulsive running, exact at any N) has no order to observe.
bool LastThreeAreFlat(const std::vector<double>& costs) {
  const size_t last = costs.size() - 1;
  return std::abs(costs[last - 2] - costs[last]) <= 1e-9 * std::abs(costs[last]);
}

std::optional<double> ObservedOrder(const std::vector<double>& grid_sizes, const std::vector<double>& costs) {
  if (grid_sizes.size() != costs.size() || costs.size() < 3) {
    throw std::invalid_argument("the observed order needs three grid sizes with a cost each");
  }
  const size_t last = costs.size() - 1;
  const double n1 = grid_sizes[last - 2], n2 = grid_sizes[last - 1], n3 = grid_sizes[last];
  if (!(n1 < n2 && n2 < n3)) throw std::invalid_argument("the observed order needs increasing grid sizes");
  if (LastThreeAreFlat(costs)) return std::nullopt;
  const double ratio = (costs[last - 2] - costs[last - 1]) / (costs[last - 1] - costs[last]);
  // g(p) = (N1^-p - N2^-p) / (N2^-p - N3^-p) increases with p; for a doubling g(p) = 2^p.
  const auto g = [&](double p) {
    return (std::pow(n1, -p) - std::pow(n2, -p)) / (std::pow(n2, -p) - std::pow(n3, -p));
  };
  double lo = 1.0 / 16, hi = 16.0;
  if (!std::isfinite(ratio) || ratio < g(lo) || ratio > g(hi)) return std::nullopt;
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (g(mid) < ratio ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace gaitopt
