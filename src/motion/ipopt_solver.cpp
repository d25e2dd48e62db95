#include "motion/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

#include "core/error.h"

namespace skinbot::motion {
namespace {

using Ipopt::Index;
using Ipopt::Number;

std::string statusText(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Ipopt_Internal_Error (" + std::to_string(static_cast<int>(s)) + ")";
  }
}

/// The TNLP adapter: forwards Ipopt's callbacks to an NlpProblem and keeps the final point.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(NlpProblem& problem, const IpoptOptions& options)
      : problem_(problem), options_(options), sizes_(problem.sizes()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = sizes_.n;
    m = sizes_.m;
    nnz_jac_g = sizes_.jac_nnz;
    nnz_h_lag = sizes_.hess_nnz;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    VecX xl(n), xu(n), gl(m), gu(m);
    problem_.bounds(xl, xu, gl, gu);
    std::copy(xl.data(), xl.data() + n, x_l);
    std::copy(xu.data(), xu.data() + n, x_u);
    std::copy(gl.data(), gl.data() + m, g_l);
    std::copy(gu.data(), gu.data() + m, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) {
      if (options_.x_start.size() == n) {
        std::copy(options_.x_start.data(), options_.x_start.data() + n, x);
      } else {
        VecX x0(n);
        problem_.initialPoint(x0);
        std::copy(x0.data(), x0.data() + n, x);
      }
    }
    const NlpMultipliers& mu = options_.multipliers_start;
    if (init_z) {
      if (mu.z_l.size() != n || mu.z_u.size() != n) return false;
      std::copy(mu.z_l.data(), mu.z_l.data() + n, z_l);
      std::copy(mu.z_u.data(), mu.z_u.data() + n, z_u);
    }
    if (init_lambda) {
      if (mu.lambda.size() != m) return false;
      std::copy(mu.lambda.data(), mu.lambda.data() + m, lambda);
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    return problem_.objective(Eigen::Map<const VecX>(x, n), new_x, obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    Eigen::Map<VecX> g(grad_f, n);
    return problem_.gradient(Eigen::Map<const VecX>(x, n), new_x, g);
  }
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    Eigen::Map<VecX> gm(g, m);
    return problem_.constraints(Eigen::Map<const VecX>(x, n), new_x, gm);
  }
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* i_row,
                  Index* j_col, Number* values) override {
    if (values == nullptr) {
      std::vector<int> rows, cols;
      problem_.jacobianStructure(rows, cols);
      if (static_cast<Index>(rows.size()) != nele_jac) return false;
      std::copy(rows.begin(), rows.end(), i_row);
      std::copy(cols.begin(), cols.end(), j_col);
      return true;
    }
    Eigen::Map<VecX> v(values, nele_jac);
    return problem_.jacobianValues(Eigen::Map<const VecX>(x, n), new_x, v);
  }
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool new_lambda, Index nele_hess, Index* i_row, Index* j_col,
              Number* values) override {
    if (values == nullptr) {
      std::vector<int> rows, cols;
      problem_.hessianStructure(rows, cols);
      if (static_cast<Index>(rows.size()) != nele_hess) return false;
      std::copy(rows.begin(), rows.end(), i_row);
      std::copy(cols.begin(), cols.end(), j_col);
      return true;
    }
    Eigen::Map<VecX> v(values, nele_hess);
    return problem_.hessianValues(Eigen::Map<const VecX>(x, n), new_x, obj_factor,
                                  Eigen::Map<const VecX>(lambda, m), v);
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result.x = Eigen::Map<const VecX>(x, n);
    result.multipliers.z_l = Eigen::Map<const VecX>(z_l, n);
    result.multipliers.z_u = Eigen::Map<const VecX>(z_u, n);
    result.multipliers.lambda = Eigen::Map<const VecX>(lambda, m);
    result.objective = obj_value;
  }

  IpoptResult result;

 private:
  NlpProblem& problem_;
  const IpoptOptions& options_;
  NlpSizes sizes_;
};

