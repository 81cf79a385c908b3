// Private to solvers/ipopt/: the force scaling of IPOPT's warm starts of impulsive gaits
// (docs/transcription.md, "Warm starts of impulsive gaits"). Not thread-safe on its own: the
// IpoptApplication and the SparseNlp are the caller's, used under its lock.
#ifndef GAITOPT_SOLVERS_IPOPT_FORCE_SCALING_H_
#define GAITOPT_SOLVERS_IPOPT_FORCE_SCALING_H_

#include <Eigen/Core>
#include <IpIpoptApplication.hpp>
#include <vector>

#include "model/problem.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "transcription/sparse_nlp.h"

namespace gaitopt {

// IPOPT's gradient-based row scaling computed in the scaled variables x~ = d x, at `start`.
void GradientBasedScaling(SparseNlp& nlp, const Eigen::VectorXd& start, const std::vector<double>& d,
                          Ipopt::Number& obj_scaling, Ipopt::Index m, Ipopt::Number* g_scaling);

// The variables' scales of a warm start from w0 whose stance is below `below` of the period; empty
// where IPOPT's own scaling stands.
std::vector<double> ForceScaling(const GaitProblem& problem, const Eigen::VectorXd& w0, double below);

// Sets IPOPT up for a solve with `scaling` (user-scaling, tol / d), and back (DropForceScaling).
void UseForceScaling(Ipopt::IpoptApplication& app, const std::vector<double>& scaling,
                     const IpoptOptions& options);
void DropForceScaling(Ipopt::IpoptApplication& app, const IpoptOptions& options);

}  // namespace gaitopt

#endif  // GAITOPT_SOLVERS_IPOPT_FORCE_SCALING_H_
