// Private to analytic/: what the slope's walk and its pendular run both use (docs/collisional.md,
// "On a slope").
#ifndef GAITOPT_ANALYTIC_SLOPE_ARC_H_
#define GAITOPT_ANALYTIC_SLOPE_ARC_H_

namespace gaitopt::slope_arc {

// int_0^beta dpsi / sqrt(c + 4 sin^2(psi/2)), c > 0: the time from the top of the arc to beta at
// top speed sqrt(c) (W3).
double TimeFromTop(double c, double beta);
// The time on the unit arc from alpha to beta (alpha < beta) at least speed squared c, either side of
// the top (S6).
double SegmentTime(double c, double alpha, double beta);
// Throws std::invalid_argument, naming `what`, where V, D or G is out of range.
void CheckSlope(double speed, double step_length, double slope, const char* what);

}  // namespace gaitopt::slope_arc

#endif  // GAITOPT_ANALYTIC_SLOPE_ARC_H_
