#pragma once
/// A DenseQp handed to Ipopt through the project's adapter (tests/ fixture for the dense QP
/// solver's cross-check and benchmark).
#include <vector>

#include "core/types.h"
#include "motion/frame/dense_qp.h"
#include "motion/nlp_problem.h"

namespace skinbot::motion {

/// A DenseQp as an NlpProblem for Ipopt: g(x) = [A_eq x; A_in x] with bounds [b_eq, b_eq] and
/// [b_in, +inf]; dense Jacobian and dense lower-triangle Hessian.
class DenseQpNlp : public NlpProblem {
 public:
  explicit DenseQpNlp(const DenseQp& qp) : qp_(qp) {
    A_.resize(qp.A_eq.rows() + qp.A_in.rows(), qp.H.rows());
    if (qp.A_eq.rows() > 0) A_.topRows(qp.A_eq.rows()) = qp.A_eq;
    if (qp.A_in.rows() > 0) A_.bottomRows(qp.A_in.rows()) = qp.A_in;
  }
  NlpSizes sizes() const override {
    const int n = static_cast<int>(A_.cols()), m = static_cast<int>(A_.rows());
    return {n, m, n * m, n * (n + 1) / 2};
  }
  void bounds(Eigen::Ref<VecX> xl, Eigen::Ref<VecX> xu, Eigen::Ref<VecX> gl,
              Eigen::Ref<VecX> gu) const override {
    xl.setConstant(-kNlpInfinity);
    xu.setConstant(kNlpInfinity);
    const auto me = qp_.A_eq.rows(), mi = qp_.A_in.rows();
    gl.head(me) = qp_.b_eq;
    gu.head(me) = qp_.b_eq;
    gl.tail(mi) = qp_.b_in;
    gu.tail(mi).setConstant(kNlpInfinity);
  }
  void initialPoint(Eigen::Ref<VecX> x0) const override { x0.setZero(); }
  bool objective(const Eigen::Ref<const VecX>& x, bool, double& f) override {
    f = 0.5 * x.dot(qp_.H * x) + qp_.g.dot(x);
    return true;
  }
  bool gradient(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> grad) override {
    grad = qp_.H * x + qp_.g;
    return true;
  }
  bool constraints(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> g) override {
    g = A_ * x;
    return true;
  }
  void jacobianStructure(std::vector<int>& r, std::vector<int>& c) const override {
    r.clear();
    c.clear();
    for (int i = 0; i < A_.rows(); ++i)
      for (int j = 0; j < A_.cols(); ++j) r.push_back(i), c.push_back(j);
  }
  bool jacobianValues(const Eigen::Ref<const VecX>&, bool, Eigen::Ref<VecX> v) override {
    int k = 0;
    for (int i = 0; i < A_.rows(); ++i)
      for (int j = 0; j < A_.cols(); ++j) v(k++) = A_(i, j);
    return true;
  }
  void hessianStructure(std::vector<int>& r, std::vector<int>& c) const override {
    r.clear();
    c.clear();
    for (int i = 0; i < A_.cols(); ++i)
      for (int j = 0; j <= i; ++j) r.push_back(i), c.push_back(j);
  }
  bool hessianValues(const Eigen::Ref<const VecX>&, bool, double sigma,
                     const Eigen::Ref<const VecX>&, Eigen::Ref<VecX> v) override {
    int k = 0;
    for (int i = 0; i < A_.cols(); ++i)
      for (int j = 0; j <= i; ++j) v(k++) = sigma * qp_.H(i, j);
    return true;
  }

 private:
  const DenseQp& qp_;
  MatX A_;
};

}  // namespace skinbot::motion
