// A sparse nonlinear program as an interior-point solver needs it, with no physics and no solver:
// the interface between the multiple-shooting transcription and the IPOPT adapter.
// Thread safety: an implementation may cache its last point; one instance per solve.
#ifndef GAITOPT_TRANSCRIPTION_SPARSE_NLP_H_
#define GAITOPT_TRANSCRIPTION_SPARSE_NLP_H_

#include <Eigen/Core>
#include <vector>

namespace gaitopt {

// min f(z) subject to g_l <= g(z) <= g_u and z_l <= z <= z_u, with the constraint Jacobian and the
// lower triangle of the Hessian of the Lagrangian as (row, column, value) triplets in fixed orders.
class SparseNlp {
 public:
  virtual ~SparseNlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void Bounds(Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper, Eigen::VectorXd& g_lower,
                      Eigen::VectorXd& g_upper) const = 0;
  virtual const std::vector<int>& jacobian_rows() const = 0;
  virtual const std::vector<int>& jacobian_cols() const = 0;
  virtual const std::vector<int>& hessian_rows() const = 0;  // row >= column
  virtual const std::vector<int>& hessian_cols() const = 0;
  virtual double Cost(const Eigen::Ref<const Eigen::VectorXd>& z) = 0;
  virtual void CostGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                            Eigen::Ref<Eigen::VectorXd> gradient) = 0;
  virtual void Constraints(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> g) = 0;
  // Values in the order of jacobian_rows()/jacobian_cols().
  virtual void JacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double* values) = 0;
  // Hessian of sigma f + lambda^T g, in the order of hessian_rows()/hessian_cols().
  virtual void HessianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double sigma,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda, double* values) = 0;
};

}  // namespace gaitopt

#endif  // GAITOPT_TRANSCRIPTION_SPARSE_NLP_H_