void checkOptions(const IpoptOptions& o, const NlpSizes& s) {
  if (o.max_iter <= 0) throwBadInput("ipopt options: max_iter must be > 0");
  if (!(o.tol > 0) || !(o.constr_viol_tol > 0) || !(o.acceptable_tol > 0)) {
    throwBadInput("ipopt options: tol, constr_viol_tol and acceptable_tol must be > 0");
  }
  if (o.print_level < 0 || o.print_level > 12) {
    throwBadInput("ipopt options: print_level must be in 0..12");
  }
  if (o.x_start.size() != 0 && o.x_start.size() != s.n) {
    throwBadInput("ipopt options: x_start has " + std::to_string(o.x_start.size()) +
                  " entries, the problem has " + std::to_string(s.n) + " variables");
  }
  const NlpMultipliers& mu = o.multipliers_start;
  if (!mu.empty() && (mu.lambda.size() != s.m || mu.z_l.size() != s.n || mu.z_u.size() != s.n)) {
    throwBadInput("ipopt options: warm-start multipliers must have m = " + std::to_string(s.m) +
                  " (lambda) and n = " + std::to_string(s.n) + " (z_l, z_u) entries");
  }
  if (o.hessian != "exact" && o.hessian != "limited-memory") {
    throwBadInput("ipopt options: hessian must be \"exact\" or \"limited-memory\", got \"" +
                  o.hessian + "\"");
  }
}

void setOptions(Ipopt::IpoptApplication& app, const IpoptOptions& o, bool warm) {
  Ipopt::OptionsList& opt = *app.Options();
  opt.SetIntegerValue("max_iter", o.max_iter);
  opt.SetNumericValue("tol", o.tol);
  opt.SetNumericValue("constr_viol_tol", o.constr_viol_tol);
  opt.SetNumericValue("acceptable_tol", o.acceptable_tol);
  opt.SetIntegerValue("print_level", o.print_level);
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetStringValue("hessian_approximation", o.hessian);
  if (o.max_wall_time_s > 0) opt.SetNumericValue("max_cpu_time", o.max_wall_time_s);
  if (!o.linear_solver.empty()) opt.SetStringValue("linear_solver", o.linear_solver);
  if (warm) {
    opt.SetStringValue("warm_start_init_point", "yes");
    opt.SetNumericValue("mu_init", o.warm_start_mu);
    opt.SetNumericValue("warm_start_bound_push", 1e-9);
    opt.SetNumericValue("warm_start_bound_frac", 1e-9);
    opt.SetNumericValue("warm_start_slack_bound_push", 1e-9);
    opt.SetNumericValue("warm_start_slack_bound_frac", 1e-9);
    opt.SetNumericValue("warm_start_mult_bound_push", 1e-9);
  }
}

}  // namespace

double maxBoundViolation(NlpProblem& problem, const Eigen::Ref<const VecX>& x) {
  const NlpSizes s = problem.sizes();
  VecX xl(s.n), xu(s.n), gl(s.m), gu(s.m), g(s.m);
  problem.bounds(xl, xu, gl, gu);
  if (s.m > 0 && !problem.constraints(x, true, g)) return std::numeric_limits<double>::infinity();
  double v = 0;
  for (int j = 0; j < s.m; ++j) v = std::max({v, gl(j) - g(j), g(j) - gu(j)});
  for (int j = 0; j < s.n; ++j) v = std::max({v, xl(j) - x(j), x(j) - xu(j)});
  return v;
}

IpoptResult solveWithIpopt(NlpProblem& problem, const IpoptOptions& options) {
  const NlpSizes sizes = problem.sizes();
  checkOptions(options, sizes);
  const bool warm = !options.multipliers_start.empty();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(true);
  setOptions(*app, options, warm);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    throwNumerical("ipopt: the solver could not be initialized (options or linear solver)");
  }
  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(problem, options);
  const auto start = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
  IpoptResult r = std::move(tnlp->result);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.status = statusText(status);
  r.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  r.infeasible = status == Ipopt::Infeasible_Problem_Detected;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) {
    r.iterations = stats->IterationCount();
  }
  if (r.x.size() == sizes.n) {
    r.max_constraint_violation = maxBoundViolation(problem, r.x);
  } else {
    r.max_constraint_violation = std::numeric_limits<double>::infinity();
  }
  return r;
}

}  // namespace skinbot::motion
